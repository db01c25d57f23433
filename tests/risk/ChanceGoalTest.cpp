// The goal chance constraint rejects beliefs that no bound can be trusted for (NaN, infinite, not
// symmetric positive definite), as the obstacle checkers do.
#include "gbt/risk/ChanceGoal.h"
#include "gbt/belief/BeliefStateSpace.h"

#include <gtest/gtest.h>
#include <limits>
#include <ompl/base/SpaceInformation.h>

namespace gbt::risk
{
TEST(ChanceGoal, NonFiniteOrNonSpdBeliefIsNeverInTheGoal)
{
    auto space = std::make_shared<belief::BeliefStateSpace>(2, 2, belief::makeMetric("wasserstein"));
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(-10.0);
    bounds.setHigh(10.0);
    space->setBounds(bounds);
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    const ChanceGoal goal(si, geometry::ConvexPolytope::box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)), 0.05);
    ompl::base::State *state = space->allocState();
    auto *s = state->as<belief::BeliefStateSpace::StateType>();
    auto reset = [&]()
    {
        s->mean()[0] = s->mean()[1] = 0.0;
        double *S = s->sigma(2), *L = s->lambda(2);
        for (int i = 0; i < 4; ++i)
            S[i] = L[i] = 0.0;
        S[0] = S[3] = 0.01;
    };
    reset();
    double distance = -1.0;
    EXPECT_TRUE(goal.isSatisfied(state, &distance)) << "control: a small belief at the goal's centre";
    EXPECT_EQ(distance, 0.0);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<const char *, std::pair<int, double>>> edits{
        {"NaN mean", {0, nan}},       {"infinite mean", {1, inf}},       {"NaN variance", {2, nan}},
        {"NaN covariance", {3, nan}}, {"negative variance", {2, -0.01}}, {"infinite Lambda", {2 + 4, inf}}};
    for (const auto &[what, edit] : edits)
    {
        reset();
        s->values[edit.first] = edit.second;
        EXPECT_FALSE(goal.isSatisfied(state, &distance)) << what;
        EXPECT_EQ(goal.missBound(state), 1.0) << what;
    }
    space->freeState(state);
}
} // namespace gbt::risk
