#include "gbt/model/MeasurementModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
} // namespace

MeasurementModel::MeasurementModel(std::vector<MeasurementRegion> regions, double marginSigmas)
  : regions_(std::move(regions)), margin_(marginSigmas)
{
    if (!(margin_ >= 0.0) || !std::isfinite(margin_))
        throw std::invalid_argument("MeasurementModel: the margin must be a non-negative number of sigmas");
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
    if (regions_.empty())
        return nullptr;
    if (margin_ == 0.0)
        return noiseAt(x_W);
    double h[3] = {0.0, 0.0, 0.0}, trace = 0.0;
    for (unsigned i = 0; i < d && i < 3; ++i)
    {
        const double v = std::max(0.0, P_W[i * (d + 1)]);
        h[i] = margin_ * std::sqrt(v);
        trace += v;
    }
    const double rho = margin_ * std::sqrt(trace);
    const Eigen::MatrixXd *best = nullptr;
    double bestTrace = 0.0;
    for (const auto &r : regions_)
        if (holds(r.region, x_W, h, rho, d))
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
} // namespace gbt::model
