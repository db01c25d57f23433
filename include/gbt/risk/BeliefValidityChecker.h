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
/// \brief workspaceMarginal() of raw state values (BeliefStateSpace::StateType::values).
WorkspaceBelief workspaceMarginal(const double *values, unsigned n, unsigned d);

/// \brief A belief is valid if its mean lies in the bounds, its mean velocity (state entries d to
/// 2d - 1) has at least the minimum speed if one is set, and the checker accepts its position
/// marginal with the budget left after the state's missed-measurement charge: checker->isSafe()
/// without a charge, checker->withinBudget(Delta - missCharge) with one (docs/math.md, "3.
/// Measurement accounting", says why the charge is added). OMPL's control planners call it after
/// every propagation step (SpaceInformation::propagateWhileValid with the step size set to dt),
/// which gives the chance constraint at every time step. A step that model::BeliefPropagator
/// refuses ends on a blocked state (belief::BeliefStateSpace::markBlocked()), which fails the
/// bounds check: thin walls cannot be jumped between two checked states.
///
/// Between the steps: a step's motion is admissible (isSegmentValid()) if the checker's segment
/// bound of the straight segment between the two positions (ChanceChecker::segmentBound(), with
/// the cross covariance from model::BeliefPropagator::positionCrossCovariance()) plus the later
/// step's miss charge is within Delta. The planners test it on every step (planning::EdgePropagator,
/// and model::BeliefPropagator::propagate() for OMPL's planners); a step's reported bound is its
/// segment bound.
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
    /// \brief The step from the raw state \a from to the raw state \a to (values of
    /// BeliefStateSpace::StateType) with the cross covariance \a cross = Cov(x_to, x_from) of the
    /// positions (d x d, column-major).
    WorkspaceSegment workspaceSegment(const double *from, const double *to, const double *cross) const;
    /// \brief The checker's segment bound of the step (ignores bounds and the miss charge); with the
    /// segment check off, the collision bound of \a to alone.
    double segmentBound(const double *from, const double *to, const double *cross) const;
    /// \brief True if the step's segment bound plus the miss charge of \a to is within Delta
    /// (always true with the segment check off).
    bool isSegmentValid(const double *from, const double *to, const double *cross) const;
    /// \brief Switches the bound of the motion between the steps on (the default) or off. Off, a
    /// step is bounded at its state only, which does not bound the probability of a collision on the
    /// way there: for experiments that show what the segment bound prevents, never for planning.
    /// Not while a planner runs.
    void setSegmentCheck(bool on) { segmentCheck_ = on; }
    /// \brief True if the motion between the steps is bounded (setSegmentCheck()).
    bool segmentCheck() const { return segmentCheck_; }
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
    bool segmentCheck_{true};
};
} // namespace gbt::risk
