#include "FuzzEntry.h"

#include "gbt/geometry/MeshLoader.h"
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace gbt::fuzz
{
namespace
{
namespace fs = std::filesystem;

/// Where a scene "comes from": relative mesh paths resolve as in examples/scenes.
const std::string kSceneOrigin = std::string(GBT_SOURCE_DIR) + "/examples/scenes/fuzz_input.yaml";

constexpr std::array<const char *, 6> kMeshExtensions{".obj", ".stl", ".ply", ".dae", ".gltf", ".glb"};

std::string describe(const std::exception &e)
{
    return std::string("unexpected exception: ") + e.what();
}

std::string sceneProblem(const io::Scene &s)
{
    const unsigned d = s.workspaceDim();
    if (d != 2 && d != 3)
        return "workspace dimension " + std::to_string(d);
    if (!s.workspaceLower.allFinite() || !s.workspaceUpper.allFinite() ||
        !(s.workspaceLower.array() < s.workspaceUpper.array()).all())
        return "workspace bounds not finite and ordered";
    if (!(s.robotRadius >= 0.0) || !std::isfinite(s.robotRadius))
        return "robot radius";
    if (!(s.pSafe > 0.0 && s.pSafe < 1.0))
        return "p_safe outside (0, 1)";
    if (!std::isfinite(s.measurementMargin) || !std::isfinite(s.planner.time) || !(s.planner.time > 0.0))
        return "non-finite margin or planning time";
    if (s.minSteps < 1 || s.minSteps > s.maxSteps)
        return "step range";
    if (s.startMean.size() != s.system.A.rows() || !s.startMean.allFinite() || !s.startCovariance.allFinite())
        return "start belief";
    if (s.controlLower.size() != s.controlUpper.size() || !s.controlLower.allFinite() || !s.controlUpper.allFinite())
        return "control bounds";
    try
    {
        s.system.validate();
    }
    catch (const std::exception &e)
    {
        return std::string("the parsed system does not validate: ") + e.what();
    }
    return "";
}
} // namespace

std::string checkScene(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    try
    {
        const std::string problem = sceneProblem(io::parseScene(text, kSceneOrigin));
        return problem.empty() ? "" : "accepted a broken scene: " + problem;
    }
    catch (const io::SceneError &e)
    {
        if (std::string(e.what()).find(kSceneOrigin) == std::string::npos || e.reason().empty())
            return std::string("error without the file or a reason: ") + e.what();
        return "";
    }
    catch (const std::exception &e)
    {
        return describe(e);
    }
}

std::string checkPlan(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    planning::Plan plan;
    try
    {
        plan = io::planFromJson(text);
    }
    catch (const std::runtime_error &e)
    {
        return std::string(e.what()).rfind("plan file:", 0) == 0 ? "" : describe(e);
    }
    catch (const std::exception &e)
    {
        return describe(e);
    }
    try
    {
        const std::string once = io::planToJson(plan);
        const std::string twice = io::planToJson(io::planFromJson(once));
        return once == twice ? "" : "a plan read back from its own text differs";
    }
    catch (const std::exception &e)
    {
        return std::string("an accepted plan does not round-trip: ") + e.what();
    }
}

std::string meshExtension(std::uint8_t selector)
{
    return kMeshExtensions[selector % kMeshExtensions.size()];
}

std::string checkMesh(const std::uint8_t *data, std::size_t size)
{
    if (size == 0)
        return "";
    // One directory per process: glTF buffers or OBJ material files the input names resolve there.
    const fs::path dir = fs::temp_directory_path() / ("gbt_fuzz_mesh_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir);
    const std::string path = (dir / ("input" + meshExtension(data[0]))).string();
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try
    {
        const geometry::TriangleMesh mesh = geometry::loadMesh(path);
        if (mesh.triangles.empty())
            return "accepted a mesh without triangles";
        for (const auto &v : mesh.vertices)
            if (!v.allFinite())
                return "accepted a non-finite vertex";
        const int n = static_cast<int>(mesh.vertices.size());
        for (const auto &t : mesh.triangles)
            for (int i : t)
                if (i < 0 || i >= n)
                    return "accepted a triangle with vertex index " + std::to_string(i) + " of " + std::to_string(n);
        return "";
    }
    catch (const geometry::MeshError &e)
    {
        return std::string(e.what()).find(path) == std::string::npos
                   ? std::string("error without the file: ") + e.what()
                   : "";
    }
    catch (const std::exception &e)
    {
        return describe(e);
    }
}
} // namespace gbt::fuzz
