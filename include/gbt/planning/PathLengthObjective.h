/// \file PathLengthObjective.h
/// \brief Nominal mean path length in the workspace, summed over every propagation step.
#pragma once

#include <ompl/base/OptimizationObjective.h>

namespace gbt::planning
{
/// \brief The one path-length function: the workspace distance between two nominal means, the
/// Euclidean distance of the first \a d entries (W frame) of \a a and \a b. The length of one
/// propagation step; a path's length is its sum over every step.
double meanStepLength(const double *a, const double *b, unsigned d);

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
    /// \brief Workspace distance of the two means (meanStepLength()).
    ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    /// \brief Workspace distance of the means (admissible).
    ompl::base::Cost motionCostHeuristic(const ompl::base::State *s1, const ompl::base::State *s2) const override;

private:
    unsigned d_;
};
} // namespace gbt::planning
