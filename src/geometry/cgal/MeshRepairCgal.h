// Internal interface between the mesh repair (MeshRepair.cpp) and the CGAL Polygon Mesh
// Processing code in MeshRepair.cpp of this folder; plain types only, so that CGAL stays in its
// translation unit.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// Result of repairComponentCgal().
struct ComponentRepairCgal
{
    /// The repaired component (points may be repeated where orient_polygon_soup split a
    /// non-manifold vertex).
    std::vector<Eigen::Vector3d> points;
    std::vector<std::array<int, 3>> triangles;
    /// Triangles removed by repair_polygon_soup (degenerate or repeated).
    std::size_t removed{0};
    /// Triangles reversed, border edge pairs stitched, holes filled and triangles added.
    std::size_t flipped{0}, stitched{0}, holesFilled{0}, holeTriangles{0};
    /// Closed, bounding a volume, outward oriented.
    bool closed{false};
};

/// CGAL PMP on one connected component given as a triangle soup: repair_polygon_soup,
/// orient_polygon_soup, polygon_soup_to_polygon_mesh, stitch_borders, triangulate_hole for
/// holes with at most \a maxHoleEdges edges whose bounding-box diagonal is at most
/// \a maxHoleDiagonal, then is_closed / does_bound_a_volume / orient_to_bound_a_volume.
/// Throws std::runtime_error if CGAL fails.
ComponentRepairCgal repairComponentCgal(const std::vector<Eigen::Vector3d> &points,
                                        const std::vector<std::array<int, 3>> &triangles, std::size_t maxHoleEdges,
                                        double maxHoleDiagonal);
} // namespace gbt::geometry
