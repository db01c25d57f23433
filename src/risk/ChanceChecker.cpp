#include "gbt/risk/ChanceChecker.h"

#include "gbt/risk/Checkers.h"
#include "gbt/risk/EllipsoidChecker.h"
#include "gbt/risk/Gaussian.h"
#include "gbt/util/Registry.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gbt::risk
{
bool isValidBelief(const WorkspaceBelief &belief, unsigned d)
{
    const auto n = static_cast<Eigen::Index>(d);
    if (belief.mean.size() != n || belief.P.rows() != n || belief.P.cols() != n)
        throw std::invalid_argument("belief of dimension " + std::to_string(belief.mean.size()) + " (covariance " +
                                    std::to_string(belief.P.rows()) + " x " + std::to_string(belief.P.cols()) +
                                    ") in a workspace of dimension " + std::to_string(d));
    if (!belief.mean.allFinite() || !belief.P.allFinite())
        return false;
    const double tol = 1e-9 * belief.P.diagonal().cwiseAbs().maxCoeff();
    if (!((belief.P - belief.P.transpose()).cwiseAbs().maxCoeff() <= tol))
        return false;
    const WorkspaceMatrix symmetric = 0.5 * (belief.P + belief.P.transpose());
    return Eigen::LLT<WorkspaceMatrix>(symmetric).info() == Eigen::Success;
}

ChanceChecker::ChanceChecker(geometry::ObstacleSetPtr obstacles, double delta)
  : obstacles_(std::move(obstacles)), delta_(delta)
{
    if (!obstacles_)
        throw std::invalid_argument("ChanceChecker: no obstacle set");
    if (!(delta_ > 0.0 && delta_ < 1.0))
        throw std::invalid_argument("ChanceChecker: risk budget Delta must lie in (0, 1)");
}

bool ChanceChecker::isSafe(const WorkspaceBelief &belief) const
{
    return isValidBelief(belief, obstacles_->dimension()) && collisionBound(belief) <= delta_;
}

bool ChanceChecker::withinBudget(const WorkspaceBelief &belief, double budget) const
{
    return isValidBelief(belief, obstacles_->dimension()) && collisionBound(belief) <= budget;
}

namespace
{
/// Keeps the face with the smallest t = margin / sqrt(var) without a square root per face:
/// t1 < t2 is decided on the signs and on margin^2 / var.
struct SmallestMargin
{
    double margin{1.0};
    double var{0.0}; // var = 0 with margin > 0 stands for t = +inf
    bool any{false};

    void offer(double m, double v)
    {
        if (!any || less(m, v))
        {
            margin = m;
            var = v;
            any = true;
        }
    }
    bool less(double m, double v) const
    {
        // Compare m / sqrt(v) with margin / sqrt(var); v = 0 gives +-inf.
        if (v <= 0.0 || var <= 0.0)
            return value(m, v) < value(margin, var);
        if ((m < 0.0) != (margin < 0.0))
            return m < 0.0;
        const double lhs = m * m * var, rhs = margin * margin * v;
        return m < 0.0 ? lhs > rhs : lhs < rhs;
    }
    static double value(double m, double v)
    {
        if (v > 0.0)
            return m / std::sqrt(v);
        return m >= 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    }
};
} // namespace

double ChanceChecker::minStandardisedMargin(std::size_t j, const WorkspaceBelief &belief) const
{
    const geometry::ObstacleSet &obs = *obstacles_;
    const unsigned d = obs.dimension();
    const double *mu = belief.mean.data();
    const double *P = belief.P.data();
    SmallestMargin best;
    if (d == 2)
    {
        const double p00 = P[0], p01 = P[2], p11 = P[3];
        for (std::size_t f = obs.faceBegin(j); f < obs.faceBegin(j + 1); ++f)
        {
            const double *a = obs.normal(f);
            const double am = a[0] * mu[0] + a[1] * mu[1];
            const double var = a[0] * a[0] * p00 + 2.0 * a[0] * a[1] * p01 + a[1] * a[1] * p11;
            best.offer(obs.offset(f) - am, var);
        }
    }
    else
    {
        for (std::size_t f = obs.faceBegin(j); f < obs.faceBegin(j + 1); ++f)
        {
            const double *a = obs.normal(f);
            double am = 0.0, var = 0.0;
            for (unsigned r = 0; r < d; ++r)
            {
                am += a[r] * mu[r];
                double pa = 0.0;
                for (unsigned c = 0; c < d; ++c)
                    pa += P[r + c * d] * a[c];
                var += a[r] * pa;
            }
            best.offer(obs.offset(f) - am, var);
        }
    }
    // A degenerate direction (var = 0) gives t = +-inf, i.e. probability 1 or 0 for the face.
    return best.any ? SmallestMargin::value(best.margin, best.var) : std::numeric_limits<double>::infinity();
}

bool ChanceChecker::isValidSegment(const WorkspaceSegment &segment) const
{
    const unsigned d = obstacles_->dimension();
    const auto n = static_cast<Eigen::Index>(d);
    if (segment.cross.rows() != n || segment.cross.cols() != n)
        throw std::invalid_argument("segment cross covariance of " + std::to_string(segment.cross.rows()) + " x " +
                                    std::to_string(segment.cross.cols()) + " in a workspace of dimension " +
                                    std::to_string(d));
    return isValidBelief(segment.from, d) && isValidBelief(segment.to, d) && segment.cross.allFinite();
}

namespace
{
/// The two ends' projections on one face: standardised margins t = (b - a^T mu) / sigma and the
/// correlation of the two projections.
struct FaceEnds
{
    double t1, t2, rho;
};

/// t = margin / sqrt(var); a degenerate direction (var = 0) gives t = +-inf (probability 1 or 0).
double standardised(double margin, double var)
{
    if (var > 0.0)
        return margin / std::sqrt(var);
    return margin >= 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

FaceEnds faceEnds(const geometry::ObstacleSet &obs, std::size_t f, const WorkspaceSegment &segment)
{
    const unsigned d = obs.dimension();
    const double *mu1 = segment.from.mean.data(), *mu2 = segment.to.mean.data();
    const double *P1 = segment.from.P.data(), *P2 = segment.to.P.data(), *C = segment.cross.data();
    const double *a = obs.normal(f);
    double am1 = 0.0, am2 = 0.0, v1 = 0.0, v2 = 0.0, c12 = 0.0;
    for (unsigned r = 0; r < d; ++r)
    {
        am1 += a[r] * mu1[r];
        am2 += a[r] * mu2[r];
        double pa1 = 0.0, pa2 = 0.0, ca = 0.0;
        for (unsigned c = 0; c < d; ++c)
        {
            pa1 += P1[r + c * d] * a[c];
            pa2 += P2[r + c * d] * a[c];
            ca += C[r + c * d] * a[c];
        }
        v1 += a[r] * pa1;
        v2 += a[r] * pa2;
        c12 += a[r] * ca;
    }
    const double b = obs.offset(f);
    const double rho = v1 > 0.0 && v2 > 0.0 ? std::clamp(c12 / std::sqrt(v1 * v2), -1.0, 1.0) : 0.0;
    return {standardised(b - am1, v1), standardised(b - am2, v2), rho};
}
} // namespace

namespace
{
/// The face of part j whose larger standardised margin M = max(t1, t2) is smallest (\a best) and
/// that M; the part must have faces.
double bestFace(const geometry::ObstacleSet &obs, std::size_t j, const WorkspaceSegment &segment, FaceEnds &best)
{
    double bestM = std::numeric_limits<double>::infinity();
    for (std::size_t f = obs.faceBegin(j); f < obs.faceBegin(j + 1); ++f)
    {
        const FaceEnds e = faceEnds(obs, f, segment);
        const double M = std::max(e.t1, e.t2);
        if (M < bestM || f == obs.faceBegin(j))
        {
            bestM = M;
            best = e;
        }
    }
    return bestM;
}
} // namespace

double ChanceChecker::segmentPartBound(std::size_t j, const WorkspaceSegment &segment, SegmentPart part) const
{
    // Every face gives a sound bound (a segment with both ends beyond it misses the part); the
    // smallest is wanted. A face's value lies in [Phi(M), 2 Phi(M)], M = max(t1, t2): the face of
    // the smallest M gives the cheap ends of the part's value (Phi(M) below it: every face's value
    // is at least its own Phi(M); the union bound Phi(t1) + Phi(t2) above), and the tight value is
    // the smallest bivariate value (normalUnionBound()) of the faces whose M is within 1 of it.
    if (part != SegmentPart::Tight)
    {
        double unionBound = 1.0;
        const double lower = segmentPartEnds(j, segment, unionBound);
        return part == SegmentPart::Lower ? lower : unionBound;
    }
    const geometry::ObstacleSet &obs = *obstacles_;
    if (obs.faceBegin(j) == obs.faceBegin(j + 1))
        return 1.0;
    FaceEnds best{0.0, 0.0, 0.0};
    const double bestM = bestFace(obs, j, segment, best);
    double value = normalUnionBound(best.t1, best.t2, best.rho);
    for (std::size_t f = obs.faceBegin(j); f < obs.faceBegin(j + 1); ++f)
    {
        const FaceEnds e = faceEnds(obs, f, segment);
        const double M = std::max(e.t1, e.t2);
        if (M < bestM + 1.0 && !(e.t1 == best.t1 && e.t2 == best.t2))
            value = std::min(value, normalUnionBound(e.t1, e.t2, e.rho));
    }
    return value;
}

double ChanceChecker::segmentPartEnds(std::size_t j, const WorkspaceSegment &segment, double &unionBound) const
{
    const geometry::ObstacleSet &obs = *obstacles_;
    unionBound = 1.0;
    if (obs.faceBegin(j) == obs.faceBegin(j + 1))
        return 1.0;
    FaceEnds best{0.0, 0.0, 0.0};
    const double bestM = bestFace(obs, j, segment, best);
    unionBound = std::min(1.0, normalCdf(best.t1) + normalCdf(best.t2));
    return normalCdf(bestM);
}

double ChanceChecker::segmentBound(const WorkspaceSegment &segment) const
{
    if (!isValidSegment(segment))
        return 1.0;
    double sum = 0.0;
    for (std::size_t j = 0; j < obstacles_->size() && sum < 1.0; ++j)
        sum += segmentPartBound(j, segment, SegmentPart::Tight);
    return std::min(1.0, sum);
}

bool ChanceChecker::segmentWithinBudget(const WorkspaceSegment &segment, double budget) const
{
    if (!isValidSegment(segment))
        return false;
    // The cheap ends first: the parts' union bounds (never below the tight sum) within the budget
    // accept, their lower ends (never above it) beyond the budget refuse; only between the two is
    // the tight sum computed.
    double upper = 0.0, lower = 0.0;
    for (std::size_t j = 0; j < obstacles_->size() && lower <= budget; ++j)
    {
        double u = 1.0;
        lower += segmentPartEnds(j, segment, u);
        upper += u;
    }
    if (upper <= budget)
        return true;
    if (lower > budget)
        return false;
    double sum = 0.0;
    for (std::size_t j = 0; j < obstacles_->size(); ++j)
    {
        sum += segmentPartBound(j, segment, SegmentPart::Tight);
        if (!(sum <= budget))
            return false;
    }
    return std::min(1.0, sum) <= budget;
}

namespace
{
using Ptr = geometry::ObstacleSetPtr;

/// The checkers, one entry each; the first is the default.
const util::Registry<CheckerInfo> &registry()
{
    static const util::Registry<CheckerInfo> checkers(
        {{SumOfBoundsChecker::kName,
          "the union bound: the sum over the parts of each part's single-face Gaussian bound", true,
          [](Ptr obstacles, double delta, const CheckerOptions &options) -> ChanceCheckerPtr
          {
              if (obstacles && options.cullingMinParts > 0 && obstacles->size() >= options.cullingMinParts)
                  return std::make_shared<CulledSumOfBoundsChecker>(
                      std::move(obstacles), delta, options.cullingTailShare, options.cullingMinTailShare);
              return std::make_shared<SumOfBoundsChecker>(std::move(obstacles), delta);
          }},
         {BlackmoreChecker::kName, "Blackmore, Ono and Williams (2011): N times the largest part bound", true,
          [](Ptr obstacles, double delta, const CheckerOptions &) -> ChanceCheckerPtr
          { return std::make_shared<BlackmoreChecker>(std::move(obstacles), delta); }},
         {EllipsoidChecker::kName, "the tail mass outside the largest k-sigma ellipsoid that touches no obstacle", true,
          [](Ptr obstacles, double delta, const CheckerOptions &) -> ChanceCheckerPtr
          { return std::make_shared<EllipsoidChecker>(std::move(obstacles), delta); }},
         {MonteCarloChecker::kName, "sampled estimate with a Clopper-Pearson upper limit (the ground truth)", false,
          [](Ptr obstacles, double delta, const CheckerOptions &options) -> ChanceCheckerPtr
          {
              return std::make_shared<MonteCarloChecker>(std::move(obstacles), delta, options.monteCarloSamples,
                                                         options.monteCarloConfidence, options.seed);
          }}});
    return checkers;
}
} // namespace

const std::vector<CheckerInfo> &checkerRegistry()
{
    return registry().entries();
}

std::vector<std::string> checkerNames()
{
    return registry().names();
}

std::vector<std::string> boundCheckerNames()
{
    std::vector<std::string> names;
    for (const CheckerInfo &c : registry())
        if (c.isBound)
            names.push_back(c.name);
    return names;
}

const std::string &defaultCheckerName()
{
    return registry().defaultEntry().name;
}

ChanceCheckerPtr makeChecker(const std::string &name, geometry::ObstacleSetPtr obstacles, double delta,
                             const CheckerOptions &options)
{
    return registry().at(name, "checker").make(std::move(obstacles), delta, options);
}
} // namespace gbt::risk
