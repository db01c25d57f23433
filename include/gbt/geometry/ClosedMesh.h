/// \file ClosedMesh.h
/// \brief A closed obstacle mesh kept as its raw surface (the exact solid behind its convex parts).
#pragma once

#include "gbt/geometry/TriangleMesh.h"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace gbt::geometry
{
/// \brief A closed obstacle mesh component kept as its raw surface (W frame, not inflated): the
/// exact solid for the ground truth and the ellipsoid checker. The obstacle is every point within
/// \a inflation (the robot radius) of the solid the surface encloses.
class ClosedMesh
{
public:
    /// \brief The solid bounded by \a surface (closed and consistently oriented, either
    /// orientation) grown by \a inflation >= 0; \a parts are the indices (into the ObstacleSet) of
    /// the convex parts decomposed from it, which this mesh replaces where the exact solid is used.
    /// \throws std::invalid_argument if the surface is not closed or the inflation is negative.
    ClosedMesh(TriangleMesh surface, double inflation, std::vector<std::size_t> parts);
    /// \brief The raw surface in W.
    const TriangleMesh &surface() const { return surface_; }
    /// \brief The inflation radius r (metres).
    double inflation() const { return inflation_; }
    /// \brief Indices of the convex parts it replaces.
    const std::vector<std::size_t> &parts() const { return parts_; }
    /// \brief True if x_W (3 values) lies inside the surface (generalised winding number >= 1/2).
    bool solidContains(const double *x_W) const;
    /// \brief True if x_W lies in the solid or within the inflation radius of its surface.
    bool contains(const double *x_W) const;

private:
    TriangleMesh surface_;
    double inflation_;
    std::vector<std::size_t> parts_;
    Eigen::Vector3d lower_, upper_; // bounds of the surface grown by the inflation
};
} // namespace gbt::geometry
