/// \file Region.h
/// \brief A simple workspace region (box, polygon or ball) as written in a scene file.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gbt::geometry
{
/// \brief A region of the workspace W as the user wrote it: an axis-aligned box (2D or 3D),
/// a simple polygon (2D, any orientation, convex or not) or a ball.
struct Region
{
    /// \brief Which of the shapes below is meant.
    enum class Kind
    {
        Box,
        Polygon,
        Ball
    };
    /// \brief Shape of the region.
    Kind kind{Kind::Box};
    /// \brief Box corners in W (Kind::Box), each of workspace dimension.
    Eigen::VectorXd min, max;
    /// \brief Polygon vertices in W (Kind::Polygon), in order, without repeating the first.
    std::vector<Eigen::Vector2d> vertices;
    /// \brief Ball centre in W (Kind::Ball).
    Eigen::VectorXd center;
    /// \brief Ball radius (Kind::Ball).
    double radius{0.0};

    /// \brief An axis-aligned box [lo, hi]. \throws std::invalid_argument (see validate()) unless
    /// lo and hi have 2 or 3 finite entries each, as many of one as of the other, and lo <= hi.
    static Region box(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi);
    /// \brief A simple polygon with the given vertices (any orientation). \throws
    /// std::invalid_argument (see validate()) unless there are at least 3 vertices, all finite.
    static Region polygon(std::vector<Eigen::Vector2d> vertices);
    /// \brief A ball of radius r around c. \throws std::invalid_argument (see validate()) unless c
    /// has 2 or 3 finite entries and r is positive and finite.
    static Region ball(const Eigen::VectorXd &c, double r);

    /// \brief Checks the fields of the region's kind as the factories do (the fields are public, so
    /// a region edited after it was made is checked again where it is used: convexParts(),
    /// model::MeasurementModel). \throws std::invalid_argument with the shape, the field and the
    /// reason ("box: min[0] = nan is not a finite number").
    void validate() const;

    /// \brief Dimension of the workspace the region lives in (2 or 3).
    unsigned dimension() const;
    /// \brief True if the workspace point x_W (dimension() values) lies in the closed region.
    bool contains(const double *x_W) const;
    /// \brief Axis-aligned bounding box of the region.
    void bounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const;
    /// \brief Short human-readable description ("box [0,1]x[2,3]").
    std::string describe() const;
};

/// \brief Signed area of a polygon (positive when counter-clockwise).
double signedArea(const std::vector<Eigen::Vector2d> &polygon);
/// \brief True if the polygon has no two non-adjacent edges that intersect and no repeated vertex.
bool isSimplePolygon(const std::vector<Eigen::Vector2d> &polygon);
/// \brief True if the (simple) polygon is convex.
bool isConvexPolygon(const std::vector<Eigen::Vector2d> &polygon);
} // namespace gbt::geometry
