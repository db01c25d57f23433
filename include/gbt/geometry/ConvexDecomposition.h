/// \file ConvexDecomposition.h
/// \brief Convex decomposition of obstacle meshes (CGAL, kept out of this header).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"
#include "gbt/util/Progress.h"

#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief What to do with a component that is not a closed, consistently oriented 2-manifold
/// (after repair: see MeshRepair.h).
enum class MeshFallback
{
    /// \brief Its convex hull (one part; contains the component, but also fills whatever free
    /// space it encloses: only when asked for).
    Hull,
    /// \brief The thin-shell cover of its surface (default): slabs of total thickness
    /// minThickness around the surface, one per maximal convex patch of coplanar adjacent
    /// triangles (at most one per triangle). Contains every triangle; free space stays free.
    Slabs
};

/// \brief Options of decomposeMesh(). Defaults in one place; the scene's mesh keys and the
/// `gbt decompose` flags set them.
struct DecompositionOptions
{
    /// \brief Cover of open components (scene key `fallback`: `slabs` or `hull`).
    MeshFallback fallback{MeshFallback::Slabs};
    /// \brief Total thickness of a shell slab (metres, > 0; scene key `thickness`): the surface
    /// is grown by half of it on each side.
    double minThickness{0.1};
    /// \brief Closed components of more triangles are covered by solidCover() instead of the
    /// exact decomposition (scene key `max_exact_faces`; CGAL takes seconds to minutes per 10^3).
    std::size_t maxExactFaces{1000};
    /// \brief Wall-clock budget (seconds, scene key `exact_seconds`) for exact decompositions of
    /// one mesh: a closed component whose turn comes after it is spent gets solidCover() (the
    /// choice then depends on the machine's speed; it is reported per component).
    double exactSeconds{30.0};
    /// \brief Cells along the longest side of a component for solidCover() (scene key
    /// `cover_resolution`): the cover exceeds the solid by at most sqrt(3) side / resolution.
    std::size_t coverResolution{64};
    /// \brief Extra outward offset of every part (metres, >= 0), e.g. the displacement of a
    /// repair (RepairReport::maxDisplacement), so parts cover the surface before repair.
    double margin{0.0};
    /// \brief Worker threads (0: one per core). The output does not depend on it, except for
    /// the choices made by the exactSeconds budget.
    unsigned threads{0};
    /// \brief Receives progress lines (triangles of finished components, ETA; null: none).
    util::ProgressSink progress;
};

/// \brief What was done with one connected component.
struct ComponentReport
{
    /// \brief Triangles of the component.
    std::size_t triangles{0};
    /// \brief Closed, consistently oriented 2-manifold.
    bool closed{false};
    /// \brief "exact" (CGAL Nef convex_decomposition_3), "convex" (the solid is its hull),
    /// "cover" (solidCover(), with the reason), "slabs" (shell) or "hull", with the reason when
    /// an exact decomposition was not possible.
    std::string method;
    /// \brief Convex parts produced.
    std::size_t parts{0};
    /// \brief Zero-volume parts dropped (measure zero: no probability mass is lost).
    std::size_t droppedSlivers{0};
};

/// \brief The convex parts of a mesh and a report per component.
struct Decomposition
{
    /// \brief Convex parts whose union contains the mesh's solid (closed components) or surface.
    std::vector<ConvexPolytope> parts;
    /// \brief One report per connected component.
    std::vector<ComponentReport> components;
    /// \brief Wall-clock seconds.
    double seconds{0.0};
};

/// \brief Decomposes each connected component (components in parallel, output in component
/// order): closed ones (outward oriented) into their hull if convex, exactly into convex parts
/// (CGAL's Nef_polyhedron_3 + convex_decomposition_3) within maxExactFaces and exactSeconds, and
/// by solidCover() beyond them or when CGAL fails; open ones by the chosen fallback (the shell
/// by default). Every part is grown by max(margin, 1e-9 of the mesh size) (ConvexPolytope::inflated(),
/// the cover's boxes as boxes), so rounding the exact parts to doubles never shrinks them. Repair
/// the mesh first (repairMesh(), as loadMesh() does) so cracked or double-sided solids are closed.
Decomposition decomposeMesh(const TriangleMesh &mesh, const DecompositionOptions &options = {});

/// \brief The convex hull of points in 3D as a ConvexPolytope (CGAL convex_hull_3).
/// \throws std::invalid_argument if the points span no volume.
ConvexPolytope convexHull3(const std::vector<Eigen::Vector3d> &points);
} // namespace gbt::geometry
