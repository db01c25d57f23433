// Execution with exactly the measurements the plan counted on: a counted measurement near a
// region's edge is missed often enough to break the old per-step bound, and the miss charge
// covers it; an uncounted measurement is not used, so the execution's covariance stays the
// planner's Sigma + Lambda even where the robot often is inside a region.
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <cmath>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

namespace gbt::sim
{
namespace
{
/// A straight plan of \a steps steps of the constant control \a u from the scene's start, with
/// every step's bounds and miss accounting as BeliefProblem::makePlan records them.
planning::Plan straightPlan(const planning::BeliefProblem &problem, const Eigen::VectorXd &u, unsigned steps)
{
    const problem::ProblemDescription &s = problem.description();
    const unsigned n = s.system.stateDim();
    const auto &space = problem.beliefSpace();
    ompl::base::State *state = space->allocState();
    auto *b = state->as<belief::BeliefStateSpace::StateType>();
    Eigen::Map<Eigen::VectorXd>(b->mean(), n) = s.startMean;
    b->setSigma(n, s.startCovariance);
    planning::Plan plan;
    auto record = [&](unsigned step, bool measured)
    {
        planning::PlanState ps;
        ps.step = step;
        ps.mean = Eigen::Map<const Eigen::VectorXd>(b->mean(), n);
        ps.sigma = b->sigma(n);
        ps.lambda = b->lambda(n);
        ps.collisionBound = problem.validityChecker()->collisionBound(state);
        ps.measured = measured;
        ps.missBound = b->missHere(n);
        ps.missCharge = b->missCharge(n);
        plan.states.push_back(ps);
    };
    record(0, false);
    for (unsigned k = 1; k <= steps; ++k)
    {
        model::StepReport report;
        problem.propagator()->advance(b->values, u.data(), b->values, &report);
        record(k, report.region >= 0);
    }
    plan.controls.push_back({u, steps});
    space->freeState(state);
    return plan;
}
} // namespace

TEST(CountedMeasurementsTest, MissedMeasurementsAtTheEdgeAreCharged)
{
    // Single integrator at 1 m per step along y = 0 from Sigma = 1.4 I. The measurement region is
    // so narrow that with margin 1 exactly one step counts on a measurement, just inside its
    // edge (missed with probability about Phi(-1)); after it a corridor of half-width 1 m that is
    // safe only if that measurement came (sigma 0.1 instead of 1.3).
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const io::Scene s = io::parseScene(R"(
name: edge
workspace: {bounds: [[-10, 60], [-20, 20]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.0004, feedback_gain: 7.0,
         control_bounds: [-10, 10], steps: [1, 20]}
measurement_regions:
  - {box: {min: [10, -20], max: [13.25, 20]}, noise: 0.0001}
obstacles:
  - {box: {min: [20, 1], max: [40, 10]}}
  - {box: {min: [20, -10], max: [40, -1]}}
start: {mean: [0, 0], covariance: 1.4}
goal: {box: {min: [45, -5], max: [55, 5]}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 1}
planner: {name: sst, lambda_max: 5}
)");
    const planning::BeliefProblem problem(io::problemDescription(s));
    const planning::Plan plan = straightPlan(problem, Eigen::Vector2d(10.0, 0.0), 45);
    int counted = 0;
    for (const auto &ps : plan.states)
        counted += ps.measured ? 1 : 0;
    ASSERT_EQ(counted, 1) << "the scene must count on exactly one measurement";

    SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 5;
    options.threads = 2;
    // Bonferroni over the steps: a sound bound lies below a step's lower limit only with
    // family-wise probability 1e-3.
    options.confidence = 1.0 - 2e-3 / static_cast<double>(plan.states.size());
    const SimulationReport r = ClosedLoopSimulator(s, plan).run(options);
    ASSERT_EQ(r.steps.size(), plan.states.size());
    bool oldBoundBroken = false;
    for (std::size_t k = 0; k < r.steps.size(); ++k)
    {
        const planning::PlanState &ps = plan.states[k];
        EXPECT_LE(r.steps[k].collision.lower, ps.collisionBound + ps.missCharge) << "step " << k;
        oldBoundBroken = oldBoundBroken || r.steps[k].collision.lower > ps.collisionBound;
    }
    EXPECT_TRUE(oldBoundBroken) << "without the miss charge some step's bound lies below the truth";
    EXPECT_GT(plan.states.back().missCharge, 0.1);
    EXPECT_LE(
        r.pathwise.lower, plan.states.back().missCharge +
                              [&]()
                              {
                                  double sum = 0.0;
                                  for (const auto &ps : plan.states)
                                      sum += ps.collisionBound;
                                  return sum;
                              }());
}

TEST(CountedMeasurementsTest, UncountedMeasurementsAreNotUsed)
{
    // Double integrator (LQR weights 100 / 1) from a belief whose position and velocity are
    // anti-correlated, standing still at the centre of a small region: the 3-sigma box never
    // fits, so the plan counts on no measurement, although the true position is inside the
    // region most of the time. A measurement there would raise the position variance of step 9
    // from 0.219 to 0.342 (model/MeasurementModelTest); used or not, the execution must show
    // the planned Sigma + Lambda.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const io::Scene s = io::parseScene(R"(
name: uncounted
workspace: {bounds: [[-50, 50], [-50, 50]]}
robot: {radius: 0.0}
system:
  model: double_integrator
  dt: 0.1
  process_noise: [[0.001, 0, 0, 0], [0, 0.001, 0, 0], [0, 0, 0.01, 0], [0, 0, 0, 0.01]]
  feedback_gain: {state_weight: 100.0, control_weight: 1.0}
  control_bounds: [-10, 10]
  velocity_bounds: [-10, 10]
  steps: [1, 20]
measurement_regions:
  - {box: {min: [-1, -1], max: [1, 1]}, noise: 0.01}
start:
  mean: [0, 0, 0, 0]
  covariance: [[1, 0, -0.9, 0], [0, 1, 0, -0.9], [-0.9, 0, 1, 0], [0, -0.9, 0, 1]]
goal: {box: {min: [-5, -5], max: [5, 5]}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 3}
planner: {name: sst, lambda_max: [5, 5, 5, 5]}
)");
    const planning::BeliefProblem problem(io::problemDescription(s));
    const planning::Plan plan = straightPlan(problem, Eigen::Vector2d::Zero(), 9);
    for (const auto &ps : plan.states)
        ASSERT_FALSE(ps.measured) << "step " << ps.step;
    SimulationOptions options;
    options.rollouts = 20000;
    options.seed = 3;
    options.threads = 2;
    const SimulationReport r = ClosedLoopSimulator(s, plan).run(options);
    const Eigen::MatrixXd P = plan.states.back().sigma + plan.states.back().lambda;
    EXPECT_NEAR(P(0, 0), 0.2194, 1e-3);
    // Sample variance around the known mean of N Gaussian draws: sd sqrt(2 / N) P_00; allow 5.
    const double sd = std::sqrt(2.0 / static_cast<double>(options.rollouts)) * P(0, 0);
    EXPECT_NEAR(r.finalCovariance(0, 0), P(0, 0), 5.0 * sd);
    EXPECT_NEAR(r.finalCovariance(1, 1), P(1, 1), 5.0 * sd);
}
} // namespace gbt::sim
