#include "gbt/risk/BeliefValidityChecker.h"

#include "gbt/belief/BeliefStateSpace.h"

#include <cmath>
#include <stdexcept>

namespace gbt::risk
{
WorkspaceBelief workspaceMarginal(const ompl::base::State *state, unsigned n, unsigned d)
{
    return workspaceMarginal(state->as<belief::BeliefStateSpace::StateType>()->values, n, d);
}

WorkspaceBelief workspaceMarginal(const double *values, unsigned n, unsigned d)
{
    WorkspaceBelief b;
    b.mean.resize(d);
    b.P.resize(d, d);
    const double *S = values + belief::BeliefStateSpace::sigmaOffset(n);
    const double *L = values + belief::BeliefStateSpace::lambdaOffset(n);
    for (unsigned c = 0; c < d; ++c)
    {
        b.mean[c] = values[c];
        for (unsigned r = 0; r < d; ++r)
        {
            const unsigned k = belief::packedSymmetricIndex(r, c);
            b.P(r, c) = S[k] + L[k];
        }
    }
    return b;
}

BeliefValidityChecker::BeliefValidityChecker(const ompl::base::SpaceInformationPtr &si, ChanceCheckerPtr checker)
  : ompl::base::StateValidityChecker(si), checker_(std::move(checker))
{
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si->getStateSpace().get());
    if (space == nullptr)
        throw std::invalid_argument("BeliefValidityChecker: the state space is not a BeliefStateSpace");
    if (!checker_)
        throw std::invalid_argument("BeliefValidityChecker: no checker");
    n_ = space->stateDim();
    d_ = space->workspaceDim();
    setChecker(checker_);
}

void BeliefValidityChecker::setChecker(ChanceCheckerPtr checker)
{
    if (!checker)
        throw std::invalid_argument("BeliefValidityChecker: no checker");
    if (checker->obstacles()->dimension() != d_)
        throw std::invalid_argument("BeliefValidityChecker: obstacles and state space differ in dimension");
    checker_ = std::move(checker);
}

bool BeliefValidityChecker::isValid(const ompl::base::State *state) const
{
    if (!si_->satisfiesBounds(state))
        return false;
    if (minSpeed_ > 0.0)
    {
        const double *mean = state->as<belief::BeliefStateSpace::StateType>()->mean();
        double v2 = 0.0;
        for (unsigned i = d_; i < 2 * d_; ++i)
            v2 += mean[i] * mean[i];
        if (!(v2 >= minSpeed_ * minSpeed_))
            return false;
    }
    const double charge = missCharge(state);
    if (charge == 0.0)
        return checker_->isSafe(workspaceMarginal(state, n_, d_));
    return charge <= checker_->delta() &&
           checker_->withinBudget(workspaceMarginal(state, n_, d_), checker_->delta() - charge);
}

void BeliefValidityChecker::setMinSpeed(double vMin)
{
    if (!(vMin >= 0.0) || !std::isfinite(vMin))
        throw std::invalid_argument("BeliefValidityChecker: the minimum speed must be a non-negative finite number");
    if (vMin > 0.0 && n_ < 2 * d_)
        throw std::invalid_argument("BeliefValidityChecker: a minimum speed needs velocity states (n >= 2d)");
    minSpeed_ = vMin;
}

WorkspaceSegment BeliefValidityChecker::workspaceSegment(const double *from, const double *to,
                                                         const double *cross) const
{
    WorkspaceSegment segment{workspaceMarginal(from, n_, d_), workspaceMarginal(to, n_, d_), {}};
    segment.cross = Eigen::Map<const Eigen::MatrixXd>(cross, d_, d_);
    return segment;
}

double BeliefValidityChecker::segmentBound(const double *from, const double *to, const double *cross) const
{
    if (!segmentCheck_)
        return checker_->collisionBound(workspaceMarginal(to, n_, d_));
    return checker_->segmentBound(workspaceSegment(from, to, cross));
}

bool BeliefValidityChecker::isSegmentValid(const double *from, const double *to, const double *cross) const
{
    if (!segmentCheck_)
        return true;
    const double charge = to[belief::BeliefStateSpace::beliefValueCount(n_)]; // missCharge (StateType layout)
    return charge <= checker_->delta() &&
           checker_->segmentWithinBudget(workspaceSegment(from, to, cross), checker_->delta() - charge);
}

double BeliefValidityChecker::collisionBound(const ompl::base::State *state) const
{
    return checker_->collisionBound(workspaceMarginal(state, n_, d_));
}
} // namespace gbt::risk

namespace gbt::risk
{
double BeliefValidityChecker::missCharge(const ompl::base::State *state) const
{
    return state->as<belief::BeliefStateSpace::StateType>()->missCharge(n_);
}
} // namespace gbt::risk
