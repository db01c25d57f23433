/// \file SceneMeshes.cpp
/// \brief The obstacles of a scene: regions and mesh obstacles (file, placement, repair, decomposition).
#include "SceneParser.h"

#include <filesystem>

namespace gbt::io::detail
{
using yaml::at;
using yaml::join;

void SceneParser::parseObstacles(const YAML::Node &node, Scene &scene) const
{
    if (!node.IsDefined() || node.IsNull())
        return;
    if (!node.IsSequence())
        fail("obstacles", "expected a list of obstacles");
    for (std::size_t i = 0; i < node.size(); ++i)
    {
        const std::string path = at("obstacles", i);
        if (node[i].IsMap() && node[i]["mesh"].IsDefined())
        {
            checkKeys(node[i], path, {"mesh"});
            scene.obstacles.push_back(meshObstacle(node[i]["mesh"], join(path, "mesh")));
        }
        else
        {
            ObstacleSpec o;
            o.region = region(node[i], path, {"box", "polygon", "mesh"}, {});
            scene.obstacles.push_back(o);
        }
    }
}

std::string SceneParser::meshFile(const YAML::Node &node, const std::string &path) const
{
    std::filesystem::path resolved(string(node, path));
    if (resolved.is_relative() && !sourcePath_.empty())
        resolved = std::filesystem::path(sourcePath_).parent_path() / resolved;
    std::error_code ec;
    if (std::filesystem::is_directory(resolved, ec))
        fail(path, "'" + resolved.string() + "' is a directory, not a mesh file");
    if (!std::filesystem::exists(resolved, ec))
        fail(path, "no such mesh file '" + resolved.string() + "'");
    if (!std::filesystem::is_regular_file(resolved, ec))
        fail(path, "'" + resolved.string() + "' is not a regular file (a mesh file is needed)");
    return resolved.string();
}

ObstacleSpec SceneParser::meshObstacle(const YAML::Node &node, const std::string &path) const
{
    requireMap(node, path);
    // 2D scenes use the mesh's footprint (geometry::footprintPartition): no fallback there.
    if (d_ == 2 && node["fallback"].IsDefined())
        fail(join(path, "fallback"), "a 2D scene uses the mesh's footprint, which needs no fallback");
    ObstacleSpec o;
    o.isMesh = true;
    o.footprint = d_ == 2;
    using P = const std::string &;
    using V = const YAML::Node &;
    const bool solid = d_ == 3;
    readKeys(node, path,
             {{"file", [&](V v, P p) { o.meshFile = meshFile(v, p); }, true},
              {"scale",
               [&](V v, P p)
               {
                   o.placement.scale = number(v, p);
                   if (!(o.placement.scale > 0.0))
                       fail(p, "must be positive");
               }},
              {"translation",
               [&](V t, P p)
               {
                   if (d_ == 2 && t.IsSequence() && t.size() == 2)
                       o.placement.translation << vector(t, p, 2), 0.0;
                   else
                       o.placement.translation = vector(t, p, 3);
               }},
              {"rotation_rpy", [&](V v, P p) { o.placement.rotationRpy = vector(v, p, 3); }},
              {"fallback",
               [&](V v, P p)
               {
                   o.decomposition.fallback = oneOf(v, p, {"hull", "slabs"}, "fallback") == "hull"
                                                  ? geometry::MeshFallback::Hull
                                                  : geometry::MeshFallback::Slabs;
               },
               false, solid},
              {"repair", store(o.repair.enabled, &YamlReader::boolean)},
              {"weld_tolerance", store(o.repair.weldTolerance, &YamlReader::nonNegative)},
              {"max_hole_size", store(o.repair.maxHoleSize, &YamlReader::nonNegative)},
              {"max_hole_edges", store(o.repair.maxHoleEdges, &YamlReader::nonNegativeInteger)},
              {"thickness", store(o.decomposition.minThickness, &YamlReader::positive)},
              {"max_exact_faces", store(o.decomposition.maxExactFaces, &YamlReader::positiveInteger), false, solid},
              {"cover_resolution", store(o.decomposition.coverResolution, &YamlReader::positiveInteger), false, solid},
              {"exact_seconds", store(o.decomposition.exactSeconds, &YamlReader::nonNegative), false, solid}});
    return o;
}
} // namespace gbt::io::detail
