// End-to-end planning on the paper's three 2D environments and the 3D UAV scene, with fixed
// seeds: the planners solve them, every step of every returned plan satisfies the chance
// constraint when re-checked independently, and SST's pruning keeps its tree small.
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/EdgePropagator.h"
#include "gbt/risk/Checkers.h"
#include "support/Ompl.h"
#include "support/TempDir.h"

#include <filesystem>
#include <gtest/gtest.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/control/PlannerData.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace gbt::planning
{
namespace
{
std::string scenePath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml";
}

io::Scene loadQuiet(const std::string &name)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return io::loadScene(scenePath(name));
}

/// Re-checks a plan independently of the planner: re-propagates the controls from the start,
/// compares with the recorded steps, and bounds every step's collision probability and the goal
/// miss probability with a freshly built sum_of_bounds checker on the scene's obstacles.
void expectPlanSatisfiesChanceConstraints(const BeliefProblem &problem, const io::Scene &scene, const Plan &plan)
{
    const double delta = 1.0 - scene.pSafe;
    const unsigned n = scene.system.stateDim(), d = scene.workspaceDim();
    ASSERT_FALSE(plan.states.empty());
    unsigned steps = 0;
    for (const auto &c : plan.controls)
        steps += c.steps;
    ASSERT_EQ(steps + 1, plan.states.size());
    EXPECT_TRUE(plan.states.front().mean.isApprox(scene.startMean, 1e-12));
    EXPECT_TRUE(plan.states.front().sigma.isApprox(scene.startCovariance, 1e-12));

    std::vector<geometry::ConvexPolytope> parts;
    for (const auto &o : scene.obstacles)
        for (const auto &p : io::obstacleParts(o))
            parts.push_back(p.inflated(scene.robotRadius));
    // The planner's sum_of_bounds (culled in worlds of 16 parts or more, as makeChecker() decides),
    // built anew from the parts.
    const auto freshChecker =
        risk::makeChecker("sum_of_bounds", std::make_shared<geometry::ObstacleSet>(parts, d), delta);
    const risk::ChanceChecker &fresh = *freshChecker;

    std::vector<double> x(belief::BeliefStateSpace::beliefValueCount(n));
    Eigen::Map<Eigen::VectorXd>(x.data(), n) = scene.startMean;
    belief::BeliefStateSpace::setSigma(x.data(), n, scene.startCovariance);
    belief::BeliefStateSpace::setLambda(x.data(), n, Eigen::MatrixXd::Zero(n, n));
    std::size_t k = 0;
    double length = 0.0;
    const model::LinearSystem &sys = problem.propagator()->system();
    const Eigen::MatrixXd F = sys.A - sys.B * sys.K;
    // Each state's bound: the start's belief alone; every later step's, the bound of the segment
    // from the previous position (docs/math.md, "Between time steps"), recomputed here from the
    // cross covariance Cov(x_k, x_{k-1}) = A Sigma_{k-1} + (A - B K) Lambda_{k-1}.
    auto checkStep = [&](const PlanState &s, const PlanState *previous)
    {
        EXPECT_TRUE(s.mean.isApprox(Eigen::Map<const Eigen::VectorXd>(x.data(), n), 1e-9)) << "step " << k;
        for (unsigned i = 0; i < n; ++i)
        {
            const double lo = i < d ? scene.workspaceLower[i] : scene.velocityLower[i - d];
            const double hi = i < d ? scene.workspaceUpper[i] : scene.velocityUpper[i - d];
            EXPECT_GE(s.mean[i], lo);
            EXPECT_LE(s.mean[i], hi);
        }
        risk::WorkspaceBelief b;
        b.mean = s.mean.head(d);
        b.P = (s.sigma + s.lambda).topLeftCorner(d, d);
        EXPECT_LE(fresh.collisionBound(b) + s.missCharge, delta * (1.0 + 1e-12)) << "step " << s.step;
        if (previous == nullptr)
        {
            EXPECT_NEAR(fresh.collisionBound(b), s.collisionBound, 1e-12);
            return;
        }
        risk::WorkspaceSegment segment;
        segment.from.mean = previous->mean.head(d);
        segment.from.P = (previous->sigma + previous->lambda).topLeftCorner(d, d);
        segment.to = b;
        segment.cross = (sys.A * previous->sigma + F * previous->lambda).topLeftCorner(d, d);
        const double bound = fresh.segmentBound(segment);
        EXPECT_LE(bound + s.missCharge, delta * (1.0 + 1e-12)) << "step " << s.step;
        EXPECT_NEAR(bound, s.collisionBound, 1e-9 * std::max(bound, 1e-12)) << "step " << s.step;
    };
    checkStep(plan.states[0], nullptr);
    for (const auto &c : plan.controls)
        for (unsigned j = 0; j < c.steps; ++j)
        {
            std::vector<double> next(x.size());
            problem.propagator()->step(x.data(), c.u.data(), next.data());
            length +=
                (Eigen::Map<const Eigen::VectorXd>(next.data(), d) - Eigen::Map<const Eigen::VectorXd>(x.data(), d))
                    .norm();
            x.swap(next);
            ++k;
            checkStep(plan.states[k], &plan.states[k - 1]);
        }
    EXPECT_NEAR(length, plan.cost, 1e-9 * std::max(1.0, length));

    // Goal: P(x_T not in G) <= sum over the goal polytope's faces <= Delta.
    const auto goal = geometry::convexParts(scene.goal, false).front();
    const PlanState &last = plan.states.back();
    const Eigen::VectorXd mu = last.mean.head(d);
    const Eigen::MatrixXd P = (last.sigma + last.lambda).topLeftCorner(d, d);
    double miss = 0.0;
    for (unsigned f = 0; f < goal.numFaces(); ++f)
    {
        const Eigen::VectorXd a = goal.normals().row(f).transpose();
        miss += 0.5 * std::erfc(-(a.dot(mu) - goal.offsets()[f]) / std::sqrt(a.dot(P * a)) / std::sqrt(2.0));
    }
    // The plan's goal bound also charges the measurements it may miss on the way.
    EXPECT_LE(miss + plan.missBound, delta);
    EXPECT_NEAR(std::min(1.0, miss + plan.missBound), plan.goalMissBound, 1e-12);
}

using test::reseedOmpl;

struct PlanRun
{
    std::string scene;
    std::string planner;
    unsigned long long iterations;
    /// OMPL's seed for the run (0: the scene's).
    std::uint32_t seed{0};
};

class SolvesEnvironment : public ::testing::TestWithParam<PlanRun>
{
};
} // namespace

TEST_P(SolvesEnvironment, WithFixedSeedAndEveryStepSafe)
{
    const PlanRun run = GetParam();
    io::Scene scene = loadQuiet(run.scene);
    scene.planner.name = run.planner;
    if (run.seed > 0)
        scene.planner.seed = run.seed;
    reseedOmpl(scene.planner.seed);
    BeliefProblem problem(io::problemDescription(scene));
    // Iteration-limited (not timed) so that the outcome does not depend on the machine's load.
    const Plan plan = problem.solve(600.0, {}, run.iterations);
    ASSERT_TRUE(plan.exact) << run.scene << " with " << run.planner << " after " << plan.iterations << " iterations";
    EXPECT_GT(plan.timeToFirstSolution, 0.0);
    EXPECT_LE(plan.maxCollisionBound, 1.0 - scene.pSafe);
    expectPlanSatisfiesChanceConstraints(problem, scene, plan);
}

// SST runs for its whole budget (it is anytime); RRT stops at its first solution.
INSTANTIATE_TEST_SUITE_P(PaperEnvironments, SolvesEnvironment,
                         ::testing::Values(PlanRun{"env1_open", "sst", 60000},
                                           PlanRun{"env2_narrow_passage", "sst", 150000},
                                           PlanRun{"env3_block", "sst", 30000}, PlanRun{"env1_open", "rrt", 2000000},
                                           PlanRun{"env2_narrow_passage", "rrt", 2000000},
                                           PlanRun{"env3_block", "rrt", 2000000},
                                           // Seed 3: the scene's seed 1 needs more than 30 000
                                           // iterations since missed GPS fixes are charged.
                                           PlanRun{"uav3d_double_integrator", "sst", 15000, 3}),
                         [](const auto &info) { return info.param.scene + "_" + info.param.planner; });

// Mesh worlds: a 2D maze whose walls are a mesh (its footprint partitioned into convex parts), a
// 3D single integrator around a mesh building (exact decomposition), a UAV leaving the corpus trap
// (open, double-sided, 1 622 slabs; lambda_max auto) through its narrow exit and a UAV crossing the
// corpus city (64 buildings; lambda_max auto).
INSTANTIATE_TEST_SUITE_P(MeshWorlds, SolvesEnvironment,
                         ::testing::Values(PlanRun{"maze2d_mesh", "sst", 100000},
                                           PlanRun{"uav3d_mesh_single", "sst", 5000},
                                           PlanRun{"uav3d_trap", "sst", 3000}, PlanRun{"uav3d_city", "sst", 4000}),
                         [](const auto &info) { return info.param.scene + "_" + info.param.planner; });

// Localize-then-pass: the window can be passed only after a GPS fix deep enough for the 3-sigma
// measurement margin. Seeds 2 and 4 need about 6 000 and 7 000 iterations with the certain
// selection's point target (certain_point, the default; 6 000 and 16 000 since certain_goal and
// goal_stop are on by default; seed 2 needs up to 15 000 since every step bounds its segment);
// without it neither solves in 45 000.
INSTANTIATE_TEST_SUITE_P(LocalizeThenPass, SolvesEnvironment,
                         ::testing::Values(PlanRun{"uav3d_window", "sst", 15000, 2},
                                           PlanRun{"uav3d_window", "sst", 20000, 4}),
                         [](const auto &info) { return info.param.scene + "_seed" + std::to_string(info.param.seed); });

// Goal reaching without measurements: the linearized unicycle's goal constraint holds only for a
// mean near the goal's centre reached early (sigma grows with time). Seeds 1 and 3 need about
// 6 600 and 5 700 iterations with the certain selection for goal samples (certain_goal, the
// default); without it they need about 31 000 and 16 000.
INSTANTIATE_TEST_SUITE_P(GoalReaching, SolvesEnvironment,
                         ::testing::Values(PlanRun{"unicycle_env1", "sst", 8000, 1},
                                           PlanRun{"unicycle_env1", "sst", 8000, 3}),
                         [](const auto &info) { return info.param.scene + "_seed" + std::to_string(info.param.seed); });

TEST(BeliefSSTTest, PruningKeepsTreeSmallerThanRRT)
{
    // The same number of iterations on the narrow passage, with a goal that cannot be reached
    // (a 0.5 m ball is below the start's own 2.2 m standard deviation), so neither planner
    // stops early. RRT keeps every valid extension; SST keeps one node per witness.
    io::Scene scene = loadQuiet("env2_narrow_passage");
    scene.goal = geometry::Region::ball(Eigen::Vector2d(90, 90), 0.5);
    std::size_t sizes[2];
    for (int i = 0; i < 2; ++i)
    {
        scene.planner.name = i == 0 ? "sst" : "rrt";
        reseedOmpl(3);
        BeliefProblem problem(io::problemDescription(scene));
        const Plan plan = problem.solve(600.0, {}, 20000);
        EXPECT_FALSE(plan.exact);
        sizes[i] = plan.treeSize;
        if (i == 0)
        {
            const auto *sst = dynamic_cast<const BeliefSST *>(problem.planner().get());
            ASSERT_NE(sst, nullptr);
            EXPECT_LE(sst->activeSize(), sst->treeSize());
            EXPECT_EQ(sst->treeSize(), plan.treeSize);
        }
    }
    EXPECT_LT(sizes[0], sizes[1]) << "SST " << sizes[0] << " nodes, RRT " << sizes[1];
}

TEST(BeliefSSTTest, IterationLimitedRunsAreRepeatable)
{
    io::Scene scene = loadQuiet("env3_block");
    double cost[2];
    std::size_t tree[2];
    for (int i = 0; i < 2; ++i)
    {
        reseedOmpl(42);
        BeliefProblem problem(io::problemDescription(scene));
        const Plan plan = problem.solve(600.0, {}, 3000);
        cost[i] = plan.cost;
        tree[i] = plan.treeSize;
    }
    EXPECT_EQ(cost[0], cost[1]);
    EXPECT_EQ(tree[0], tree[1]);
}

TEST(BeliefSSTTest, CostImprovesMonotonically)
{
    io::Scene scene = loadQuiet("env3_block");
    reseedOmpl(5);
    BeliefProblem problem(io::problemDescription(scene));
    const Plan plan = problem.solve(600.0, {}, 40000);
    ASSERT_TRUE(plan.exact);
    ASSERT_FALSE(plan.costHistory.empty());
    for (std::size_t i = 1; i < plan.costHistory.size(); ++i)
    {
        EXPECT_GE(plan.costHistory[i].first, plan.costHistory[i - 1].first);
        EXPECT_LT(plan.costHistory[i].second, plan.costHistory[i - 1].second);
    }
    EXPECT_NEAR(plan.costHistory.back().second, plan.cost, 1e-9 * plan.cost);
    EXPECT_NEAR(plan.costHistory.front().first, plan.timeToFirstSolution, 1e-12);
}

TEST(BeliefSSTTest, SstStarShrinksRadiiOnSchedule)
{
    // SST*'s schedule with xi = 0.5 and K_0 = 100 in 2D (n = 2 state and w = 2 control
    // dimensions): the radii halve after iteration 100, stage 1 lasts
    // (1 + ln 1) 0.5^-(2 + 2 + 1) 100 = 3200 iterations (until 3300), stage 2
    // (1 + ln 2) 0.5^-10 100, about 173 000.
    io::Scene scene = loadQuiet("env3_block");
    const std::pair<unsigned long long, double> expected[] = {{99, 1.0}, {1000, 0.5}, {3299, 0.5}, {4000, 0.25}};
    for (const auto &[iterations, factor] : expected)
    {
        reseedOmpl(7);
        BeliefProblem problem(io::problemDescription(scene));
        auto *sst = dynamic_cast<BeliefSST *>(problem.planner().get());
        ASSERT_NE(sst, nullptr);
        sst->setRadiusDecay(0.5);
        sst->setRadiusStageIterations(100);
        const Plan plan = problem.solve(600.0, {}, iterations);
        ASSERT_EQ(plan.iterations, iterations);
        EXPECT_DOUBLE_EQ(sst->currentRadii().first, scene.planner.selectionRadius * factor) << iterations;
        EXPECT_DOUBLE_EQ(sst->currentRadii().second, scene.planner.pruningRadius * factor) << iterations;
        EXPECT_DOUBLE_EQ(sst->getSelectionRadius(), scene.planner.selectionRadius);
    }
}

TEST(BeliefSSTTest, BranchAndBoundLeavesOnlyPromisingNodesSelectable)
{
    // After planning, every node the selection may still pick (vertex tag 1) must be able to lie
    // on a cheaper solution: its cost (re-propagated edge by edge from the start) plus the
    // distance of its mean to the goal is below the best cost. Without branch and bound, nodes
    // beyond the bound stay selectable (the test then fails).
    io::Scene scene = loadQuiet("env3_block");
    reseedOmpl(11);
    BeliefProblem problem(io::problemDescription(scene));
    auto *sst = dynamic_cast<BeliefSST *>(problem.planner().get());
    ASSERT_NE(sst, nullptr);
    ASSERT_TRUE(sst->getBranchAndBound());
    const Plan plan = problem.solve(600.0, {}, 20000);
    ASSERT_TRUE(plan.exact);
    expectPlanSatisfiesChanceConstraints(problem, scene, plan);

    const auto si = std::dynamic_pointer_cast<ompl::control::SpaceInformation>(sst->getSpaceInformation());
    const auto pdef = sst->getProblemDefinition();
    const auto *goal = dynamic_cast<const ompl::base::GoalRegion *>(pdef->getGoal().get());
    ASSERT_NE(goal, nullptr);
    ompl::control::PlannerData data(si);
    sst->getPlannerData(data);
    ASSERT_EQ(data.numStartVertices(), 1u);
    EdgePropagator edges(si, pdef->getOptimizationObjective());
    ompl::base::State *to = si->allocState();
    std::vector<double> cost(data.numVertices(), -1.0);
    std::vector<unsigned> queue{data.getStartIndex(0)};
    cost[queue[0]] = 0.0;
    std::size_t selectable = 0, promising = 0;
    for (std::size_t q = 0; q < queue.size(); ++q)
    {
        const unsigned v = queue[q];
        const ompl::base::State *state = data.getVertex(v).getState();
        if (data.getVertex(v).getTag() == 1)
        {
            ++selectable;
            promising += cost[v] + goal->distanceGoal(state) < sst->bestCost() ? 1 : 0;
        }
        std::vector<unsigned> out;
        data.getEdges(v, out);
        for (unsigned w : out)
        {
            const auto &e = static_cast<const ompl::control::PlannerDataEdgeControl &>(data.getEdge(v, w));
            const auto steps = static_cast<unsigned>(std::lround(e.getDuration() / si->getPropagationStepSize()));
            const EdgeResult r = edges.propagate(state, e.getControl(), steps, 0.0, to);
            ASSERT_TRUE(r.complete);
            cost[w] = cost[v] + r.cost;
            queue.push_back(w);
        }
    }
    si->freeState(to);
    EXPECT_EQ(queue.size(), data.numVertices());
    EXPECT_GT(selectable, 0u);
    EXPECT_EQ(promising, selectable) << selectable - promising << " selectable nodes cannot improve on "
                                     << sst->bestCost();
    EXPECT_EQ(selectable, sst->activeSize());
}

TEST(BeliefSSTTest, TreeEdgesReproduceTheirNodes)
{
    // Every edge of the tree, re-propagated from its parent's belief with the control and step
    // count the tree stores for it, gives its child's belief exactly (the same computation), and
    // every node is reachable from the start. This checks the nodes' control storage and the
    // tree's states after pruning freed nodes whose witnesses keep their beliefs, in 2D and 6D,
    // with one representative per witness and with several (Sigma dominance).
    const std::pair<const char *, unsigned long long> runs[] = {{"env2_narrow_passage", 6000},
                                                                {"uav3d_double_integrator", 3000}};
    for (const auto &[name, iterations] : runs)
        for (const bool sigmaDominance : {false, true})
        {
            SCOPED_TRACE(std::string(name) + (sigmaDominance ? " with Sigma dominance" : ""));
            const io::Scene scene = loadQuiet(name);
            reseedOmpl(9);
            BeliefProblem problem(io::problemDescription(scene));
            auto *sst = dynamic_cast<BeliefSST *>(problem.planner().get());
            ASSERT_NE(sst, nullptr);
            sst->setSigmaDominance(sigmaDominance);
            const Plan plan = problem.solve(600.0, {}, iterations);
            ASSERT_EQ(plan.iterations, iterations);
            ASSERT_LT(sst->activeSize(), sst->treeSize()) << "no node was pruned";

            const auto si = std::dynamic_pointer_cast<ompl::control::SpaceInformation>(sst->getSpaceInformation());
            ompl::control::PlannerData data(si);
            sst->getPlannerData(data);
            ASSERT_EQ(data.numStartVertices(), 1u);
            EdgePropagator edges(si, sst->getProblemDefinition()->getOptimizationObjective());
            ompl::base::State *to = si->allocState();
            std::vector<unsigned> queue{data.getStartIndex(0)};
            std::size_t selectable = 0, mismatched = 0;
            for (std::size_t q = 0; q < queue.size(); ++q)
            {
                const unsigned v = queue[q];
                const ompl::base::State *state = data.getVertex(v).getState();
                selectable += data.getVertex(v).getTag() == 1 ? 1 : 0;
                std::vector<unsigned> out;
                data.getEdges(v, out);
                for (unsigned w : out)
                {
                    const auto &e = static_cast<const ompl::control::PlannerDataEdgeControl &>(data.getEdge(v, w));
                    const auto steps =
                        static_cast<unsigned>(std::lround(e.getDuration() / si->getPropagationStepSize()));
                    ASSERT_GE(steps, si->getMinControlDuration());
                    ASSERT_LE(steps, si->getMaxControlDuration());
                    edges.propagate(state, e.getControl(), steps, 0.0, to);
                    mismatched += si->getStateSpace()->equalStates(to, data.getVertex(w).getState()) ? 0 : 1;
                    queue.push_back(w);
                }
            }
            si->freeState(to);
            EXPECT_EQ(queue.size(), data.numVertices());
            EXPECT_EQ(data.numVertices(), sst->treeSize());
            EXPECT_EQ(mismatched, 0u) << "of " << data.numEdges() << " edges";
            EXPECT_EQ(selectable, sst->activeSize());
            // The plan draws the same tree: one edge per node but the start, in workspace positions.
            ASSERT_EQ(plan.tree.size(), data.numEdges());
            const auto d = static_cast<Eigen::Index>(scene.workspaceDim());
            for (const TreeEdge &e : plan.tree)
            {
                ASSERT_EQ(e.from.size(), d);
                ASSERT_EQ(e.to.size(), d);
            }
            EXPECT_EQ(plan.tree.size() + 1, sst->treeSize());
        }
}

TEST(BeliefSSTTest, ImprovementOptionsKeepPlansSound)
{
    // Sampling near the best path, informed sampling and SST*'s shrinking radii only choose
    // which node to extend, and shortcuts pass the checks of every extension: the plan still
    // re-checks step by step and the cost only falls.
    io::Scene scene = loadQuiet("env3_block");
    reseedOmpl(5);
    BeliefProblem problem(io::problemDescription(scene));
    auto *sst = dynamic_cast<BeliefSST *>(problem.planner().get());
    ASSERT_NE(sst, nullptr);
    sst->setImprovementBias(0.5);
    sst->setShortcutBias(0.05);
    sst->setRadiusDecay(0.8);
    sst->setRadiusStageIterations(2000);
    const Plan plan = problem.solve(600.0, {}, 30000);
    ASSERT_TRUE(plan.exact);
    expectPlanSatisfiesChanceConstraints(problem, scene, plan);
    ASSERT_GT(plan.costHistory.size(), 1u);
    for (std::size_t i = 1; i < plan.costHistory.size(); ++i)
        EXPECT_LT(plan.costHistory[i].second, plan.costHistory[i - 1].second);
    EXPECT_NEAR(plan.costHistory.back().second, plan.cost, 1e-9 * plan.cost);
    EXPECT_LT(sst->currentRadii().first, scene.planner.selectionRadius);
}

TEST(BeliefSSTTest, ShortcutsStraightenTheBestPath)
{
    // In the open environment (no obstacles, no measurements) the shortcut from the start to the
    // best path's last node is valid once a solution exists: the straight line at full speed has
    // fewer steps than any detour, so its covariances are smaller and its last belief still
    // satisfies the goal. With half the iterations after the first solution trying shortcuts
    // (about 50 node pairs for a path of 10 nodes), the best path ends up a straight line: its
    // length equals the distance between its end means. Random controls alone never give one.
    io::Scene scene = loadQuiet("env1_open");
    reseedOmpl(3);
    BeliefProblem problem(io::problemDescription(scene));
    auto *sst = dynamic_cast<BeliefSST *>(problem.planner().get());
    ASSERT_NE(sst, nullptr);
    sst->setShortcutBias(0.5);
    const Plan plan = problem.solve(600.0, {}, 8000);
    ASSERT_TRUE(plan.exact);
    expectPlanSatisfiesChanceConstraints(problem, scene, plan);
    const unsigned d = scene.workspaceDim();
    const double chord = (plan.states.back().mean.head(d) - plan.states.front().mean.head(d)).norm();
    EXPECT_NEAR(plan.cost, chord, 1e-6 * chord) << "the best path is not straight";
}

TEST(BeliefProblemTest, OtherOmplControlPlannersRun)
{
    // EST, KPIECE1 and PDST need the default projection on the workspace position.
    io::Scene scene = loadQuiet("env3_block");
    for (const std::string name : {"est", "kpiece1", "pdst", "ompl_sst"})
    {
        scene.planner.name = name;
        reseedOmpl(1);
        BeliefProblem problem(io::problemDescription(scene));
        const Plan plan = problem.solve(600.0, {}, 5000);
        EXPECT_GT(plan.iterations, 0u) << name;
        EXPECT_GT(plan.treeSize, 1u) << name;
        if (plan.exact)
            expectPlanSatisfiesChanceConstraints(problem, scene, plan);
    }
}

TEST(BeliefProblemTest, StartViolatingChanceConstraintIsRejected)
{
    io::Scene scene = loadQuiet("env2_narrow_passage");
    scene.startMean = Eigen::Vector2d(46.5, 65); // in the gap, 3.5 m from both walls
    scene.startCovariance = Eigen::Matrix2d::Identity() * 25.0;
    try
    {
        BeliefProblem problem(io::problemDescription(scene));
        FAIL() << "expected a SetupError";
    }
    catch (const SetupError &e)
    {
        EXPECT_EQ(e.key(), "start");
        EXPECT_NE(e.reason().find("chance constraint"), std::string::npos) << e.reason();
    }
}

TEST(BeliefProblemTest, NonConvexGoalIsRejected)
{
    io::Scene scene = loadQuiet("env1_open");
    scene.goal = geometry::Region::polygon({{80, 80}, {95, 80}, {95, 95}, {90, 95}, {90, 85}, {80, 85}});
    EXPECT_THROW(BeliefProblem{io::problemDescription(scene)}, io::SceneError);
}

TEST(BeliefProblemTest, AutoLambdaMaxFollowsTheDefinition)
{
    // Environment 1 (no obstacles): the best mean is the centre, where leaving [0, 100] has
    // probability 2 Phi(-50 / sigma) = Delta, so lambda = (50 / Phi^-1(1 - Delta / 2))^2.
    const io::Scene open = loadQuiet("env1_open");
    const Eigen::VectorXd lm = autoLambdaMax(io::problemDescription(open));
    const double z = 1.959963984540054;
    for (int i = 0; i < 2; ++i)
        EXPECT_NEAR(lm[i], (50.0 / z) * (50.0 / z), 0.02 * (50.0 / z) * (50.0 / z));
    // A wall across the workspace, y in [40, 60]: the widest free band in y is 40 m, so
    // lambda_y = (20 / z)^2, while x still spans the whole 100 m.
    io::Scene walled = open;
    walled.obstacles.push_back({geometry::Region::box(Eigen::Vector2d(0, 40), Eigen::Vector2d(100, 60))});
    // The means tried are the centres of a 41 x 41 grid, at most h / 2 = 100 / 82 m from the
    // best mean y = 20, so the margin found is at least 20 - h / 2 (and never above 20).
    const Eigen::VectorXd w = autoLambdaMax(io::problemDescription(walled), 41);
    const double h = 100.0 / 41.0;
    EXPECT_GE(w[1], ((20.0 - h / 2) / z) * ((20.0 - h / 2) / z));
    EXPECT_LE(w[1], 1.001 * (20.0 / z) * (20.0 / z));
    EXPECT_NEAR(w[0], lm[0], 0.02 * lm[0]);
}

TEST(BeliefProblemTest, PlanFileRoundTripsARealPlan)
{
    io::Scene scene = loadQuiet("env3_block");
    reseedOmpl(2);
    BeliefProblem problem(io::problemDescription(scene));
    const Plan plan = problem.solve(600.0, {}, 5000);
    ASSERT_TRUE(plan.solved);
    const auto file = gbt::test::tempPath("gbt_real_plan.json");
    io::writePlan(plan, file.string());
    const Plan back = io::readPlan(file.string());
    ASSERT_EQ(back.states.size(), plan.states.size());
    for (std::size_t i = 0; i < plan.states.size(); ++i)
    {
        EXPECT_EQ(back.states[i].mean, plan.states[i].mean);
        EXPECT_EQ(back.states[i].sigma, plan.states[i].sigma);
        EXPECT_EQ(back.states[i].lambda, plan.states[i].lambda);
        EXPECT_EQ(back.states[i].collisionBound, plan.states[i].collisionBound);
    }
    EXPECT_EQ(back.cost, plan.cost);
    EXPECT_EQ(back.controls.size(), plan.controls.size());
    std::filesystem::remove(file);
}
} // namespace gbt::planning
