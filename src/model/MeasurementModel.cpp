#include "gbt/model/MeasurementModel.h"

#include "gbt/model/LinearSystem.h"
#include "gbt/util/Normal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gbt::model
{
namespace
{
/// True if the box x +- h (per axis) lies in the region (for a box), or the disc/ball of radius
/// rho around x does (polygon, ball).
bool holds(const geometry::Region &region, const double *x, const double *h, double rho, unsigned d)
{
    switch (region.kind)
    {
    case geometry::Region::Kind::Box:
        for (unsigned i = 0; i < d; ++i)
            if (x[i] - h[i] < region.min[i] || x[i] + h[i] > region.max[i])
                return false;
        return true;
    case geometry::Region::Kind::Ball:
    {
        double s = 0.0;
        for (unsigned i = 0; i < d; ++i)
            s += (x[i] - region.center[i]) * (x[i] - region.center[i]);
        return std::sqrt(s) + rho <= region.radius;
    }
    case geometry::Region::Kind::Polygon:
    {
        if (!region.contains(x))
            return false;
        const auto &v = region.vertices;
        for (std::size_t i = 0; i < v.size(); ++i)
        {
            const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()], p(x[0], x[1]);
            const Eigen::Vector2d ab = b - a;
            const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            if ((a + t * ab - p).norm() < rho)
                return false;
        }
        return true;
    }
    }
    return false;
}

/// P(a^T x <= b) for the scalar a^T x ~ N(am, var): 1 or 0 for a degenerate direction.
double below(double b, double am, double var)
{
    return var > 0.0 ? util::normalCdf((b - am) / std::sqrt(var)) : (am <= b ? 1.0 : 0.0);
}

/// P(a^T x > b) for the scalar a^T x ~ N(am, var), taken in the tail itself (not 1 - P(a^T x <= b),
/// which rounds a tail below 1.1e-16 to 0): 0 or 1 for a degenerate direction.
double above(double b, double am, double var)
{
    return var > 0.0 ? util::normalCdf((am - b) / std::sqrt(var)) : (am > b ? 1.0 : 0.0);
}

/// Union bound on P(x outside the polytope) for x ~ N(x, P): sum over the faces of P(a^T x > b).
double outsideTail(const geometry::ConvexPolytope &c, const double *x, const double *P, unsigned d)
{
    double sum = 0.0;
    for (unsigned f = 0; f < c.numFaces(); ++f)
    {
        double am = 0.0, var = 0.0;
        for (unsigned r = 0; r < d; ++r)
        {
            const double ar = c.normals()(f, r);
            am += ar * x[r];
            for (unsigned q = 0; q < d; ++q)
                var += ar * P[r + q * d] * c.normals()(f, q);
        }
        sum += above(c.offsets()[f], am, var);
    }
    return sum;
}

/// P(x inside the region) <= P(x inside its bounding box) <= the smallest face term of the box.
double insideBound(const geometry::Region &region, const double *x, const double *P, unsigned d)
{
    Eigen::VectorXd lo, hi;
    region.bounds(lo, hi);
    double best = 1.0;
    for (unsigned i = 0; i < d; ++i)
    {
        const double var = P[i * (d + 1)];
        best = std::min({best, below(hi[i], x[i], var), below(-lo[i], -x[i], var)});
    }
    return best;
}

double distanceToBoundary(const std::vector<Eigen::Vector2d> &v, const double *x)
{
    const Eigen::Vector2d p(x[0], x[1]);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < v.size(); ++i)
    {
        const Eigen::Vector2d a = v[i], ab = v[(i + 1) % v.size()] - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
}
} // namespace

void validateNoise(const Eigen::MatrixXd &R)
{
    if (R.rows() == 0 || R.rows() != R.cols())
        throw std::invalid_argument("noise R: expected a non-empty square matrix, got " + std::to_string(R.rows()) +
                                    "x" + std::to_string(R.cols()));
    if (!R.allFinite())
        throw std::invalid_argument("noise R: has a non-finite entry");
    if (R.rows() == 1 && !(R(0, 0) > 0.0))
    {
        std::ostringstream got;
        got << R(0, 0);
        throw std::invalid_argument("noise R: a scalar noise must be positive (got " + got.str() + ")");
    }
    if (!isSymmetricPositiveDefinite(R))
        throw std::invalid_argument("noise R: not symmetric positive definite");
}

MeasurementModel::MeasurementModel(std::vector<MeasurementRegion> regions, double marginSigmas)
  : regions_(std::move(regions)), margin_(marginSigmas)
{
    if (!(margin_ >= 0.0) || !std::isfinite(margin_))
        throw std::invalid_argument("MeasurementModel: the margin must be a non-negative number of sigmas");
    for (std::size_t k = 0; k < regions_.size(); ++k)
    {
        const MeasurementRegion &r = regions_[k];
        try
        {
            r.region.validate();
            validateNoise(r.R);
        }
        catch (const std::invalid_argument &e)
        {
            throw std::invalid_argument("MeasurementModel: region " + std::to_string(k) + ": " + e.what());
        }
        const geometry::Region &g = r.region;
        switch (g.kind)
        {
        case geometry::Region::Kind::Box:
            inner_.push_back(geometry::ConvexPolytope::box(g.min, g.max));
            break;
        case geometry::Region::Kind::Ball:
            inner_.push_back(geometry::ConvexPolytope::inscribedInBall(g.center, g.radius));
            break;
        case geometry::Region::Kind::Polygon:
            inner_.push_back(geometry::isConvexPolygon(g.vertices) ? geometry::ConvexPolytope::convexPolygon(g.vertices)
                                                                   : geometry::ConvexPolytope());
            break;
        }
    }
}

double MeasurementModel::missBound(int k, const double *x_W, const double *P_W, unsigned d) const
{
    if (k < 0 || static_cast<std::size_t>(k) >= regions_.size())
        throw std::out_of_range("MeasurementModel::missBound: no region " + std::to_string(k));
    const MeasurementRegion &own = regions_[static_cast<std::size_t>(k)];
    if (!own.region.contains(x_W))
        return 1.0;
    const geometry::ConvexPolytope &inner = inner_[static_cast<std::size_t>(k)];
    double sum = 0.0;
    if (inner.numFaces() > 0)
        sum = outsideTail(inner, x_W, P_W, d);
    else
    {
        // Non-convex polygon: the polytope inscribed in the largest disc around x_W inside it.
        const double r = distanceToBoundary(own.region.vertices, x_W);
        if (!(r > 0.0))
            return 1.0;
        sum = outsideTail(geometry::ConvexPolytope::inscribedInBall(Eigen::Vector2d(x_W[0], x_W[1]), r), x_W, P_W, d);
    }
    const double trace = own.R.trace();
    for (const auto &other : regions_)
        if (&other != &own && other.R.trace() <= trace && other.R != own.R)
            sum += insideBound(other.region, x_W, P_W, d);
    return std::min(1.0, sum);
}

const Eigen::MatrixXd *MeasurementModel::noiseAt(const double *x_W) const
{
    const Eigen::MatrixXd *best = nullptr;
    double bestTrace = 0.0;
    for (const auto &r : regions_)
        if (r.region.contains(x_W))
        {
            const double tr = r.R.trace();
            if (best == nullptr || tr < bestTrace)
            {
                best = &r.R;
                bestTrace = tr;
            }
        }
    return best;
}

const Eigen::MatrixXd *MeasurementModel::noiseAt(const double *x_W, const double *P_W, unsigned d) const
{
    const int k = regionAt(x_W, P_W, d);
    return k < 0 ? nullptr : &regions_[static_cast<std::size_t>(k)].R;
}

int MeasurementModel::regionAt(const double *x_W, const double *P_W, unsigned d) const
{
    if (regions_.empty())
        return -1;
    double h[3] = {0.0, 0.0, 0.0}, trace = 0.0;
    for (unsigned i = 0; i < d && i < 3; ++i)
    {
        const double v = std::max(0.0, P_W[i * (d + 1)]);
        h[i] = margin_ * std::sqrt(v);
        trace += v;
    }
    const double rho = margin_ * std::sqrt(trace);
    int best = -1;
    double bestTrace = 0.0;
    for (std::size_t k = 0; k < regions_.size(); ++k)
    {
        const auto &r = regions_[k];
        if (margin_ == 0.0 ? r.region.contains(x_W) : holds(r.region, x_W, h, rho, d))
        {
            const double tr = r.R.trace();
            if (best < 0 || tr < bestTrace)
            {
                best = static_cast<int>(k);
                bestTrace = tr;
            }
        }
    }
    return best;
}
} // namespace gbt::model
