/// \file SceneTest.cpp
/// \brief Tests of the scene file parser: valid scenes, the bundled examples and a table of broken
/// scenes, each of which must name the offending key and the reason.
#include "gbt/io/Scene.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace
{
using gbt::io::loadScene;
using gbt::io::parseScene;
using gbt::io::Scene;
using gbt::io::SceneError;

/// \brief The top-level sections of a valid 2D single-integrator scene, in file order.
const std::vector<std::pair<std::string, std::string>> &baseSections()
{
    static const std::vector<std::pair<std::string, std::string>> sections{
        {"workspace", "workspace: {bounds: [[0, 100], [0, 100]]}"},
        {"system", "system:\n"
                   "  model: single_integrator\n"
                   "  dt: 0.1\n"
                   "  process_noise: 0.04\n"
                   "  feedback_gain: 7.0\n"
                   "  control_bounds: [-10, 10]\n"
                   "  steps: [1, 20]"},
        {"measurement_regions", "measurement_regions:\n"
                                "  - {box: {min: [50, 0], max: [100, 30]}, noise: 0.01}"},
        {"obstacles", "obstacles:\n"
                      "  - {box: {min: [0, 50], max: [43, 80]}}"},
        {"start", "start: {mean: [10, 10], covariance: 5.0}"},
        {"goal", "goal: {ball: {center: [90, 90], radius: 10}}"},
        {"chance", "chance: {p_safe: 0.95, checker: sum_of_bounds}"},
        {"planner", "planner: {name: sst, metric: wasserstein, time: 10, seed: 1}"},
    };
    return sections;
}

/// \brief The base scene with some sections replaced ("" removes one); sections not in the base
/// are appended.
std::string sceneWith(const std::map<std::string, std::string> &replace = {})
{
    std::string text;
    for (const auto &[key, body] : baseSections())
    {
        const auto it = replace.find(key);
        const std::string &s = it == replace.end() ? body : it->second;
        if (!s.empty())
            text += s + "\n";
    }
    for (const auto &[key, body] : replace)
    {
        bool known = false;
        for (const auto &section : baseSections())
            known = known || section.first == key;
        if (!known)
            text += body + "\n";
    }
    return text;
}

/// \brief A valid 3D double-integrator scene with the system and obstacles sections replaceable.
std::string scene3d(const std::string &system = "", const std::string &obstacles = "")
{
    const std::string defaultSystem = "system:\n"
                                      "  model: double_integrator\n"
                                      "  dt: 0.1\n"
                                      "  process_noise: 0.01\n"
                                      "  feedback_gain: {state_weight: 1.0, control_weight: 0.1}\n"
                                      "  control_bounds: [-3, 3]\n"
                                      "  velocity_bounds: [[-5, 5], [-5, 5], [-2, 2]]\n";
    return "name: uav\n"
           "workspace: {bounds: [[0, 100], [0, 100], [0, 30]]}\n"
           "robot: {radius: 0.5}\n" +
           (system.empty() ? defaultSystem : system) +
           "measurement_regions:\n"
           "  - {ball: {center: [50, 50, 20], radius: 30}, noise: [[0.25, 0, 0], [0, 0.25, 0], [0, 0, 1]]}\n" +
           (obstacles.empty() ? "obstacles:\n  - {box: {min: [25, 0, 0], max: [40, 55, 30]}}\n" : obstacles) +
           "start: {mean: [10, 10, 15], covariance: 0.25}\n"
           "goal: {box: {min: [85, 75, 10], max: [95, 85, 20]}}\n"
           "planner: {metric: w2, lambda_max: 2.0}\n";
}

/// \brief \a text with the first occurrence of \a from replaced by \a to.
std::string replaced(std::string text, const std::string &from, const std::string &to)
{
    const auto pos = text.find(from);
    if (pos != std::string::npos)
        text.replace(pos, from.size(), to);
    return text;
}

TEST(SceneTest, SingleIntegrator2D)
{
    const std::string text =
        sceneWith({{"obstacles", "obstacles:\n"
                                 "  - {box: {min: [0, 50], max: [43, 80]}}\n"
                                 "  - {polygon: [[60, 10], [70, 10], [70, 20], [65, 15], [60, 20], [60, 10]]}"},
                   {"chance", ""},
                   {"planner", ""}});
    const Scene s = parseScene(text, "/some/dir/my_scene.yaml");
    EXPECT_EQ(s.name, "my_scene");
    EXPECT_EQ(s.sourcePath, "/some/dir/my_scene.yaml");
    ASSERT_EQ(s.workspaceDim(), 2u);
    EXPECT_EQ(s.workspaceLower, Eigen::Vector2d(0, 0));
    EXPECT_EQ(s.workspaceUpper, Eigen::Vector2d(100, 100));
    EXPECT_EQ(s.robotRadius, 0.0);

    const auto &sys = s.system;
    EXPECT_EQ(sys.model, "single_integrator");
    EXPECT_DOUBLE_EQ(sys.dt, 0.1);
    ASSERT_EQ(sys.stateDim(), 2u);
    ASSERT_EQ(sys.controlDim(), 2u);
    const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
    EXPECT_TRUE(sys.A.isApprox(I));
    EXPECT_TRUE(sys.B.isApprox(0.1 * I));
    EXPECT_TRUE(sys.C.isApprox(I));
    EXPECT_TRUE(sys.K.isApprox(7.0 * I));
    EXPECT_TRUE(sys.Q.isApprox(0.04 * I));
    EXPECT_NEAR(sys.closedLoopSpectralRadius(), 0.3, 1e-12);

    EXPECT_EQ(s.controlLower, Eigen::Vector2d(-10, -10));
    EXPECT_EQ(s.controlUpper, Eigen::Vector2d(10, 10));
    EXPECT_EQ(s.minSteps, 1u);
    EXPECT_EQ(s.maxSteps, 20u);
    EXPECT_EQ(s.velocityLower.size(), 0);

    ASSERT_EQ(s.measurementRegions.size(), 1u);
    EXPECT_EQ(s.measurementRegions[0].region.kind, gbt::geometry::Region::Kind::Box);
    EXPECT_TRUE(s.measurementRegions[0].R.isApprox(0.01 * I));

    ASSERT_EQ(s.obstacles.size(), 2u);
    EXPECT_EQ(s.obstacles[0].region.kind, gbt::geometry::Region::Kind::Box);
    EXPECT_EQ(s.obstacles[0].region.min, Eigen::Vector2d(0, 50));
    EXPECT_EQ(s.obstacles[0].region.max, Eigen::Vector2d(43, 80));
    EXPECT_EQ(s.obstacles[1].region.kind, gbt::geometry::Region::Kind::Polygon);
    EXPECT_EQ(s.obstacles[1].region.vertices.size(), 5u) << "the repeated closing vertex is dropped";

    EXPECT_EQ(s.startMean, Eigen::Vector2d(10, 10));
    EXPECT_TRUE(s.startCovariance.isApprox(5.0 * I));

    EXPECT_EQ(s.goal.kind, gbt::geometry::Region::Kind::Ball);
    EXPECT_EQ(s.goal.center, Eigen::Vector2d(90, 90));
    EXPECT_EQ(s.goal.radius, 10.0);

    // Defaults of the omitted sections.
    EXPECT_EQ(s.pSafe, 0.95);
    EXPECT_EQ(s.checker, "sum_of_bounds");
    const gbt::io::PlannerSettings defaults;
    EXPECT_EQ(s.planner.name, defaults.name);
    EXPECT_EQ(s.planner.metric, defaults.metric);
    EXPECT_EQ(s.planner.time, defaults.time);
    EXPECT_EQ(s.planner.seed, defaults.seed);
    EXPECT_EQ(s.planner.lambdaMax.size(), 0);
}

TEST(SceneTest, InMemoryDefaults)
{
    const Scene s = parseScene(sceneWith({{"system", "system:\n"
                                                     "  model: single_integrator\n"
                                                     "  dt: 0.1\n"
                                                     "  process_noise: [[0.04, 0.01], [0.01, 0.05]]\n"
                                                     "  feedback_gain: [[7, 0], [0, 5]]\n"
                                                     "  control_bounds: [[-10, 10], [-5, 20]]"}}));
    EXPECT_EQ(s.name, "scene");
    EXPECT_EQ(s.sourcePath, "");
    EXPECT_EQ(s.controlLower, Eigen::Vector2d(-10, -5));
    EXPECT_EQ(s.controlUpper, Eigen::Vector2d(10, 20));
    EXPECT_EQ(s.system.Q(0, 1), 0.01);
    EXPECT_EQ(s.system.K(1, 1), 5.0);
    EXPECT_EQ(s.minSteps, 1u);
    EXPECT_EQ(s.maxSteps, 20u);
}

TEST(SceneTest, DoubleIntegrator3D)
{
    const Scene s = parseScene(scene3d());
    EXPECT_EQ(s.name, "uav");
    ASSERT_EQ(s.workspaceDim(), 3u);
    const auto &sys = s.system;
    EXPECT_EQ(sys.model, "double_integrator");
    ASSERT_EQ(sys.stateDim(), 6u);
    ASSERT_EQ(sys.controlDim(), 3u);
    ASSERT_EQ(sys.measurementDim(), 3u);
    EXPECT_TRUE(sys.A.topLeftCorner(3, 3).isApprox(Eigen::Matrix3d::Identity()));
    EXPECT_TRUE(sys.A.topRightCorner(3, 3).isApprox(0.1 * Eigen::Matrix3d::Identity()));
    EXPECT_TRUE(sys.B.topRows(3).isApprox(0.005 * Eigen::Matrix3d::Identity()));
    EXPECT_TRUE(sys.B.bottomRows(3).isApprox(0.1 * Eigen::Matrix3d::Identity()));
    EXPECT_TRUE(sys.Q.isApprox(0.01 * Eigen::MatrixXd::Identity(6, 6)));
    ASSERT_EQ(sys.K.rows(), 3);
    ASSERT_EQ(sys.K.cols(), 6);
    EXPECT_LT(sys.closedLoopSpectralRadius(), 1.0);
    EXPECT_GT(sys.K(0, 0), 0.0);
    EXPECT_GT(sys.K(0, 3), 0.0);

    EXPECT_EQ(s.robotRadius, 0.5);
    EXPECT_EQ(s.controlLower, Eigen::Vector3d::Constant(-3));
    EXPECT_EQ(s.velocityLower, Eigen::Vector3d(-5, -5, -2));
    EXPECT_EQ(s.velocityUpper, Eigen::Vector3d(5, 5, 2));
    ASSERT_EQ(s.startMean.size(), 6);
    EXPECT_EQ(s.startMean.head(3), Eigen::Vector3d(10, 10, 15));
    EXPECT_EQ(s.startMean.tail(3), Eigen::Vector3d::Zero()) << "d values mean zero velocity";
    EXPECT_TRUE(s.startCovariance.isApprox(0.25 * Eigen::MatrixXd::Identity(6, 6)));
    ASSERT_EQ(s.measurementRegions.size(), 1u);
    EXPECT_EQ(s.measurementRegions[0].region.kind, gbt::geometry::Region::Kind::Ball);
    EXPECT_EQ(s.measurementRegions[0].R(2, 2), 1.0);
    EXPECT_EQ(s.goal.kind, gbt::geometry::Region::Kind::Box);
    EXPECT_EQ(s.planner.metric, "wasserstein");
    EXPECT_EQ(s.planner.lambdaMax, Eigen::VectorXd::Constant(6, 2.0));
}

TEST(SceneTest, LinearModel)
{
    const std::string system = "system:\n"
                               "  model: linear\n"
                               "  dt: 0.1\n"
                               "  A: [[1, 0, 0], [0, 1, 0], [0, 0, 0.5]]\n"
                               "  B: [[0.1, 0], [0, 0.1], [0, 0]]\n"
                               "  C: [[1, 0, 0], [0, 1, 0]]\n"
                               "  Q: 0.01\n"
                               "  K: [[5, 0, 0], [0, 5, 0]]\n"
                               "  velocity_bounds: [[-1, 1]]\n"
                               "  control_bounds: [-1, 1]\n";
    const std::string text = "workspace: {bounds: [[0, 10], [0, 10]]}\n" + system +
                             "measurement_regions: [{box: {min: [0, 0], max: [5, 5]}, noise: [[1, 0], [0, 2]]}]\n"
                             "start: {mean: [1, 1, 0], covariance: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n"
                             "goal: {polygon: [[8, 8], [9, 8], [9, 9]]}\n"
                             "planner: {metric: l2, lambda_max: [1, 2, 3], name: kpiece1}\n";
    const Scene s = parseScene(text);
    EXPECT_EQ(s.system.model, "linear");
    EXPECT_EQ(s.system.workspaceDim, 2u);
    EXPECT_EQ(s.system.stateDim(), 3u);
    EXPECT_EQ(s.system.controlDim(), 2u);
    EXPECT_EQ(s.system.measurementDim(), 2u);
    EXPECT_EQ(s.system.A(2, 2), 0.5);
    EXPECT_EQ(s.system.K(1, 1), 5.0);
    EXPECT_EQ(s.measurementRegions[0].R(1, 1), 2.0);
    EXPECT_EQ(s.goal.kind, gbt::geometry::Region::Kind::Polygon);
    EXPECT_EQ(s.planner.metric, "euclidean");
    EXPECT_EQ(s.planner.name, "kpiece1");
    EXPECT_EQ(s.planner.lambdaMax, Eigen::Vector3d(1, 2, 3));
}

TEST(SceneTest, PlannerAndChanceSettings)
{
    const Scene s = parseScene(
        sceneWith({{"chance", "chance: {p_safe: 0.99, checker: blackmore}"},
                   {"planner", "planner: {name: rrt, metric: euclidean, time: 2.5, seed: 42, goal_bias: 0.1,\n"
                               "          sampling_bias: 0.2, lambda_low: 0.5, lambda_max: auto,\n"
                               "          selection_radius: 0.5, pruning_radius: 2.0}"}}));
    EXPECT_EQ(s.pSafe, 0.99);
    EXPECT_EQ(s.checker, "blackmore");
    EXPECT_EQ(s.planner.name, "rrt");
    EXPECT_EQ(s.planner.metric, "euclidean");
    EXPECT_EQ(s.planner.time, 2.5);
    EXPECT_EQ(s.planner.seed, 42u);
    EXPECT_EQ(s.planner.goalBias, 0.1);
    EXPECT_EQ(s.planner.samplingBias, 0.2);
    EXPECT_EQ(s.planner.lambdaLow, 0.5);
    EXPECT_EQ(s.planner.lambdaMax.size(), 0);
    EXPECT_EQ(s.planner.selectionRadius, 0.5);
    EXPECT_EQ(s.planner.pruningRadius, 2.0) << "pruning_radius > selection_radius is allowed";
}

TEST(SceneTest, EveryModelDeclaresItsStateLayout)
{
    const std::filesystem::path dir = std::filesystem::path(GBT_SOURCE_DIR) / "examples" / "scenes";
    std::set<std::string> seen;
    for (const auto &entry : std::filesystem::directory_iterator(dir))
    {
        if (entry.path().extension() != ".yaml")
            continue;
        SCOPED_TRACE(entry.path().string());
        const Scene s = loadScene(entry.path().string());
        seen.insert(s.system.model);
        ASSERT_EQ(s.stateLayout.size(), s.system.stateDim());
        EXPECT_EQ(s.stateLayout.front(), "x");
        if (s.system.model == "double_integrator" || s.system.model == "linearized_unicycle")
            EXPECT_EQ(s.stateLayout[s.workspaceDim()], "vx");
    }
    for (const gbt::io::ModelInfo &info : gbt::io::modelRegistry())
    {
        EXPECT_FALSE(info.description.empty()) << info.name;
        EXPECT_TRUE(seen.count(info.name)) << info.name << " has no example scene";
    }
    EXPECT_EQ(gbt::io::modelNames(),
              (std::vector<std::string>{"single_integrator", "double_integrator", "linearized_unicycle", "linear"}));
}

TEST(SceneTest, BundledExamplesParse)
{
    const std::filesystem::path dir = std::filesystem::path(GBT_SOURCE_DIR) / "examples" / "scenes";
    std::vector<std::string> names;
    for (const auto &entry : std::filesystem::directory_iterator(dir))
    {
        if (entry.path().extension() != ".yaml")
            continue;
        SCOPED_TRACE(entry.path().string());
        EXPECT_NO_THROW({
            try
            {
                const Scene s = loadScene(entry.path().string());
                EXPECT_EQ(s.sourcePath, entry.path().string());
            }
            catch (const SceneError &e)
            {
                ADD_FAILURE() << e.what();
                throw;
            }
        });
        names.push_back(entry.path().filename().string());
    }
    for (const char *expected : {"env1_open.yaml", "env2_narrow_passage.yaml", "env3_block.yaml",
                                 "uav3d_double_integrator.yaml", "default.yaml"})
        EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;

    const Scene def = loadScene((dir / "default.yaml").string());
    const Scene env3 = loadScene((dir / "env3_block.yaml").string());
    EXPECT_EQ(def.name, "default");
    EXPECT_EQ(def.obstacles.size(), env3.obstacles.size());
    EXPECT_EQ(def.controlUpper, env3.controlUpper);
    EXPECT_EQ(def.goal.radius, env3.goal.radius);

    const Scene uav = loadScene((dir / "uav3d_double_integrator.yaml").string());
    EXPECT_EQ(uav.system.model, "double_integrator");
    EXPECT_LT(uav.system.closedLoopSpectralRadius(), 1.0);
    EXPECT_NEAR(uav.system.K(0, 0), 2.5857, 1e-3);
    EXPECT_NEAR(uav.system.K(0, 3), 3.4434, 1e-3);
}

/// Standard normal CDF.
double Phi(double x)
{
    return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

TEST(SceneTest, Env1GoalRadiusIsFeasibleWithoutMeasurements)
{
    // The computation written in env1_open.yaml: without measurements Lambda stays 0 and
    // Sigma_N = (5 + 0.04 N) I; the goal bound over the 16 faces of the inscribed 16-gon, with the
    // mean at the centre, must not exceed Delta after the 113 steps of the straight line at
    // 10 m/s, nor (the margin claimed there) after 190 steps; radius 4 (the reference code's)
    // must not be enough even at the start.
    const Scene s =
        loadScene((std::filesystem::path(GBT_SOURCE_DIR) / "examples" / "scenes" / "env1_open.yaml").string());
    const double delta = 1.0 - s.pSafe;
    const auto missBound = [&](double r, unsigned steps)
    {
        const double sigma = std::sqrt(s.startCovariance(0, 0) + steps * s.system.Q(0, 0));
        return 16.0 * Phi(-r * std::cos(M_PI / 16.0) / sigma);
    };
    EXPECT_LE(missBound(s.goal.radius, 113), delta);
    EXPECT_LE(missBound(s.goal.radius, 190), delta);
    EXPECT_GT(missBound(s.goal.radius, 200), delta) << "the comment's limit of 196 steps";
    EXPECT_GT(missBound(4.0, 0), delta);
}

/// \brief One broken scene: the text (or, with isPath, a file path for loadScene), the key that
/// the error must name and a substring of the reason.
struct BrokenScene
{
    std::string name;
    std::string text;
    std::string key;
    std::string reason;
    bool isPath{false};
};

std::string systemWith(const std::string &lines)
{
    return "system:\n"
           "  model: single_integrator\n"
           "  dt: 0.1\n"
           "  control_bounds: [-10, 10]\n" +
           lines;
}

std::vector<BrokenScene> brokenScenes()
{
    const std::string noiseAndGain = "  process_noise: 0.04\n  feedback_gain: 7.0\n";
    return {
        {"unknown top-level key", sceneWith({{"colour", "colour: red"}}), "colour", "unknown key"},
        {"unknown nested key", sceneWith({{"system", systemWith("  process_noise: 0.04\n  feedbak_gain: 7.0")}}),
         "system.feedbak_gain", "unknown key"},
        {"unknown key in a list item",
         sceneWith({{"obstacles", "obstacles:\n  - {box: {min: [0, 50], max: [43, 80]}}\n"
                                  "  - {box: {min: [0, 50], max: [43, 80], mid: [1, 1]}}"}}),
         "obstacles[1].box.mid", "unknown key"},
        {"duplicate key", sceneWith({{"system", systemWith(noiseAndGain + "  dt: 0.2")}}), "system.dt",
         "duplicate key"},
        {"malformed YAML syntax",
         "workspace: {bounds: [[0, 100], [0, 100]]}\nsystem:\n  model: [single_integrator\n  dt: 0.1\n", "",
         "YAML syntax error at line"},
        {"empty document", "# nothing here\n", "", "empty"},
        {"top level is a list", "- workspace\n- system\n", "", "expected a map"},
        {"missing workspace", sceneWith({{"workspace", ""}}), "workspace", "missing"},
        {"missing goal", sceneWith({{"goal", ""}}), "goal", "missing"},
        {"empty bounds (lo >= hi)", sceneWith({{"workspace", "workspace: {bounds: [[0, 100], [5, 5]]}"}}),
         "workspace.bounds[1]", "empty interval"},
        {"4-axis workspace", sceneWith({{"workspace", "workspace: {bounds: [[0, 1], [0, 1], [0, 1], [0, 1]]}"}}),
         "workspace.bounds", "expected 2 or 3 axes"},
        {"NaN in a bound", sceneWith({{"workspace", "workspace: {bounds: [[0, .nan], [0, 100]]}"}}),
         "workspace.bounds[0][1]", "not a finite number"},
        {"infinite bound", sceneWith({{"workspace", "workspace: {bounds: [[-.inf, 100], [0, 100]]}"}}),
         "workspace.bounds[0][0]", "not a finite number"},
        {"bounds not pairs", sceneWith({{"workspace", "workspace: {bounds: [[0, 100, 5], [0, 100]]}"}}),
         "workspace.bounds[0]", "expected a list of 2 numbers"},
        {"non-SPD process_noise matrix",
         sceneWith({{"system", systemWith("  process_noise: [[1, 2], [2, 1]]\n  feedback_gain: 7.0")}}),
         "system.process_noise", "not symmetric positive definite"},
        {"wrong-shape matrix",
         sceneWith({{"system", systemWith("  process_noise: [[1, 0, 0], [0, 1, 0]]\n  feedback_gain: 7.0")}}),
         "system.process_noise", "expected a 2x2 matrix"},
        {"ragged gain matrix",
         sceneWith({{"system", systemWith("  process_noise: 0.04\n  feedback_gain: [[7, 0], [0]]")}}),
         "system.feedback_gain", "expected a 2x2 matrix"},
        {"negative dt",
         sceneWith({{"system", "system:\n  model: single_integrator\n  dt: -0.1\n" + noiseAndGain +
                                   "  control_bounds: [-10, 10]"}}),
         "system.dt", "must be positive"},
        {"dt not a number",
         sceneWith({{"system", "system:\n  model: single_integrator\n  dt: fast\n" + noiseAndGain +
                                   "  control_bounds: [-10, 10]"}}),
         "system.dt", "expected a number"},
        {"quoted number",
         sceneWith({{"system", "system:\n  model: single_integrator\n  dt: \"0.1\"\n" + noiseAndGain +
                                   "  control_bounds: [-10, 10]"}}),
         "system.dt", "expected a number"},
        {"unknown model", sceneWith({{"system", "system:\n  model: bicycle\n  dt: 0.1"}}), "system.model",
         "unknown model 'bicycle'"},
        {"linearized unicycle without noise",
         sceneWith({{"system", "system:\n  model: linearized_unicycle\n  dt: 0.1"}}), "system.process_noise",
         "missing"},
        {"key of another model", sceneWith({{"system", systemWith(noiseAndGain + "  velocity_bounds: [-1, 1]")}}),
         "system.velocity_bounds", "not used by model single_integrator"},
        {"preset key in a linear model",
         sceneWith({{"system", "system:\n  model: linear\n  dt: 0.1\n  A: [[1, 0], [0, 1]]\n"
                               "  B: [[0.1, 0], [0, 0.1]]\n  C: [[1, 0], [0, 1]]\n  Q: 0.04\n"
                               "  K: [[7, 0], [0, 7]]\n  process_noise: 0.04\n  control_bounds: [-10, 10]"}}),
         "system.process_noise", "not used by model linear"},
        {"linear model with a non-square A",
         sceneWith({{"system", "system:\n  model: linear\n  dt: 0.1\n  A: [[1, 0, 0], [0, 1, 0]]\n"
                               "  B: [[0.1, 0], [0, 0.1]]\n  C: [[1, 0], [0, 1]]\n  Q: 0.04\n"
                               "  K: [[7, 0], [0, 7]]\n  control_bounds: [-10, 10]"}}),
         "system.A", "expected a square matrix"},
        {"unstable feedback gain", sceneWith({{"system", systemWith("  process_noise: 0.04\n  feedback_gain: 30")}}),
         "system", "not stable"},
        {"steps min > max", sceneWith({{"system", systemWith(noiseAndGain + "  steps: [5, 2]")}}), "system.steps",
         "larger than max"},
        {"steps zero", sceneWith({{"system", systemWith(noiseAndGain + "  steps: [0, 2]")}}), "system.steps",
         "at least 1"},
        {"steps not integers", sceneWith({{"system", systemWith(noiseAndGain + "  steps: [1.5, 2]")}}),
         "system.steps[0]", "expected an integer"},
        {"control_bounds wrong count",
         sceneWith({{"system", "system:\n  model: single_integrator\n  dt: 0.1\n" + noiseAndGain +
                                   "  control_bounds: [[-1, 1], [-1, 1], [-1, 1]]"}}),
         "system.control_bounds", "expected 2 pairs"},
        {"missing control_bounds",
         sceneWith({{"system", "system:\n  model: single_integrator\n  dt: 0.1\n" + noiseAndGain}}),
         "system.control_bounds", "missing"},
        {"double integrator without velocity_bounds",
         scene3d("system:\n  model: double_integrator\n  dt: 0.1\n  process_noise: 0.01\n"
                 "  feedback_gain: {state_weight: 1.0, control_weight: 0.1}\n  control_bounds: [-3, 3]\n"),
         "system.velocity_bounds", "missing"},
        {"double integrator with a scalar gain",
         scene3d("system:\n  model: double_integrator\n  dt: 0.1\n  process_noise: 0.01\n"
                 "  feedback_gain: 7\n  control_bounds: [-3, 3]\n  velocity_bounds: [-5, 5]\n"),
         "system.feedback_gain", "LQR weights"},
        {"LQR control weight not SPD",
         scene3d("system:\n  model: double_integrator\n  dt: 0.1\n  process_noise: 0.01\n"
                 "  feedback_gain: {state_weight: 1.0, control_weight: 0}\n  control_bounds: [-3, 3]\n"
                 "  velocity_bounds: [-5, 5]\n"),
         "system.feedback_gain.control_weight", "must be positive"},
        {"negative robot radius", sceneWith({{"robot", "robot: {radius: -1}"}}), "robot.radius",
         "must not be negative"},
        {"box min > max", sceneWith({{"obstacles", "obstacles:\n  - {box: {min: [50, 50], max: [43, 80]}}"}}),
         "obstacles[0].box", "empty box"},
        {"box with wrong dimension",
         sceneWith({{"obstacles", "obstacles:\n  - {box: {min: [0, 50, 0], max: [43, 80, 1]}}"}}),
         "obstacles[0].box.min", "expected a list of 2 numbers"},
        {"self-intersecting polygon",
         sceneWith({{"obstacles", "obstacles:\n  - {polygon: [[0, 0], [10, 10], [10, 0], [0, 10]]}"}}),
         "obstacles[0].polygon", "not a simple polygon"},
        {"polygon with two vertices", sceneWith({{"obstacles", "obstacles:\n  - {polygon: [[0, 0], [10, 10]]}"}}),
         "obstacles[0].polygon", "at least 3"},
        {"polygon in 3D", scene3d("", "obstacles:\n  - {polygon: [[0, 0], [10, 0], [10, 10]]}\n"),
         "obstacles[0].polygon", "2D workspace"},
        {"3D start mean wrong length",
         replaced(scene3d(), "start: {mean: [10, 10, 15]", "start: {mean: [10, 10, 15, 0]"), "start.mean",
         "expected a list of 6 numbers (or 3"},
        {"start velocity outside velocity_bounds",
         replaced(scene3d(), "start: {mean: [10, 10, 15]", "start: {mean: [10, 10, 15, 0, 0, 3]"), "start.mean",
         "velocity"},
        {"mesh obstacle",
         sceneWith({{"obstacles", "obstacles:\n  - {mesh: {file: ../meshes/forest.obj, scale: 1.0}}"}}),
         "obstacles[0].mesh.file", "no such mesh file"},
        {"obstacle without shape", sceneWith({{"obstacles", "obstacles:\n  - {}"}}), "obstacles[0]",
         "expected one shape"},
        {"noise not SPD",
         sceneWith({{"measurement_regions", "measurement_regions:\n"
                                            "  - {box: {min: [50, 0], max: [100, 30]}, noise: 0.01}\n"
                                            "  - {ball: {center: [10, 10], radius: 5}, noise: [[1, 0], [0, -1]]}"}}),
         "measurement_regions[1].noise", "not symmetric positive definite"},
        {"noise missing",
         sceneWith({{"measurement_regions", "measurement_regions:\n  - {box: {min: [50, 0], max: [100, 30]}}"}}),
         "measurement_regions[0].noise", "missing"},
        {"start mean wrong length", sceneWith({{"start", "start: {mean: [10, 10, 10], covariance: 5.0}"}}),
         "start.mean", "expected a list of 2 numbers"},
        {"start outside workspace", sceneWith({{"start", "start: {mean: [-5, 10], covariance: 5.0}"}}), "start.mean",
         "outside the workspace"},
        {"start covariance not SPD", sceneWith({{"start", "start: {mean: [10, 10], covariance: [[1, 0], [0, 0]]}"}}),
         "start.covariance", "not symmetric positive definite"},
        {"start covariance negative scalar", sceneWith({{"start", "start: {mean: [10, 10], covariance: -1}"}}),
         "start.covariance", "must be positive"},
        {"goal outside workspace", sceneWith({{"goal", "goal: {ball: {center: [95, 95], radius: 10}}"}}), "goal",
         "not inside the workspace"},
        {"goal ball radius zero", sceneWith({{"goal", "goal: {ball: {center: [90, 90], radius: 0}}"}}),
         "goal.ball.radius", "must be positive"},
        {"goal with two shapes",
         sceneWith({{"goal", "goal: {ball: {center: [90, 90], radius: 1}, box: {min: [1, 1], max: [2, 2]}}"}}), "goal",
         "more than one shape"},
        {"p_safe = 1.5", sceneWith({{"chance", "chance: {p_safe: 1.5}"}}), "chance.p_safe", "strictly between 0 and 1"},
        {"unknown checker", sceneWith({{"chance", "chance: {checker: optimistic}"}}), "chance.checker",
         "unknown checker 'optimistic'"},
        {"unknown planner", sceneWith({{"planner", "planner: {name: prm}"}}), "planner.name", "unknown planner 'prm'"},
        {"unknown metric", sceneWith({{"planner", "planner: {metric: manhattan}"}}), "planner.metric",
         "unknown metric 'manhattan'"},
        {"lambda_max negative", sceneWith({{"planner", "planner: {lambda_max: -1}"}}), "planner.lambda_max",
         "must be positive"},
        {"lambda_max list entry negative", sceneWith({{"planner", "planner: {lambda_max: [1, -1]}"}}),
         "planner.lambda_max[1]", "must be positive"},
        {"lambda_max wrong length", sceneWith({{"planner", "planner: {lambda_max: [1, 1, 1]}"}}), "planner.lambda_max",
         "list of 2 positive numbers"},
        {"negative seed", sceneWith({{"planner", "planner: {seed: -3}"}}), "planner.seed", "expected an integer in"},
        {"goal_bias above 1", sceneWith({{"planner", "planner: {goal_bias: 1.2}"}}), "planner.goal_bias",
         "must lie in [0, 1]"},
        {"missing file", "/nonexistent/dir/no_such_scene.yaml", "", "no such file", true},
    };
}

TEST(SceneErrorTest, BrokenScenesNameKeyAndReason)
{
    const auto cases = brokenScenes();
    ASSERT_GE(cases.size(), 20u);
    for (const BrokenScene &c : cases)
    {
        SCOPED_TRACE(c.name);
        try
        {
            if (c.isPath)
                loadScene(c.text);
            else
                parseScene(c.text, "broken.yaml");
            ADD_FAILURE() << "no SceneError for:\n" << c.text;
        }
        catch (const SceneError &e)
        {
            EXPECT_EQ(e.key(), c.key) << e.what();
            EXPECT_NE(e.reason().find(c.reason), std::string::npos)
                << "reason '" << e.reason() << "' lacks '" << c.reason << "'";
        }
        catch (const std::exception &e)
        {
            ADD_FAILURE() << "not a SceneError: " << e.what();
        }
    }
}

TEST(SceneErrorTest, MessageNamesFileKeyAndReason)
{
    try
    {
        parseScene(sceneWith({{"colour", "colour: red"}}), "scenes/x.yaml");
        FAIL() << "no SceneError";
    }
    catch (const SceneError &e)
    {
        EXPECT_STREQ(e.what(), "scenes/x.yaml: colour: unknown key");
    }
}

TEST(SceneErrorTest, SyntaxErrorReportsLineAndColumn)
{
    try
    {
        parseScene("workspace: {bounds: [[0, 100], [0, 100]]}\nsystem:\n  model: [single_integrator\n  dt: 0.1\n");
        FAIL() << "no SceneError";
    }
    catch (const SceneError &e)
    {
        EXPECT_EQ(e.key(), "");
        EXPECT_NE(e.reason().find("line 4"), std::string::npos) << e.reason();
        EXPECT_NE(e.reason().find("column"), std::string::npos) << e.reason();
    }
}

TEST(SceneErrorTest, UnreadableFileAndDirectory)
{
    const std::filesystem::path dir = gbt::test::tempPath("gbt_scene_test_dir");
    std::filesystem::create_directories(dir);
    try
    {
        loadScene(dir.string());
        FAIL() << "no SceneError";
    }
    catch (const SceneError &e)
    {
        EXPECT_EQ(e.key(), "");
        EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos);
    }
    const std::filesystem::path file = dir / "bad.yaml";
    {
        std::ofstream out(file);
        out << sceneWith({{"start", "start: {mean: [10, 10], covariance: [[1, 0], [0, 0]]}"}});
    }
    try
    {
        loadScene(file.string());
        FAIL() << "no SceneError";
    }
    catch (const SceneError &e)
    {
        EXPECT_EQ(e.key(), "start.covariance");
        EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": start.covariance: ", 0), 0u) << e.what();
    }
    std::filesystem::remove_all(dir);
}
} // namespace
