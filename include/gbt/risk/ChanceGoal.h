/// \file ChanceGoal.h
/// \brief A convex goal region with a chance constraint on the final belief, sampleable for goal bias.
#pragma once

#include "gbt/belief/CovarianceSampler.h"
#include "gbt/geometry/ConvexPolytope.h"

#include <ompl/base/goals/GoalSampleableRegion.h>

namespace gbt::risk
{
/// \brief Satisfied when P(x not in G) <= sum_i Phi((a_i^T mu - b_i) / sigma_i) + missCharge <= Delta for the
/// convex goal G (a ball goal is passed as its inscribed polytope, so G under-approximates the
/// user's goal). distanceGoal() is the distance of the mean to G, for approximate solutions.
/// sampleGoal() draws a mean uniformly inside G and a covariance from the space's sampler
/// options, which is how OMPL's planners apply their goal bias. isSatisfied(), distanceGoal()
/// and missBound() are thread-safe; sampleGoal() uses the goal's own random generator and, like
/// OMPL's goal samplers, must not be called from two threads at once.
class ChanceGoal : public ompl::base::GoalSampleableRegion
{
public:
    /// \brief A goal on the BeliefStateSpace of \a si.
    ChanceGoal(const ompl::base::SpaceInformationPtr &si, geometry::ConvexPolytope goal_W, double delta);
    /// \brief Distance of the mean to G (0 inside) and whether the chance constraint holds.
    bool isSatisfied(const ompl::base::State *st, double *distance) const override;
    /// \brief Distance of the mean to G, 0 inside (infinite for a NaN mean).
    double distanceGoal(const ompl::base::State *st) const override;
    /// \brief A belief with mean uniform in G, sampled Sigma, Lambda = 0.
    void sampleGoal(ompl::base::State *st) const override;
    /// \brief Unbounded.
    unsigned int maxSampleCount() const override;
    /// \brief The bound sum_i Phi((a_i^T mu - b_i) / sigma_i) on P(x not in G), plus the state's
    /// missed-measurement charge (model::BeliefPropagator), at most 1; 1 for a belief that is not
    /// isValidBelief().
    double missBound(const ompl::base::State *st) const;
    /// \brief The goal polytope (W frame).
    const geometry::ConvexPolytope &polytope() const { return goal_; }

private:
    geometry::ConvexPolytope goal_;
    double delta_;
    unsigned n_, d_;
    mutable ompl::RNG rng_;
    mutable ompl::base::StateSamplerPtr sampler_;
};
} // namespace gbt::risk
