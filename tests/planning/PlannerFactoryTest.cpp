// The planner registry: every name builds its planner with the settings it has, unknown names are
// refused with the list of known ones.
#include "gbt/planning/PlannerFactory.h"
#include "gbt/belief/BeliefStateSpace.h"

#include <gtest/gtest.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <string>

namespace gbt::planning
{
namespace
{
ompl::control::SpaceInformationPtr beliefSpaceInformation()
{
    auto space = std::make_shared<belief::BeliefStateSpace>(2, 2, belief::makeMetric("wasserstein"));
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(10.0);
    space->setBounds(bounds);
    auto controls = std::make_shared<ompl::control::RealVectorControlSpace>(space, 2);
    ompl::base::RealVectorBounds cbounds(2);
    cbounds.setLow(-1.0);
    cbounds.setHigh(1.0);
    controls->setBounds(cbounds);
    return std::make_shared<ompl::control::SpaceInformation>(space, controls);
}

TEST(PlannerFactory, EveryRegisteredNameBuildsAPlanner)
{
    const auto si = beliefSpaceInformation();
    PlannerConfig config;
    config.goalBias = 0.2;
    ASSERT_EQ(plannerNames().size(), plannerRegistry().size());
    EXPECT_EQ(plannerNames().front(), "sst") << "the default of planner.name";
    for (const PlannerInfo &info : plannerRegistry())
    {
        SCOPED_TRACE(info.name);
        EXPECT_FALSE(info.description.empty());
        const ompl::base::PlannerPtr p = makePlanner(info.name, si, config);
        ASSERT_TRUE(p);
        std::string goalBias;
        ASSERT_TRUE(p->params().getParam("goal_bias", goalBias));
        EXPECT_DOUBLE_EQ(std::stod(goalBias), 0.2);
    }
}

TEST(PlannerFactory, UnknownNameListsTheKnownOnes)
{
    try
    {
        makePlanner("prm", beliefSpaceInformation());
        FAIL() << "an unknown name must throw";
    }
    catch (const std::invalid_argument &e)
    {
        for (const std::string &name : plannerNames())
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
}
} // namespace
} // namespace gbt::planning
