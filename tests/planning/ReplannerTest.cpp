// Online re-planning (the paper's Fig. 5 scenario) and the path-wise risk option: after a world
// update every node of the reused tree is valid in the new world (checked edge by edge, step by
// step, with a propagator and checker built independently from the new world's scene), a warm
// re-plan returns a valid plan from the current belief, and path-wise plans keep the sum of their
// per-step bounds, and their simulated any-step collision frequency, within Delta.
#include "gbt/planning/Replanner.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/BeliefSST.h"
#include "gbt/risk/Checkers.h"
#include "gbt/sim/ClosedLoopSimulator.h"
#include "support/Ompl.h"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <ompl/control/PlannerData.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <sstream>

namespace gbt::planning
{
namespace
{
using test::reseedOmpl;

io::Scene scene(const std::string &name)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
}

std::string sceneText(const std::string &name)
{
    std::ifstream in(std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

using Values = std::vector<double>;

Values valuesOf(const ompl::base::State *s, unsigned n)
{
    const double *v = s->as<belief::BeliefStateSpace::StateType>()->values;
    return Values(v, v + belief::BeliefStateSpace::beliefValueCount(n));
}

/// Every edge of the planner's tree, re-propagated step by step from its source vertex with the
/// propagator of a problem built from \a world, reaches its target vertex, and every step
/// (and every vertex) satisfies the chance constraint of a fresh sum_of_bounds checker on
/// \a world's obstacles. Returns the number of edges checked.
std::size_t expectTreeValidIn(const BeliefProblem &problem, const io::Scene &world)
{
    const BeliefProblem fresh(io::problemDescription(world));
    const unsigned n = world.system.stateDim(), d = world.workspaceDim();
    const double delta = 1.0 - world.pSafe, dt = world.system.dt;
    std::vector<geometry::ConvexPolytope> parts;
    for (const auto &o : world.obstacles)
        for (const auto &p : io::obstacleParts(o))
            parts.push_back(p.inflated(world.robotRadius));
    const risk::SumOfBoundsChecker checker(std::make_shared<geometry::ObstacleSet>(parts, d), delta);
    auto bound = [&](const Values &x)
    {
        risk::WorkspaceBelief b;
        b.mean = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
        b.P = (belief::BeliefStateSpace::sigmaOf(x.data(), n) + belief::BeliefStateSpace::lambdaOf(x.data(), n))
                  .topLeftCorner(d, d);
        return checker.collisionBound(b);
    };

    ompl::control::PlannerData data(problem.spaceInformation());
    problem.planner()->getPlannerData(data);
    std::size_t edges = 0;
    for (unsigned v = 0; v < data.numVertices(); ++v)
    {
        const Values source = valuesOf(data.getVertex(v).getState(), n);
        EXPECT_LE(bound(source), delta) << "vertex " << v;
        std::vector<unsigned> out;
        data.getEdges(v, out);
        for (unsigned w : out)
        {
            const auto &edge = static_cast<const ompl::control::PlannerDataEdgeControl &>(data.getEdge(v, w));
            const double *u = edge.getControl()->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
            const auto steps = static_cast<unsigned>(std::lround(edge.getDuration() / dt));
            Values x = source, next(x.size());
            for (unsigned j = 0; j < steps; ++j)
            {
                fresh.propagator()->step(x.data(), u, next.data());
                x.swap(next);
                EXPECT_LE(bound(x), delta) << "edge " << v << "->" << w << " step " << j + 1;
            }
            const Values target = valuesOf(data.getVertex(w).getState(), n);
            for (std::size_t i = 0; i < x.size(); ++i)
                EXPECT_NEAR(x[i], target[i], 1e-9 * (1.0 + std::abs(target[i]))) << "edge " << v << "->" << w;
            ++edges;
        }
    }
    return edges;
}

void expectStartsAt(const Plan &plan, const ompl::base::State *belief, unsigned n)
{
    ASSERT_FALSE(plan.states.empty());
    const Values b = valuesOf(belief, n);
    EXPECT_TRUE(plan.states.front().mean.isApprox(Eigen::Map<const Eigen::VectorXd>(b.data(), n), 1e-12));
    EXPECT_TRUE(plan.states.front().sigma.isApprox(belief::BeliefStateSpace::sigmaOf(b.data(), n), 1e-12));
}

class ReplannerTest : public ::testing::Test
{
protected:
    void SetUp() override
    {
        known_ = scene("fig5_known");
        world_ = scene("fig5_world");
        reseedOmpl(7);
        replanner_ = std::make_unique<Replanner>(io::problemDescription(known_));
        first_ = replanner_->plan(600.0, 30000);
        ASSERT_TRUE(first_.exact);
    }

    io::Scene known_, world_;
    std::unique_ptr<Replanner> replanner_;
    Plan first_;
};

TEST_F(ReplannerTest, ReusedTreeIsValidInTheNewWorld)
{
    const unsigned executed = 10;
    const auto current = replanner_->plannedBelief(executed);
    replanner_->setWorld(io::sceneObstacleSets(world_), world_.measurementRegions);
    // One iteration: the tree is (almost exactly) what reuseTree() kept.
    const ReplanResult r = replanner_->replan(executed, 600.0, true, 1);
    EXPECT_TRUE(r.warm);
    EXPECT_GT(r.keptNodes, 1u);
    EXPECT_GT(r.droppedNodes, 0u) << "the update and the executed prefix must cost some nodes";
    EXPECT_GT(expectTreeValidIn(replanner_->problem(), world_), 0u);
    // The root is the current belief.
    const auto &pdef = replanner_->problem().problemDefinition();
    ASSERT_EQ(pdef->getStartStateCount(), 1u);
    const unsigned n = known_.system.stateDim();
    EXPECT_EQ(valuesOf(pdef->getStartState(0), n), valuesOf(current.get(), n));
}

TEST_F(ReplannerTest, MeasurementUpdatesRepropagateTheKeptBeliefs)
{
    // Removing every measurement region changes Sigma and Lambda along every kept edge that
    // passed a region; the kept tree must follow (re-propagated, not just re-checked).
    replanner_->setWorld(io::sceneObstacleSets(known_), {});
    const ReplanResult r = replanner_->replan(0, 600.0, true, 1);
    EXPECT_GT(r.keptNodes, 1u);
    io::Scene noMeasurements = known_;
    noMeasurements.measurementRegions.clear();
    EXPECT_GT(expectTreeValidIn(replanner_->problem(), noMeasurements), 0u);
}

TEST_F(ReplannerTest, WarmReplanReturnsAValidPlanFromTheCurrentBelief)
{
    const unsigned executed = 0;
    const auto current = replanner_->plannedBelief(executed);
    replanner_->setWorld(io::sceneObstacleSets(world_), world_.measurementRegions);
    const ReplanResult r = replanner_->replan(executed, 600.0, true, 60000);
    ASSERT_TRUE(r.plan.exact) << "no re-plan within the iteration limit";
    EXPECT_TRUE(r.plan.verified);
    EXPECT_GE(r.timeToFirstSolution, r.reuseSeconds);
    expectStartsAt(r.plan, current.get(), known_.system.stateDim());
    EXPECT_LE(r.plan.maxCollisionBound, 1.0 - world_.pSafe);
    EXPECT_LE(r.plan.goalMissBound, 1.0 - world_.pSafe);
    // The re-planned path checked in a problem that only knows the new world.
    const BeliefProblem fresh(io::problemDescription(world_));
    ompl::control::PathControl path(fresh.spaceInformation());
    const auto &solution =
        *replanner_->problem().problemDefinition()->getSolutionPath()->as<ompl::control::PathControl>();
    for (std::size_t i = 0; i < solution.getStateCount(); ++i)
    {
        if (i == 0)
            path.append(solution.getState(0));
        else
            path.append(solution.getState(i), solution.getControl(i - 1), solution.getControlDuration(i - 1));
    }
    EXPECT_TRUE(fresh.makePlan(path).verified);
}

TEST_F(ReplannerTest, ColdReplanAndWorldEditing)
{
    EXPECT_THROW(replanner_->removeObstacle(5), std::out_of_range);
    EXPECT_THROW(replanner_->removeMeasurementRegion(5), std::out_of_range);
    const std::size_t k =
        replanner_->addObstacle(io::obstacleSet(world_.obstacles[1], world_.robotRadius, world_.workspaceDim()));
    EXPECT_EQ(k, 1u);
    const ReplanResult r = replanner_->replan(0, 600.0, false, 150000);
    EXPECT_FALSE(r.warm);
    EXPECT_EQ(r.keptNodes, 0u);
    ASSERT_TRUE(r.plan.exact);
    EXPECT_EQ(replanner_->problem().description().obstacles.size(), 2u);
    replanner_->removeObstacle(1);
    // A belief inside the re-added world's obstacle is rejected with a clear error.
    replanner_->addObstacle(io::obstacleSet(world_.obstacles[1], world_.robotRadius, world_.workspaceDim()));
    auto inside = replanner_->plannedBelief(0);
    auto *b = inside->as<belief::BeliefStateSpace::StateType>();
    b->mean()[0] = 20.0;
    b->mean()[1] = 60.0;
    EXPECT_THROW(replanner_->replanFrom(inside.get(), 0, 1.0), std::invalid_argument);
}

// RRBT re-planned cold after world updates: it must plan in the new world (it once kept a raw
// pointer to the obstacles of its first setup(), freed by the first update). A wall that closes
// the workspace is added (no plan may cross it), then removed again (the direct route is free).
TEST(RRBTReplannerTest, ColdReplansUseTheUpdatedWorld)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const io::Scene open = io::parseScene(R"(
name: rrbt-replan
workspace: {bounds: [[0, 20], [0, 20]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.001, feedback_gain: 7.0,
         control_bounds: [-10, 10], steps: [1, 10]}
obstacles:
  - {box: {min: [4, 0], max: [5, 3]}}
start: {mean: [2, 10], covariance: 0.01}
goal: {box: {min: [16, 8], max: [19, 12]}}
chance: {p_safe: 0.95, checker: sum_of_bounds}
planner: {name: rrbt, metric: wasserstein, time: 60, seed: 1, lambda_max: 1, lambda_low: 0.01}
)");
    io::ObstacleSpec wall = open.obstacles.front();
    wall.region = geometry::Region::box(Eigen::Vector2d(9.0, 0.0), Eigen::Vector2d(11.0, 20.0));

    reseedOmpl(5);
    Replanner replanner(io::problemDescription(open));
    ASSERT_EQ(replanner.problem().planner()->getName(), "RRBT");
    const Plan first = replanner.plan(600.0, 400);
    ASSERT_TRUE(first.exact);
    const auto start = replanner.plannedBelief(0);

    replanner.addObstacle(io::obstacleSet(wall, open.robotRadius, open.workspaceDim()));
    const ReplanResult closed = replanner.replanFrom(start.get(), 0, 600.0, false, 400);
    EXPECT_FALSE(closed.warm);
    EXPECT_FALSE(closed.plan.exact) << "the wall closes the workspace";
    EXPECT_FALSE(replanner.problem().problemDefinition()->hasExactSolution());

    replanner.removeObstacle(1);
    const ReplanResult reopened = replanner.replanFrom(start.get(), 0, 600.0, false, 400);
    ASSERT_TRUE(reopened.plan.exact) << "the wall is gone: the direct route is free again";
    EXPECT_TRUE(reopened.plan.verified);
}

TEST(PathRiskTest, PathWisePlansBoundTheAnyStepRisk)
{
    std::string text = sceneText("env1_open");
    const std::string chance = "chance: {p_safe: 0.95";
    ASSERT_NE(text.find(chance), std::string::npos);
    text.replace(text.find(chance), chance.size(), "chance: {risk: path, p_safe: 0.95");
    const io::Scene s = io::parseScene(text, std::string(GBT_SOURCE_DIR) + "/examples/scenes/env1_open.yaml");
    ASSERT_TRUE(s.pathRisk);
    reseedOmpl(3);
    BeliefProblem problem(io::problemDescription(s));
    const Plan plan = problem.solve(600.0, {}, 60000);
    ASSERT_TRUE(plan.exact);
    EXPECT_TRUE(plan.pathRisk);
    const double delta = 1.0 - s.pSafe;
    double sum = 0.0;
    for (const auto &st : plan.states)
        sum += st.collisionBound;
    EXPECT_NEAR(sum, plan.pathCollisionBound, 1e-12);
    EXPECT_LE(plan.pathCollisionBound, delta);

    // Executed in closed loop, the frequency of colliding at any step stays within Delta up to
    // sampling noise: delta + z sqrt(delta (1 - delta) / N), z for a one-sided 1e-4 error.
    sim::SimulationOptions options;
    options.rollouts = 4000;
    options.seed = 11;
    const sim::SimulationReport report = sim::ClosedLoopSimulator(s, plan).run(options);
    const double allowed = delta + 3.72 * std::sqrt(delta * (1.0 - delta) / 4000.0);
    EXPECT_LE(report.pathwise.estimate, allowed);
}

TEST(PathRiskTest, SceneKeyAndPlannerSupport)
{
    std::string text = sceneText("env1_open");
    const std::string chance = "chance: {p_safe: 0.95";
    text.replace(text.find(chance), chance.size(), "chance: {risk: sometimes, p_safe: 0.95");
    try
    {
        io::parseScene(text);
        FAIL() << "expected a SceneError";
    }
    catch (const io::SceneError &e)
    {
        EXPECT_EQ(e.key(), "chance.risk");
    }
    io::Scene s = scene("env1_open");
    s.pathRisk = true;
    s.planner.name = "rrt";
    try
    {
        BeliefProblem problem(io::problemDescription(s));
        FAIL() << "expected a SetupError";
    }
    catch (const SetupError &e)
    {
        EXPECT_EQ(e.key(), "chance.risk");
    }
}
} // namespace
} // namespace gbt::planning
