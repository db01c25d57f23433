/// \file PathLengthObjective.h
/// \brief Nominal mean path length in the workspace, summed over every propagation step.
#pragma once

#include <ompl/base/OptimizationObjective.h>

namespace gbt::planning
{
/// \brief The paper's cost: the length of the nominal mean path in the workspace. State cost is
/// zero; motionCost(s1, s2) is the straight workspace distance of the means, exact for one
/// propagation step (and for any constant-control motion of the single integrator); planners
/// sum it over every step. Optionally stops planning once a cost below a threshold is found.
class PathLengthObjective : public ompl::base::OptimizationObjective
{
public:
    /// \brief An objective on the belief space of \a si (workspace dimension from the space).
    explicit PathLengthObjective(const ompl::base::SpaceInformationPtr &si);
    /// \brief Zero.
    ompl::base::Cost stateCost(const ompl::base::State *s) const override;
    /// \brief Workspace distance of the two means.
    ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    /// \brief Workspace distance of the means (admissible).
    ompl::base::Cost motionCostHeuristic(const ompl::base::State *s1, const ompl::base::State *s2) const override;

private:
    unsigned d_;
};
} // namespace gbt::planning
