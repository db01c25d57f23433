// The promise covers the robot's whole motion: plans through thin walls, gaps and around corners
// (2D and 3D, dt 0.1 and 1), executed in closed loop, collide at a step or on the segment before
// it no more often than each step's bound allows (docs/math.md, "Between time steps").
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <cmath>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ostream>
#include <string>

namespace gbt::sim
{
namespace
{
struct FamilyCase
{
    std::string name;
    std::string yaml;
    unsigned long long iterations;
};

/// gtest prints a case by its name.
void PrintTo(const FamilyCase &c, std::ostream *os)
{
    *os << c.name;
}

/// A single-integrator system block (2D or 3D: the workspace decides) with step dt, control
/// bound u per axis and feedback gain k (k dt < 2).
std::string system2D(double dt, double u, double k)
{
    return "system: {model: single_integrator, dt: " + std::to_string(dt) +
           ", process_noise: 0.0004, feedback_gain: " + std::to_string(k) + ", control_bounds: [-" + std::to_string(u) +
           ", " + std::to_string(u) + "], steps: [1, 10]}\n";
}

/// A 2 cm wall across the workspace at x = 10 with a gap y in [lo, hi] (2D), or a window y and z
/// in [lo, hi] (3D).
std::string wall(unsigned d, double lo, double hi)
{
    const std::string l = std::to_string(lo), h = std::to_string(hi);
    if (d == 2)
        return "obstacles:\n  - {box: {min: [10, -1], max: [10.02, " + l + "]}}\n  - {box: {min: [10, " + h +
               "], max: [10.02, 11]}}\n";
    return "obstacles:\n  - {box: {min: [10, -1, -1], max: [10.02, " + l + ", 11]}}\n  - {box: {min: [10, " + h +
           ", -1], max: [10.02, 11, 11]}}\n  - {box: {min: [10, " + l + ", -1], max: [10.02, " + h + ", " + l +
           "]}}\n  - {box: {min: [10, " + l + ", " + h + "], max: [10.02, " + h + ", 11]}}\n";
}

/// Start 2 m from the floor (and, in 3D, the ground) at x = 3, goal at x = 17 at the same height:
/// the shortest paths hug the gap's lower edge.
std::string startAndGoal(unsigned d, double covariance)
{
    const std::string c = d == 2 ? "2" : "2, 2";
    return "start: {mean: [3, " + c + "], covariance: " + std::to_string(covariance) +
           "}\ngoal: {ball: {center: [17, " + c + "], radius: 1.5}}\n";
}

std::vector<FamilyCase> family()
{
    const std::string w2 = "workspace: {bounds: [[0, 20], [0, 10]]}\n";
    const std::string w3 = "workspace: {bounds: [[0, 20], [0, 10], [0, 10]]}\n";
    const std::string gps2 = "measurement_regions:\n  - {box: {min: [0, 0], max: [8, 10]}, noise: 0.01}\n";
    const std::string gps3 = "measurement_regions:\n  - {box: {min: [0, 0, 0], max: [8, 10, 10]}, noise: 0.01}\n";
    const std::string perStep = "chance: {p_safe: 0.95}\n";
    const std::string corner =
        "robot: {radius: 0.5}\nobstacles:\n  - {box: {min: [8, 0], max: [12, 6]}}\n"
        "start: {mean: [3, 3], covariance: 0.01}\ngoal: {ball: {center: [17, 3], radius: 1.5}}\n";
    return {
        // dt 0.1: steps of up to 1 m, a 1.2 m gap, sigma 0.15 at the start.
        {"ThinWallGap2D_dt01", w2 + system2D(0.1, 10, 7) + wall(2, 4.4, 5.6) + startAndGoal(2, 0.0225) + perStep,
         20000},
        // dt 1 with Sigma0 = I: steps of up to 3 m; a GPS region before the wall localises the robot.
        {"ThinWallGap2D_dt1", w2 + system2D(1.0, 3, 0.7) + wall(2, 4, 6) + gps2 + startAndGoal(2, 1.0) + perStep,
         20000},
        // The dt 0.1 gap under the path-wise risk: the whole execution within Delta.
        {"ThinWallGap2D_dt01_PathRisk",
         w2 + system2D(0.1, 10, 7) + wall(2, 4.4, 5.6) + startAndGoal(2, 0.0225) +
             "chance: {p_safe: 0.95, risk: path}\n",
         20000},
        // Around a box corner with a robot of radius 0.5: steps of 1 m and of 3 m cut the corner.
        {"Corner2D_dt01", w2 + system2D(0.1, 10, 7) + corner + perStep, 20000},
        {"Corner2D_dt1", w2 + system2D(1.0, 3, 0.7) + corner + perStep, 20000},
        // 3D: a 2 cm wall with a window.
        {"ThinWallWindow3D_dt01", w3 + system2D(0.1, 10, 7) + wall(3, 4.4, 5.6) + startAndGoal(3, 0.0225) + perStep,
         20000},
        {"ThinWallWindow3D_dt1", w3 + system2D(1.0, 3, 0.7) + wall(3, 4, 6) + gps3 + startAndGoal(3, 1.0) + perStep,
         20000},
    };
}

class BetweenSteps : public ::testing::TestWithParam<FamilyCase>
{
};
} // namespace

TEST_P(BetweenSteps, EveryStepIncludingItsSegmentKeepsItsBound)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const io::Scene scene = io::parseScene("name: " + GetParam().name + "\n" + GetParam().yaml, GetParam().name);
    ompl::RNG::setSeed(1);
    planning::BeliefProblem problem(io::problemDescription(scene));
    const planning::Plan plan = problem.solve(600.0, {}, GetParam().iterations);
    ASSERT_TRUE(plan.exact) << "no exact plan in " << GetParam().iterations << " iterations";
    ASSERT_TRUE(plan.verified);
    SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 5;
    // Bonferroni over the steps and the path: with every bound sound, some interval lies entirely
    // above its bound with probability at most 1e-3.
    options.confidence = 1.0 - 1e-3 / static_cast<double>(plan.states.size() + 1);
    const SimulationReport r = ClosedLoopSimulator(scene, plan).run(options);
    ASSERT_EQ(r.steps.size(), plan.states.size());
    const double delta = 1.0 - scene.pSafe;
    for (std::size_t k = 0; k < r.steps.size(); ++k)
    {
        // The simulator counts step k as colliding if the robot touches an obstacle at the step or
        // on the segment from step k - 1's true position.
        EXPECT_LE(r.steps[k].collision.lower, plan.states[k].collisionBound + plan.states[k].missCharge)
            << "step " << k << ": simulated " << r.steps[k].collision.estimate;
        EXPECT_LE(plan.states[k].collisionBound + plan.states[k].missCharge, delta * (1.0 + 1e-12)) << "step " << k;
    }
    if (plan.pathRisk)
        EXPECT_LE(r.pathwise.lower, plan.pathCollisionBound + plan.missBound) << "path-wise " << r.pathwise.estimate;
}

INSTANTIATE_TEST_SUITE_P(ThinWallsGapsCorners, BetweenSteps, ::testing::ValuesIn(family()),
                         [](const auto &info) { return info.param.name; });
} // namespace gbt::sim
