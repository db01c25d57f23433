#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/PolygonPartition.h"
#include "gbt/geometry/Region.h"
#include "support/Random.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

namespace gbt::geometry
{
namespace
{
double distanceToPolytopeLowerBound(const ConvexPolytope &p, const Eigen::VectorXd &x)
{
    return p.signedDistanceBound(x);
}
} // namespace

TEST(ConvexPolytopeTest, BoxHasUnitFacesAndBounds)
{
    const auto b = ConvexPolytope::box(Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(1, 3, 5));
    EXPECT_EQ(b.numFaces(), 6u);
    EXPECT_EQ(b.vertices().size(), 8u);
    EXPECT_TRUE(b.contains(Eigen::Vector3d(0.5, 2, 3)));
    EXPECT_FALSE(b.contains(Eigen::Vector3d(1.5, 2, 3)));
    EXPECT_EQ(b.lower(), Eigen::Vector3d(0, 1, 2));
    EXPECT_EQ(b.upper(), Eigen::Vector3d(1, 3, 5));
    EXPECT_THROW(ConvexPolytope::box(Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 2)), std::invalid_argument);
}

TEST(ConvexPolytopeTest, ConvexPolygonEitherOrientation)
{
    std::vector<Eigen::Vector2d> sq{{0, 0}, {0, 1}, {1, 1}, {1, 0}}; // clockwise
    const auto p = ConvexPolytope::convexPolygon(sq);
    EXPECT_TRUE(p.contains(Eigen::Vector2d(0.5, 0.5)));
    EXPECT_FALSE(p.contains(Eigen::Vector2d(1.5, 0.5)));
    std::vector<Eigen::Vector2d> collinear{{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}};
    EXPECT_EQ(ConvexPolytope::convexPolygon(collinear).numFaces(), 4u);
    std::vector<Eigen::Vector2d> notConvex{{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}};
    EXPECT_THROW(ConvexPolytope::convexPolygon(notConvex), std::invalid_argument);
}

TEST(ConvexPolytopeTest, InscribedPolytopeLiesInBall)
{
    std::mt19937 rng(5);
    for (int d : {2, 3})
    {
        const Eigen::VectorXd c = test::randomVector(rng, d, -3, 3);
        const double r = 2.5;
        const auto p = ConvexPolytope::inscribedInBall(c, r);
        for (const auto &v : p.vertices())
        {
            EXPECT_NEAR((v - c).norm(), r, 1e-9);
            EXPECT_LE(p.signedDistanceBound(v), 1e-9) << "vertex must lie on the polytope";
        }
        int inside = 0;
        for (int k = 0; k < 20000; ++k)
        {
            const Eigen::VectorXd x = c + test::randomVector(rng, d, -r, r);
            if (p.contains(x))
            {
                ++inside;
                EXPECT_LE((x - c).norm(), r * (1 + 1e-12));
            }
        }
        // The polytope's share of the sampling cube [-r, r]^d: the 16-gon has area
        // 8 sin(pi / 8) r^2; the 3D polytope (s = 0.7 r, u = sqrt(r^2 - 2 s^2)) has volume
        // 8 s^3 - (4/3) (s - u)^3. The count is binomial: allow 5 standard deviations.
        const double s = 0.7, u = std::sqrt(1.0 - 2.0 * s * s);
        const double share =
            d == 2 ? 8.0 * std::sin(M_PI / 8.0) / 4.0 : (8.0 * s * s * s - 4.0 / 3.0 * std::pow(s - u, 3)) / 8.0;
        const double n = 20000, sd = std::sqrt(n * share * (1 - share));
        EXPECT_NEAR(inside, n * share, 5 * sd);
    }
}

TEST(ConvexPolytopeTest, InflationContainsMinkowskiSumAndCutsSpikes)
{
    // A sliver triangle with a sharp corner: pure face offsets would make a long spike.
    const auto tri = ConvexPolytope::convexPolygon({{0, 0}, {10, 0}, {10, 1}});
    const double r = 1.5;
    const auto inf = tri.inflated(r);
    std::mt19937 rng(9);
    for (int k = 0; k < 20000; ++k)
    {
        // Points within r of the triangle: a triangle point plus a vector of length <= r.
        std::uniform_real_distribution<double> u(0, 1);
        double a = u(rng), b = u(rng);
        if (a + b > 1)
        {
            a = 1 - a;
            b = 1 - b;
        }
        const Eigen::Vector2d p = a * Eigen::Vector2d(10, 0) + b * Eigen::Vector2d(10, 1);
        const double ang = 2 * M_PI * u(rng), rad = r * std::sqrt(u(rng));
        const Eigen::Vector2d x = p + rad * Eigen::Vector2d(std::cos(ang), std::sin(ang));
        EXPECT_TRUE(inf.contains(x)) << x.transpose();
    }
    EXPECT_GE(inf.lower()[0], -r - 1e-9) << "the spike must be cut at the grown bounding box";
    for (const auto &v : inf.vertices())
        EXPECT_LE(inf.signedDistanceBound(v), 1e-9);
}

TEST(PolygonPartitionTest, PartsCoverPolygonExactly)
{
    // An L-shape and a comb (several reflex vertices), in both orientations.
    std::vector<std::vector<Eigen::Vector2d>> polys{
        {{20, 10}, {40, 10}, {40, 20}, {25, 20}, {25, 35}, {20, 35}},
        {{0, 0}, {10, 0}, {10, 10}, {8, 10}, {8, 3}, {6, 3}, {6, 10}, {4, 10}, {4, 3}, {2, 3}, {2, 10}, {0, 10}}};
    polys.push_back(std::vector<Eigen::Vector2d>(polys[1].rbegin(), polys[1].rend()));
    std::mt19937 rng(3);
    for (const auto &poly : polys)
    {
        const auto region = Region::polygon(poly);
        const auto parts = convexParts(region, true);
        EXPECT_GT(parts.size(), 1u);
        double area = 0.0;
        for (const auto &p : parts)
        {
            std::vector<Eigen::Vector2d> v;
            for (const auto &x : p.vertices())
                v.emplace_back(x);
            EXPECT_TRUE(isConvexPolygon(v));
            area += std::abs(signedArea(v));
        }
        EXPECT_NEAR(area, std::abs(signedArea(poly)), 1e-9);
        Eigen::VectorXd lo, hi;
        region.bounds(lo, hi);
        for (int k = 0; k < 20000; ++k)
        {
            const Eigen::VectorXd x = lo + (hi - lo).cwiseProduct(test::randomVector(rng, 2, 0, 1));
            bool inPart = false;
            for (const auto &p : parts)
                inPart = inPart || p.contains(x);
            // Boundary points may differ by rounding; samples hit a boundary with probability 0.
            EXPECT_EQ(inPart, region.contains(x.data())) << x.transpose();
        }
    }
    std::vector<Eigen::Vector2d> bowtie{{0, 0}, {2, 2}, {2, 0}, {0, 2}};
    EXPECT_THROW(partitionConvex(bowtie), std::invalid_argument);
}

TEST(RegionTest, ContainsAndBounds)
{
    const auto ball = Region::ball(Eigen::Vector2d(1, 1), 2);
    const double in[2] = {2, 2}, out[2] = {3, 3};
    EXPECT_TRUE(ball.contains(in));
    EXPECT_FALSE(ball.contains(out));
    Eigen::VectorXd lo, hi;
    ball.bounds(lo, hi);
    EXPECT_EQ(lo, Eigen::Vector2d(-1, -1));
    EXPECT_EQ(hi, Eigen::Vector2d(3, 3));
    EXPECT_FALSE(isSimplePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
    EXPECT_TRUE(isSimplePolygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
    EXPECT_LT(distanceToPolytopeLowerBound(ConvexPolytope::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)),
                                           Eigen::Vector2d(0.5, 0.5)),
              0.0);
}
} // namespace gbt::geometry

namespace gbt::geometry
{
TEST(ConvexPolytopeTest, NearlyCollinearCornerIsAcceptedAndContained)
{
    // The middle corner is collinear in exact arithmetic (orientation +5e-17) but -2.8e-14 in
    // doubles: the polygon is convex, and its polytope must contain every input vertex.
    const std::vector<Eigen::Vector2d> poly{{8.612800773534579, 50.21200067549313},
                                            {17.51186041780932, 44.336585377472915},
                                            {31.457980030607537, 35.12895583048247},
                                            {25, 60}};
    EXPECT_TRUE(isConvexPolygon(poly));
    const auto p = ConvexPolytope::convexPolygon(poly);
    for (const auto &v : poly)
        EXPECT_TRUE(p.contains(v)) << v.transpose();
}
} // namespace gbt::geometry
