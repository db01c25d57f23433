/// \file BeliefValidityChecker.h
/// \brief OMPL validity checking of beliefs: mean in bounds and the per-step chance constraint.
#pragma once

#include "gbt/risk/ChanceChecker.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

namespace gbt::risk
{
/// \brief The position marginal (first d entries of the mean, top-left d x d block of
/// Sigma + Lambda) of a BeliefStateSpace state.
WorkspaceBelief workspaceMarginal(const ompl::base::State *state, unsigned n, unsigned d);

/// \brief A belief is valid if its mean lies in the bounds, its mean velocity (state entries d to
/// 2d - 1) has at least the minimum speed if one is set, and the checker accepts its position
/// marginal with the budget left after the state's missed-measurement charge: checker->isSafe()
/// without a charge, checker->withinBudget(Delta - missCharge) with one (model::BeliefPropagator
/// explains why the charge is added). OMPL's control planners call it after every propagation step
/// (SpaceInformation::propagateWhileValid with the step size set to dt), which gives the chance
/// constraint at every time step. A step whose mean segment crosses an obstacle part leaves a NaN
/// mean (model::BeliefPropagator's segment test), which fails the bounds check: thin walls cannot
/// be jumped between two checked states.
class BeliefValidityChecker : public ompl::base::StateValidityChecker
{
public:
    /// \brief A checker for the BeliefStateSpace of \a si.
    BeliefValidityChecker(const ompl::base::SpaceInformationPtr &si, ChanceCheckerPtr checker);
    /// \brief Mean in bounds, mean speed at least minSpeed() and the chance constraint with the
    /// miss charge (see the class comment).
    bool isValid(const ompl::base::State *state) const override;
    /// \brief Requires the nominal speed |mean[d .. 2d - 1]| >= \a vMin (m/s) at every state: the
    /// linearized unicycle's guard against its singularity at v = 0 (model/LinearizedUnicycle.h).
    /// 0 (the default) disables it. \throws std::invalid_argument if vMin is negative or not finite,
    /// or the state has no velocity part.
    void setMinSpeed(double vMin);
    /// \brief The minimum nominal speed (m/s; 0: none).
    double minSpeed() const { return minSpeed_; }
    /// \brief The checker's collision bound for the state (ignores bounds and the miss charge).
    double collisionBound(const ompl::base::State *state) const;
    /// \brief The state's missed-measurement charge (belief::BeliefStateSpace::StateType::missCharge).
    double missCharge(const ompl::base::State *state) const;
    /// \brief The checker.
    const ChanceCheckerPtr &checker() const { return checker_; }
    /// \brief Replaces the checker (a world update between planning calls; not while a planner
    /// runs). \throws std::invalid_argument for a null checker.
    void setChecker(ChanceCheckerPtr checker);

private:
    ChanceCheckerPtr checker_;
    unsigned n_, d_;
    double minSpeed_{0.0};
};
} // namespace gbt::risk
