/// \file ObstacleSet.h
/// \brief Obstacles as inflated convex parts (W frame), optionally with the closed meshes they came from.
#pragma once

#include "gbt/geometry/ClosedMesh.h"
#include "gbt/geometry/ConvexPolytope.h"

#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace gbt::geometry
{
class CollisionWorld;

/// \brief Obstacles as convex parts (already inflated by the robot radius), W frame, with their
/// faces stored flat for the hot loops; optionally with the raw closed meshes the parts came from.
class ObstacleSet
{
public:
    /// \brief Parts in W, each bounded; all of one dimension.
    explicit ObstacleSet(std::vector<ConvexPolytope> parts, unsigned dimension);
    /// \brief Parts as above plus closed meshes (3D only) whose solids the listed parts cover.
    /// \throws std::invalid_argument on a part index out of range or a closed mesh in 2D.
    ObstacleSet(std::vector<ConvexPolytope> parts, unsigned dimension, std::vector<ClosedMesh> closedMeshes);
    /// \brief Number of convex parts N.
    std::size_t size() const { return parts_.size(); }
    /// \brief Workspace dimension d.
    unsigned dimension() const { return d_; }
    /// \brief The parts.
    const std::vector<ConvexPolytope> &parts() const { return parts_; }
    /// \brief Index of the first face of part j in the flat arrays (faceBegin(N) = total faces).
    std::size_t faceBegin(std::size_t j) const { return faceBegin_[j]; }
    /// \brief Unit normal of face f (d values).
    const double *normal(std::size_t f) const { return normals_.data() + f * d_; }
    /// \brief Offset of face f.
    double offset(std::size_t f) const { return offsets_[f]; }
    /// \brief True if the point lies in some part.
    bool containsPoint(const double *x_W) const;
    /// \brief The closed meshes (empty unless given).
    const std::vector<ClosedMesh> &closedMeshes() const { return closedMeshes_; }
    /// \brief True if part j is replaced by a closed mesh's exact solid.
    bool coveredByClosedMesh(std::size_t j) const { return !covered_.empty() && covered_[j]; }
    /// \brief True if the point lies in the exact obstacle: in a part not covered by a closed
    /// mesh, or in a closed mesh's inflated solid (equals containsPoint() without closed meshes).
    bool insideObstacle(const double *x_W) const;

    /// \brief The parts in an FCL AABB tree (broadphase culling, segment tests), built on first use
    /// (thread-safe) and shared by every checker of this set.
    const CollisionWorld &world() const;
    /// \brief world() as a shared pointer (for owners that outlive this set's users).
    std::shared_ptr<const CollisionWorld> worldPtr() const;

private:
    std::vector<ConvexPolytope> parts_;
    std::vector<ClosedMesh> closedMeshes_;
    std::vector<char> covered_;
    mutable std::once_flag worldOnce_;
    mutable std::shared_ptr<const CollisionWorld> world_;
    unsigned d_;
    std::vector<std::size_t> faceBegin_;
    std::vector<double> normals_;
    std::vector<double> offsets_;
};
using ObstacleSetPtr = std::shared_ptr<const ObstacleSet>;
} // namespace gbt::geometry
