// CGAL Polygon Mesh Processing for the mesh repair (no Nef polyhedra here: see
// ConvexDecomposition3.cpp for those).
#include "MeshRepairCgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace gbt::geometry
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Eigen::Vector3d toEigen(const Point &p)
{
    return {p.x(), p.y(), p.z()};
}

/// Unnormalised normal of a triangle given by three points.
Eigen::Vector3d normalOf(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c)
{
    return (b - a).cross(c - a);
}
} // namespace

ComponentRepairCgal repairComponentCgal(const std::vector<Eigen::Vector3d> &points,
                                        const std::vector<std::array<int, 3>> &triangles, std::size_t maxHoleEdges,
                                        double maxHoleDiagonal)
{
    try
    {
        std::vector<Point> pts;
        pts.reserve(points.size());
        for (const auto &p : points)
            pts.emplace_back(p.x(), p.y(), p.z());
        std::vector<std::vector<std::size_t>> polys;
        polys.reserve(triangles.size());
        for (const auto &t : triangles)
            polys.push_back(
                {static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
        ComponentRepairCgal out;
        PMP::repair_polygon_soup(pts, polys);
        out.removed = triangles.size() - polys.size();

        // Normals before orienting, keyed by the sorted point positions of each triangle (the
        // points keep their coordinates; orient_polygon_soup only reverses or re-indexes).
        std::map<std::array<double, 9>, Eigen::Vector3d> before;
        std::vector<Eigen::Vector3d> start;
        for (const auto &p : pts)
            start.push_back(toEigen(p));
        auto key = [](const std::vector<Eigen::Vector3d> &at, const std::vector<std::size_t> &poly)
        {
            std::array<std::array<double, 3>, 3> c{};
            for (std::size_t k = 0; k < 3; ++k)
                c[k] = {at[poly[k]].x(), at[poly[k]].y(), at[poly[k]].z()};
            std::sort(c.begin(), c.end());
            return std::array<double, 9>{c[0][0], c[0][1], c[0][2], c[1][0], c[1][1],
                                         c[1][2], c[2][0], c[2][1], c[2][2]};
        };
        for (const auto &poly : polys)
            if (poly.size() == 3)
                before[key(start, poly)] = normalOf(start[poly[0]], start[poly[1]], start[poly[2]]);
        PMP::orient_polygon_soup(pts, polys);

        Mesh sm;
        PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
        out.stitched = PMP::stitch_borders(sm);

        std::vector<Mesh::Halfedge_index> cycles;
        PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
        for (const auto h : cycles)
        {
            CGAL::Bbox_3 box;
            std::size_t edges = 0;
            for (const auto e : CGAL::halfedges_around_face(h, sm))
            {
                box += sm.point(sm.target(e)).bbox();
                ++edges;
            }
            const double diagonal =
                std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                          CGAL::square(box.zmax() - box.zmin()));
            if (edges > maxHoleEdges || diagonal > maxHoleDiagonal)
                continue;
            std::vector<Mesh::Face_index> patch;
            PMP::triangulate_hole(sm, h, std::back_inserter(patch));
            if (!patch.empty())
            {
                ++out.holesFilled;
                out.holeTriangles += patch.size();
            }
        }

        if (CGAL::is_closed(sm) && CGAL::is_triangle_mesh(sm) && !PMP::does_self_intersect(sm) &&
            PMP::does_bound_a_volume(sm))
        {
            PMP::orient_to_bound_a_volume(sm);
            out.closed = true;
        }
        std::map<Mesh::Vertex_index, int> index;
        for (const auto v : sm.vertices())
        {
            index[v] = static_cast<int>(out.points.size());
            out.points.push_back(toEigen(sm.point(v)));
        }
        for (const auto f : sm.faces())
        {
            std::array<int, 3> t{};
            std::size_t k = 0;
            for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
            {
                if (k == 3)
                    throw std::runtime_error("a face of more than three vertices after repair");
                t[k++] = index.at(v);
            }
            if (k != 3)
                throw std::runtime_error("a face of fewer than three vertices after repair");
            out.triangles.push_back(t);
            const std::vector<std::size_t> poly{static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                                                static_cast<std::size_t>(t[2])};
            const auto it = before.find(key(out.points, poly));
            if (it != before.end() &&
                it->second.dot(normalOf(out.points[poly[0]], out.points[poly[1]], out.points[poly[2]])) < 0.0)
                ++out.flipped;
        }
        return out;
    }
    catch (const CGAL::Failure_exception &e)
    {
        throw std::runtime_error(std::string("CGAL failed: ") + e.what());
    }
}
} // namespace gbt::geometry
