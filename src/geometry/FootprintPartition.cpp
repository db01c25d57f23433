#include "gbt/geometry/FootprintPartition.h"

#include "cgal/FootprintCgal.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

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

namespace
{
/// The rectangle of \a points grown by \a margin, its sides along and across the direction of the
/// two points farthest apart (any direction if they all coincide).
ConvexPolytope coveringRectangle(const std::vector<Eigen::Vector2d> &points, double margin)
{
    Eigen::Vector2d along(1.0, 0.0);
    double longest = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = i + 1; j < points.size(); ++j)
            if ((points[j] - points[i]).norm() > longest)
            {
                longest = (points[j] - points[i]).norm();
                along = (points[j] - points[i]) / longest;
            }
    const Eigen::Vector2d across(-along.y(), along.x());
    Eigen::MatrixXd N(4, 2);
    N << along.transpose(), -along.transpose(), across.transpose(), -across.transpose();
    Eigen::VectorXd b = Eigen::VectorXd::Constant(4, -std::numeric_limits<double>::infinity());
    for (const auto &p : points)
        for (Eigen::Index f = 0; f < 4; ++f)
            b[f] = std::max(b[f], N.row(f).dot(p));
    b.array() += margin;
    // Counter-clockwise: (+along, -across), (+along, +across), (-along, +across), (-along, -across).
    std::vector<Eigen::VectorXd> vertices;
    for (const auto &[s, t] : {std::pair{1, -1}, std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}})
        vertices.emplace_back(Eigen::Vector2d((s > 0 ? b[0] : -b[1]) * along + (t > 0 ? b[2] : -b[3]) * across));
    return ConvexPolytope(std::move(N), std::move(b), std::move(vertices));
}

/// A part of the exact partition, rounded to doubles, as a polytope that covers it grown by
/// \a margin (> 0). A sliver of the exact union narrower than a double's rounding (between walls
/// whose rotated edges nearly coincide, say) can round to a polygon without area, which
/// coveringConvexPolygon() refuses: its rectangle grown by margin covers it instead.
ConvexPolytope coveringPart(const std::vector<Eigen::Vector2d> &part, double margin)
{
    try
    {
        return coveringConvexPolygon(part, margin);
    }
    catch (const std::invalid_argument &)
    {
        return coveringRectangle(part, margin);
    }
}
} // namespace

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
        out.parts.push_back(coveringPart(part, eps));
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
