/// \file ConvexDecomposition.h
/// \brief Convex decomposition of obstacle meshes (CGAL, kept out of this header).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief What to do with a component that is not a closed, consistently oriented 2-manifold.
enum class MeshFallback
{
    /// \brief Its convex hull (one part; contains the component).
    Hull,
    /// \brief One prism per triangle, thickened by minThickness (contains every triangle).
    Slabs
};

/// \brief Options of decomposeMesh().
struct DecompositionOptions
{
    /// \brief Fallback for open or broken components (and when CGAL fails on a closed one).
    MeshFallback fallback{MeshFallback::Hull};
    /// \brief Total thickness of a slab (metres, > 0).
    double minThickness{0.1};
};

/// \brief What was done with one connected component.
struct ComponentReport
{
    /// \brief Triangles of the component.
    std::size_t triangles{0};
    /// \brief Closed, consistently oriented 2-manifold.
    bool closed{false};
    /// \brief "exact" (CGAL Nef convex_decomposition_3), "hull" or "slabs", with the reason
    /// when an exact decomposition was not possible.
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

/// \brief Decomposes each connected component: closed ones exactly into convex parts (CGAL's
/// Nef_polyhedron_3 + convex_decomposition_3), the others (and closed ones on which CGAL
/// fails) by the chosen fallback. Every part's faces are pushed out by 1e-9 of the mesh size,
/// so rounding the exact parts to doubles never shrinks them.
Decomposition decomposeMesh(const TriangleMesh &mesh, const DecompositionOptions &options = {});

/// \brief The convex hull of points in 3D as a ConvexPolytope (CGAL convex_hull_3).
/// \throws std::invalid_argument if the points span no volume.
ConvexPolytope convexHull3(const std::vector<Eigen::Vector3d> &points);
} // namespace gbt::geometry
