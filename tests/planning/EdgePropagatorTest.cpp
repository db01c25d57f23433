// The one edge-propagation routine: it stops before the first step that crosses a thin wall or
// fails the chance constraint, costs each step through the objective as the mean path length,
// spends the path-wise risk budget, and replays every step for plan re-checking.
#include "gbt/planning/EdgePropagator.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/PathLengthObjective.h"
#include "support/ThinWall.h"

#include <gtest/gtest.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

namespace gbt::planning
{
namespace
{
using BeliefState = belief::BeliefStateSpace::StateType;

/// The thin-wall problem (a 5 cm wall at x = 10, the start 2 m before it) with a result state.
struct Fixture : test::ProblemFixture
{
    ompl::base::State *to;
    Fixture() : test::ProblemFixture(test::thinWallScene()), to(problem.spaceInformation()->allocState()) {}
    ~Fixture() { problem.spaceInformation()->freeState(to); }
    EdgePropagator edges(bool pathRisk = false) const
    {
        return EdgePropagator(problem.spaceInformation(), problem.problemDefinition()->getOptimizationObjective(),
                              pathRisk);
    }
};

TEST(EdgePropagatorTest, StopsBeforeAStepAcrossAThinWall)
{
    Fixture f;
    f.setControl(40.0, 0.0); // 8 -> 12: the first step jumps the wall
    EdgePropagator edges = f.edges();
    const EdgeResult r = edges.propagate(f.start, f.control, 3, 0.0, f.to);
    EXPECT_EQ(r.steps, 0u);
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.cost, 0.0);
    EXPECT_TRUE(f.problem.spaceInformation()->equalStates(f.to, f.start)) << "the last valid belief is the start";
}

TEST(EdgePropagatorTest, CostIsTheMeanPathLengthThroughTheObjective)
{
    Fixture f;
    f.setControl(-10.0, 5.0); // 1 m left and 0.5 m up per step, away from the wall
    EdgePropagator edges = f.edges();
    const EdgeResult r = edges.propagate(f.start, f.control, 4, 0.0, f.to);
    EXPECT_EQ(r.steps, 4u);
    EXPECT_TRUE(r.complete);
    const double *end = f.to->as<BeliefState>()->mean();
    EXPECT_NEAR(end[0], 4.0, 1e-12);
    EXPECT_NEAR(end[1], 12.0, 1e-12);
    const double step[2] = {1.0, 0.5}, zero[2] = {0.0, 0.0};
    EXPECT_NEAR(r.cost, 4.0 * meanStepLength(zero, step, 2), 1e-12);
    // The objective is the problem's: a null objective falls back to the same path length.
    EdgePropagator fallback(f.problem.spaceInformation(), nullptr);
    EXPECT_EQ(fallback.propagate(f.start, f.control, 4, 0.0, f.to).cost, r.cost);
}

/// Satisfied by a belief whose mean x is at most \a x.
class LeftOf : public ompl::base::Goal
{
public:
    LeftOf(const ompl::base::SpaceInformationPtr &si, double x) : ompl::base::Goal(si), x_(x) {}
    bool isSatisfied(const ompl::base::State *st) const override { return st->as<BeliefState>()->mean()[0] <= x_; }

private:
    double x_;
};

TEST(EdgePropagatorTest, PropagateToGoalStopsAtTheFirstStepInTheGoal)
{
    Fixture f;
    f.setControl(-10.0, 5.0); // x: 8 -> 7 -> 6 -> 5 -> 4
    EdgePropagator edges = f.edges();
    const LeftOf goal(f.problem.spaceInformation(), 5.5);
    const EdgeResult r = edges.propagateToGoal(f.start, f.control, 4, 0.0, goal, f.to);
    EXPECT_EQ(r.steps, 3u);
    EXPECT_TRUE(r.reachedGoal);
    EXPECT_FALSE(r.complete) << "not every requested step was done";
    EXPECT_NEAR(f.to->as<BeliefState>()->mean()[0], 5.0, 1e-12);
    const double step[2] = {1.0, 0.5}, zero[2] = {0.0, 0.0};
    EXPECT_NEAR(r.cost, 3.0 * meanStepLength(zero, step, 2), 1e-12);
    // The same edge without the goal runs to its end; a goal never met changes nothing.
    const EdgeResult full = edges.propagate(f.start, f.control, 4, 0.0, f.to);
    EXPECT_EQ(full.steps, 4u);
    EXPECT_FALSE(full.reachedGoal);
    const EdgeResult missed =
        edges.propagateToGoal(f.start, f.control, 4, 0.0, LeftOf(f.problem.spaceInformation(), -1.0), f.to);
    EXPECT_EQ(missed.steps, 4u);
    EXPECT_TRUE(missed.complete);
    EXPECT_FALSE(missed.reachedGoal);
    EXPECT_EQ(missed.cost, full.cost);
}

TEST(EdgePropagatorTest, ReplayReportsEveryStepAndTheBlockedOne)
{
    Fixture f;
    f.setControl(7.0, 0.0); // 8 -> 8.7 -> 9.4 -> 10.1 -> 10.8: the third step crosses the wall
    EdgePropagator edges = f.edges();
    std::vector<EdgeStep> steps;
    const EdgeResult r = edges.replay(f.start, f.control, 4, 0.0, f.to, [&](const EdgeStep &s) { steps.push_back(s); });
    ASSERT_EQ(steps.size(), 4u);
    EXPECT_EQ(r.steps, 4u);
    EXPECT_FALSE(r.complete);
    EXPECT_TRUE(steps[0].valid);
    EXPECT_TRUE(steps[1].valid);
    EXPECT_TRUE(steps[2].blocked);
    EXPECT_FALSE(steps[2].valid);
    EXPECT_FALSE(steps[3].blocked);
    EXPECT_NEAR(r.cost, 2.8, 1e-12);
    EXPECT_NEAR(f.to->as<BeliefState>()->mean()[0], 10.8, 1e-12) << "replay does not stop";
    // propagate() keeps the two steps before the wall.
    const EdgeResult p = edges.propagate(f.start, f.control, 4, 0.0, f.to);
    EXPECT_EQ(p.steps, 2u);
    EXPECT_NEAR(f.to->as<BeliefState>()->mean()[0], 9.4, 1e-12);
}

TEST(EdgePropagatorTest, PathRiskSpendsTheBudget)
{
    Fixture f;
    f.setControl(5.0, 0.0); // 8.5, 9.0, 9.5: 1.5, 1.0 and 0.5 m before the wall
    EdgePropagator edges = f.edges(true);
    const double budget = edges.riskBudget();
    EXPECT_NEAR(budget, 0.05, 1e-15);
    // The collision bound of each step, from a replay: the path risk is their sum.
    std::vector<double> bounds;
    edges.replay(f.start, f.control, 3, 0.0, f.to, [&](const EdgeStep &s) { bounds.push_back(s.collisionBound); });
    ASSERT_EQ(bounds.size(), 3u);
    ASSERT_GT(bounds[2], 1e3 * (bounds[0] + bounds[1])) << "the last step dominates";
    const EdgeResult r = edges.propagate(f.start, f.control, 3, 0.0, f.to);
    EXPECT_TRUE(r.complete);
    EXPECT_NEAR(r.risk, bounds[0] + bounds[1] + bounds[2], 1e-15);
    // With less budget left than the last step needs, the edge ends before it.
    const EdgeResult tight = edges.propagate(f.start, f.control, 3, budget - bounds[2] / 2.0, f.to);
    EXPECT_EQ(tight.steps, 2u);
    EXPECT_FALSE(tight.complete);
    // Without path risk the same call goes through.
    EdgePropagator perStep = f.edges(false);
    EXPECT_EQ(perStep.propagate(f.start, f.control, 3, budget - bounds[2] / 2.0, f.to).steps, 3u);
}
} // namespace
} // namespace gbt::planning
