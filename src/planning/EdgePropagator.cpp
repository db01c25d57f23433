#include "gbt/planning/EdgePropagator.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/planning/PathLengthObjective.h"
#include "gbt/risk/BeliefValidityChecker.h"

#include <algorithm>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <stdexcept>

namespace gbt::planning
{
EdgePropagator::EdgePropagator(const ompl::base::SpaceInformationPtr &si,
                               ompl::base::OptimizationObjectivePtr objective, bool pathRisk)
  : si_(dynamic_cast<const ompl::control::SpaceInformation *>(si.get())), objective_(std::move(objective)),
    pathRisk_(pathRisk)
{
    if (si_ == nullptr)
        throw std::invalid_argument("EdgePropagator: needs an ompl::control::SpaceInformation");
    propagator_ = dynamic_cast<const model::BeliefPropagator *>(si_->getStatePropagator().get());
    if (propagator_ == nullptr)
        throw std::invalid_argument("EdgePropagator: the state propagator is not a gbt::model::BeliefPropagator");
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si_->getStateSpace().get());
    if (space == nullptr)
        throw std::invalid_argument("EdgePropagator: the state space is not a BeliefStateSpace");
    riskChecker_ = dynamic_cast<const risk::BeliefValidityChecker *>(si_->getStateValidityChecker().get());
    if (pathRisk_ && riskChecker_ == nullptr)
        throw std::invalid_argument("EdgePropagator: path-wise risk needs a risk::BeliefValidityChecker");
    if (!objective_)
        objective_ = std::make_shared<PathLengthObjective>(si);
    values_ = belief::BeliefStateSpace::valueCount(space->stateDim());
    cur_ = si_->allocState();
    next_ = si_->allocState();
}

EdgePropagator::~EdgePropagator()
{
    si_->freeState(cur_);
    si_->freeState(next_);
}

double EdgePropagator::riskBudget() const
{
    return riskChecker_ != nullptr ? riskChecker_->checker()->delta() : 0.0;
}

template <bool Replay, typename Observe, typename Stop>
EdgeResult EdgePropagator::run(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps,
                               double risk, ompl::base::State *to, Observe &&observe, Stop &&stop)
{
    using BeliefState = belief::BeliefStateSpace::StateType;
    const double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    const double budget = riskBudget();
    const double *in = from->as<BeliefState>()->values;
    std::copy(in, in + values_, cur_->as<BeliefState>()->values);
    EdgeResult result;
    result.risk = risk;
    ompl::base::Cost cost = objective_->identityCost();
    for (unsigned j = 0; j < steps; ++j)
    {
        double *x = cur_->as<BeliefState>()->values;
        double *y = next_->as<BeliefState>()->values;
        EdgeStep step;
        step.state = next_;
        propagator_->advance(x, u, y, Replay ? &step.report : nullptr);
        step.blocked = propagator_->segmentBlocked(x, y);
        // A blocked step fails without consulting the validity checker, as the blocked state of
        // model::BeliefPropagator::propagate() does (belief::BeliefStateSpace::markBlocked()).
        step.valid = !step.blocked && si_->isValid(next_);
        if (riskChecker_ != nullptr && (Replay || step.valid))
        {
            // The step's motion: the bound covers the segment from the previous position, so it
            // is the step's bound (risk::BeliefValidityChecker's class comment).
            double cross[9];
            propagator_->positionCrossCovariance(x, cross);
            const double charge = riskChecker_->missCharge(next_);
            if (Replay || pathRisk_)
            {
                step.collisionBound = riskChecker_->segmentBound(x, y, cross);
                step.valid = step.valid && step.collisionBound + charge <= budget &&
                             (!pathRisk_ || result.risk + step.collisionBound + charge <= budget);
            }
            else
            {
                step.valid = riskChecker_->isSegmentValid(x, y, cross);
            }
        }
        if (!Replay && !step.valid)
        {
            result.complete = false;
            break;
        }
        if (Replay || pathRisk_)
            result.risk += step.collisionBound;
        const ompl::base::Cost c = objective_->motionCost(cur_, next_);
        cost = objective_->combineCosts(cost, c);
        step.cost = c.value();
        result.complete = result.complete && step.valid;
        ++result.steps;
        observe(step);
        std::swap(cur_, next_);
        if (step.valid && stop(cur_))
        {
            result.reachedGoal = true;
            result.complete = result.steps == steps;
            break;
        }
    }
    result.cost = cost.value();
    const double *out = cur_->as<BeliefState>()->values;
    std::copy(out, out + values_, to->as<BeliefState>()->values);
    return result;
}

EdgeResult EdgePropagator::propagate(const ompl::base::State *from, const ompl::control::Control *control,
                                     unsigned steps, double risk, ompl::base::State *to)
{
    return run<false>(
        from, control, steps, risk, to, [](const EdgeStep &) {}, [](const ompl::base::State *) { return false; });
}

EdgeResult EdgePropagator::propagateToGoal(const ompl::base::State *from, const ompl::control::Control *control,
                                           unsigned steps, double risk, const ompl::base::Goal &goal,
                                           ompl::base::State *to)
{
    return run<false>(
        from, control, steps, risk, to, [](const EdgeStep &) {},
        [&goal](const ompl::base::State *state) { return goal.isSatisfied(state); });
}

EdgeResult EdgePropagator::replay(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps,
                                  double risk, ompl::base::State *to,
                                  const std::function<void(const EdgeStep &)> &observe)
{
    return run<true>(
        from, control, steps, risk, to,
        [&](const EdgeStep &step)
        {
            if (observe)
                observe(step);
        },
        [](const ompl::base::State *) { return false; });
}
} // namespace gbt::planning
