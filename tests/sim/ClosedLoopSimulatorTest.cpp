// Plans executed in closed loop keep their chance constraints, and the execution's state
// covariance is the planner's Sigma + Lambda.
#include "gbt/sim/ClosedLoopSimulator.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"

#include <cmath>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <random>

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
    planning::BeliefProblem problem(io::problemDescription(s));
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

// uav3d_building (seed 1) solves after about 8 000 iterations with belief-SST's certain_goal on
// (its default), after about 1 000 without it.
INSTANTIATE_TEST_SUITE_P(ExampleScenes, ExecutesSafely,
                         ::testing::Values(SimCase{"env1_open", 30000}, SimCase{"env2_narrow_passage", 60000},
                                           SimCase{"env3_block", 30000}, SimCase{"uav3d_building", 9000},
                                           SimCase{"uav3d_trap", 3000}, SimCase{"uav3d_city", 4000}),
                         [](const auto &info) { return info.param.scene; });

TEST(ClosedLoopSimulatorTest, SmallMarginIsChargedForItsMisses)
{
    // With a 2-sigma margin a plan counts on measurements that are missed with a few per cent
    // probability (the paper's margin 0 no longer fits the budget once misses are charged). Their
    // misses are charged (model::BeliefPropagator): the plan's execution stays within every
    // step's bound plus its miss charge.
    io::Scene s = scene("env2_narrow_passage");
    s.measurementMargin = 2.0;
    // Seed 1 first solves after 60 000 - 100 000 iterations since steps bound their segments.
    const planning::Plan p = plan(s, 1, 120000);
    ASSERT_TRUE(p.exact) << "no exact plan with margin 2 in 120000 iterations";
    ASSERT_GT(p.missBound, 0.0) << "the plan counts on no measurement";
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

TEST(ClosedLoopSimulatorTest, CountsThinWallsCrossedBetweenSteps)
{
    // The mean moves 1 m per step along y = 10 past the end of a 4 cm wall x in [10.48, 10.52],
    // y in [0, 10]: no true position comes near the wall (0.48 m is 4.8 sigma of the x error), but
    // about half of the true trajectories cross it between steps 2 and 3. The expectation is derived
    // independently from the kept true positions: clip each segment to the wall's slab in x; the
    // segment meets the wall iff y at one end of the clipped part is <= 10 (y stays above 0).
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const io::Scene s = io::parseScene(R"(
name: thin-wall-sim
workspace: {bounds: [[0, 20], [0, 20]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.0001, feedback_gain: 7.0,
         control_bounds: [-10, 10], steps: [1, 10]}
obstacles:
  - {box: {min: [10.48, 0], max: [10.52, 10]}}
start: {mean: [8, 10], covariance: 0.01}
goal: {box: {min: [13, 8], max: [15, 12]}}
chance: {p_safe: 0.95, checker: sum_of_bounds}
planner: {name: sst, metric: wasserstein, time: 1, seed: 1, lambda_max: 1, lambda_low: 0.01}
)");
    planning::Plan p;
    planning::PlanState st;
    st.sigma = s.startCovariance;
    st.lambda = Eigen::Matrix2d::Zero();
    const unsigned steps = 6;
    for (unsigned k = 0; k <= steps; ++k)
    {
        st.mean = s.startMean + Eigen::Vector2d(k * 1.0, 0.0);
        p.states.push_back(st);
    }
    p.controls.push_back({Eigen::Vector2d(10, 0), steps});

    SimulationOptions options;
    options.rollouts = 2000;
    options.seed = 3;
    options.keepTrajectories = options.rollouts;
    const SimulationReport r = ClosedLoopSimulator(s, p).run(options);
    ASSERT_EQ(r.trajectories.size(), options.rollouts);

    const double x0 = 10.48, x1 = 10.52, yTop = 10.0;
    auto inWall = [&](const Eigen::VectorXd &q) { return q[0] >= x0 && q[0] <= x1 && q[1] >= 0.0 && q[1] <= yTop; };
    auto crossesWall = [&](const Eigen::VectorXd &a, const Eigen::VectorXd &b)
    {
        const double dx = b[0] - a[0];
        if (dx == 0.0)
            return false; // the x error never puts a whole step inside the slab here
        const double ta = (x0 - a[0]) / dx, tb = (x1 - a[0]) / dx;
        const double lo = std::max(0.0, std::min(ta, tb)), hi = std::min(1.0, std::max(ta, tb));
        if (lo > hi)
            return false;
        return std::min(a[1] + lo * (b[1] - a[1]), a[1] + hi * (b[1] - a[1])) <= yTop;
    };
    std::vector<std::size_t> expected(steps + 1, 0);
    std::size_t pointHits = 0, pathHits = 0;
    for (const auto &traj : r.trajectories)
    {
        ASSERT_EQ(traj.size(), steps + 1);
        bool hit = false;
        for (unsigned k = 0; k <= steps; ++k)
        {
            pointHits += inWall(traj[k]) ? 1 : 0;
            const bool h = inWall(traj[k]) || (k > 0 && crossesWall(traj[k - 1], traj[k]));
            expected[k] += h ? 1 : 0;
            hit = hit || h;
        }
        pathHits += hit ? 1 : 0;
    }
    EXPECT_EQ(pointHits, 0u) << "no true position lies in the wall: a per-step point test counts nothing";
    EXPECT_GT(pathHits, options.rollouts / 4) << "the scene must cross the wall often";
    for (unsigned k = 0; k <= steps; ++k)
        EXPECT_EQ(r.steps[k].collision.hits, expected[k]) << "step " << k;
    EXPECT_EQ(r.pathwise.hits, pathHits);
}

TEST(RobotSweepTouchesTest, MatchesAFineSamplingOfTheSegment)
{
    // For random segments near each kind of region, with and without a radius: if a point sampled
    // on the segment touches (robotTouches), the sweep must touch; if the sweep touches, some sample
    // must touch with the radius grown by half the sample spacing (the segment's closest point to
    // the region is at most that far from a sample).
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uniform(-1.0, 3.0);
    const std::vector<geometry::Region> regions = {
        geometry::Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0.05)),
        geometry::Region::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 0.05)),
        geometry::Region::ball(Eigen::Vector2d(1, 1), 0.5),
        geometry::Region::ball(Eigen::Vector3d(1, 1, 1), 0.5),
        geometry::Region::polygon({{0, 0}, {2, 0}, {2, 2}, {1.9, 2}, {1.9, 0.1}, {0, 0.1}}), // an L, not convex
    };
    constexpr int kSamples = 2000;
    for (const auto &region : regions)
        for (const double radius : {0.0, 0.3})
        {
            const auto d = static_cast<std::size_t>(region.dimension());
            std::size_t touched = 0, crossedBetweenEnds = 0;
            for (int trial = 0; trial < 400; ++trial)
            {
                std::vector<double> a(d), b(d), x(d);
                for (std::size_t i = 0; i < d; ++i)
                {
                    a[i] = uniform(rng);
                    b[i] = uniform(rng);
                }
                const bool sweep = robotSweepTouches(region, a.data(), b.data(), radius);
                double spacing = 0.0;
                for (std::size_t i = 0; i < d; ++i)
                    spacing += (b[i] - a[i]) * (b[i] - a[i]);
                spacing = std::sqrt(spacing) / (kSamples - 1);
                bool fine = false, fineGrown = false;
                for (int k = 0; k < kSamples; ++k)
                {
                    const double t = static_cast<double>(k) / (kSamples - 1);
                    for (std::size_t i = 0; i < d; ++i)
                        x[i] = a[i] + t * (b[i] - a[i]);
                    fine = fine || robotTouches(region, x.data(), radius);
                    fineGrown = fineGrown || robotTouches(region, x.data(), radius + 0.5 * spacing + 1e-12);
                }
                EXPECT_TRUE(!fine || sweep) << region.describe() << " r " << radius << " trial " << trial;
                EXPECT_TRUE(!sweep || fineGrown) << region.describe() << " r " << radius << " trial " << trial;
                touched += sweep ? 1 : 0;
                crossedBetweenEnds +=
                    sweep && !robotTouches(region, a.data(), radius) && !robotTouches(region, b.data(), radius) ? 1 : 0;
            }
            EXPECT_GT(crossedBetweenEnds, 20u) << region.describe() << " r " << radius << " (test content)";
            EXPECT_LT(touched, 400u) << region.describe() << " r " << radius << " (test content)";
        }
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
