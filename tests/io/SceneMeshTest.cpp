// Mesh obstacles in scene files: parsing, path resolution, errors naming the key, the planning
// problem built on the decomposed parts, and the consistency of every example scene's parts.
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "support/PartChecks.h"
#include "support/TempDir.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <ompl/util/Console.h>

namespace gbt::io
{
namespace
{
const std::string kHeader = R"(
workspace: {bounds: [[0, 100], [0, 100], [0, 30]]}
system:
  model: double_integrator
  dt: 0.1
  process_noise: 0.01
  feedback_gain: {state_weight: 1.0, control_weight: 0.1}
  control_bounds: [-3, 3]
  velocity_bounds: [-5, 5]
start: {mean: [5, 5, 20], covariance: 0.25}
goal: {ball: {center: [90, 90, 20], radius: 5}}
)";

std::string keyOf(const std::string &text, const std::string &origin)
{
    try
    {
        parseScene(text, origin);
    }
    catch (const SceneError &e)
    {
        return e.key() + ": " + e.reason();
    }
    return "no error";
}
} // namespace

TEST(SceneMeshTest, MeshObstacleIsResolvedAndDecomposed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::string origin = std::string(GBT_SOURCE_DIR) + "/examples/scenes/inline.yaml";
    const Scene s = parseScene(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, scale: 1.0, "
                                         "translation: [0, 0, 0], rotation_rpy: [0, 0, 0], fallback: slabs}}\n",
                               origin);
    ASSERT_EQ(s.obstacles.size(), 1u);
    EXPECT_TRUE(s.obstacles[0].isMesh);
    EXPECT_EQ(s.obstacles[0].decomposition.fallback, geometry::MeshFallback::Slabs);
    EXPECT_EQ(io::obstacleParts(s.obstacles[0]).size(), 12u);
    const planning::BeliefProblem problem(io::problemDescription(s));
    EXPECT_EQ(problem.obstacles()->size(), 12u);
}

TEST(SceneMeshTest, MeshErrorsNameTheKey)
{
    const std::string origin = std::string(GBT_SOURCE_DIR) + "/examples/scenes/inline.yaml";
    EXPECT_NE(
        keyOf(kHeader + "obstacles:\n  - {mesh: {file: nope.obj}}\n", origin).find("obstacles[0].mesh.file: no such"),
        std::string::npos);
    EXPECT_NE(keyOf(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, fallback: glue}}\n", origin)
                  .find("obstacles[0].mesh.fallback"),
              std::string::npos);
    EXPECT_NE(keyOf(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, scale: -1}}\n", origin)
                  .find("obstacles[0].mesh.scale"),
              std::string::npos);
    EXPECT_NE(keyOf(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, colour: red}}\n", origin)
                  .find("obstacles[0].mesh.colour"),
              std::string::npos);
    const std::string twoD = R"(
workspace: {bounds: [[0, 100], [0, 100]]}
system: {model: single_integrator, dt: 0.1, process_noise: 0.04, feedback_gain: 7, control_bounds: [-10, 10]}
start: {mean: [10, 10], covariance: 1}
goal: {box: {min: [80, 80], max: [90, 90]}}
obstacles:
  - {mesh: {file: ../../meshes/maze_floor.obj}}
)";
    // 2D scenes take the mesh's footprint: accepted, flagged, and without a 3D fallback key.
    const Scene s = parseScene(twoD, origin);
    ASSERT_EQ(s.obstacles.size(), 1u);
    EXPECT_TRUE(s.obstacles[0].isMesh);
    EXPECT_TRUE(s.obstacles[0].footprint);
    const std::string withFallback = R"(
workspace: {bounds: [[0, 100], [0, 100]]}
system: {model: single_integrator, dt: 0.1, process_noise: 0.04, feedback_gain: 7, control_bounds: [-10, 10]}
start: {mean: [10, 10], covariance: 1}
goal: {box: {min: [80, 80], max: [90, 90]}}
obstacles:
  - {mesh: {file: ../../meshes/maze_floor.obj, translation: [1, 2], fallback: hull}}
)";
    EXPECT_NE(keyOf(withFallback, origin).find("obstacles[0].mesh.fallback"), std::string::npos)
        << keyOf(withFallback, origin);
}

TEST(SceneMeshTest, RepairAndDecompositionKeys)
{
    const std::string origin = std::string(GBT_SOURCE_DIR) + "/examples/scenes/inline.yaml";
    const Scene s = parseScene(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, thickness: 0.2, "
                                         "max_exact_faces: 50, exact_seconds: 5, cover_resolution: 32, repair: false, "
                                         "weld_tolerance: 1e-5, max_hole_edges: 4, max_hole_size: 0.01}}\n",
                               origin);
    ASSERT_EQ(s.obstacles.size(), 1u);
    const io::ObstacleSpec &o = s.obstacles[0];
    EXPECT_EQ(o.decomposition.fallback, geometry::MeshFallback::Slabs); // the default
    EXPECT_EQ(o.decomposition.minThickness, 0.2);
    EXPECT_EQ(o.decomposition.maxExactFaces, 50u);
    EXPECT_EQ(o.decomposition.exactSeconds, 5.0);
    EXPECT_EQ(o.decomposition.coverResolution, 32u);
    EXPECT_FALSE(o.repair.enabled);
    EXPECT_EQ(o.repair.weldTolerance, 1e-5);
    EXPECT_EQ(o.repair.maxHoleEdges, 4u);
    EXPECT_EQ(o.repair.maxHoleSize, 0.01);
    for (const std::string bad : {"thickness: 0", "max_exact_faces: 0", "exact_seconds: -1", "cover_resolution: 1.5",
                                  "repair: maybe", "weld_tolerance: -1", "max_hole_edges: -2", "max_hole_size: x"})
    {
        const std::string key = "obstacles[0].mesh." + bad.substr(0, bad.find(':'));
        EXPECT_NE(
            keyOf(kHeader + "obstacles:\n  - {mesh: {file: ../../meshes/forest.obj, " + bad + "}}\n", origin).find(key),
            std::string::npos)
            << bad;
    }
}

// Every obstacle part of every example scene, as decomposed through the cache (the faces pushed
// out by the repair's displacement) and as the planner gets it (inflated by the robot radius): its
// vertices are those of its halfspaces, its box holds them, and the export writes it.
TEST(SceneMeshTest, EveryExampleSceneObstaclePartIsConsistent)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    std::vector<std::string> scenes;
    for (const auto &entry : std::filesystem::directory_iterator(std::string(GBT_SOURCE_DIR) + "/examples/scenes"))
        if (entry.path().extension() == ".yaml")
            scenes.push_back(entry.path().string());
    std::sort(scenes.begin(), scenes.end());
    ASSERT_GE(scenes.size(), 18u);
    gbt::test::PartStats stats;
    std::size_t meshScenes = 0;
    for (const std::string &file : scenes)
    {
        const Scene scene = loadScene(file);
        const bool hasMesh =
            std::any_of(scene.obstacles.begin(), scene.obstacles.end(), [](const ObstacleSpec &o) { return o.isMesh; });
        meshScenes += hasMesh ? 1 : 0;
        const std::string name = std::filesystem::path(file).filename().string();
        for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
            gbt::test::checkParts(obstacleParts(scene.obstacles[k]), name + " obstacle " + std::to_string(k), stats);
        gbt::test::checkParts(inflatedObstacleParts(scene), name + " (inflated)", stats);
    }
    std::cout << "[          ] " << stats.parts << " parts of " << scenes.size() << " scenes (" << meshScenes
              << " with meshes) checked\n";
    EXPECT_GE(meshScenes, 6u);
    EXPECT_EQ(stats.defective, 0u) << "of " << stats.parts << " parts";
    for (const auto &d : stats.defects)
        ADD_FAILURE() << d;
}

TEST(SceneMeshTest, BrokenMeshFileIsABadScene)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto dir = gbt::test::tempPath("gbt_scene_mesh");
    std::filesystem::create_directories(dir);
    {
        std::ofstream(dir / "empty.obj") << "# nothing\n";
    }
    const Scene s = parseScene(kHeader + "obstacles:\n  - {mesh: {file: empty.obj}}\n", (dir / "s.yaml").string());
    try
    {
        planning::BeliefProblem problem(io::problemDescription(s));
        FAIL() << "expected a SceneError";
    }
    catch (const SceneError &e)
    {
        EXPECT_EQ(e.key(), "obstacles[0].mesh");
        EXPECT_NE(e.reason().find("empty.obj"), std::string::npos) << e.reason();
    }
}
} // namespace gbt::io
