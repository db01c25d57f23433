/// \file FootprintPartition.h
/// \brief 2D mesh worlds: the footprint of a mesh on the workspace plane, united and partitioned
/// into convex polygons (CGAL, kept out of this header).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief Options of footprintPartition().
struct FootprintOptions
{
    /// \brief Width (metres, > 0) of the rectangle that replaces a triangle of an open component
    /// seen edge-on (a vertical wall projects to a segment, which has no area but must not be
    /// crossed).
    double minThickness{0.1};
};

/// \brief What footprintPartition() did.
struct FootprintReport
{
    /// \brief Triangles of the mesh.
    std::size_t triangles{0};
    /// \brief Triangles seen edge-on in open components, replaced by rectangles of width minThickness.
    std::size_t edgeOn{0};
    /// \brief Triangles seen edge-on in closed components (dropped: the other faces of the solid
    /// cover its footprint).
    std::size_t covered{0};
    /// \brief Triangles that project to a single point (no area, dropped).
    std::size_t points{0};
    /// \brief Connected polygons (with holes) of the united footprint.
    std::size_t polygons{0};
    /// \brief Holes of those polygons.
    std::size_t holes{0};
    /// \brief Area of the united footprint (m^2, computed exactly, rounded once).
    double area{0.0};
    /// \brief Convex parts produced.
    std::size_t parts{0};
    /// \brief Wall-clock seconds.
    double seconds{0.0};
    /// \brief One line for logs ("10 triangles -> 4 polygons, 0 holes, area 560 m^2, 5 parts").
    std::string summary() const;
};

/// \brief Convex parts covering the footprint of a mesh on the workspace plane, and the report.
struct Footprint
{
    /// \brief 2D convex parts (W frame: x, y) whose union contains the footprint.
    std::vector<ConvexPolytope> parts;
    /// \brief What was done.
    FootprintReport report;
};

/// \brief The footprint of \a mesh (already placed in W): every triangle projected onto the
/// workspace plane z = 0 (z dropped), all of them united exactly (CGAL Polygon_set_2, exact
/// kernel, holes kept) and the united polygons with holes partitioned into convex polygons
/// (constrained Delaunay triangulation merged into convex pieces). Parts are rounded to doubles
/// with their faces pushed out by 1e-9 of the mesh size, so they cover the exact union.
/// \throws std::invalid_argument if minThickness is not positive or the mesh has no area at all.
Footprint footprintPartition(const TriangleMesh &mesh, const FootprintOptions &options = {});

/// \brief A convex polygon (counter-clockwise, possibly with collinear or, after rounding, nearly
/// repeated vertices) as a ConvexPolytope that contains it grown by \a margin: its faces (offsets
/// the largest over all vertices, repeated normals merged) grown by ConvexPolytope::inflated().
/// \throws std::invalid_argument if the polygon has no area.
ConvexPolytope coveringConvexPolygon(const std::vector<Eigen::Vector2d> &polygon, double margin);
} // namespace gbt::geometry
