/// \file MeshRepair.h
/// \brief Repair of imported meshes before they are classified (closed solid or open surface):
/// snapping and merging of near-duplicate points, T-junctions, degenerate and duplicate faces
/// (front/back pairs), orientation, border stitching and small holes (CGAL Polygon Mesh
/// Processing, kept out of this header).
#pragma once

#include "gbt/geometry/TriangleMesh.h"
#include "gbt/util/Progress.h"

#include <cstddef>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief Options of repairMesh().
struct RepairOptions
{
    /// \brief Repair at all (false: the mesh is only welded at 1e-9 of its diagonal).
    bool enabled{true};
    /// \brief Merge distance, relative to the bounding-box diagonal D of the whole mesh: a point
    /// within weldTolerance * D of an earlier kept point is merged into it, and a point within
    /// that distance of a border edge splits it (T-junction). Every point of the original surface stays within
    /// RepairReport::maxDisplacement of the repaired one (the parts are grown by it, so the cover stays sound).
    /// Default 1e-4: above the rounding of float exports (~1e-7 D) and the cracks CAD tessellations leave
    /// between faces (1 mm on a 10 m part is 6e-5 D), below the gaps between distinct features of a world
    /// (10 cm on a 1 km city; two solids closer than that are merged into one component).
    double weldTolerance{1e-4};
    /// \brief Holes are closed (adding material: an over-approximation) only if their border
    /// loop has at most this many edges...
    std::size_t maxHoleEdges{16};
    /// \brief ...and fits in a box whose diagonal is at most this fraction of D (default 1e-3:
    /// cracks and pinholes; a door or a narrow exit of a real world is much larger and stays open).
    double maxHoleSize{1e-3};
    /// \brief Receives progress lines (null: none).
    util::ProgressSink progress;
};

/// \brief What repairMesh() did to one connected component of the repaired mesh.
struct ComponentRepair
{
    /// \brief Points merged into a different point of the component (exact copies, which
    /// formats and importers make per face, are not counted).
    std::size_t mergedPoints{0};
    /// \brief Triangles that collapsed to a segment or a point (removed; see repairMesh()).
    std::size_t degenerate{0};
    /// \brief Triangles that repeated another one, with either orientation (removed).
    std::size_t duplicates{0};
    /// \brief Border edges split at a point lying on them (T-junctions).
    std::size_t tJunctions{0};
    /// \brief Triangles whose orientation was reversed (consistent orientation, outward normals).
    std::size_t flipped{0};
    /// \brief Border edge pairs stitched by CGAL (stitch_borders).
    std::size_t stitched{0};
    /// \brief Small holes closed (triangulate_hole) and the triangles added.
    std::size_t holesFilled{0}, holeTriangles{0};
    /// \brief Closed and consistently oriented after repair.
    bool closed{false};
    /// \brief Closed after repair but not before.
    bool closedByRepair{false};
    /// \brief One line ("3 points merged, 12 duplicates, 1 hole filled"; "none" if nothing was done).
    std::string summary() const;
};

/// \brief What repairMesh() did.
struct RepairReport
{
    /// \brief One entry per connected component of the repaired mesh, in the order of
    /// TriangleMesh::components().
    std::vector<ComponentRepair> components;
    /// \brief Merge distance (metres).
    double tolerance{0.0};
    /// \brief Largest distance (metres) from a point of the original surface to the repaired
    /// surface; parts covering the repaired surface grown by it cover the original one.
    double maxDisplacement{0.0};
    /// \brief Collapsed triangles kept apart as separate components with their original vertices
    /// (their snapped segment is no edge of the repaired surface).
    std::size_t isolatedSlivers{0};
    /// \brief Wall-clock seconds.
    double seconds{0.0};
};

/// \brief Repairs \a mesh in place: (1) merges each point into the first earlier kept point
/// within weldTolerance * D (a hash grid of that cell size finds them); (2) splits border edges at points within one
/// cell of them (T-junctions) and merges again; (3) removes triangles that collapsed (a collapsed triangle whose
/// segment is no edge of a kept triangle is kept apart, with its original vertices, as a component of its own, so no
/// surface is lost) and triangles repeating another (front/back pairs); then, per connected component that is not
/// already closed and consistently oriented, (4) CGAL PMP: repair_polygon_soup, orient_polygon_soup,
/// polygon_soup_to_polygon_mesh, stitch_borders, triangulate_hole for holes within maxHoleEdges and maxHoleSize, and,
/// if the result is closed and bounds a volume, orient_to_bound_a_volume (outward normals). Closed components with
/// inward normals are reversed. Every point of the original surface lies within RepairReport::maxDisplacement of the
/// repaired surface, and filled holes only add material. CGAL failures on a component leave it as it was after step
/// (3). \throws std::invalid_argument on a negative tolerance or hole size.
RepairReport repairMesh(TriangleMesh &mesh, const RepairOptions &options = {});
} // namespace gbt::geometry
