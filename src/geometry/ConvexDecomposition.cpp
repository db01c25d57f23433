#include "gbt/geometry/ConvexDecomposition.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace gbt::geometry
{
// Defined in cgal/ConvexDecomposition3.cpp (the internal CGAL library).
std::vector<std::vector<Eigen::Vector3d>> convexDecompositionCgal(const TriangleMesh &mesh);
void convexHullCgal(const std::vector<Eigen::Vector3d> &points, std::vector<Eigen::Vector3d> &normals,
                    std::vector<double> &offsets, std::vector<Eigen::Vector3d> &vertices);

namespace
{
/// The hull of points with every face pushed out by eps; offsets are the largest n^T v over the
/// points, so every point satisfies every face whatever the rounding of the normals.
ConvexPolytope hullWithMargin(const std::vector<Eigen::Vector3d> &points, double eps)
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
        b[static_cast<Eigen::Index>(i)] = m + eps;
    }
    std::vector<Eigen::VectorXd> verts(vertices.begin(), vertices.end());
    return ConvexPolytope(std::move(N), std::move(b), std::move(verts));
}

} // namespace

ConvexPolytope convexHull3(const std::vector<Eigen::Vector3d> &points)
{
    return hullWithMargin(points, 0.0);
}

Decomposition decomposeMesh(const TriangleMesh &mesh, const DecompositionOptions &options)
{
    if (!(options.minThickness > 0.0))
        throw std::invalid_argument("decomposeMesh: minThickness must be positive");
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::Vector3d lo, hi;
    mesh.bounds(lo, hi);
    const double eps = 1e-9 * std::max(1.0, (hi - lo).norm());

    Decomposition out;
    for (const TriangleMesh &c : mesh.components())
    {
        ComponentReport report;
        report.triangles = c.triangles.size();
        report.closed = c.isClosed() && c.signedVolume() > 0.0;
        const std::size_t before = out.parts.size();
        bool done = false;
        if (report.closed)
        {
            try
            {
                for (const auto &pts : convexDecompositionCgal(c))
                {
                    try
                    {
                        out.parts.push_back(hullWithMargin(pts, eps));
                    }
                    catch (const std::invalid_argument &)
                    {
                        ++report.droppedSlivers; // flat part: zero volume, no probability mass
                    }
                }
                report.method = "exact";
                done = true;
            }
            catch (const std::exception &e)
            {
                out.parts.resize(before);
                report.droppedSlivers = 0;
                report.method = std::string("exact failed (") + e.what() + "), ";
            }
        }
        else
            report.method = "not closed, ";
        if (!done)
        {
            bool slabs = options.fallback == MeshFallback::Slabs;
            if (!slabs)
            {
                try
                {
                    out.parts.push_back(hullWithMargin(c.vertices, eps));
                    report.method += "hull";
                }
                catch (const std::invalid_argument &)
                {
                    slabs = true; // a planar component has no volume to hull
                    report.method += "planar, ";
                }
            }
            if (slabs)
            {
                report.method += "slabs";
                const double h = 0.5 * options.minThickness;
                for (const auto &t : c.triangles)
                {
                    const Eigen::Vector3d a = c.vertices[static_cast<std::size_t>(t[0])];
                    const Eigen::Vector3d b = c.vertices[static_cast<std::size_t>(t[1])];
                    const Eigen::Vector3d d = c.vertices[static_cast<std::size_t>(t[2])];
                    const Eigen::Vector3d cr = (b - a).cross(d - a);
                    if (!(cr.norm() > 0.0))
                    {
                        ++report.droppedSlivers; // a degenerate triangle has no area
                        continue;
                    }
                    const Eigen::Vector3d n = cr.normalized();
                    out.parts.push_back(
                        hullWithMargin({a + h * n, b + h * n, d + h * n, a - h * n, b - h * n, d - h * n}, eps));
                }
            }
        }
        report.parts = out.parts.size() - before;
        out.components.push_back(report);
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}
} // namespace gbt::geometry
