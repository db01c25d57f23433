#include "gbt/risk/ChanceGoal.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/risk/BeliefValidityChecker.h"
#include "gbt/risk/Gaussian.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gbt::risk
{
ChanceGoal::ChanceGoal(const ompl::base::SpaceInformationPtr &si, geometry::ConvexPolytope goal_W, double delta)
  : ompl::base::GoalSampleableRegion(si), goal_(std::move(goal_W)), delta_(delta)
{
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si->getStateSpace().get());
    if (space == nullptr)
        throw std::invalid_argument("ChanceGoal: the state space is not a BeliefStateSpace");
    if (!(delta_ > 0.0 && delta_ < 1.0))
        throw std::invalid_argument("ChanceGoal: Delta must lie in (0, 1)");
    n_ = space->stateDim();
    d_ = space->workspaceDim();
    if (goal_.dimension() != d_)
        throw std::invalid_argument("ChanceGoal: goal and workspace differ in dimension");
    setThreshold(0.0);
}

double ChanceGoal::missBound(const ompl::base::State *st) const
{
    const WorkspaceBelief b = workspaceMarginal(st, n_, d_);
    if (!isValidBelief(b, d_))
        return 1.0;
    double sum = st->as<belief::BeliefStateSpace::StateType>()->missCharge(n_);
    for (unsigned f = 0; f < goal_.numFaces(); ++f)
    {
        const Eigen::VectorXd a = goal_.normals().row(f).transpose();
        const double sigma = std::sqrt(a.dot(b.P * a));
        const double excess = a.dot(b.mean) - goal_.offsets()[f];
        sum += sigma > 0.0 ? normalCdf(excess / sigma) : (excess > 0.0 ? 1.0 : 0.0);
    }
    return std::min(1.0, sum);
}

double ChanceGoal::distanceGoal(const ompl::base::State *st) const
{
    const double *m = st->as<belief::BeliefStateSpace::StateType>()->mean();
    const Eigen::Map<const Eigen::VectorXd> x(m, d_);
    const double distance = goal_.signedDistanceBound(x);
    return std::isnan(distance) ? std::numeric_limits<double>::infinity() : std::max(0.0, distance);
}

bool ChanceGoal::isSatisfied(const ompl::base::State *st, double *distance) const
{
    const double dist = distanceGoal(st);
    if (distance != nullptr)
        *distance = dist;
    return dist <= 0.0 && missBound(st) <= delta_;
}

void ChanceGoal::sampleGoal(ompl::base::State *st) const
{
    if (!sampler_)
        sampler_ = si_->allocStateSampler();
    auto *bs = dynamic_cast<belief::BeliefStateSampler *>(sampler_.get());
    // Draw the whole state (velocities too) uniformly, then put the position inside G.
    sampler_->sampleUniform(st);
    double *m = st->as<belief::BeliefStateSpace::StateType>()->mean();
    Eigen::VectorXd x(d_);
    do
    {
        for (unsigned i = 0; i < d_; ++i)
            x[i] = rng_.uniformReal(goal_.lower()[i], goal_.upper()[i]);
    } while (!goal_.contains(x));
    for (unsigned i = 0; i < d_; ++i)
        m[i] = x[i];
    if (bs != nullptr)
        bs->sampleCovariance(st);
}

unsigned int ChanceGoal::maxSampleCount() const
{
    return std::numeric_limits<unsigned int>::max();
}
} // namespace gbt::risk
