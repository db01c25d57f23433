// Path-wise risk in a world of many parts: the culled sum of bounds charges only the tail a step
// needs, so a long plan fits the budget (with the old fixed tail alpha = 0.1 Delta per step the
// budget was spent after 9 steps); the executed path-wise collision frequency stays below the
// plan's path-wise bound.
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace gbt::planning
{
TEST(PathRiskCullingTest, LongPathWisePlanInAWorldOfTwentyParts)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // Two rows of ten boxes, 4 m either side of the straight line from start to goal (90 m, at
    // least 64 steps of at most 10 m/s per axis).
    const io::Scene s = io::parseScene(R"(
name: rows
workspace: {bounds: [[0, 100], [30, 70]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.0025, feedback_gain: 7.0,
         control_bounds: [-10, 10], steps: [1, 20]}
obstacles:
  - {box: {min: [12, 54], max: [15, 56]}}
  - {box: {min: [12, 44], max: [15, 46]}}
  - {box: {min: [19, 54], max: [22, 56]}}
  - {box: {min: [19, 44], max: [22, 46]}}
  - {box: {min: [26, 54], max: [29, 56]}}
  - {box: {min: [26, 44], max: [29, 46]}}
  - {box: {min: [33, 54], max: [36, 56]}}
  - {box: {min: [33, 44], max: [36, 46]}}
  - {box: {min: [40, 54], max: [43, 56]}}
  - {box: {min: [40, 44], max: [43, 46]}}
  - {box: {min: [47, 54], max: [50, 56]}}
  - {box: {min: [47, 44], max: [50, 46]}}
  - {box: {min: [54, 54], max: [57, 56]}}
  - {box: {min: [54, 44], max: [57, 46]}}
  - {box: {min: [61, 54], max: [64, 56]}}
  - {box: {min: [61, 44], max: [64, 46]}}
  - {box: {min: [68, 54], max: [71, 56]}}
  - {box: {min: [68, 44], max: [71, 46]}}
  - {box: {min: [75, 54], max: [78, 56]}}
  - {box: {min: [75, 44], max: [78, 46]}}
start: {mean: [5, 50], covariance: 0.5}
goal: {ball: {center: [95, 50], radius: 4}}
chance: {p_safe: 0.95, checker: sum_of_bounds, risk: path}
planner: {name: sst, seed: 1, goal_bias: 0.2, lambda_max: 4}
)");
    ompl::RNG::setSeed(1);
    BeliefProblem problem(io::problemDescription(s));
    const auto *culled =
        dynamic_cast<const risk::CulledSumOfBoundsChecker *>(problem.validityChecker()->checker().get());
    ASSERT_NE(culled, nullptr) << "a world of 20 parts is checked with culling";
    const Plan p = problem.solve(600.0, {}, 20000);
    ASSERT_TRUE(p.exact);
    const double delta = 1.0 - s.pSafe;
    ASSERT_GT(p.states.size(), 60u);
    EXPECT_LE(p.pathCollisionBound + p.missBound, delta);
    // Far from the rows a step costs the tail floor, not alpha.
    EXPECT_LT(p.states.front().collisionBound, culled->tail());

    sim::SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 7;
    options.threads = 2;
    const sim::SimulationReport r = sim::ClosedLoopSimulator(s, p).run(options);
    EXPECT_LE(r.pathwise.lower, p.pathCollisionBound + p.missBound);
    EXPECT_LE(r.goalMiss.lower, p.goalMissBound);
}
} // namespace gbt::planning
