#include "gbt/geometry/ClosedMesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace gbt::geometry
{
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

ClosedMesh::ClosedMesh(TriangleMesh surface, double inflation, std::vector<std::size_t> parts)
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
} // namespace gbt::geometry
