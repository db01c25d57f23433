#include "gbt/model/LinearizedUnicycle.h"
#include "gbt/io/SceneProblem.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"
#include "support/Random.h"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <random>
#include <string>

using namespace gbt;
using model::UnicycleState;
using model::UnicycleTrajectory;

namespace
{
const double kDt = 0.1;

model::LinearSystem sceneModel()
{
    // The weights and noise of examples/scenes/unicycle_env*.yaml.
    Eigen::MatrixXd Q = Eigen::Vector4d(0.0025, 0.0025, 2.5e-5, 2.5e-5).asDiagonal();
    return model::linearizedUnicycle(kDt, Q, Eigen::MatrixXd::Identity(4, 4), 0.1 * Eigen::MatrixXd::Identity(2, 2));
}

/// Continuous double integrator in (x, y, vx, vy): d/dt s = Ac s + Bc u.
Eigen::Vector4d continuousDerivative(const Eigen::Vector4d &s, const Eigen::Vector2d &u)
{
    return Eigen::Vector4d(s[2], s[3], u[0], u[1]);
}

/// A curved trajectory made by the discrete model: accelerations mostly normal to the velocity
/// (turning with radius v^2 / 1.5 m) plus a slowly varying tangential part (speed changes).
void curvedTrajectory(const model::LinearSystem &sys, std::size_t steps, std::vector<Eigen::Vector4d> &states,
                      std::vector<Eigen::Vector2d> &accel)
{
    states = {Eigen::Vector4d(10, 10, 3, 0)};
    accel.clear();
    for (std::size_t k = 0; k < steps; ++k)
    {
        const Eigen::Vector2d v = states.back().tail<2>();
        const Eigen::Vector2d t = v.normalized(), n(-t[1], t[0]);
        const double turn = k < steps / 2 ? 1.5 : -1.0;
        accel.push_back(turn * n + 0.4 * std::sin(0.02 * static_cast<double>(k)) * t);
        states.push_back(sys.A * states.back() + sys.B * accel.back());
    }
}

/// Largest position error of a rollout against the planned states.
double maxPositionError(const std::vector<UnicycleState> &rollout, const std::vector<Eigen::Vector4d> &states)
{
    double e = 0.0;
    for (std::size_t k = 0; k < states.size(); ++k)
        e = std::max(e, (rollout[k].head<2>() - states[k].head<2>()).norm());
    return e;
}

/// Largest position difference between two rollouts.
double maxDifference(const std::vector<UnicycleState> &a, const std::vector<UnicycleState> &b)
{
    double e = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        e = std::max(e, (a[k].head<2>() - b[k].head<2>()).norm());
    return e;
}

/// Rolls \a trajectory out with h = dt / substeps and h / 2 and checks that the tracking error at
/// h / 2 matches RK4's fourth order: to leading order err(h/2) = |q_h - q_{h/2}| / 15 (Richardson),
/// allowed a factor 2 for the higher-order terms, and at most \a limit metres.
void expectRk4Tracking(const UnicycleTrajectory &trajectory, const std::vector<Eigen::Vector4d> &states,
                       unsigned substeps, double limit)
{
    const UnicycleState q0 = model::unicycleState(states.front());
    const auto coarse = model::rolloutUnicycle(trajectory, q0, substeps);
    const auto fine = model::rolloutUnicycle(trajectory, q0, 2 * substeps);
    ASSERT_EQ(fine.size(), states.size());
    const double errFine = maxPositionError(fine, states);
    const double richardson = maxDifference(coarse, fine) / 15.0;
    EXPECT_LE(errFine, 2.0 * richardson + 1e-12) << "err(h/2) " << errFine << ", Richardson " << richardson;
    EXPECT_LE(errFine, limit) << "err(h) " << maxPositionError(coarse, states);
    // Speeds and headings follow too (heading compared modulo 2 pi).
    for (std::size_t k = 0; k < states.size(); ++k)
    {
        const UnicycleState planned = model::unicycleState(states[k]);
        EXPECT_NEAR(fine[k][3], planned[3], 10 * limit) << "step " << k;
        EXPECT_NEAR(std::remainder(fine[k][2] - planned[2], 2 * M_PI), 0.0, 10 * limit) << "step " << k;
    }
}

void quietReseed(std::uint32_t seed)
{
    const auto level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
}

io::Scene loadUnicycleScene(int env)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/unicycle_env" + std::to_string(env) + ".yaml");
}
} // namespace

TEST(LinearizedUnicycleTest, ZeroOrderHoldIsTheExactDiscretization)
{
    const model::LinearSystem sys = sceneModel();
    EXPECT_EQ(sys.model, "linearized_unicycle");
    EXPECT_NO_THROW(sys.validate());
    // Matrix exponential of the augmented continuous system [[Ac, Bc], [0, 0]] dt = [[A, B], [0, I]].
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
    M(0, 2) = M(1, 3) = 1.0;
    M(2, 4) = M(3, 5) = 1.0;
    const Eigen::MatrixXd E = (M * kDt).exp();
    EXPECT_LE((E.topLeftCorner(4, 4) - sys.A).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((E.topRightCorner(4, 2) - sys.B).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(sys.C, (Eigen::MatrixXd(2, 4) << 1, 0, 0, 0, 0, 1, 0, 0).finished());

    // Fine RK4 integration of the continuous system with the input held: the exact solution is
    // quadratic in time and RK4 integrates polynomials of degree <= 4 exactly, so only round-off
    // remains (1e-12 relative to the state's size).
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Eigen::Vector4d s0 = test::randomVector(rng, 4, -50, 50);
        const Eigen::Vector2d u = test::randomVector(rng, 2, -3, 3);
        Eigen::Vector4d s = s0;
        const int n = 1000;
        const double h = kDt / n;
        for (int i = 0; i < n; ++i)
        {
            const Eigen::Vector4d k1 = continuousDerivative(s, u), k2 = continuousDerivative(s + 0.5 * h * k1, u),
                                  k3 = continuousDerivative(s + 0.5 * h * k2, u),
                                  k4 = continuousDerivative(s + h * k3, u);
            s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        const Eigen::Vector4d zoh = sys.A * s0 + sys.B * u;
        EXPECT_LE((s - zoh).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + s0.cwiseAbs().maxCoeff()));
    }
}

TEST(LinearizedUnicycleTest, LqrGainStabilizes)
{
    const model::LinearSystem sys = sceneModel();
    // The gain is the existing double integrator's discrete LQR, per axis [2.5857 3.4434].
    EXPECT_NEAR(sys.K(0, 0), 2.5857, 1e-4);
    EXPECT_NEAR(sys.K(0, 2), 3.4434, 1e-4);
    EXPECT_EQ(sys.K(0, 1), 0.0);
    EXPECT_LT(sys.closedLoopSpectralRadius(), 1.0);
    const Eigen::MatrixXd Q = 0.01 * Eigen::MatrixXd::Identity(4, 4);
    for (double r : {1e-3, 0.1, 1.0, 100.0})
        for (double q : {1e-3, 1.0, 10.0})
        {
            const model::LinearSystem s = model::linearizedUnicycle(kDt, Q, q * Eigen::MatrixXd::Identity(4, 4),
                                                                    r * Eigen::MatrixXd::Identity(2, 2));
            EXPECT_LT(s.closedLoopSpectralRadius(), 1.0) << "q " << q << ", r " << r;
        }
}

TEST(LinearizedUnicycleTest, MapBackInvertsTheLinearization)
{
    // D(phi, v) [a; omega] must give back the acceleration (xdd, ydd) for any state with v > 0.
    std::mt19937 rng(11);
    for (int trial = 0; trial < 100; ++trial)
    {
        Eigen::Vector4d s = test::randomVector(rng, 4, -5, 5);
        if (s.tail<2>().norm() < 0.1)
            continue;
        const Eigen::Vector2d accel = test::randomVector(rng, 2, -3, 3);
        const UnicycleState q = model::unicycleState(s);
        EXPECT_NEAR(q[3] * std::cos(q[2]), s[2], 1e-12);
        EXPECT_NEAR(q[3] * std::sin(q[2]), s[3], 1e-12);
        const model::UnicycleControl c = model::unicycleControl(s, accel);
        const double v = q[3], phi = q[2];
        const Eigen::Vector2d back(c[0] * std::cos(phi) - v * c[1] * std::sin(phi),
                                   c[0] * std::sin(phi) + v * c[1] * std::cos(phi));
        EXPECT_LE((back - accel).norm(), 1e-12 * (1.0 + accel.norm()));
    }
}

TEST(LinearizedUnicycleTest, RolloutTracksHandMadeCurvedPath)
{
    const model::LinearSystem sys = sceneModel();
    std::vector<Eigen::Vector4d> states;
    std::vector<Eigen::Vector2d> accel;
    curvedTrajectory(sys, 400, states, accel);
    const UnicycleTrajectory trajectory(states, accel, kDt);
    ASSERT_GT(trajectory.minSpeed(), 1.0);
    // The path turns by more than a full circle in total (left, then right).
    double turned = 0.0;
    for (std::size_t k = 0; k + 1 < states.size(); ++k)
        turned += std::abs(
            std::remainder(model::unicycleState(states[k + 1])[2] - model::unicycleState(states[k])[2], 2 * M_PI));
    EXPECT_GT(turned, 2 * M_PI);
    expectRk4Tracking(trajectory, states, 4, 1e-6);
}

TEST(LinearizedUnicycleTest, SingularityIsRejected)
{
    EXPECT_THROW(model::unicycleState(Eigen::Vector4d(1, 2, 0, 0)), std::invalid_argument);
    EXPECT_THROW(model::unicycleControl(Eigen::Vector4d(1, 2, 0, 0), Eigen::Vector2d(1, 0)), std::invalid_argument);
    // A step that brakes through zero speed: v = 0.1 - 2 tau reaches 0 at tau = 0.05 < dt, although
    // both ends have speed 0.1.
    const model::LinearSystem sys = sceneModel();
    const Eigen::Vector4d s0(0, 0, 0.1, 0);
    const Eigen::Vector2d u(-2, 0);
    const Eigen::Vector4d s1 = sys.A * s0 + sys.B * u;
    EXPECT_NEAR(s1[2], -0.1, 1e-15);
    EXPECT_THROW(UnicycleTrajectory({s0, s1}, {u}, kDt), std::invalid_argument);
    // States that do not follow the dynamics are rejected.
    EXPECT_THROW(UnicycleTrajectory({s0, s0}, {u}, kDt), std::invalid_argument);

    // minSpeedGuarantee: half a step of the largest acceleration.
    const Eigen::Vector2d lo(-2, -2), hi(2, 2);
    EXPECT_NEAR(model::minSpeedGuarantee(1.0, lo, hi, kDt), 1.0 - 0.05 * std::sqrt(8.0), 1e-15);
    EXPECT_NEAR(model::defaultMinSpeed(lo, hi, kDt), 0.1 * std::sqrt(8.0), 1e-15);
    EXPECT_GT(model::minSpeedGuarantee(model::defaultMinSpeed(lo, hi, kDt), lo, hi, kDt), 0.0);

    // The planning problem's validity checker enforces the scene's minimum nominal speed.
    const io::Scene scene = loadUnicycleScene(1);
    ASSERT_GT(scene.minSpeed, 0.0);
    planning::BeliefProblem problem(io::problemDescription(scene));
    EXPECT_EQ(problem.validityChecker()->minSpeed(), scene.minSpeed);
    const auto &si = problem.spaceInformation();
    ompl::base::State *state = si->allocState();
    auto *bs = state->as<belief::BeliefStateSpace::StateType>();
    const unsigned n = 4;
    bs->setSigma(n, 0.1 * Eigen::MatrixXd::Identity(n, n));
    bs->setLambda(n, Eigen::MatrixXd::Zero(n, n));
    const double v = scene.minSpeed;
    for (const auto &[vx, vy, valid] :
         {std::tuple{1.01 * v, 0.0, true}, std::tuple{0.0, -1.01 * v, true},
          std::tuple{0.99 * v / std::sqrt(2.0), 0.99 * v / std::sqrt(2.0), false}, std::tuple{0.0, 0.0, false}})
    {
        Eigen::Map<Eigen::VectorXd>(bs->mean(), n) = Eigen::Vector4d(50, 50, vx, vy);
        EXPECT_EQ(problem.validityChecker()->isValid(state), valid) << "velocity (" << vx << ", " << vy << ")";
    }
    si->freeState(state);
}

TEST(LinearizedUnicycleTest, PlannedPathMapsBackAndRolloutTracksIt)
{
    // Iteration-limited with a fixed seed, so the outcome does not depend on the machine's load.
    const io::Scene scene = loadUnicycleScene(1);
    quietReseed(scene.planner.seed);
    planning::BeliefProblem problem(io::problemDescription(scene));
    const planning::Plan plan = problem.solve(600.0, {}, 40000);
    ASSERT_TRUE(plan.exact) << "after " << plan.iterations << " iterations";
    EXPECT_LE(plan.maxCollisionBound, 1.0 - scene.pSafe);
    EXPECT_LE(plan.goalMissBound, 1.0 - scene.pSafe);

    std::vector<Eigen::Vector4d> states;
    std::vector<Eigen::Vector2d> accel;
    for (const auto &s : plan.states)
        states.emplace_back(s.mean);
    for (const auto &c : plan.controls)
        for (unsigned j = 0; j < c.steps; ++j)
            accel.emplace_back(c.u);
    ASSERT_EQ(states.size(), accel.size() + 1);
    for (const auto &s : states)
        EXPECT_GE(s.tail<2>().norm(), scene.minSpeed);
    const UnicycleTrajectory trajectory(states, accel, scene.system.dt);
    // Between steps the speed stays above the guarantee of the min_speed condition.
    EXPECT_GE(trajectory.minSpeed(),
              model::minSpeedGuarantee(scene.minSpeed, scene.controlLower, scene.controlUpper, scene.system.dt));
    expectRk4Tracking(trajectory, states, 10, 1e-6);
}

namespace
{
std::string unicycleSceneText(const std::string &systemExtra, const std::string &start = "[10, 10, 1, 1]",
                              const std::string &workspace = "[[0, 100], [0, 100]]")
{
    return "workspace: {bounds: " + workspace +
           "}\n"
           "system:\n"
           "  model: linearized_unicycle\n"
           "  dt: 0.1\n"
           "  process_noise: 0.01\n"
           "  feedback_gain: {state_weight: 1.0, control_weight: 0.1}\n"
           "  control_bounds: [-2, 2]\n"
           "  velocity_bounds: [-5, 5]\n" +
           systemExtra + "start: {mean: " + start +
           ", covariance: 1.0}\n"
           "goal: {ball: {center: [90, 90], radius: 10}}\n";
}
} // namespace

TEST(LinearizedUnicycleTest, SceneParsesModelAndDefaultMinSpeed)
{
    const io::Scene s = io::parseScene(unicycleSceneText(""), "unicycle.yaml");
    EXPECT_EQ(s.system.model, "linearized_unicycle");
    EXPECT_EQ(s.system.stateDim(), 4u);
    EXPECT_NEAR(s.minSpeed, 0.1 * std::sqrt(8.0), 1e-15);
    const io::Scene t = io::parseScene(unicycleSceneText("  min_speed: 0.5\n"), "unicycle.yaml");
    EXPECT_EQ(t.minSpeed, 0.5);
    // The example scenes parse and set up a planning problem (their start beliefs are valid).
    for (int env = 1; env <= 3; ++env)
    {
        const io::Scene scene = loadUnicycleScene(env);
        EXPECT_EQ(scene.system.model, "linearized_unicycle");
        EXPECT_GT(model::minSpeedGuarantee(scene.minSpeed, scene.controlLower, scene.controlUpper, scene.system.dt),
                  0.0);
        EXPECT_NO_THROW(planning::BeliefProblem{io::problemDescription(scene)}) << "unicycle_env" << env;
    }
}

TEST(LinearizedUnicycleTest, SceneErrorsNameTheKey)
{
    struct Case
    {
        std::string text, key, reason;
    };
    const std::vector<Case> cases{
        {unicycleSceneText("  min_speed: 0.1\n"), "system.min_speed", "must exceed |u_max| dt / 2"},
        {unicycleSceneText("  min_speed: -1\n"), "system.min_speed", "must exceed"},
        {unicycleSceneText("  min_speed: 8\n"), "system.min_speed", "not below the largest speed"},
        {unicycleSceneText("  min_speed: fast\n"), "system.min_speed", "expected a number"},
        {unicycleSceneText("", "[10, 10]"), "start.mean", "singular at zero speed"},
        {unicycleSceneText("", "[10, 10, 0.1, 0]"), "start.mean", "below system.min_speed"},
        {unicycleSceneText("", "[10, 10, 1, 1]", "[[0, 100], [0, 100], [0, 10]]"), "system.model",
         "needs a 2D workspace"},
        {"workspace: {bounds: [[0, 100], [0, 100]]}\n"
         "system: {model: double_integrator, dt: 0.1, process_noise: 0.01, min_speed: 1,\n"
         "         feedback_gain: {state_weight: 1.0, control_weight: 0.1}, control_bounds: [-2, 2],\n"
         "         velocity_bounds: [-5, 5]}\n"
         "start: {mean: [10, 10], covariance: 1.0}\n"
         "goal: {ball: {center: [90, 90], radius: 10}}\n",
         "system.min_speed", "not used by model double_integrator"},
    };
    for (const Case &c : cases)
    {
        SCOPED_TRACE(c.key + ": " + c.reason);
        try
        {
            io::parseScene(c.text, "unicycle.yaml");
            ADD_FAILURE() << "no SceneError for:\n" << c.text;
        }
        catch (const io::SceneError &e)
        {
            EXPECT_EQ(e.key(), c.key) << e.what();
            EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
        }
    }
    // Missing velocity bounds.
    std::string noBounds = unicycleSceneText("");
    noBounds.erase(noBounds.find("  velocity_bounds"), std::string("  velocity_bounds: [-5, 5]\n").size());
    try
    {
        io::parseScene(noBounds, "unicycle.yaml");
        ADD_FAILURE() << "no SceneError without velocity_bounds";
    }
    catch (const io::SceneError &e)
    {
        EXPECT_EQ(e.key(), "system.velocity_bounds") << e.what();
    }
}
