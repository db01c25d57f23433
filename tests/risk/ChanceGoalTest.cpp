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
        s->setSigma(2, 0.01 * Eigen::Matrix2d::Identity());
        s->setLambda(2, Eigen::Matrix2d::Zero());
    };
    using Space = belief::BeliefStateSpace;
    const int sigma00 = static_cast<int>(Space::sigmaOffset(2) + belief::packedSymmetricIndex(0, 0));
    const int sigma01 = static_cast<int>(Space::sigmaOffset(2) + belief::packedSymmetricIndex(0, 1));
    const int lambda00 = static_cast<int>(Space::lambdaOffset(2) + belief::packedSymmetricIndex(0, 0));
    reset();
    double distance = -1.0;
    EXPECT_TRUE(goal.isSatisfied(state, &distance)) << "control: a small belief at the goal's centre";
    EXPECT_EQ(distance, 0.0);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<const char *, std::pair<int, double>>> edits{{"NaN mean", {0, nan}},
                                                                             {"infinite mean", {1, inf}},
                                                                             {"NaN variance", {sigma00, nan}},
                                                                             {"NaN covariance", {sigma01, nan}},
                                                                             {"negative variance", {sigma00, -0.01}},
                                                                             {"infinite Lambda", {lambda00, inf}}};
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
