// gbt simulate's verdict (exit 4) judges the frequency the plan's risk allocation bounds: the
// worst step's under risk per_step, the path-wise one under risk path.
#include "gbt/io/PlanFile.h"
#include "support/Cli.h"
#include "support/TempDir.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace
{
namespace fs = std::filesystem;
using gbt::test::runCli;

/// A corridor along a wall: the robot is measured everywhere almost exactly, and the feedback
/// (k = 7 1/s, dt = 0.1 s: the error shrinks to 0.3 of itself per step) holds its position error
/// near N(0, 0.044) at every step, nearly independent from step to step. The wall is 0.5 m from
/// the nominal path: every step collides with probability about 1 %, far below Delta = 0.05,
/// but a run of 50 steps touches the wall at some step with probability far above it.
const char *kCorridor = R"(name: corridor
workspace: {bounds: [[0, 100], [0, 100]]}
system:
  model: single_integrator
  dt: 0.1
  process_noise: 0.04
  feedback_gain: 7.0
  control_bounds: [-20, 20]
measurement_regions:
  - {box: {min: [0, 0], max: [100, 100]}, noise: 1.0e-6}
obstacles:
  - {box: {min: [0, 10.5], max: [100, 20]}}
start: {mean: [10, 10], covariance: 0.001}
goal: {ball: {center: [60, 10], radius: 5}}
chance: {p_safe: 0.95, measurement_margin: 0}
)";

/// The straight plan along the corridor: 50 steps of 1 m, measured at every step after the start.
gbt::problem::Plan corridorPlan(bool pathRisk)
{
    gbt::problem::Plan plan;
    plan.scene = "corridor";
    plan.planner = "sst";
    plan.metric = "wasserstein";
    plan.checker = "sum_of_bounds";
    plan.pSafe = 0.95;
    plan.solved = plan.exact = true;
    plan.pathRisk = pathRisk;
    plan.goalMissBound = 0.0;
    const unsigned steps = 50;
    for (unsigned k = 0; k <= steps; ++k)
    {
        gbt::problem::PlanState s;
        s.step = k;
        s.mean = Eigen::Vector2d(10.0 + k, 10.0);
        s.sigma = 0.001 * Eigen::Matrix2d::Identity();
        s.lambda = 0.04 * Eigen::Matrix2d::Identity();
        s.collisionBound = 0.01;
        s.measured = k > 0;
        plan.states.push_back(s);
    }
    plan.controls.push_back({Eigen::Vector2d(10.0, 0.0), steps});
    plan.cost = steps;
    plan.maxCollisionBound = 0.01;
    plan.pathCollisionBound = 0.01 * (steps + 1);
    return plan;
}
} // namespace

TEST(SimulateVerdictTest, PathRiskIsJudgedByThePathWiseFrequency)
{
    const fs::path dir = gbt::test::tempPath("gbt_simulate_verdict");
    fs::create_directories(dir);
    const fs::path scene = dir / "corridor.yaml", perStep = dir / "per_step.json", path = dir / "path.json";
    std::ofstream(scene) << kCorridor;
    gbt::io::writePlan(corridorPlan(false), perStep.string());
    gbt::io::writePlan(corridorPlan(true), path.string());
    const std::string options = " --rollouts 4000 --seed 5 --threads 2";

    // Per-step risk: every step keeps Delta (the worst step's interval lies below it), so the
    // plan keeps its promise although most runs touch the wall at some step.
    const gbt::test::CliResult a = runCli("simulate " + scene.string() + " " + perStep.string() + options);
    ASSERT_EQ(a.code, 0) << a.output;
    EXPECT_NE(a.output.find("chance constraint Delta         0.0500 per step"), std::string::npos) << a.output;

    // Path-wise risk: the same execution breaks the promise (the path-wise interval lies above Delta).
    const gbt::test::CliResult b = runCli("simulate " + scene.string() + " " + path.string() + options);
    EXPECT_EQ(b.code, 4) << b.output;
    EXPECT_NE(b.output.find("chance constraint Delta         0.0500 over the path (risk: path)"), std::string::npos)
        << b.output;
    EXPECT_NE(b.output.find("of the path-wise frequency above Delta"), std::string::npos) << b.output;
}
