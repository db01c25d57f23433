#include "gbt/planning/PathLengthObjective.h"

#include "gbt/belief/BeliefStateSpace.h"

#include <cmath>
#include <ompl/util/Exception.h>

namespace gbt::planning
{
double meanStepLength(const double *a, const double *b, unsigned d)
{
    double s2 = 0.0;
    for (unsigned i = 0; i < d; ++i)
        s2 += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s2);
}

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
    return ompl::base::Cost(meanStepLength(s1->as<belief::BeliefStateSpace::StateType>()->mean(),
                                           s2->as<belief::BeliefStateSpace::StateType>()->mean(), d_));
}

ompl::base::Cost PathLengthObjective::motionCostHeuristic(const ompl::base::State *s1,
                                                          const ompl::base::State *s2) const
{
    return motionCost(s1, s2);
}
} // namespace gbt::planning
