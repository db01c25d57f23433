#include "gbt/geometry/FootprintPartition.h"

#include "cgal/FootprintCgal.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gbt::geometry
{
std::string FootprintReport::summary() const
{
    std::ostringstream s;
    s << triangles << " triangles (" << edgeOn << " edge-on thickened, " << covered << " edge-on in closed solids, "
      << points << " points) -> " << polygons << " polygons, " << holes << " holes, area " << area << " m^2, " << parts
      << " convex parts";
    return s.str();
}

ConvexPolytope coveringConvexPolygon(const std::vector<Eigen::Vector2d> &polygon, double margin)
{
    std::vector<Eigen::Vector2d> normals;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        const Eigen::Vector2d e = polygon[(i + 1) % n] - polygon[i];
        if (!(e.norm() > 0.0))
            continue;
        const Eigen::Vector2d a = Eigen::Vector2d(e.y(), -e.x()).normalized(); // outward (counter-clockwise)
        bool seen = false;
        for (const auto &u : normals)
            seen = seen || (u - a).norm() < 1e-12;
        if (!seen)
            normals.push_back(a);
    }
    double area = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        area += polygon[i].x() * polygon[(i + 1) % n].y() - polygon[(i + 1) % n].x() * polygon[i].y();
    if (normals.size() < 3 || !(area > 0.0))
        throw std::invalid_argument("convex polygon has no area");
    Eigen::MatrixXd N(normals.size(), 2);
    Eigen::VectorXd b(normals.size());
    for (std::size_t i = 0; i < normals.size(); ++i)
    {
        double m = -std::numeric_limits<double>::infinity();
        for (const auto &p : polygon)
            m = std::max(m, normals[i].dot(p));
        N.row(static_cast<Eigen::Index>(i)) = normals[i].transpose();
        b[static_cast<Eigen::Index>(i)] = m;
    }
    // The polygon's corners lie on its faces; the margin moves both (the vertices and the box are
    // recomputed from the pushed faces, see ConvexPolytope::inflated()).
    std::vector<Eigen::VectorXd> vertices(polygon.begin(), polygon.end());
    return ConvexPolytope(std::move(N), std::move(b), std::move(vertices)).inflated(margin);
}

Footprint footprintPartition(const TriangleMesh &mesh, const FootprintOptions &options)
{
    if (!(options.minThickness > 0.0) || !std::isfinite(options.minThickness))
        throw std::invalid_argument("footprintPartition: minThickness must be positive");
    const auto t0 = std::chrono::steady_clock::now();
    // A closed solid's footprint is the union of the projections of its faces that are not seen
    // edge-on (a vertical line through the footprint meets the surface in such a face, except
    // on a set of measure zero, and the union is closed), so its walls need no thickening.
    std::vector<std::array<Eigen::Vector2d, 3>> triangles;
    std::vector<char> dropEdgeOn;
    for (const TriangleMesh &c : mesh.components())
    {
        const char closed = c.isClosed() ? 1 : 0;
        for (const auto &t : c.triangles)
        {
            std::array<Eigen::Vector2d, 3> p;
            for (std::size_t k = 0; k < 3; ++k)
                p[k] = c.vertices[static_cast<std::size_t>(t[k])].head<2>();
            triangles.push_back(p);
            dropEdgeOn.push_back(closed);
        }
    }
    const FootprintCgal exact = footprintUnionPartitionCgal(triangles, dropEdgeOn, options.minThickness);

    Eigen::Vector3d lo, hi;
    mesh.bounds(lo, hi);
    const double eps = 1e-9 * std::max(1.0, (hi - lo).head<2>().norm() + options.minThickness);
    Footprint out;
    for (const auto &part : exact.parts)
        out.parts.push_back(coveringConvexPolygon(part, eps));
    out.report.triangles = mesh.triangles.size();
    out.report.edgeOn = exact.edgeOn;
    out.report.covered = exact.covered;
    out.report.points = exact.points;
    out.report.polygons = exact.polygons;
    out.report.holes = exact.holes;
    out.report.area = exact.area;
    out.report.parts = out.parts.size();
    if (out.parts.empty())
        throw std::invalid_argument("the mesh's footprint has no area (every triangle projects to a point)");
    out.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}
} // namespace gbt::geometry
