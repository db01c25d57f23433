#include "gbt/planning/PathLengthObjective.h"

#include "gbt/belief/BeliefStateSpace.h"

#include <cmath>
#include <ompl/util/Exception.h>

namespace gbt::planning
{
PathLengthObjective::PathLengthObjective(const ompl::base::SpaceInformationPtr &si)
  : ompl::base::OptimizationObjective(si)
{
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si->getStateSpace().get());
    if (space == nullptr)
        throw ompl::Exception("PathLengthObjective", "the state space is not a BeliefStateSpace");
    d_ = space->workspaceDim();
    description_ = "Nominal mean path length";
}

ompl::base::Cost PathLengthObjective::stateCost(const ompl::base::State *) const
{
    return identityCost();
}

ompl::base::Cost PathLengthObjective::motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const
{
    const double *a = s1->as<belief::BeliefStateSpace::StateType>()->mean();
    const double *b = s2->as<belief::BeliefStateSpace::StateType>()->mean();
    double s = 0.0;
    for (unsigned i = 0; i < d_; ++i)
        s += (a[i] - b[i]) * (a[i] - b[i]);
    return ompl::base::Cost(std::sqrt(s));
}

ompl::base::Cost PathLengthObjective::motionCostHeuristic(const ompl::base::State *s1,
                                                          const ompl::base::State *s2) const
{
    return motionCost(s1, s2);
}
} // namespace gbt::planning
