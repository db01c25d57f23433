/// \file Checkers.h
/// \brief The erf-based checkers (Blackmore's and the sum of bounds) and the Monte Carlo estimator.
#pragma once

#include "gbt/risk/ChanceChecker.h"

#include <cstdint>

namespace gbt::risk
{
/// \brief Blackmore, Ono and Williams (2011), "Chance-constrained optimal path planning with
/// obstacles", IEEE T-RO: the risk Delta is split evenly over the N parts; the belief is safe iff
/// for every part some face satisfies a_i^T mu - b_i >= sqrt(2) sigma_i erfinv(1 - 2 Delta / N),
/// sigma_i = sqrt(a_i^T P a_i) with the full (correlated) P. The matching bound is
/// N max_j min_i Phi((b_i - a_i^T mu) / sigma_i), which is <= Delta exactly when safe.
class BlackmoreChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta.
    BlackmoreChecker(ObstacleSetPtr obstacles, double delta);
    /// \brief "blackmore".
    std::string name() const override { return "blackmore"; }
    /// \brief N max_j p_j.
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief The erfinv test above (with no parts: always safe).
    bool isSafe(const WorkspaceBelief &belief) const override;

private:
    double threshold_; // sqrt(2) erfinv(1 - 2 Delta / N)
};

/// \brief The union bound sum_j min_i Phi((b_i - a_i^T mu) / sigma_i) <= Delta: sound, and never
/// more conservative than Blackmore's (sum <= N max).
class SumOfBoundsChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta.
    SumOfBoundsChecker(ObstacleSetPtr obstacles, double delta);
    /// \brief "sum_of_bounds".
    std::string name() const override { return "sum_of_bounds"; }
    /// \brief sum_j p_j.
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief sum_j p_j <= Delta, stopping early once the sum exceeds Delta.
    bool isSafe(const WorkspaceBelief &belief) const override;
};

/// \brief The sum of bounds with broadphase culling (docs/math.md). With the ellipsoid
/// E = {x : (x - mu)^T P^-1 (x - mu) <= k^2}, k^2 the chi-square quantile (d dof) of 1 - alpha,
/// so that P(x outside E) = alpha = tailShare Delta:
///
///     P(collision) <= alpha + sum_{j : AABB_j meets AABB(E)} min_i Phi((b_i - a_i^T mu) / sigma_i),
///
/// where AABB(E) = mu +- k sqrt(diag P) (W frame): a part whose box misses E's box misses E, so its
/// probability is part of alpha. The parts come from the obstacle set's FCL tree, so a check costs
/// O(log N + parts near the belief). If no part is culled the plain sum is returned (no alpha).
/// The bound can lie below SumOfBoundsChecker's (loose face bounds of far parts are replaced by
/// alpha) and never lies above it by more than alpha.
class CulledSumOfBoundsChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta, alpha = \a tailShare delta.
    /// \throws std::invalid_argument unless 0 < tailShare < 1.
    CulledSumOfBoundsChecker(ObstacleSetPtr obstacles, double delta, double tailShare);
    /// \brief "sum_of_bounds" (the same bound family; culling is an implementation choice).
    std::string name() const override { return "sum_of_bounds"; }
    /// \brief alpha + sum over the parts near the belief (the plain sum if none is culled).
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief collisionBound() <= Delta, stopping early once the partial sum alone exceeds Delta.
    bool isSafe(const WorkspaceBelief &belief) const override;
    /// \brief The tail alpha = P(x outside E).
    double tail() const { return alpha_; }
    /// \brief The ellipsoid's radius k (Mahalanobis units).
    double radius() const { return k_; }

private:
    /// Sum of p_j over the parts meeting E's box and their count; stops once the sum exceeds \a stopAbove.
    double nearSum(const WorkspaceBelief &belief, double stopAbove, std::size_t &count) const;

    const geometry::CollisionWorld *world_; // owned by obstacles_
    double alpha_;
    double k_;
};

/// \brief A Monte Carlo estimate with an exact (Clopper-Pearson) confidence interval.
struct MonteCarloEstimate
{
    /// \brief Fraction of samples in collision.
    double estimate{0.0};
    /// \brief Lower confidence limit.
    double lower{0.0};
    /// \brief Upper confidence limit.
    double upper{1.0};
    /// \brief Samples drawn.
    std::size_t samples{0};
    /// \brief Samples in collision.
    std::size_t hits{0};
};

/// \brief Clopper-Pearson interval for \a hits of \a n at two-sided \a confidence (Boost.Math).
MonteCarloEstimate clopperPearson(std::size_t hits, std::size_t n, double confidence);

/// \brief Ground truth for the other checkers: samples x ~ N(mu, P) and counts those inside the
/// obstacles (ObstacleSet::insideObstacle: the convex parts, and the exact inflated solid of every
/// closed mesh in place of its parts, which may be a fallback over-approximation). Its "bound" is the upper confidence
/// limit. Deterministic: the random stream is seeded from the seed and the belief itself, so const calls are
/// thread-safe and repeatable.
class MonteCarloChecker : public ChanceChecker
{
public:
    /// \brief An estimator with \a samples draws per check at two-sided \a confidence.
    MonteCarloChecker(ObstacleSetPtr obstacles, double delta, std::size_t samples, double confidence,
                      std::uint64_t seed);
    /// \brief "monte_carlo".
    std::string name() const override { return "monte_carlo"; }
    /// \brief Upper confidence limit of the estimate.
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief The estimate with its interval, with \a samples draws (0: the configured count).
    /// \throws std::invalid_argument for a belief that is not isValidBelief() (collisionBound() gives 1).
    MonteCarloEstimate estimate(const WorkspaceBelief &belief, std::size_t samples = 0) const;

private:
    std::size_t samples_;
    double confidence_;
    std::uint64_t seed_;
};
} // namespace gbt::risk
