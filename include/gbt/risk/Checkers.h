/// \file Checkers.h
/// \brief The erf-based checkers (Blackmore's and the sum of bounds) and the Monte Carlo estimator.
#pragma once

#include "gbt/risk/ChanceChecker.h"

#include <cstdint>
#include <utility>
#include <vector>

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
    BlackmoreChecker(geometry::ObstacleSetPtr obstacles, double delta);
    /// \brief The name in scene files and in the checker registry: "blackmore".
    static constexpr const char *kName = "blackmore";
    /// \brief kName.
    std::string name() const override { return kName; }
    /// \brief N max_j p_j.
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief The erfinv test above (with no parts: always safe).
    bool isSafe(const WorkspaceBelief &belief) const override;
    /// \brief N max_j of the part's segment bound (segmentPartBound()): the same even split of
    /// Delta over the parts, for the whole step.
    double segmentBound(const WorkspaceSegment &segment) const override;
    /// \brief segmentBound() <= budget, stopping at the first part above budget / N.
    bool segmentWithinBudget(const WorkspaceSegment &segment, double budget) const override;

private:
    double threshold_; // sqrt(2) erfinv(1 - 2 Delta / N)
};

/// \brief The union bound sum_j min_i Phi((b_i - a_i^T mu) / sigma_i) <= Delta: sound, and never
/// more conservative than Blackmore's (sum <= N max).
class SumOfBoundsChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta.
    SumOfBoundsChecker(geometry::ObstacleSetPtr obstacles, double delta);
    /// \brief The name in scene files and in the checker registry: "sum_of_bounds".
    static constexpr const char *kName = "sum_of_bounds";
    /// \brief kName.
    std::string name() const override { return kName; }
    /// \brief sum_j p_j.
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief sum_j p_j <= Delta, stopping early once the sum exceeds Delta.
    bool isSafe(const WorkspaceBelief &belief) const override;
    /// \brief sum_j p_j <= budget, stopping early once the sum exceeds it.
    bool withinBudget(const WorkspaceBelief &belief, double budget) const override;
};

/// \brief The sum of bounds with broadphase culling (docs/math.md), charging per check
/// only the tail that check needs.
///
/// For any box B (chosen from mu and P alone, not from x), every part whose AABB misses B lies
/// outside B (the AABB contains the part), so
///
///     P(collision) <= P(x outside B) + sum_{j : AABB_j meets B} min_i Phi((b_i - a_i^T mu) / sigma_i),
///
/// and P(x outside B_k) <= 2 d Phi(-k) for B_k = mu +- k sqrt(diag P) (union over the 2d sides;
/// each x_r ~ N(mu_r, P_rr)). B_k also contains the ellipsoid E_k = {(x - mu)^T P^-1 (x - mu) <= k^2},
/// so P(x outside B_k) <= P(x outside E_k) too; the tail charged is the smaller of the two. A
/// check first sums over the parts meeting B_{k0}, k0^2 the chi-square quantile (d dof) of
/// 1 - alpha, alpha = tailShare Delta (the box that keeps a check cheap). If that box's tail is
/// more than 1 % of the near sum S0 (typically: the belief is far from everything), the box is
/// grown to the first k of a ladder of tails alpha 10^-j (down to the floor minTailShare Delta)
/// whose tail is at most max(0.01 S0, floor), and the check also sums there; it returns the
/// smaller of the two bounds. Both are sound bounds, so their minimum is. A check therefore costs
/// the floor (not alpha) where nothing is near, which matters where bounds are added up over the
/// steps of a path (path-wise risk: alpha at every step would spend the budget in 1 / tailShare
/// steps). If no part is culled the plain sum is returned (no tail). The bound never lies above
/// SumOfBoundsChecker's by more than alpha, and may lie below it (loose face bounds of far parts
/// are replaced by the tail). The parts come from the obstacle set's FCL tree, so a check costs
/// O(log N + parts near the belief).
///
/// A step's segment (segmentBound()) is culled the same way with the box that contains both ends'
/// boxes B_k(from) and B_k(to): with both ends in their boxes the segment lies in that box, so
/// parts whose AABB misses it are not met, and the tail charged is that of both ends (twice a
/// belief's).
class CulledSumOfBoundsChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta, alpha = \a tailShare delta and the
    /// tail floor \a minTailShare delta. \throws std::invalid_argument unless 0 < tailShare < 1 and
    /// 0 < minTailShare <= tailShare.
    CulledSumOfBoundsChecker(geometry::ObstacleSetPtr obstacles, double delta, double tailShare,
                             double minTailShare = 1e-6);
    /// \brief SumOfBoundsChecker::kName (the same bound family; culling is an implementation choice).
    std::string name() const override { return SumOfBoundsChecker::kName; }
    /// \brief The smaller bound of the two boxes (the plain sum if nothing is culled).
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief collisionBound() <= Delta, stopping early where the answer is known.
    bool isSafe(const WorkspaceBelief &belief) const override;
    /// \brief collisionBound() <= budget, stopping early where the answer is known.
    bool withinBudget(const WorkspaceBelief &belief, double budget) const override;
    /// \brief The culled segment sum of bounds (see the class comment).
    double segmentBound(const WorkspaceSegment &segment) const override;
    /// \brief segmentBound() <= budget, stopping early where the answer is known.
    bool segmentWithinBudget(const WorkspaceSegment &segment, double budget) const override;
    /// \brief alpha = tailShare Delta, the chi-square tail of the first box's ellipsoid.
    double tail() const { return alpha_; }
    /// \brief The first box's radius k0 (Mahalanobis units).
    double radius() const { return k_; }
    /// \brief The smallest tail a check charges: minTailShare Delta.
    double minTail() const { return ladder_.back().first; }

private:
    struct PointQuery;
    struct SegmentQuery;
    /// Sum of the query's part terms over the parts meeting its box of radius k and their count;
    /// stops once the sum exceeds \a stopAbove. A Query (a point or a segment, in Checkers.cpp)
    /// gives box(k, lo, hi), term(j) and kEnds, the number of beliefs whose tails are charged.
    template <class Query> double nearSum(const Query &query, double k, double stopAbove, std::size_t &count) const;
    /// The bound; with \a decideOnly, any value on the right side of \a budget once that is known.
    template <class Query> double bound(const Query &query, double budget, bool decideOnly) const;
    /// bound() given the first box's sum \a s0 over its \a count parts (a caller that has walked
    /// the first box already).
    template <class Query>
    double boundFrom(const Query &query, double s0, std::size_t count, double budget, bool decideOnly) const;

    const geometry::CollisionWorld *world_; // owned by obstacles_
    double alpha_;
    double k_;
    double tail0_;                                  // tail charged with the first box
    std::vector<std::pair<double, double>> ladder_; // (tail, k) of the grown boxes, tails decreasing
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
    MonteCarloChecker(geometry::ObstacleSetPtr obstacles, double delta, std::size_t samples, double confidence,
                      std::uint64_t seed);
    /// \brief The name in scene files and in the checker registry: "monte_carlo".
    static constexpr const char *kName = "monte_carlo";
    /// \brief kName.
    std::string name() const override { return kName; }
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
