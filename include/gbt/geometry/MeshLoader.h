/// \file MeshLoader.h
/// \brief Loading obstacle meshes (OBJ, STL, PLY, COLLADA, glTF) into the workspace frame.
#pragma once

#include "gbt/geometry/MeshRepair.h"
#include "gbt/geometry/TriangleMesh.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief Where a mesh file goes in the workspace: x_W = T(translation) R(roll, pitch, yaw)
/// (scale * x_file), after the file's own node transforms.
struct MeshPlacement
{
    /// \brief Uniform scale (e.g. 0.01 for a file in centimetres); must be positive.
    double scale{1.0};
    /// \brief Translation in W (metres).
    Eigen::Vector3d translation{Eigen::Vector3d::Zero()};
    /// \brief Roll, pitch, yaw in radians (R = Rz(yaw) Ry(pitch) Rx(roll)).
    Eigen::Vector3d rotationRpy{Eigen::Vector3d::Zero()};
};

/// \brief Loads every triangle of every mesh of the file's node hierarchy, with node transforms
/// applied, placed by \a placement, and repaired by repairMesh(mesh, \a repair) (with
/// repair.enabled false: welded at 1e-9 of the diagonal only). Uses assimp; the formats are
/// those assimp reads (OBJ, STL, PLY, DAE, glTF 2 among them). Reading reports its progress to
/// repair.progress. \a report (if given) receives what the repair did.
/// \a filesRead (if given) receives every other file the reader opened besides \a path (a glTF's
/// buffers, an OBJ's material library), as the reader named them.
/// \throws MeshError for a missing or unreadable file, an unsupported format, a file without
/// triangles, or non-finite vertices.
TriangleMesh loadMesh(const std::string &path, const MeshPlacement &placement = {}, const RepairOptions &repair = {},
                      RepairReport *report = nullptr, std::vector<std::string> *filesRead = nullptr);

/// \brief The mesh reader and its version ("assimp 5.2.5"): a file read by another version may
/// give another mesh.
std::string meshReaderVersion();
} // namespace gbt::geometry
