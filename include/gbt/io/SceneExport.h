/// \file SceneExport.h
/// \brief 3D export of scenes, plans and convex parts as meshes (glTF 2, GLB, OBJ, PLY, STL,
/// COLLADA) for any 3D viewer; assimp is kept out of this header.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"
#include "gbt/io/Scene.h"
#include "gbt/problem/Plan.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gbt::io
{
/// \brief Options of writeSceneExport().
struct ExportOptions
{
    /// \brief Number of steps (spread evenly along the plan, first and last included) that get an
    /// uncertainty ellipsoid.
    unsigned ellipsoids{20};
    /// \brief Ellipsoid size in standard deviations: {x : (x - mu)^T P^-1 (x - mu) <= k^2} with
    /// P = Sigma + Lambda (position block, W frame).
    double sigmaScale{2.0};
    /// \brief Half-width of the path tube (m); 0 means 0.2% of the workspace diagonal.
    double pathRadius{0.0};
};

/// \brief A named, coloured triangle mesh of an export (W frame).
struct ExportMesh
{
    /// \brief Node and mesh name ("obstacle_0", "path", ...).
    std::string name;
    /// \brief Triangles in W (a 2D workspace is embedded at z = 0).
    geometry::TriangleMesh mesh;
    /// \brief RGBA colour in [0, 1] (alpha < 1: translucent).
    Eigen::Vector4d color{0.5, 0.5, 0.5, 1.0};
};

/// \brief The assimp export format for the extension of \a path ("gltf2", "glb2", "obj", "ply",
/// "stl", "collada"). \throws std::invalid_argument for another extension.
std::string exportFormat(const std::string &path);

/// \brief Writes named meshes, one node (with its own mesh and material) each, to \a path; the
/// format follows the extension: .gltf, .glb, .obj, .dae, or .ply and .stl (single-mesh formats:
/// every mesh is merged into one). Vertices stay in W (Z up); in glTF (.gltf, .glb, Y up by
/// definition) and COLLADA (.dae, written as Y_UP) the root node "gbt" rotates W into the file's
/// Y-up frame, (x, y, z) -> (x, z, -y). A colour's
/// alpha becomes the material's opacity (and the colour itself is written opaque, since exporters
/// multiply the two). Returns the files written: \a path first, then side files (.gltf: the
/// buffer <stem>.bin, .obj: the materials <stem>.mtl). \throws std::runtime_error if the file
/// cannot be written, std::invalid_argument for an unknown extension or no triangles at all.
std::vector<std::string> writeMeshes(const std::vector<ExportMesh> &meshes, const std::string &path);

/// \brief The boundary of a convex part as triangles: faces of a 3D polytope (vertices on each
/// face plane fanned around their centroid, outward), or a 2D polygon at z = 0.
geometry::TriangleMesh polytopeMesh(const geometry::ConvexPolytope &part);

/// \brief \a part cut by the box [lo, hi] (same dimension), or an empty polytope (no vertices)
/// if they do not overlap in a set of positive volume.
geometry::ConvexPolytope clipToBox(const geometry::ConvexPolytope &part, const Eigen::VectorXd &lo,
                                   const Eigen::VectorXd &hi);

/// \brief Writes a scene and (if \a plan is not null) a plan for a 3D viewer: one node per
/// obstacle (meshes as loaded, regions as their convex parts), per measurement region, the goal
/// (regions clipped to the workspace bounds, so that a region reaching far beyond them, such as a
/// measurement region "everywhere", stays in view), the start (its sigmaScale ellipsoid of
/// Sigma_0), the path of means as a tube and 2-sigma ellipsoids of P = Sigma + Lambda at a subset
/// of steps (see ExportOptions). Format by extension as in writeMeshes(); returns the files written.
std::vector<std::string> writeSceneExport(const Scene &scene, const problem::Plan *plan, const std::string &path,
                                          const ExportOptions &options = {});
} // namespace gbt::io
