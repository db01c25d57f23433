/// \file RegionTest.cpp
/// \brief geometry::Region refuses malformed shapes where it is made (the factories) and where it
/// is used (convexParts of a region edited field by field): non-finite corners, centres and
/// vertices, a box with min above max, a radius that is not positive, wrong sizes.
#include "gbt/geometry/Region.h"
#include "gbt/geometry/ConvexPolytope.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace gbt::geometry
{
namespace
{
const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

/// The message of the std::invalid_argument that \a f throws ("" if it throws none).
template <typename F> std::string refusal(F &&f)
{
    try
    {
        f();
    }
    catch (const std::invalid_argument &e)
    {
        return e.what();
    }
    return "";
}
} // namespace

TEST(RegionValidationTest, WellFormedRegionsAreAccepted)
{
    EXPECT_NO_THROW(Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)));
    EXPECT_NO_THROW(Region::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)));
    EXPECT_NO_THROW(Region::box(Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1))); // flat: min == max
    EXPECT_NO_THROW(Region::ball(Eigen::Vector2d(0, 0), 1e-9));
    EXPECT_NO_THROW(Region::ball(Eigen::Vector3d(0, 0, 0), 5));
    EXPECT_NO_THROW(Region::polygon({{0, 0}, {1, 0}, {0, 1}}));
}

TEST(RegionValidationTest, NanBoxIsRefused)
{
    const std::string why = refusal([] { Region::box(Eigen::Vector2d(nan, 0), Eigen::Vector2d(1, 1)); });
    EXPECT_NE(why.find("min[0]"), std::string::npos) << why;
    EXPECT_NE(why.find("finite"), std::string::npos) << why;
    EXPECT_NE(refusal([] { Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, inf)); }).find("max[1]"),
              std::string::npos);
    EXPECT_NE(refusal([] { Region::box(Eigen::Vector3d(0, 0, -inf), Eigen::Vector3d(1, 1, 1)); }), "");
}

TEST(RegionValidationTest, BoxWithMinAboveMaxIsRefused)
{
    const std::string why = refusal([] { Region::box(Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1)); });
    EXPECT_NE(why.find("min[1] = 2"), std::string::npos) << why;
    EXPECT_NE(why.find("max[1] = 1"), std::string::npos) << why;
}

TEST(RegionValidationTest, BoxOfWrongSizesIsRefused)
{
    EXPECT_NE(refusal([] { Region::box(Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)); }), "");
    EXPECT_NE(refusal([] { Region::box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)); }), "");
    EXPECT_NE(refusal([] { Region::box(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)); }), "");
    EXPECT_NE(refusal([] { Region::box(Eigen::VectorXd(), Eigen::VectorXd()); }), "");
}

TEST(RegionValidationTest, BallWithoutPositiveFiniteRadiusIsRefused)
{
    for (const double r : {-1.0, 0.0, nan, inf})
    {
        const std::string why = refusal([r] { Region::ball(Eigen::Vector2d(0, 0), r); });
        EXPECT_NE(why.find("radius"), std::string::npos) << "r = " << r << ": " << why;
    }
}

TEST(RegionValidationTest, BallWithBadCentreIsRefused)
{
    EXPECT_NE(refusal([] { Region::ball(Eigen::Vector2d(nan, 0), 1); }).find("center[0]"), std::string::npos);
    EXPECT_NE(refusal([] { Region::ball(Eigen::Vector3d(0, 0, inf), 1); }).find("center[2]"), std::string::npos);
    EXPECT_NE(refusal([] { Region::ball(Eigen::VectorXd::Zero(1), 1); }), "");
}

TEST(RegionValidationTest, PolygonWithNonFiniteOrTooFewVerticesIsRefused)
{
    const std::string why = refusal([] { Region::polygon({{0, 0}, {1, nan}, {0, 1}}); });
    EXPECT_NE(why.find("vertices[1]"), std::string::npos) << why;
    EXPECT_NE(why.find("finite"), std::string::npos) << why;
    EXPECT_NE(refusal([] { Region::polygon({{0, 0}, {inf, 0}, {0, 1}}); }), "");
    EXPECT_NE(refusal([] { Region::polygon({{0, 0}, {1, 0}}); }).find("3 vertices"), std::string::npos);
    EXPECT_NE(refusal([] { Region::polygon({}); }), "");
}

TEST(RegionValidationTest, RegionEditedFieldByFieldIsRefusedWhereItIsUsed)
{
    Region box = Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
    box.min[0] = nan;
    EXPECT_THROW(box.validate(), std::invalid_argument);
    EXPECT_THROW(convexParts(box, true), std::invalid_argument);
    Region ball = Region::ball(Eigen::Vector2d(0, 0), 1);
    ball.radius = -1;
    EXPECT_THROW(convexParts(ball, false), std::invalid_argument);
    Region polygon = Region::polygon({{0, 0}, {1, 0}, {0, 1}});
    polygon.vertices[2].x() = nan;
    EXPECT_THROW(convexParts(polygon, true), std::invalid_argument);
}
} // namespace gbt::geometry
