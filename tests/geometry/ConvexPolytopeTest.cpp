#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/PolygonPartition.h"
#include "gbt/geometry/Region.h"
#include "support/MeshWorld.h"
#include "support/Random.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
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

namespace gbt::geometry
{
namespace
{
/// Random closed pyramids (a 4- to 8-gon base: the apex is a vertex where more than 3 faces meet)
/// and hulls of random point clouds, as CGAL hulls without a face push.
std::vector<ConvexPolytope> randomSolids(std::mt19937 &rng, int count)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<ConvexPolytope> out;
    for (int j = 0; j < count; ++j)
    {
        std::vector<Eigen::Vector3d> pts;
        const Eigen::Vector3d c = test::randomVector(rng, 3, -5.0, 5.0);
        if (j % 2 == 0)
        {
            const int k = 4 + j / 2 % 5;
            const double phase = 2.0 * M_PI * u(rng), height = 0.2 + 3.0 * u(rng);
            for (int i = 0; i < k; ++i)
            {
                const double a = phase + 2.0 * M_PI * i / k;
                pts.push_back(c + Eigen::Vector3d(std::cos(a), (0.3 + u(rng)) * std::sin(a), 0.0));
            }
            pts.push_back(c + Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), height));
        }
        else
            for (int i = 0; i < 12; ++i)
                pts.push_back(c +
                              test::randomVector(rng, 3, -1.0, 1.0).cwiseProduct(test::randomVector(rng, 3, 0.2, 3.0)));
        out.push_back(convexHull3(pts));
    }
    return out;
}

/// Random convex polygons from the constructor (no face push).
std::vector<ConvexPolytope> randomPolygons(std::mt19937 &rng, int count)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<ConvexPolytope> out;
    for (int j = 0; j < count; ++j)
    {
        const int k = 3 + j % 6;
        const double phase = 2.0 * M_PI * u(rng), sy = 0.05 + 2.0 * u(rng);
        std::vector<Eigen::Vector2d> v;
        for (int i = 0; i < k; ++i)
        {
            const double a = phase + 2.0 * M_PI * i / k;
            v.emplace_back(3.0 * std::cos(a), sy * std::sin(a));
        }
        out.push_back(ConvexPolytope::convexPolygon(v));
    }
    return out;
}

/// Largest amount by which the inflation's box or vertex hull falls short of P + B_r (<= 0 when
/// both contain it), and the largest violation of its halfspaces by its own vertices.
struct InflationError
{
    double boxShortfall{-1.0};
    double hullShortfall{-1.0};
    double vertexOutside{-1.0};
};

InflationError inflationError(std::mt19937 &rng, const ConvexPolytope &p, double r)
{
    const ConvexPolytope q = p.inflated(r);
    const unsigned d = p.dimension();
    InflationError e;
    e.boxShortfall = -std::numeric_limits<double>::infinity();
    for (unsigned i = 0; i < d; ++i)
        e.boxShortfall =
            std::max({e.boxShortfall, q.lower()[i] - (p.lower()[i] - r), (p.upper()[i] + r) - q.upper()[i]});
    // The support function of P + B_r in direction w is max_v w^T v + r.
    std::normal_distribution<double> g;
    e.hullShortfall = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 300; ++k)
    {
        Eigen::VectorXd w(d);
        for (unsigned i = 0; i < d; ++i)
            w[i] = g(rng);
        w.normalize();
        double hp = -std::numeric_limits<double>::infinity(), hq = hp;
        for (const auto &v : p.vertices())
            hp = std::max(hp, w.dot(v));
        for (const auto &v : q.vertices())
            hq = std::max(hq, w.dot(v));
        e.hullShortfall = std::max(e.hullShortfall, hp + r - hq);
    }
    e.vertexOutside = -std::numeric_limits<double>::infinity();
    for (const auto &v : q.vertices())
    {
        e.vertexOutside = std::max(e.vertexOutside, q.signedDistanceBound(v));
        for (unsigned i = 0; i < d; ++i)
            EXPECT_TRUE(v[i] >= q.lower()[i] && v[i] <= q.upper()[i]) << "vertex outside the part's own box";
    }
    return e;
}
} // namespace

TEST(ConvexPolytopeTest, InflatedBoxAndVerticesContainTheMinkowskiSum)
{
    // Every consumer of an inflated part's box (culling, the segment broadphase) or vertices
    // (drawing, FCL shapes) needs them to contain P + B_r. Mesh parts have every face pushed out
    // by 1e-9 of the mesh size, so that no face passes through a vertex; pyramids have an apex
    // where more than three faces meet.
    std::mt19937 rng(31);
    const std::vector<std::pair<const char *, std::vector<ConvexPolytope>>> families{
        {"2D polygons", randomPolygons(rng, 24)},
        {"2D mesh parts", test::meshWorld2D(rng, 16)},
        {"3D pyramids and hulls", randomSolids(rng, 24)},
        {"3D mesh pyramids", test::meshWorld3D(rng, 16)}};
    for (const auto &[name, parts] : families)
        for (double r : {0.1, 0.5, 2.0})
        {
            InflationError worst;
            for (const auto &p : parts)
            {
                const InflationError e = inflationError(rng, p, r);
                worst.boxShortfall = std::max(worst.boxShortfall, e.boxShortfall);
                worst.hullShortfall = std::max(worst.hullShortfall, e.hullShortfall);
                worst.vertexOutside = std::max(worst.vertexOutside, e.vertexOutside);
            }
            // The box is exact (grown outwards by one rounding); the hull and the halfspaces are
            // computed in doubles of magnitude about 10: 1e-9 is far above their rounding.
            EXPECT_LE(worst.boxShortfall, 0.0) << name << ", r = " << r;
            EXPECT_LE(worst.hullShortfall, 1e-9) << name << ", r = " << r;
            EXPECT_LE(worst.vertexOutside, 1e-9) << name << ", r = " << r;
        }
}
} // namespace gbt::geometry
