#include "gbt/geometry/SurfaceShell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>

namespace gbt::geometry
{
// Defined in cgal/ConvexDecomposition3.cpp (the internal CGAL library).
void convexHullCgal(const std::vector<Eigen::Vector3d> &points, std::vector<Eigen::Vector3d> &normals,
                    std::vector<double> &offsets, std::vector<Eigen::Vector3d> &vertices);

ConvexPolytope hullWithMargin(const std::vector<Eigen::Vector3d> &points, double margin)
{
    std::vector<Eigen::Vector3d> normals, vertices;
    std::vector<double> offsets;
    convexHullCgal(points, normals, offsets, vertices);
    // Merge coplanar triangles of the hull (same normal).
    std::vector<Eigen::Vector3d> unique;
    for (const auto &n : normals)
    {
        bool seen = false;
        for (const auto &u : unique)
            seen = seen || (u - n).norm() < 1e-12;
        if (!seen)
            unique.push_back(n);
    }
    Eigen::MatrixXd N(unique.size(), 3);
    Eigen::VectorXd b(unique.size());
    for (std::size_t i = 0; i < unique.size(); ++i)
    {
        N.row(static_cast<Eigen::Index>(i)) = unique[i].transpose();
        double m = -std::numeric_limits<double>::infinity();
        for (const auto &p : points)
            m = std::max(m, unique[i].dot(p));
        b[static_cast<Eigen::Index>(i)] = m;
    }
    std::vector<Eigen::VectorXd> verts(vertices.begin(), vertices.end());
    // The hull's faces pass through its vertices; the margin moves both (the vertices and the box
    // are recomputed from the pushed faces, see ConvexPolytope::inflated()).
    return ConvexPolytope(std::move(N), std::move(b), std::move(verts)).inflated(margin);
}

namespace
{
/// Indices of the convex hull of 2D points, counter-clockwise, without collinear points
/// (Andrew's monotone chain).
std::vector<std::size_t> hull2(const std::vector<Eigen::Vector2d> &p)
{
    std::vector<std::size_t> order(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(),
              [&p](std::size_t a, std::size_t b)
              { return p[a].x() < p[b].x() || (p[a].x() == p[b].x() && p[a].y() < p[b].y()); });
    if (p.size() < 3)
        return order;
    auto cross = [&p](std::size_t o, std::size_t a, std::size_t b)
    { return (p[a].x() - p[o].x()) * (p[b].y() - p[o].y()) - (p[a].y() - p[o].y()) * (p[b].x() - p[o].x()); };
    std::vector<std::size_t> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i : order)
    {
        while (k >= 2 && cross(h[k - 2], h[k - 1], i) <= 0.0)
            --k;
        h[k++] = i;
    }
    for (std::size_t r = order.size() - 1, t = k + 1; r > 0; --r)
    {
        const std::size_t i = order[r - 1];
        while (k >= t && cross(h[k - 2], h[k - 1], i) <= 0.0)
            --k;
        h[k++] = i;
    }
    h.resize(k - 1); // the last point repeats the first
    return h;
}

/// Area of a counter-clockwise polygon given by indices into \a p.
double area2(const std::vector<Eigen::Vector2d> &p, const std::vector<std::size_t> &poly)
{
    double a = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i)
    {
        const Eigen::Vector2d &x = p[poly[i]], &y = p[poly[(i + 1) % poly.size()]];
        a += x.x() * y.y() - y.x() * x.y();
    }
    return 0.5 * a;
}

/// The slab around a planar convex patch: the prism over the hull of its corners (plane basis
/// u, w, normal n = u x w), half-thickness h, grown by the margin. Every offset of the prism is
/// the largest over its corners, so the corners (and the patch) satisfy every face whatever the
/// rounding; built directly, without a 3D hull. The margin is ConvexPolytope::inflated(), which
/// recomputes the vertices and the box from the pushed faces.
ConvexPolytope slab(const std::vector<Eigen::Vector3d> &corners, const std::vector<Eigen::Vector2d> &flat,
                    const Eigen::Vector3d &u, const Eigen::Vector3d &w, const Eigen::Vector3d &n, double h,
                    double margin)
{
    const std::vector<std::size_t> hull = hull2(flat);
    std::vector<Eigen::Vector3d> normals{n, -n};
    for (std::size_t i = 0; i < hull.size(); ++i)
    {
        const Eigen::Vector2d e = flat[hull[(i + 1) % hull.size()]] - flat[hull[i]];
        const Eigen::Vector2d out = Eigen::Vector2d(e.y(), -e.x()).normalized();
        normals.push_back((out.x() * u + out.y() * w).normalized());
    }
    std::vector<Eigen::VectorXd> vertices;
    for (std::size_t i : hull)
    {
        vertices.emplace_back(Eigen::Vector3d(corners[i] + h * n));
        vertices.emplace_back(Eigen::Vector3d(corners[i] - h * n));
    }
    Eigen::MatrixXd N(normals.size(), 3);
    Eigen::VectorXd b(normals.size());
    for (std::size_t f = 0; f < normals.size(); ++f)
    {
        double m = -std::numeric_limits<double>::infinity();
        for (const auto &c : corners)
            m = std::max({m, normals[f].dot(c + h * n), normals[f].dot(c - h * n)});
        N.row(static_cast<Eigen::Index>(f)) = normals[f].transpose();
        b[static_cast<Eigen::Index>(f)] = m;
    }
    return ConvexPolytope(std::move(N), std::move(b), std::move(vertices)).inflated(margin);
}
} // namespace

std::vector<ConvexPolytope> surfaceShell(const TriangleMesh &surface, double thickness, double margin,
                                         std::size_t *degenerate)
{
    if (!(thickness > 0.0) || !std::isfinite(thickness))
        throw std::invalid_argument("surfaceShell: the thickness must be positive");
    const std::size_t T = surface.triangles.size();
    Eigen::Vector3d lo, hi;
    surface.bounds(lo, hi);
    const double planeTol = 1e-9 * std::max(1.0, (hi - lo).norm());
    auto corner = [&surface](std::size_t t, std::size_t k)
    { return surface.vertices[static_cast<std::size_t>(surface.triangles[t][k])]; };
    std::vector<Eigen::Vector3d> normal(T);
    std::vector<double> area(T);
    for (std::size_t t = 0; t < T; ++t)
    {
        const Eigen::Vector3d c = (corner(t, 1) - corner(t, 0)).cross(corner(t, 2) - corner(t, 0));
        area[t] = 0.5 * c.norm();
        normal[t] = area[t] > 0.0 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::Zero();
    }
    std::map<std::pair<int, int>, std::vector<std::size_t>> byEdge;
    for (std::size_t t = 0; t < T; ++t)
        for (std::size_t k = 0; k < 3; ++k)
        {
            const int a = surface.triangles[t][k], b = surface.triangles[t][(k + 1) % 3];
            byEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
        }
    constexpr std::size_t kMaxPatch = 256;
    std::vector<char> assigned(T, 0);
    std::vector<ConvexPolytope> out;
    std::size_t skipped = 0;
    const double h = 0.5 * thickness;
    for (std::size_t seed = 0; seed < T; ++seed)
    {
        if (assigned[seed])
            continue;
        assigned[seed] = 1;
        if (!(area[seed] > 0.0))
        {
            // A segment or a point: a prism of square section 2h around it.
            ++skipped;
            Eigen::Vector3d d = corner(seed, 1) - corner(seed, 0);
            if ((corner(seed, 2) - corner(seed, 0)).norm() > d.norm())
                d = corner(seed, 2) - corner(seed, 0);
            const Eigen::Vector3d u = d.norm() > 0.0 ? Eigen::Vector3d(d.unitOrthogonal()) : Eigen::Vector3d::UnitX();
            const Eigen::Vector3d w =
                d.norm() > 0.0 ? Eigen::Vector3d(d.normalized().cross(u)) : Eigen::Vector3d::UnitY();
            const Eigen::Vector3d z = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
            std::vector<Eigen::Vector3d> box;
            for (std::size_t k = 0; k < 3; ++k)
                for (int m = 0; m < 8; ++m)
                    box.push_back(corner(seed, k) +
                                  h * (((m & 1) != 0 ? 1.0 : -1.0) * u + ((m & 2) != 0 ? 1.0 : -1.0) * w +
                                       ((m & 4) != 0 ? 1.0 : -1.0) * z));
            out.push_back(hullWithMargin(box, margin));
            continue;
        }
        const Eigen::Vector3d n = normal[seed];
        const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
        const Eigen::Vector3d origin = corner(seed, 0);
        std::vector<Eigen::Vector2d> flat;
        std::vector<Eigen::Vector3d> corners;
        auto add = [&](std::size_t t)
        {
            for (std::size_t k = 0; k < 3; ++k)
            {
                corners.push_back(corner(t, k));
                flat.emplace_back((corner(t, k) - origin).dot(u), (corner(t, k) - origin).dot(w));
            }
        };
        add(seed);
        double patchArea = area[seed];
        std::deque<std::size_t> frontier{seed};
        std::size_t members = 1;
        while (!frontier.empty() && members < kMaxPatch)
        {
            const std::size_t t = frontier.front();
            frontier.pop_front();
            for (std::size_t k = 0; k < 3 && members < kMaxPatch; ++k)
            {
                const int a = surface.triangles[t][k], b = surface.triangles[t][(k + 1) % 3];
                for (std::size_t o : byEdge[{std::min(a, b), std::max(a, b)}])
                {
                    if (assigned[o] || !(area[o] > 0.0) || std::abs(normal[o].dot(n)) < 1.0 - 1e-12)
                        continue;
                    bool coplanar = true;
                    for (std::size_t q = 0; q < 3; ++q)
                        coplanar = coplanar && std::abs((corner(o, q) - origin).dot(n)) <= planeTol;
                    if (!coplanar)
                        continue;
                    std::vector<Eigen::Vector2d> test = flat;
                    for (std::size_t q = 0; q < 3; ++q)
                        test.emplace_back((corner(o, q) - origin).dot(u), (corner(o, q) - origin).dot(w));
                    const double merged = patchArea + area[o];
                    if (std::abs(area2(test, hull2(test)) - merged) > 1e-9 * merged)
                        continue; // the union would not be convex
                    assigned[o] = 1;
                    add(o);
                    patchArea = merged;
                    frontier.push_back(o);
                    ++members;
                    if (members >= kMaxPatch)
                        break;
                }
            }
        }
        out.push_back(slab(corners, flat, u, w, n, h, margin));
    }
    if (degenerate != nullptr)
        *degenerate = skipped;
    return out;
}
} // namespace gbt::geometry
