/// \file TriangleMesh.h
/// \brief Triangle meshes in the workspace frame, and their topology checks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief An indexed triangle mesh; vertices in the workspace frame W (metres).
struct TriangleMesh
{
    /// \brief Vertex positions in W.
    std::vector<Eigen::Vector3d> vertices;
    /// \brief Triangles as vertex indices (counter-clockwise seen from outside when closed).
    std::vector<std::array<int, 3>> triangles;

    /// \brief Merges vertices closer than \a tolerance, drops degenerate triangles and triangles
    /// that repeat another (with either orientation: COLLADA exports often hold both faces).
    void weld(double tolerance = 1e-9);
    /// \brief Splits into connected components (triangles sharing a vertex), ordered by their
    /// first triangle.
    std::vector<TriangleMesh> components() const;
    /// \brief The component (index into components()) of each vertex; -1 for a vertex no
    /// triangle uses.
    std::vector<int> componentLabels() const;
    /// \brief True if every edge is shared by exactly two triangles that use it in opposite
    /// directions (a closed, consistently oriented 2-manifold surface).
    bool isClosed() const;
    /// \brief Signed enclosed volume (divergence theorem; positive for outward orientation).
    double signedVolume() const;
    /// \brief Axis-aligned bounds of the vertices.
    void bounds(Eigen::Vector3d &lo, Eigen::Vector3d &hi) const;
};

/// \brief A mesh file that could not be used: names the file and the reason.
class MeshError : public std::runtime_error
{
public:
    /// \brief An error about \a file.
    MeshError(const std::string &file, const std::string &reason)
      : std::runtime_error(file + ": " + reason), file_(file), reason_(reason)
    {
    }
    /// \brief The file.
    const std::string &file() const { return file_; }
    /// \brief The reason, without the file.
    const std::string &reason() const { return reason_; }

private:
    std::string file_;
    std::string reason_;
};
} // namespace gbt::geometry
