// RRBT (Bry and Roy 2011) as a gbt planner: steering reaches its targets within the bounds,
// epsilon-dominance is the Loewner order, pruning never loses a vertex's cheapest belief, every
// returned step satisfies the chance constraint when re-checked independently, and on a tiny
// scene no simple path of RRBT's own graph beats RRBT's best plan.
#include "gbt/planning/RRBT.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/BeliefValidityChecker.h"
#include "gbt/risk/Checkers.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <map>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <random>

namespace gbt::planning
{
namespace
{
std::string scenePath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml";
}

void reseed(std::uint32_t seed)
{
    const auto level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
}

/// A 10 m x 10 m world: a wall [4,6] x [0,5] between start (1,1) and goal (8.5,1.5), a measurement
/// region on the left. All covariances stay multiples of I (isotropic start, Q, R, single
/// integrator, no measurement margin), so belief propagation is monotone in (Sigma, Lambda) and
/// pruning with epsilon = 0 is exact.
const char *kTinyScene = R"(
name: rrbt_tiny
workspace: {bounds: [[0, 10], [0, 10]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.004, feedback_gain: 7.0,
         control_bounds: [-5, 5], steps: [1, 20]}
measurement_regions:
  - {box: {min: [0, 3], max: [3, 10]}, noise: 0.001}
obstacles:
  - {box: {min: [4, 0], max: [6, 5]}}
start: {mean: [1, 1], covariance: 0.05}
goal: {ball: {center: [8.5, 1.5], radius: 1.5}}
chance: {p_safe: 0.95, checker: sum_of_bounds, measurement_margin: 0}
planner: {name: rrbt, time: 10, seed: 3, goal_bias: 0.2, lambda_max: 2.0}
)";

std::shared_ptr<RRBT> rrbtOf(const BeliefProblem &problem)
{
    auto p = std::dynamic_pointer_cast<RRBT>(problem.planner());
    EXPECT_NE(p, nullptr);
    return p;
}

/// Re-checks a plan without the planner: re-propagates its controls from the start belief,
/// compares with the recorded steps and bounds every step's collision probability with a freshly
/// built sum_of_bounds checker, and the goal miss probability at the end.
void expectEveryStepSafe(const BeliefProblem &problem, const io::Scene &scene, const Plan &plan)
{
    const double delta = 1.0 - scene.pSafe;
    const unsigned n = scene.system.stateDim(), d = scene.workspaceDim();
    ASSERT_FALSE(plan.states.empty());
    std::vector<geometry::ConvexPolytope> parts;
    for (const auto &o : scene.obstacles)
        for (const auto &p : io::obstacleParts(o))
            parts.push_back(p.inflated(scene.robotRadius));
    // The planner's sum_of_bounds (culled in worlds of 16 parts or more), built anew from the parts.
    const auto freshChecker =
        risk::makeChecker("sum_of_bounds", std::make_shared<geometry::ObstacleSet>(parts, d), delta);
    const risk::ChanceChecker &fresh = *freshChecker;

    std::vector<double> x(belief::BeliefStateSpace::valueCount(n)), next(x.size());
    Eigen::Map<Eigen::VectorXd>(x.data(), n) = scene.startMean;
    belief::BeliefStateSpace::setSigma(x.data(), n, scene.startCovariance);
    belief::BeliefStateSpace::setLambda(x.data(), n, Eigen::MatrixXd::Zero(n, n));
    std::size_t k = 0;
    double length = 0.0;
    const model::LinearSystem &sys = problem.propagator()->system();
    const Eigen::MatrixXd F = sys.A - sys.B * sys.K;
    std::vector<double> previous(x.size());
    auto check = [&]()
    {
        ASSERT_LT(k, plan.states.size());
        const PlanState &s = plan.states[k];
        EXPECT_TRUE(s.mean.isApprox(Eigen::Map<const Eigen::VectorXd>(x.data(), n), 1e-9)) << "step " << k;
        for (unsigned i = 0; i < d; ++i)
        {
            EXPECT_GE(s.mean[i], scene.workspaceLower[i]);
            EXPECT_LE(s.mean[i], scene.workspaceUpper[i]);
        }
        risk::WorkspaceBelief b;
        b.mean = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
        b.P = (belief::BeliefStateSpace::sigmaOf(x.data(), n) + belief::BeliefStateSpace::lambdaOf(x.data(), n))
                  .topLeftCorner(d, d);
        EXPECT_LE(fresh.collisionBound(b), delta) << "step " << k;
        if (k == 0)
            return;
        // The motion from the previous step (docs/math.md, "Between time steps").
        risk::WorkspaceSegment segment;
        segment.from = risk::workspaceMarginal(previous.data(), n, d);
        segment.to = b;
        segment.cross = (sys.A * belief::BeliefStateSpace::sigmaOf(previous.data(), n) +
                         F * belief::BeliefStateSpace::lambdaOf(previous.data(), n))
                            .topLeftCorner(d, d);
        EXPECT_LE(fresh.segmentBound(segment), delta) << "step " << k;
        EXPECT_NEAR(fresh.segmentBound(segment), s.collisionBound, 1e-9 * s.collisionBound + 1e-15) << "step " << k;
    };
    check();
    for (const auto &c : plan.controls)
    {
        for (unsigned j = 0; j < scene.system.controlDim(); ++j)
        {
            EXPECT_GE(c.u[j], scene.controlLower[j]);
            EXPECT_LE(c.u[j], scene.controlUpper[j]);
        }
        for (unsigned j = 0; j < c.steps; ++j)
        {
            problem.propagator()->advance(x.data(), c.u.data(), next.data());
            previous = x;
            length +=
                (Eigen::Map<const Eigen::VectorXd>(next.data(), d) - Eigen::Map<const Eigen::VectorXd>(x.data(), d))
                    .norm();
            x.swap(next);
            ++k;
            check();
        }
    }
    EXPECT_EQ(k + 1, plan.states.size());
    EXPECT_NEAR(length, plan.cost, 1e-9 * std::max(1.0, length));
    const auto goal = geometry::convexParts(scene.goal, false).front();
    const Eigen::VectorXd mu = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
    const Eigen::MatrixXd P =
        (belief::BeliefStateSpace::sigmaOf(x.data(), n) + belief::BeliefStateSpace::lambdaOf(x.data(), n))
            .topLeftCorner(d, d);
    double miss = 0.0;
    for (unsigned f = 0; f < goal.numFaces(); ++f)
    {
        const Eigen::VectorXd a = goal.normals().row(f).transpose();
        miss += 0.5 * std::erfc(-(a.dot(mu) - goal.offsets()[f]) / std::sqrt(a.dot(P * a)) / std::sqrt(2.0));
    }
    EXPECT_LE(miss, delta);
}

/// Cheapest goal-satisfying belief over every simple path of the graph from vertex 0, beliefs
/// propagated with the problem's propagator and checked with its validity checker after every
/// step (depth-first, cut where a step fails or the cost plus the distance to the goal cannot beat
/// the best found: both exact).
struct BruteForce
{
    const BeliefProblem &problem;
    const RRBT &rrbt;
    std::vector<std::vector<std::uint32_t>> out;
    std::vector<bool> onPath;
    double best{std::numeric_limits<double>::infinity()};
    unsigned long long paths{0};

    BruteForce(const BeliefProblem &p, const RRBT &r) : problem(p), rrbt(r)
    {
        out.resize(rrbt.numVertices());
        for (std::uint32_t e = 0; e < rrbt.edges().size(); ++e)
            out[rrbt.edges()[e].from].push_back(e);
        onPath.assign(rrbt.numVertices(), false);
    }

    void search(std::uint32_t v, const std::vector<double> &belief, double cost)
    {
        ++paths;
        const unsigned d = problem.beliefSpace()->workspaceDim();
        ompl::base::State *s = problem.spaceInformation()->allocState();
        std::copy(belief.begin(), belief.end(), s->as<belief::BeliefStateSpace::StateType>()->values);
        if (problem.goal()->isSatisfied(s, nullptr))
            best = std::min(best, cost);
        problem.spaceInformation()->freeState(s);
        onPath[v] = true;
        for (std::uint32_t e : out[v])
        {
            const RRBT::Edge &edge = rrbt.edges()[e];
            if (onPath[edge.to])
                continue;
            std::vector<double> x = belief, next(x.size());
            double c = cost;
            bool ok = true;
            ompl::base::State *t = problem.spaceInformation()->allocState();
            for (const auto &ctl : edge.controls)
                for (unsigned j = 0; j < ctl.steps && ok; ++j)
                {
                    problem.propagator()->advance(x.data(), ctl.u.data(), next.data());
                    std::copy(next.begin(), next.end(), t->as<belief::BeliefStateSpace::StateType>()->values);
                    double cross[9];
                    problem.propagator()->positionCrossCovariance(x.data(), cross);
                    ok = problem.validityChecker()->isValid(t) &&
                         !problem.propagator()->segmentBlocked(x.data(), next.data()) &&
                         problem.validityChecker()->isSegmentValid(x.data(), next.data(), cross);
                    c += (Eigen::Map<const Eigen::VectorXd>(next.data(), d) -
                          Eigen::Map<const Eigen::VectorXd>(x.data(), d))
                             .norm();
                    x.swap(next);
                }
            const double toGoal = ok ? problem.goal()->distanceGoal(t) : 0.0;
            problem.spaceInformation()->freeState(t);
            if (ok && c + toGoal < best)
                search(edge.to, x, c);
        }
        onPath[v] = false;
    }
};
} // namespace

TEST(RRBTDominance, IsTheLoewnerOrderWithTolerance)
{
    // dominates() takes the covariances packed, as the belief states hold them.
    const auto packed = [](const Eigen::MatrixXd &M)
    {
        std::vector<double> p(belief::packedSymmetricCount(static_cast<unsigned>(M.rows())));
        belief::packSymmetric(M, p.data());
        return p;
    };
    std::srand(7);
    for (int trial = 0; trial < 200; ++trial)
    {
        const unsigned n = trial % 2 == 0 ? 2 : 4;
        Eigen::MatrixXd S = Eigen::MatrixXd::Random(n, n);
        S = S * S.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
        S = 0.5 * (S + S.transpose()).eval();
        const Eigen::MatrixXd R = Eigen::MatrixXd::Random(n, n);
        const Eigen::MatrixXd D = 0.5 * (R + R.transpose()); // indefinite in general
        const Eigen::MatrixXd T = S + D;
        const std::vector<double> pS = packed(S), pT = packed(T), pL = packed(Eigen::MatrixXd::Identity(n, n)),
                                  pL2 = packed(2.0 * Eigen::MatrixXd::Identity(n, n));
        const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues().minCoeff();
        for (double eps : {0.0, 0.3})
        {
            // S <= T + eps I  iff  lambda_min(T - S) >= -eps.
            const bool expected = lmin >= -eps;
            if (std::abs(lmin + eps) < 1e-9)
                continue;
            EXPECT_EQ(RRBT::dominates(pS.data(), pL.data(), 1.0, pT.data(), pL.data(), 1.0, n, eps), expected)
                << "n " << n << " lambda_min " << lmin << " eps " << eps;
        }
        // A higher cost never dominates.
        EXPECT_FALSE(RRBT::dominates(pS.data(), pL.data(), 2.0, pS.data(), pL.data(), 1.0, n, 0.3));
        // Equal beliefs dominate each other (ties are rejected, not duplicated).
        EXPECT_TRUE(RRBT::dominates(pS.data(), pL.data(), 1.0, pS.data(), pL.data(), 1.0, n, 0.0));
        // Lambda is compared too (L2 = L + I).
        EXPECT_FALSE(RRBT::dominates(pS.data(), pL2.data(), 1.0, pS.data(), pL.data(), 1.0, n, 0.5));
        EXPECT_TRUE(RRBT::dominates(pS.data(), pL.data(), 1.0, pS.data(), pL2.data(), 1.0, n, 0.0));
    }
}

TEST(RRBTSteering, ReachesTargetsWithinBoundsForBothModels)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    for (const std::string name : {"env2_narrow_passage", "uav3d_double_integrator"})
    {
        io::Scene scene = io::loadScene(scenePath(name));
        scene.planner.name = "rrbt";
        reseed(1);
        BeliefProblem problem(io::problemDescription(scene));
        auto rrbt = rrbtOf(problem);
        rrbt->setup();
        const auto &sys = problem.propagator()->system();
        const unsigned n = sys.stateDim();
        const auto &bounds = problem.beliefSpace()->getBounds();
        std::mt19937 rng(11);
        unsigned reached = 0, tried = 0;
        for (int trial = 0; trial < 100; ++trial)
        {
            Eigen::VectorXd a(n), b(n);
            for (unsigned i = 0; i < n; ++i)
            {
                std::uniform_real_distribution<double> u(bounds.low[i], bounds.high[i]);
                a[i] = u(rng);
                b[i] = a[i] + 0.1 * (u(rng) - a[i]);
            }
            if (problem.obstacles()->containsPoint(a.data()) || problem.obstacles()->containsPoint(b.data()))
                continue;
            ++tried;
            RRBT::Edge e;
            if (!rrbt->steer(a.data(), b.data(), e))
                continue;
            ++reached;
            Eigen::VectorXd x = a;
            for (const auto &c : e.controls)
            {
                EXPECT_GE(c.steps, scene.minSteps);
                EXPECT_LE(c.steps, scene.maxSteps);
                for (unsigned j = 0; j < sys.controlDim(); ++j)
                {
                    EXPECT_GE(c.u[j], scene.controlLower[j]);
                    EXPECT_LE(c.u[j], scene.controlUpper[j]);
                }
                for (unsigned s = 0; s < c.steps; ++s)
                    x = sys.A * x + sys.B * c.u;
            }
            EXPECT_LT((x - b).norm(), 1e-6 * (1.0 + b.norm())) << name << " trial " << trial;
        }
        // Short hops between free states are steerable unless an obstacle lies in between.
        EXPECT_GE(reached, 7 * tried / 10) << name;
        EXPECT_GE(tried, 50u) << name;
    }
}

TEST(RRBTDominance, PruningNeverRemovesTheCheapestBeliefAtAVertex)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    io::Scene scene = io::loadScene(scenePath("env2_narrow_passage"));
    scene.planner.name = "rrbt";
    reseed(scene.planner.seed);
    BeliefProblem problem(io::problemDescription(scene));
    auto rrbt = rrbtOf(problem);
    // Reference: the cheapest cost ever offered to each vertex (kept without any pruning).
    std::map<std::uint32_t, double> cheapest;
    std::size_t events = 0, removals = 0, rejections = 0;
    rrbt->setInsertionObserver(
        [&](const RRBT::InsertionEvent &ev)
        {
            ++events;
            removals += ev.removed;
            rejections += ev.accepted ? 0 : 1;
            auto it = cheapest.find(ev.vertex);
            const double ref = it == cheapest.end() ? ev.cost : std::min(it->second, ev.cost);
            cheapest[ev.vertex] = ref;
            ASSERT_EQ(ev.minCostAfter, ref) << "vertex " << ev.vertex << " event " << events;
        });
    // 200 iterations already offer about 3e5 beliefs (1 s in Release); the count grows
    // superlinearly with the iterations (1500 took a minute, ten under the sanitizers).
    problem.solve(600.0, {}, 200);
    EXPECT_GT(events, 1000u);
    // The test is only meaningful if pruning and rejection happened.
    EXPECT_GT(removals, 0u);
    EXPECT_GT(rejections, 0u);
    for (const auto &[v, c] : cheapest)
    {
        double live = std::numeric_limits<double>::infinity();
        for (const auto &b : rrbt->beliefsAt(v))
            live = std::min(live, b.cost);
        EXPECT_EQ(live, c) << "vertex " << v;
    }
}

TEST(RRBTPlanning, SolvesEnv1WithEveryStepSafe)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    io::Scene scene = io::loadScene(scenePath("env1_open"));
    scene.planner.name = "rrbt";
    reseed(scene.planner.seed);
    BeliefProblem problem(io::problemDescription(scene));
    const Plan plan = problem.solve(600.0, {}, 300);
    ASSERT_TRUE(plan.exact) << "after " << plan.iterations << " iterations";
    EXPECT_TRUE(plan.verified);
    EXPECT_EQ(plan.iterations, 300u);
    EXPECT_GT(plan.timeToFirstSolution, 0.0);
    EXPECT_NEAR(plan.cost, rrbtOf(problem)->bestCost(), 1e-9 * plan.cost);
    // No path is shorter than the straight line to the goal ball's inscribed 16-gon.
    EXPECT_GE(plan.cost, (Eigen::Vector2d(90, 90) - scene.startMean).norm() - 10.0);
    expectEveryStepSafe(problem, scene, plan);
}

TEST(RRBTPlanning, SolvesTheDoubleIntegratorUavSceneWithEveryStepSafe)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    io::Scene scene = io::loadScene(scenePath("uav3d_double_integrator"));
    scene.planner.name = "rrbt";
    reseed(scene.planner.seed);
    BeliefProblem problem(io::problemDescription(scene));
    const Plan plan = problem.solve(600.0, {}, 200);
    ASSERT_TRUE(plan.exact) << "after " << plan.iterations << " iterations";
    EXPECT_TRUE(plan.verified);
    for (const auto &s : plan.states)
        for (unsigned i = 0; i < 3; ++i)
        {
            EXPECT_GE(s.mean[3 + i], scene.velocityLower[i]);
            EXPECT_LE(s.mean[3 + i], scene.velocityUpper[i]);
        }
    expectEveryStepSafe(problem, scene, plan);
}

TEST(RRBTPlanning, TinySceneBestPlanIsNoWorseThanAnySimplePathOfItsGraph)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // Seeds 8 and 9: about 40 vertices and 1 880 and 4 597 simple paths searched. (Seed 3, used
    // before steps bounded their segments, now needs over 10^7 paths; seeds 1, 2, 4-7 and 10 find
    // no exact plan in 60 iterations.)
    for (std::uint32_t seed : {8u, 9u})
    {
        io::Scene scene = io::parseScene(kTinyScene, "rrbt_tiny");
        reseed(seed);
        BeliefProblem problem(io::problemDescription(scene));
        auto rrbt = rrbtOf(problem);
        rrbt->setEpsilon(0.0);
        rrbt->setRange(6.0);
        const Plan plan = problem.solve(600.0, {}, 60);
        ASSERT_TRUE(plan.exact) << "seed " << seed;
        EXPECT_TRUE(plan.verified);
        expectEveryStepSafe(problem, scene, plan);
        ASSERT_LE(rrbt->numVertices(), 61u);

        std::vector<double> start(belief::BeliefStateSpace::valueCount(problem.beliefSpace()->stateDim()));
        const unsigned n = problem.beliefSpace()->stateDim();
        Eigen::Map<Eigen::VectorXd>(start.data(), n) = scene.startMean;
        belief::BeliefStateSpace::setSigma(start.data(), n, scene.startCovariance);
        belief::BeliefStateSpace::setLambda(start.data(), n, Eigen::MatrixXd::Zero(n, n));
        BruteForce brute(problem, *rrbt);
        brute.search(0, start, 0.0);
        EXPECT_LE(rrbt->bestCost(), brute.best + 1e-9)
            << "seed " << seed << ": " << rrbt->numVertices() << " vertices, " << rrbt->edges().size() << " edges, "
            << brute.paths << " paths";
        // RRBT's plan is itself a path of the graph, so brute force finds at least as good a one
        // unless RRBT's plan revisits a vertex.
        EXPECT_GT(brute.paths, rrbt->numVertices());
    }
}
} // namespace gbt::planning
