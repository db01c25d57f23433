// Plans executed in closed loop keep their chance constraints, and the execution's state
// covariance is the planner's Sigma + Lambda.
#include "gbt/sim/ClosedLoopSimulator.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"

#include <cmath>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace gbt::sim
{
namespace
{
io::Scene scene(const std::string &name)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    return io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
}

planning::Plan plan(const io::Scene &s, std::uint32_t seed, unsigned long long iterations)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    planning::BeliefProblem problem(s);
    return problem.solve(600.0, {}, iterations);
}

/// Upper limit for a frequency whose true value is at most delta: delta plus z standard
/// deviations of a binomial proportion over N rollouts, with z for a one-sided error rate of
/// 1e-4 per scene (the tests are deterministic; the margin says how much sampling noise a
/// correct plan may show).
double allowed(double delta, std::size_t N)
{
    const double z = 3.72; // Phi^-1(1 - 1e-4)
    return delta + z * std::sqrt(delta * (1.0 - delta) / static_cast<double>(N));
}

struct SimCase
{
    std::string scene;
    unsigned long long iterations;
};

class ExecutesSafely : public ::testing::TestWithParam<SimCase>
{
};
} // namespace

TEST_P(ExecutesSafely, PerStepCollisionAndGoalMissWithinDelta)
{
    const io::Scene s = scene(GetParam().scene);
    const planning::Plan p = plan(s, 1, GetParam().iterations);
    ASSERT_TRUE(p.exact);
    SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 9;
    const SimulationReport r = ClosedLoopSimulator(s, p).run(options);
    const double delta = 1.0 - s.pSafe;
    ASSERT_EQ(r.steps.size(), p.states.size());
    EXPECT_LE(r.steps[r.worstStep].collision.estimate, allowed(delta, options.rollouts))
        << "step " << r.worstStep << " planned bound " << r.steps[r.worstStep].plannedBound;
    EXPECT_LE(r.goalMiss.estimate, allowed(delta, options.rollouts)) << "planned " << p.goalMissBound;
    // The path-wise frequency is at least the worst step's and at most the sum over steps.
    EXPECT_GE(r.pathwise.hits, r.steps[r.worstStep].collision.hits);
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, ExecutesSafely,
                         ::testing::Values(SimCase{"env1_open", 30000}, SimCase{"env2_narrow_passage", 60000},
                                           SimCase{"env3_block", 30000}, SimCase{"uav3d_building", 6000}),
                         [](const auto &info) { return info.param.scene; });

TEST(ClosedLoopSimulatorTest, PaperMeasurementModelIsChargedForItsMisses)
{
    // With R at the nominal mean only (margin 0, the paper's model) a plan grazing the
    // measurement region counts on measurements that often do not come. Their misses are now
    // charged (model::BeliefPropagator): whatever plan is returned, its execution stays within
    // every step's bound plus its miss charge.
    io::Scene s = scene("env2_narrow_passage");
    s.measurementMargin = 0.0;
    const planning::Plan p = plan(s, 1, 60000);
    if (!p.exact)
        GTEST_SKIP() << "no exact plan with margin 0 (the misses do not fit the budget)";
    SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 9;
    options.confidence = 1.0 - 1e-3 / static_cast<double>(p.states.size());
    const SimulationReport r = ClosedLoopSimulator(s, p).run(options);
    for (std::size_t k = 0; k < r.steps.size(); ++k)
        EXPECT_LE(r.steps[k].collision.lower, p.states[k].collisionBound + p.states[k].missCharge) << "step " << k;
}

TEST(ClosedLoopSimulatorTest, FinalCovarianceMatchesSigmaPlusLambda)
{
    // Environment 2's plan visits the measurement region, so both Sigma and Lambda matter.
    const io::Scene s = scene("env2_narrow_passage");
    const planning::Plan p = plan(s, 1, 60000);
    ASSERT_TRUE(p.exact);
    SimulationOptions options;
    options.rollouts = 20000;
    options.seed = 4;
    const SimulationReport r = ClosedLoopSimulator(s, p).run(options);
    const auto &last = p.states.back();
    const Eigen::MatrixXd P = last.sigma + last.lambda;
    const auto N = static_cast<double>(options.rollouts);
    // Each entry of the sample covariance (around the known nominal mean) of N Gaussian draws has
    // standard deviation sqrt((P_ii P_jj + P_ij^2) / N); allow 5 of them. The regions switch R on
    // and off at the true rather than the nominal position, which the planner does not model;
    // far from region boundaries that effect is nil.
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        for (Eigen::Index j = 0; j < P.cols(); ++j)
        {
            const double sd = std::sqrt((P(i, i) * P(j, j) + P(i, j) * P(i, j)) / N);
            EXPECT_NEAR(r.finalCovariance(i, j), P(i, j), 5 * sd) << i << "," << j;
        }
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        EXPECT_NEAR(r.finalMean[i], last.mean[i], 5 * std::sqrt(P(i, i) / N));
}

TEST(ClosedLoopSimulatorTest, ResultsDoNotDependOnThreadCount)
{
    const io::Scene s = scene("env3_block");
    const planning::Plan p = plan(s, 2, 5000);
    SimulationOptions options;
    options.rollouts = 500;
    options.threads = 1;
    const auto one = ClosedLoopSimulator(s, p).run(options);
    options.threads = 3;
    const auto three = ClosedLoopSimulator(s, p).run(options);
    EXPECT_EQ(one.pathwise.hits, three.pathwise.hits);
    EXPECT_EQ(one.goalMiss.hits, three.goalMiss.hits);
    EXPECT_TRUE(one.finalCovariance.isApprox(three.finalCovariance, 1e-12));
}

TEST(ClosedLoopSimulatorTest, DetectsAnUnsafePlan)
{
    // A plan that drives its mean straight into an obstacle must show collisions: the
    // simulator can fail a plan.
    io::Scene s = scene("env1_open");
    s.obstacles.push_back({geometry::Region::box(Eigen::Vector2d(20, 0), Eigen::Vector2d(30, 100))});
    planning::Plan p;
    planning::PlanState st;
    st.mean = s.startMean;
    st.sigma = s.startCovariance;
    st.lambda = Eigen::Matrix2d::Zero();
    p.states.push_back(st);
    p.controls.push_back({Eigen::Vector2d(10, 0), 15});
    for (unsigned k = 1; k <= 15; ++k)
    {
        st.mean = s.startMean + Eigen::Vector2d(k * 1.0, 0);
        p.states.push_back(st);
    }
    SimulationOptions options;
    options.rollouts = 1000;
    const auto r = ClosedLoopSimulator(s, p).run(options);
    EXPECT_GT(r.steps.back().collision.estimate, 0.4);
    EXPECT_GT(r.pathwise.lower, 0.05);
}

TEST(ClosedLoopSimulatorTest, RejectsMismatchedPlans)
{
    const io::Scene s = scene("env1_open");
    planning::Plan p;
    EXPECT_THROW(ClosedLoopSimulator(s, p), std::invalid_argument);
    planning::PlanState st;
    st.mean = s.startMean;
    p.states.push_back(st);
    p.controls.push_back({Eigen::Vector2d(1, 0), 3});
    EXPECT_THROW(ClosedLoopSimulator(s, p), std::invalid_argument);
}

TEST(RobotTouchesTest, BoxBallPolygonWithRadius)
{
    const auto box = geometry::Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
    const double near[2] = {1.4, 0.5}, far[2] = {1.6, 0.5}, corner[2] = {1.3, 1.3};
    EXPECT_TRUE(robotTouches(box, near, 0.5));
    EXPECT_FALSE(robotTouches(box, far, 0.5));
    EXPECT_FALSE(robotTouches(box, corner, 0.4)); // distance sqrt(0.18) = 0.424
    EXPECT_TRUE(robotTouches(box, corner, 0.43));
    const auto poly = geometry::Region::polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    EXPECT_TRUE(robotTouches(poly, near, 0.5));
    EXPECT_FALSE(robotTouches(poly, far, 0.5));
    const auto ball = geometry::Region::ball(Eigen::Vector2d(0, 0), 1);
    EXPECT_TRUE(robotTouches(ball, near, 0.5));
    EXPECT_FALSE(robotTouches(ball, far, 0.5));
}
} // namespace gbt::sim
