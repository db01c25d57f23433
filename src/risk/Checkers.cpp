#include "gbt/risk/Checkers.h"

#include "gbt/geometry/CollisionWorld.h"
#include "gbt/risk/Gaussian.h"

#include <Eigen/Cholesky>
#include <boost/math/special_functions/beta.hpp>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

namespace gbt::risk
{
BlackmoreChecker::BlackmoreChecker(geometry::ObstacleSetPtr obstacles, double delta)
  : ChanceChecker(std::move(obstacles), delta), threshold_(0.0)
{
    const std::size_t N = obstacles_->size();
    if (N > 0)
    {
        // sqrt(2) erfinv(1 - 2 Delta / N) = Phi^-1(1 - Delta / N); 1 - 2 Delta / N lies in (-1, 1).
        threshold_ = sqrt2ErfInv(1.0 - 2.0 * delta_ / static_cast<double>(N));
    }
}

double BlackmoreChecker::collisionBound(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return 1.0;
    double worst = 0.0;
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
        worst = std::max(worst, normalCdf(minStandardisedMargin(j, belief)));
    return std::min(1.0, static_cast<double>(obstacles_->size()) * worst);
}

bool BlackmoreChecker::isSafe(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return false;
    // Safe iff for every part some face has (a^T mu - b) / sigma >= threshold, i.e. the smallest
    // standardised margin (b - a^T mu) / sigma is at most -threshold.
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
        if (!(minStandardisedMargin(j, belief) <= -threshold_))
            return false;
    return true;
}

double BlackmoreChecker::segmentBound(const WorkspaceSegment &segment) const
{
    if (!isValidSegment(segment))
        return 1.0;
    double worst = 0.0;
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
        worst = std::max(worst, segmentPartBound(j, segment));
    return std::min(1.0, static_cast<double>(obstacles_->size()) * worst);
}

bool BlackmoreChecker::segmentWithinBudget(const WorkspaceSegment &segment, double budget) const
{
    if (!isValidSegment(segment))
        return false;
    const auto N = static_cast<double>(obstacles_->size());
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
    {
        if (N * segmentPartBound(j, segment, SegmentPart::Union) <= budget)
            continue;
        if (N * segmentPartBound(j, segment, SegmentPart::Lower) > budget ||
            !(N * segmentPartBound(j, segment) <= budget))
            return false;
    }
    return true;
}

SumOfBoundsChecker::SumOfBoundsChecker(geometry::ObstacleSetPtr obstacles, double delta)
  : ChanceChecker(std::move(obstacles), delta)
{
}

double SumOfBoundsChecker::collisionBound(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return 1.0;
    double sum = 0.0;
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
        sum += normalCdf(minStandardisedMargin(j, belief));
    return std::min(1.0, sum);
}

bool SumOfBoundsChecker::isSafe(const WorkspaceBelief &belief) const
{
    return withinBudget(belief, delta_);
}

bool SumOfBoundsChecker::withinBudget(const WorkspaceBelief &belief, double budget) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return false;
    double sum = 0.0;
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
    {
        sum += normalCdf(minStandardisedMargin(j, belief));
        if (!(sum <= budget))
            return false;
    }
    return std::min(1.0, sum) <= budget;
}

CulledSumOfBoundsChecker::CulledSumOfBoundsChecker(geometry::ObstacleSetPtr obstacles, double delta, double tailShare,
                                                   double minTailShare)
  : ChanceChecker(std::move(obstacles), delta), world_(nullptr), alpha_(tailShare * delta), k_(0.0), tail0_(0.0)
{
    if (!(tailShare > 0.0 && tailShare < 1.0))
        throw std::invalid_argument("CulledSumOfBoundsChecker: the culling tail share must lie in (0, 1)");
    if (!(minTailShare > 0.0 && minTailShare <= tailShare))
        throw std::invalid_argument("CulledSumOfBoundsChecker: the minimum tail share must lie in (0, tail share]");
    const unsigned d = obstacles_->dimension();
    k_ = std::sqrt(chiSquareQuantile(d, 1.0 - alpha_));
    // Outside the box mu +- k sqrt(diag P) with probability at most 2 d Phi(-k) (the 2d sides).
    const double sides = 2.0 * d;
    tail0_ = std::min(alpha_, sides * normalCdf(-k_));
    const double floor = minTailShare * delta;
    for (double t = 0.1 * tail0_; t > floor; t *= 0.1)
        ladder_.emplace_back(t, -normalQuantile(t / sides));
    ladder_.emplace_back(floor, -normalQuantile(floor / sides));
    world_ = &obstacles_->world(); // built now, not in the first (possibly concurrent) check
}

namespace
{
/// The box mu +- k sqrt(diag P) of one belief, in \a lo and \a hi (d values each).
void beliefBox(const WorkspaceBelief &belief, double k, double *lo, double *hi)
{
    for (Eigen::Index r = 0; r < belief.mean.size(); ++r)
    {
        const double h = k * std::sqrt(std::max(0.0, belief.P(r, r)));
        lo[r] = belief.mean[r] - h;
        hi[r] = belief.mean[r] + h;
    }
}
} // namespace

/// A culled query of one belief: its box and the part's single-face bound.
struct CulledSumOfBoundsChecker::PointQuery
{
    static constexpr unsigned kEnds = 1;
    const CulledSumOfBoundsChecker &checker;
    const WorkspaceBelief &belief;
    void box(double k, double *lo, double *hi) const { beliefBox(belief, k, lo, hi); }
    double term(std::size_t j) const { return normalCdf(checker.minStandardisedMargin(j, belief)); }
};

/// A culled query of a step's segment: the box holding both ends' boxes and the part's segment bound.
struct CulledSumOfBoundsChecker::SegmentQuery
{
    static constexpr unsigned kEnds = 2;
    const CulledSumOfBoundsChecker &checker;
    const WorkspaceSegment &segment;
    SegmentPart part; // the parts' bounds, their (cheaper) union bounds or their lower ends
    void box(double k, double *lo, double *hi) const
    {
        double lo2[3], hi2[3];
        beliefBox(segment.from, k, lo, hi);
        beliefBox(segment.to, k, lo2, hi2);
        for (Eigen::Index r = 0; r < segment.from.mean.size(); ++r)
        {
            lo[r] = std::min(lo[r], lo2[r]);
            hi[r] = std::max(hi[r], hi2[r]);
        }
    }
    double term(std::size_t j) const { return checker.segmentPartBound(j, segment, part); }
};

template <class Query>
double CulledSumOfBoundsChecker::nearSum(const Query &query, double k, double stopAbove, std::size_t &count) const
{
    double lo[3], hi[3];
    query.box(k, lo, hi);
    double sum = 0.0;
    count = 0;
    world_->forEachOverlap(lo, hi,
                           [&](std::size_t j)
                           {
                               sum += query.term(j);
                               ++count;
                               return !(sum > stopAbove);
                           });
    return sum;
}

template <class Query> double CulledSumOfBoundsChecker::bound(const Query &query, double budget, bool decideOnly) const
{
    std::size_t count = 0;
    const double s0 = nearSum(query, k_, budget, count);
    return boundFrom(query, s0, count, budget, decideOnly);
}

template <class Query>
double CulledSumOfBoundsChecker::boundFrom(const Query &query, double s0, std::size_t count, double budget,
                                           bool decideOnly) const
{
    // Stopping a sum once it exceeds the budget keeps the answer: the terms are non-negative and
    // the grown box's parts include the first box's, so every bound then exceeds the budget.
    // Each end of the query outside its box is charged: kEnds times a belief's tail.
    constexpr double ends = Query::kEnds;
    const std::size_t all = obstacles_->size();
    if (s0 > budget || count == all)
        return s0;
    const double tail0 = ends * tail0_;
    const double b0 = tail0 + s0;
    if (decideOnly && b0 <= budget)
        return b0;
    const double target = 0.01 * s0;
    if (tail0 <= target)
        return b0;
    auto level = ladder_.begin();
    while (level + 1 != ladder_.end() && ends * level->first > target)
        ++level;
    if (!(level->first < tail0_))
        return b0;
    const double s1 = nearSum(query, level->second, budget, count);
    return std::min(b0, count == all ? s1 : ends * level->first + s1);
}

double CulledSumOfBoundsChecker::collisionBound(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return 1.0;
    return std::min(1.0, bound(PointQuery{*this, belief}, std::numeric_limits<double>::infinity(), false));
}

bool CulledSumOfBoundsChecker::isSafe(const WorkspaceBelief &belief) const
{
    return withinBudget(belief, delta_);
}

bool CulledSumOfBoundsChecker::withinBudget(const WorkspaceBelief &belief, double budget) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return false;
    return std::min(1.0, bound(PointQuery{*this, belief}, budget, true)) <= budget;
}

double CulledSumOfBoundsChecker::segmentBound(const WorkspaceSegment &segment) const
{
    if (!isValidSegment(segment))
        return 1.0;
    return std::min(
        1.0, bound(SegmentQuery{*this, segment, SegmentPart::Tight}, std::numeric_limits<double>::infinity(), false));
}

bool CulledSumOfBoundsChecker::segmentWithinBudget(const WorkspaceSegment &segment, double budget) const
{
    if (!isValidSegment(segment))
        return false;
    // The cheap ends first, from one walk of the first box: the parts' union bounds (never below
    // their tight values) accept where bound() on them would (the same steps, the grown box only
    // where bound() grows it); the lower ends of the first box's parts beyond the budget refuse
    // (the first box's tight sum, and so the grown box's, then exceeds the budget, and so does
    // every bound of the two); only between the two is the tight sum computed.
    const SegmentQuery query{*this, segment, SegmentPart::Union};
    double lo[3], hi[3];
    query.box(k_, lo, hi);
    double s0 = 0.0, lower = 0.0;
    std::size_t count = 0;
    world_->forEachOverlap(lo, hi,
                           [&](std::size_t j)
                           {
                               double u = 1.0;
                               lower += segmentPartEnds(j, segment, u);
                               s0 += u;
                               ++count;
                               return !(lower > budget);
                           });
    if (lower > budget)
        return false;
    if (std::min(1.0, boundFrom(query, s0, count, budget, true)) <= budget)
        return true;
    return std::min(1.0, bound(SegmentQuery{*this, segment, SegmentPart::Tight}, budget, true)) <= budget;
}

MonteCarloEstimate clopperPearson(std::size_t hits, std::size_t n, double confidence)
{
    if (n == 0 || hits > n || !(confidence > 0.0 && confidence < 1.0))
        throw std::invalid_argument("clopperPearson: need 0 <= hits <= n, n > 0 and confidence in (0, 1)");
    MonteCarloEstimate e;
    e.samples = n;
    e.hits = hits;
    e.estimate = static_cast<double>(hits) / static_cast<double>(n);
    const double alpha = 1.0 - confidence;
    const auto k = static_cast<double>(hits), nn = static_cast<double>(n);
    e.lower = hits == 0 ? 0.0 : boost::math::ibeta_inv(k, nn - k + 1.0, alpha / 2.0);
    e.upper = hits == n ? 1.0 : boost::math::ibeta_inv(k + 1.0, nn - k, 1.0 - alpha / 2.0);
    return e;
}

MonteCarloChecker::MonteCarloChecker(geometry::ObstacleSetPtr obstacles, double delta, std::size_t samples,
                                     double confidence, std::uint64_t seed)
  : ChanceChecker(std::move(obstacles), delta), samples_(samples), confidence_(confidence), seed_(seed)
{
    if (samples_ == 0)
        throw std::invalid_argument("MonteCarloChecker: need at least one sample");
    if (!(confidence_ > 0.0 && confidence_ < 1.0))
        throw std::invalid_argument("MonteCarloChecker: confidence must lie in (0, 1)");
}

MonteCarloEstimate MonteCarloChecker::estimate(const WorkspaceBelief &belief, std::size_t samples) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        throw std::invalid_argument("MonteCarloChecker: the belief has a non-finite mean or a covariance that is not "
                                    "symmetric positive definite");
    const std::size_t n = samples == 0 ? samples_ : samples;
    const auto d = belief.mean.size();
    // Seed from the configured seed and the belief's bytes: repeatable and free of shared state.
    std::uint64_t h = seed_ * 0x9E3779B97F4A7C15ULL;
    auto mix = [&h](double v)
    {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        h ^= bits + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    };
    for (Eigen::Index i = 0; i < d; ++i)
        mix(belief.mean[i]);
    for (Eigen::Index i = 0; i < belief.P.size(); ++i)
        mix(belief.P.data()[i]);
    std::mt19937_64 rng(h);
    std::normal_distribution<double> normal;

    const Eigen::LLT<WorkspaceMatrix> llt(belief.P);
    if (llt.info() != Eigen::Success)
        throw std::invalid_argument("MonteCarloChecker: covariance is not positive definite");
    const WorkspaceMatrix L = llt.matrixL();
    std::size_t hits = 0;
    WorkspaceVector z(d), x(d);
    for (std::size_t s = 0; s < n; ++s)
    {
        for (Eigen::Index i = 0; i < d; ++i)
            z[i] = normal(rng);
        x.noalias() = belief.mean + L * z;
        if (obstacles_->insideObstacle(x.data()))
            ++hits;
    }
    return clopperPearson(hits, n, confidence_);
}

double MonteCarloChecker::collisionBound(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return 1.0;
    return estimate(belief).upper;
}
} // namespace gbt::risk
