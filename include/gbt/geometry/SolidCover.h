/// \file SolidCover.h
/// \brief A fast sound cover of a closed solid by axis-aligned boxes (voxels of its surface and
/// of its interior, merged), for components too large for an exact convex decomposition.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <cstddef>
#include <vector>

namespace gbt::geometry
{
/// \brief Options of solidCover().
struct SolidCoverOptions
{
    /// \brief Cells along the longest side of the bounding box (>= 1). The cover exceeds the
    /// solid by at most one cell diagonal, sqrt(3) * longest side / resolution.
    std::size_t resolution{64};
    /// \brief Every box face is pushed out by this much (metres, >= 0).
    double margin{0.0};
};

/// \brief Boxes (3D ConvexPolytopes, W frame) whose union contains the solid bounded by the closed
/// surface \a surface (and the surface itself). A grid of cubic cells covers the bounding box
/// plus one cell on each side; cells that a triangle may touch (a conservative separating-axis
/// test) are "surface" cells; the other cells lie wholly inside or wholly outside the solid, and
/// those connected through faces to the grid's border are outside (a flood fill, no point-in-solid
/// test needed). Surface cells and the cells the flood fill did not reach (interior, and any
/// enclosed cavity: an over-approximation) are merged greedily into boxes. The surface need not
/// be free of self-intersections. \throws std::invalid_argument on an empty surface or a
/// resolution of 0.
std::vector<ConvexPolytope> solidCover(const TriangleMesh &surface, const SolidCoverOptions &options = {});
} // namespace gbt::geometry
