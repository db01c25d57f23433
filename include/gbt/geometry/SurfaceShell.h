/// \file SurfaceShell.h
/// \brief The thin-shell cover of a surface: convex slabs around maximal convex patches of
/// coplanar adjacent triangles (the default cover of open mesh components).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <cstddef>
#include <vector>

namespace gbt::geometry
{
/// \brief The shell of \a surface (W frame): triangles are grouped greedily into patches of
/// edge-adjacent coplanar triangles whose union stays convex (at most 256 per patch), and each
/// patch becomes the convex hull of its corners moved by +-thickness/2 along the patch normal,
/// grown by \a margin (ConvexPolytope::inflated()). Each slab contains its patch (the hull of a
/// set contains it, whatever the rounding of the convexity test), so the union contains the
/// surface and exceeds it by at most thickness/2 + margin across a face, and within the slab's box
/// grown by margin at its corners (sqrt(3) thickness/2 around a triangle of zero area, which
/// gets a box around its segment or point, counted in \a degenerate if given).
/// \throws std::invalid_argument if thickness is not positive.
std::vector<ConvexPolytope> surfaceShell(const TriangleMesh &surface, double thickness, double margin,
                                         std::size_t *degenerate = nullptr);

/// \brief The convex hull of 3D points grown by \a margin (CGAL convex_hull_3; offsets are
/// recomputed over the points so that rounding never excludes one): ConvexPolytope::inflated(),
/// every face pushed out by \a margin and cut by the points' bounding box grown by it, with the
/// vertices and the box of the grown polytope. It contains every point within \a margin of the
/// hull. \throws std::invalid_argument if the points span no volume.
ConvexPolytope hullWithMargin(const std::vector<Eigen::Vector3d> &points, double margin);
} // namespace gbt::geometry
