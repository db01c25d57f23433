// Thin walls: a wall much thinner than one propagation step's travel must never be jumped, neither
// by a propagation (OMPL's propagateWhileValid, gbt's BeliefSST and RRBT), nor by a plan's
// re-verification; every planner of the factory is run against it.
#include "support/ThinWall.h"
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/PlannerFactory.h"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace gbt::planning
{
namespace
{
using Fixture = test::ProblemFixture;

io::Scene scene()
{
    return test::thinWallScene();
}

double meanX(const ompl::base::State *s)
{
    return s->as<belief::BeliefStateSpace::StateType>()->mean()[0];
}
} // namespace

TEST(ThinWall, PropagationAcrossTheWallIsRejected)
{
    Fixture f(scene());
    const auto &si = f.problem.spaceInformation();
    ompl::base::State *result = si->allocState();
    f.setControl(40.0, 0.0); // 8 -> 12 in one step, across the wall
    EXPECT_EQ(si->propagateWhileValid(f.start, f.control, 1, result), 0u);
    f.problem.propagator()->propagate(f.start, f.control, si->getPropagationStepSize(), result);
    EXPECT_FALSE(si->isValid(result)) << "the propagator marks a step across a part invalid";

    // The state check alone would accept the jumped state: this is what the segment test adds.
    const auto *from = f.start->as<belief::BeliefStateSpace::StateType>();
    f.problem.propagator()->step(from->values,
                                 f.control->as<ompl::control::RealVectorControlSpace::ControlType>()->values,
                                 result->as<belief::BeliefStateSpace::StateType>()->values);
    EXPECT_DOUBLE_EQ(meanX(result), 12.0);
    EXPECT_TRUE(si->isValid(result));
    EXPECT_TRUE(f.problem.propagator()->segmentBlocked(from->values,
                                                       result->as<belief::BeliefStateSpace::StateType>()->values));

    f.setControl(10.0, 0.0); // 8 -> 9: towards the wall, not across it
    EXPECT_EQ(si->propagateWhileValid(f.start, f.control, 1, result), 1u);
    EXPECT_TRUE(si->isValid(result));
    si->freeState(result);
}

TEST(ThinWall, PropagationAcrossTheWallEndsOnABlockedState)
{
    Fixture f(scene());
    const auto &si = f.problem.spaceInformation();
    const unsigned n = si->getStateSpace()->as<belief::BeliefStateSpace>()->stateDim();
    ompl::base::State *result = si->allocState();
    f.setControl(40.0, 0.0); // 8 -> 12 in one step, across the wall
    f.problem.propagator()->propagate(f.start, f.control, si->getPropagationStepSize(), result);
    EXPECT_TRUE(belief::BeliefStateSpace::isBlocked(result->as<belief::BeliefStateSpace::StateType>()->values, n));
    f.setControl(10.0, 0.0); // 8 -> 9: towards the wall, not across it
    f.problem.propagator()->propagate(f.start, f.control, si->getPropagationStepSize(), result);
    EXPECT_FALSE(belief::BeliefStateSpace::isBlocked(result->as<belief::BeliefStateSpace::StateType>()->values, n));
    si->freeState(result);
}

TEST(ThinWall, PlanJumpingTheWallIsNotVerified)
{
    Fixture f(scene());
    const auto &si = f.problem.spaceInformation();
    auto makePath = [&](double ux)
    {
        f.setControl(ux, 0.0);
        ompl::control::PathControl path(si);
        ompl::base::State *end = si->allocState();
        const auto *from = f.start->as<belief::BeliefStateSpace::StateType>();
        f.problem.propagator()->step(from->values,
                                     f.control->as<ompl::control::RealVectorControlSpace::ControlType>()->values,
                                     end->as<belief::BeliefStateSpace::StateType>()->values);
        path.append(f.start);
        path.append(end, f.control, si->getPropagationStepSize());
        si->freeState(end);
        return f.problem.makePlan(path);
    };
    EXPECT_FALSE(makePath(40.0).verified);
    EXPECT_TRUE(makePath(10.0).verified);
}

class ThinWallPlanner : public ::testing::TestWithParam<std::string>
{
};

TEST_P(ThinWallPlanner, TreeStaysOnTheStartSide)
{
    // The goal lies behind a wall that closes the workspace: no planner may reach it, and no tree
    // vertex may lie beyond the wall (a step of 4 m would jump its 5 cm without the segment test).
    ompl::RNG::setSeed(1);
    io::Scene s = scene();
    s.planner.name = GetParam();
    BeliefProblem problem(io::problemDescription(s));
    const Plan plan = problem.solve(600.0, {}, 3000);
    EXPECT_FALSE(plan.exact);
    EXPECT_FALSE(problem.problemDefinition()->hasExactSolution())
        << "the planner itself must not claim a solution behind the wall";
    ompl::base::PlannerData data(problem.spaceInformation());
    problem.planner()->getPlannerData(data);
    ASSERT_GT(data.numVertices(), 10u);
    unsigned beyond = 0, nearWall = 0;
    for (unsigned v = 0; v < data.numVertices(); ++v)
    {
        const double x = meanX(data.getVertex(v).getState());
        beyond += x >= 10.0 ? 1 : 0;
        nearWall += x > 6.0 ? 1 : 0;
    }
    EXPECT_EQ(beyond, 0u);
    EXPECT_GT(nearWall, 0u) << "the tree must come near the wall to test anything";
}

TEST_P(ThinWallPlanner, WithoutTheSegmentTestTheTreeJumpsTheWall)
{
    // Control experiment: the same run with the segment tests switched off (the mean segment and
    // the risk bound of the motion between the steps) crosses the wall, so the test above can fail.
    ompl::RNG::setSeed(1);
    io::Scene s = scene();
    s.planner.name = GetParam();
    BeliefProblem problem(io::problemDescription(s));
    problem.propagator()->setSegmentObstacles(nullptr);
    problem.validityChecker()->setSegmentCheck(false);
    problem.solve(600.0, {}, 3000);
    ompl::base::PlannerData data(problem.spaceInformation());
    problem.planner()->getPlannerData(data);
    unsigned beyond = 0;
    for (unsigned v = 0; v < data.numVertices(); ++v)
        beyond += meanX(data.getVertex(v).getState()) >= 10.0 ? 1 : 0;
    EXPECT_GT(beyond, 0u);
}

INSTANTIATE_TEST_SUITE_P(Planners, ThinWallPlanner, ::testing::ValuesIn(plannerNames()),
                         [](const auto &info) { return info.param; });
} // namespace gbt::planning
