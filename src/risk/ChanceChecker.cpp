#include "gbt/risk/ChanceChecker.h"

#include "gbt/geometry/CollisionWorld.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/EllipsoidChecker.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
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

ObstacleSet::ObstacleSet(std::vector<geometry::ConvexPolytope> parts, unsigned dimension)
  : parts_(std::move(parts)), d_(dimension)
{
    if (d_ != 2 && d_ != 3)
        throw std::invalid_argument("ObstacleSet: workspace dimension must be 2 or 3");
    faceBegin_.reserve(parts_.size() + 1);
    faceBegin_.push_back(0);
    for (const auto &p : parts_)
    {
        if (p.dimension() != d_)
            throw std::invalid_argument("ObstacleSet: part of the wrong dimension");
        for (unsigned f = 0; f < p.numFaces(); ++f)
        {
            for (unsigned k = 0; k < d_; ++k)
                normals_.push_back(p.normals()(f, k));
            offsets_.push_back(p.offsets()[f]);
        }
        faceBegin_.push_back(offsets_.size());
    }
}

bool ObstacleSet::containsPoint(const double *x) const
{
    for (std::size_t j = 0; j < parts_.size(); ++j)
    {
        bool inside = true;
        for (std::size_t f = faceBegin_[j]; f < faceBegin_[j + 1] && inside; ++f)
        {
            const double *a = normal(f);
            double ax = 0.0;
            for (unsigned k = 0; k < d_; ++k)
                ax += a[k] * x[k];
            inside = ax <= offsets_[f];
        }
        if (inside)
            return true;
    }
    return false;
}

namespace
{
/// Squared distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double pointTriangleDistance2(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                              const Eigen::Vector3d &c)
{
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return ap.squaredNorm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3)
        return bp.squaredNorm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6)
        return cp.squaredNorm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}
} // namespace

ClosedMesh::ClosedMesh(geometry::TriangleMesh surface, double inflation, std::vector<std::size_t> parts)
  : surface_(std::move(surface)), inflation_(inflation), parts_(std::move(parts))
{
    if (!(inflation_ >= 0.0))
        throw std::invalid_argument("ClosedMesh: the inflation radius must be non-negative");
    if (surface_.triangles.empty() || !surface_.isClosed())
        throw std::invalid_argument("ClosedMesh: the surface is not a closed, consistently oriented mesh");
    surface_.bounds(lower_, upper_);
    lower_.array() -= inflation_;
    upper_.array() += inflation_;
}

bool ClosedMesh::solidContains(const double *x) const
{
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    if ((p.array() < lower_.array()).any() || (p.array() > upper_.array()).any())
        return false;
    // Generalised winding number (Jacobson et al. 2013): the sum of the triangles' signed solid
    // angles (Van Oosterom and Strackee) over 4 pi is +-1 inside a closed surface, 0 outside.
    double omega = 0.0;
    for (const auto &t : surface_.triangles)
    {
        const Eigen::Vector3d a = surface_.vertices[t[0]] - p, b = surface_.vertices[t[1]] - p,
                              c = surface_.vertices[t[2]] - p;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        const double num = a.dot(b.cross(c));
        const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        omega += 2.0 * std::atan2(num, den);
    }
    return std::abs(omega) >= 2.0 * M_PI;
}

bool ClosedMesh::contains(const double *x) const
{
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    if ((p.array() < lower_.array()).any() || (p.array() > upper_.array()).any())
        return false;
    if (inflation_ > 0.0)
    {
        const double r2 = inflation_ * inflation_;
        for (const auto &t : surface_.triangles)
            if (pointTriangleDistance2(p, surface_.vertices[t[0]], surface_.vertices[t[1]], surface_.vertices[t[2]]) <=
                r2)
                return true;
    }
    return solidContains(x);
}

ObstacleSet::ObstacleSet(std::vector<geometry::ConvexPolytope> parts, unsigned dimension,
                         std::vector<ClosedMesh> closedMeshes)
  : ObstacleSet(std::move(parts), dimension)
{
    if (!closedMeshes.empty() && d_ != 3)
        throw std::invalid_argument("ObstacleSet: closed meshes need a 3D workspace");
    closedMeshes_ = std::move(closedMeshes);
    covered_.assign(parts_.size(), 0);
    for (const auto &m : closedMeshes_)
        for (std::size_t j : m.parts())
        {
            if (j >= parts_.size())
                throw std::invalid_argument("ObstacleSet: closed mesh names part " + std::to_string(j) + " of only " +
                                            std::to_string(parts_.size()));
            covered_[j] = 1;
        }
}

bool ObstacleSet::insideObstacle(const double *x) const
{
    if (closedMeshes_.empty())
        return containsPoint(x);
    auto inPart = [&](std::size_t j)
    {
        for (std::size_t f = faceBegin_[j]; f < faceBegin_[j + 1]; ++f)
        {
            const double *a = normal(f);
            if (a[0] * x[0] + a[1] * x[1] + a[2] * x[2] > offsets_[f])
                return false;
        }
        return true;
    };
    for (std::size_t j = 0; j < parts_.size(); ++j)
        if (!covered_[j] && inPart(j))
            return true;
    // A closed mesh's inflated parts contain its solid grown by the radius, so the exact (and
    // costlier) test is needed only for points inside one of them.
    for (const auto &m : closedMeshes_)
        if (std::any_of(m.parts().begin(), m.parts().end(), inPart) && m.contains(x))
            return true;
    return false;
}

const geometry::CollisionWorld &ObstacleSet::world() const
{
    std::call_once(worldOnce_, [this]() { world_ = std::make_shared<const geometry::CollisionWorld>(parts_, d_); });
    return *world_;
}

std::shared_ptr<const geometry::CollisionWorld> ObstacleSet::worldPtr() const
{
    world();
    return world_;
}

ChanceChecker::ChanceChecker(ObstacleSetPtr obstacles, double delta) : obstacles_(std::move(obstacles)), delta_(delta)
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
    const ObstacleSet &obs = *obstacles_;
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

ChanceCheckerPtr makeChecker(const std::string &name, ObstacleSetPtr obstacles, double delta,
                             const CheckerOptions &options)
{
    if (name == "sum_of_bounds")
    {
        if (obstacles && options.cullingMinParts > 0 && obstacles->size() >= options.cullingMinParts)
            return std::make_shared<CulledSumOfBoundsChecker>(std::move(obstacles), delta, options.cullingTailShare,
                                                              options.cullingMinTailShare);
        return std::make_shared<SumOfBoundsChecker>(std::move(obstacles), delta);
    }
    if (name == "blackmore")
        return std::make_shared<BlackmoreChecker>(std::move(obstacles), delta);
    if (name == "ellipsoid")
        return std::make_shared<EllipsoidChecker>(std::move(obstacles), delta);
    if (name == "monte_carlo")
        return std::make_shared<MonteCarloChecker>(std::move(obstacles), delta, options.monteCarloSamples,
                                                   options.monteCarloConfidence, options.seed);
    throw std::invalid_argument("unknown checker '" + name +
                                "' (expected sum_of_bounds, blackmore, ellipsoid or monte_carlo)");
}
} // namespace gbt::risk
