/// \file ConvexPolytope.h
/// \brief Convex polytopes in halfspace form, the unit every chance bound works on.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gbt::geometry
{
/// \brief A bounded convex polytope P = {x in W : a_i^T x <= b_i for every face i} in the
/// workspace frame W, with unit normals a_i, its axis-aligned bounding box and its vertices.
class ConvexPolytope
{
public:
    /// \brief An empty polytope (no faces); only useful as a placeholder.
    ConvexPolytope() = default;
    /// \brief Builds from halfspaces and vertices; normals are normalised, offsets scaled alike.
    /// \throws std::invalid_argument on a zero normal, NaN, or mismatched dimensions.
    ConvexPolytope(Eigen::MatrixXd normals, Eigen::VectorXd offsets, std::vector<Eigen::VectorXd> vertices);

    /// \brief The box [lo, hi] (2D or 3D).
    static ConvexPolytope box(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi);
    /// \brief A convex polygon from its vertices (either orientation; collinear vertices allowed).
    /// \throws std::invalid_argument if the polygon is not convex or has zero area.
    static ConvexPolytope convexPolygon(const std::vector<Eigen::Vector2d> &vertices);
    /// \brief The polytope whose vertices all lie on the sphere of radius r around c, so that it
    /// is contained in the ball (an under-approximation, used for ball goals): a regular
    /// 16-gon in 2D, a cube cut by an octahedron (24 vertices on the sphere) in 3D.
    static ConvexPolytope inscribedInBall(const Eigen::VectorXd &c, double r);

    /// \brief Workspace dimension d.
    unsigned dimension() const { return static_cast<unsigned>(normals_.cols()); }
    /// \brief Number of faces.
    unsigned numFaces() const { return static_cast<unsigned>(normals_.rows()); }
    /// \brief Unit face normals, one row per face (W frame).
    const Eigen::MatrixXd &normals() const { return normals_; }
    /// \brief Face offsets b_i (W frame, metres).
    const Eigen::VectorXd &offsets() const { return offsets_; }
    /// \brief Vertices (W frame).
    const std::vector<Eigen::VectorXd> &vertices() const { return vertices_; }
    /// \brief Lower corner of the axis-aligned bounding box.
    const Eigen::VectorXd &lower() const { return lower_; }
    /// \brief Upper corner of the axis-aligned bounding box.
    const Eigen::VectorXd &upper() const { return upper_; }

    /// \brief True if x_W satisfies every face inequality (closed polytope).
    bool contains(const Eigen::Ref<const Eigen::VectorXd> &x_W) const;
    /// \brief Largest signed face distance max_i (a_i^T x - b_i): <= 0 inside, > 0 outside.
    double signedDistanceBound(const Eigen::Ref<const Eigen::VectorXd> &x_W) const;
    /// \brief This polytope grown by r: every offset b_i += r (normals are unit), cut by the
    /// bounding box grown by r (which removes the spikes of sharp corners). It contains the
    /// Minkowski sum with a ball of radius r, so inflating an obstacle over-approximates it.
    ConvexPolytope inflated(double r) const;

private:
    Eigen::MatrixXd normals_;
    Eigen::VectorXd offsets_;
    std::vector<Eigen::VectorXd> vertices_;
    Eigen::VectorXd lower_, upper_;
};

/// \brief Turns a region into convex polytopes covering it exactly: a box or convex polygon is one
/// part, a non-convex polygon is partitioned into convex polygons (CGAL), a ball becomes its
/// circumscribing polytope when \a overApproximate is true (obstacles) or its inscribed one when
/// false (goals). \throws std::invalid_argument (Region::validate()) if the region is malformed.
std::vector<ConvexPolytope> convexParts(const struct Region &region, bool overApproximate);
} // namespace gbt::geometry
