/// \file Scene.cpp
/// \brief The scene file parser (format: docs/scene-format.md): yaml-cpp in, a validated Scene out.
/// The top level and the order of the sections are here; the sections are read in
/// SceneSections.cpp, SceneModels.cpp, SceneRegions.cpp and SceneMeshes.cpp.
#include "gbt/io/Scene.h"

#include "SceneParser.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gbt::io
{
namespace
{
std::string composeMessage(const std::string &file, const std::string &key, const std::string &reason)
{
    if (key.empty())
        return file + ": " + reason;
    return file + ": " + key + ": " + reason;
}
} // namespace

SceneError::SceneError(const std::string &file, const std::string &key, const std::string &reason)
  : std::runtime_error(composeMessage(file, key, reason)), key_(key), reason_(reason)
{
}

Scene detail::SceneParser::parse(const YAML::Node &root)
{
    if (root.IsNull())
        fail("", "the scene is empty (expected a map with workspace, system, start and goal)");
    if (!root.IsMap())
        fail("", "expected a map of scene keys at the top level");
    checkKeys(root, "",
              {"name", "workspace", "robot", "system", "measurement_regions", "obstacles", "start", "goal", "chance",
               "planner"});

    Scene scene;
    scene.sourcePath = sourcePath_;
    scene.name = parseName(root["name"]);
    parseWorkspace(require(root, "", "workspace"), scene);
    parseRobot(root["robot"], scene);
    parseSystem(require(root, "", "system"), scene);
    parseMeasurementRegions(root["measurement_regions"], scene);
    parseObstacles(root["obstacles"], scene);
    parseStart(require(root, "", "start"), scene);
    parseGoal(require(root, "", "goal"), scene);
    parseChance(root["chance"], scene);
    parsePlanner(root["planner"], scene);
    return scene;
}

namespace
{
Scene parseDocument(const std::string &yamlText, const std::string &file, const std::string &sourcePath)
{
    detail::SceneParser parser(file, sourcePath);
    YAML::Node root;
    try
    {
        root = YAML::Load(yamlText);
    }
    catch (const YAML::ParserException &e)
    {
        parser.fail("", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                            std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
    catch (const YAML::Exception &e)
    {
        parser.fail("", std::string("YAML error: ") + e.what());
    }
    try
    {
        return parser.parse(root);
    }
    catch (const YAML::Exception &e)
    {
        parser.fail("", std::string("YAML error: ") + e.what());
    }
}
} // namespace

Scene loadScene(const std::string &path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw SceneError(path, "", "no such file");
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(path, "", "is a directory, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw SceneError(path, "", "cannot open the file for reading");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw SceneError(path, "", "cannot read the file");
    return parseDocument(text.str(), path, path);
}

Scene parseScene(const std::string &yamlText, const std::string &origin)
{
    const bool inMemory = origin.empty() || origin.front() == '<';
    return parseDocument(yamlText, origin, inMemory ? std::string() : origin);
}
} // namespace gbt::io
