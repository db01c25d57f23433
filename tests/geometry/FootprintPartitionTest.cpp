// 2D mesh footprints: the convex parts cover exactly the united footprint (area equality and
// sampled points), holes stay holes, edge-on triangles over-approximate their segment, and bad
// input is an error.
#include "gbt/geometry/FootprintPartition.h"
#include "gbt/geometry/MeshLoader.h"
#include "support/Random.h"
#include "support/SyntheticMeshes.h"
#include "support/TempDir.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <random>

namespace gbt::geometry
{
namespace
{
/// Adds the rectangle [x0, x1] x [y0, y1] at height z as two triangles.
void addRect(TriangleMesh &m, double x0, double y0, double x1, double y1, double z = 0.0)
{
    const int b = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(x0, y0, z);
    m.vertices.emplace_back(x1, y0, z);
    m.vertices.emplace_back(x1, y1, z);
    m.vertices.emplace_back(x0, y1, z);
    m.triangles.push_back({b, b + 1, b + 2});
    m.triangles.push_back({b, b + 2, b + 3});
}

double polygonArea(const ConvexPolytope &p)
{
    double a = 0.0;
    const auto &v = p.vertices();
    for (std::size_t i = 0; i < v.size(); ++i)
        a += v[i][0] * v[(i + 1) % v.size()][1] - v[(i + 1) % v.size()][0] * v[i][1];
    return 0.5 * a;
}

/// The parts are the exact convex pieces grown by 1e-9 of the mesh size (their vertices those of
/// the grown faces): their areas sum to \a area (the pieces') plus at most their perimeters times
/// that push (and its square at the corners).
void expectGrownArea(const Footprint &f, const TriangleMesh &m, double area)
{
    Eigen::Vector3d lo, hi;
    m.bounds(lo, hi);
    const double push = 1e-9 * std::max(1.0, (hi - lo).head<2>().norm() + FootprintOptions{}.minThickness);
    double sum = 0.0, perimeter = 0.0;
    for (const auto &p : f.parts)
    {
        sum += polygonArea(p);
        const auto &v = p.vertices();
        for (std::size_t i = 0; i < v.size(); ++i)
            perimeter += (v[(i + 1) % v.size()] - v[i]).norm();
    }
    EXPECT_GE(sum, area - 1e-9 * area);
    EXPECT_LE(sum, area + perimeter * push + 1e-9 * area);
}

bool inAnyPart(const Footprint &f, const Eigen::Vector2d &x)
{
    for (const auto &p : f.parts)
        if (p.contains(x))
            return true;
    return false;
}

/// Samples points in [lo, hi]^2: every point of the region (by \a inside, farther than \a margin
/// from its boundary by \a distance) lies in a part, and no point farther than margin outside does.
void expectCovers(const Footprint &f, const Eigen::Vector2d &lo, const Eigen::Vector2d &hi,
                  const std::function<double(const Eigen::Vector2d &)> &signedDistance, double margin)
{
    std::mt19937 rng(7);
    int inside = 0;
    for (int k = 0; k < 20000; ++k)
    {
        const Eigen::Vector2d x = lo + (hi - lo).cwiseProduct(test::randomVector(rng, 2, 0.0, 1.0));
        const double sd = signedDistance(x);
        if (sd < -margin)
        {
            ++inside;
            EXPECT_TRUE(inAnyPart(f, x)) << x.transpose();
        }
        else if (sd > margin)
            EXPECT_FALSE(inAnyPart(f, x)) << x.transpose();
    }
    EXPECT_GT(inside, 1000);
}

/// Signed distance (approximate outside corners, exact sign) to a union of boxes.
double boxUnionDistance(const std::vector<std::array<double, 4>> &boxes, const Eigen::Vector2d &x)
{
    double best = std::numeric_limits<double>::infinity();
    for (const auto &b : boxes)
    {
        const double dx = std::max(b[0] - x.x(), x.x() - b[2]), dy = std::max(b[1] - x.y(), x.y() - b[3]);
        best = std::min(best, std::max(dx, dy));
    }
    return best;
}
} // namespace

TEST(FootprintPartitionTest, SquareWithHoleIsCoveredExactly)
{
    // A 10 x 10 square with a 4 x 4 hole, made of four overlapping strips (so the union matters).
    TriangleMesh m;
    addRect(m, 0, 0, 10, 3);
    addRect(m, 0, 7, 10, 10);
    addRect(m, 0, 0, 3, 10);
    addRect(m, 7, 0, 10, 10);
    const Footprint f = footprintPartition(m);
    EXPECT_EQ(f.report.polygons, 1u);
    EXPECT_EQ(f.report.holes, 1u);
    EXPECT_DOUBLE_EQ(f.report.area, 100.0 - 16.0);
    expectGrownArea(f, m, 84.0);
    EXPECT_EQ(f.report.parts, f.parts.size());
    EXPECT_GE(f.parts.size(), 4u); // a ring needs at least four convex parts
    const auto sd = [](const Eigen::Vector2d &x)
    {
        const double outer = std::max(std::abs(x.x() - 5.0), std::abs(x.y() - 5.0)) - 5.0;
        const double hole = 2.0 - std::max(std::abs(x.x() - 5.0), std::abs(x.y() - 5.0));
        return std::max(outer, hole);
    };
    expectCovers(f, Eigen::Vector2d(-1, -1), Eigen::Vector2d(11, 11), sd, 1e-6);
}

TEST(FootprintPartitionTest, RandomOverlappingTrianglesAreCoveredExactly)
{
    // 40 random triangles (crossing edges, nested pieces, holes between them) at random heights:
    // a point is in some part exactly when it is in some triangle (away from the boundaries).
    std::mt19937 rng(11);
    TriangleMesh m;
    std::vector<std::array<Eigen::Vector2d, 3>> tris;
    for (int k = 0; k < 40; ++k)
    {
        const Eigen::Vector2d c = test::randomVector(rng, 2, 0.0, 50.0);
        std::array<Eigen::Vector2d, 3> t;
        for (auto &p : t)
            p = c + test::randomVector(rng, 2, -8.0, 8.0);
        const int b = static_cast<int>(m.vertices.size());
        const double z = test::randomVector(rng, 1, 0.0, 3.0)[0];
        for (const auto &p : t)
            m.vertices.emplace_back(p.x(), p.y(), z);
        m.triangles.push_back({b, b + 1, b + 2});
        tris.push_back(t);
    }
    const Footprint f = footprintPartition(m);
    expectGrownArea(f, m, f.report.area);
    // Signed distance to the union (exact sign; outside, a lower bound of the distance).
    const auto sd = [&](const Eigen::Vector2d &x)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const auto &t : tris)
        {
            const double orient = (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x();
            double worst = -std::numeric_limits<double>::infinity();
            for (int i = 0; i < 3; ++i)
            {
                const Eigen::Vector2d a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
                Eigen::Vector2d n((b - a).y(), -(b - a).x()); // outward for counter-clockwise
                if (orient < 0.0)
                    n = -n;
                worst = std::max(worst, n.normalized().dot(x - a));
            }
            best = std::min(best, worst);
        }
        return best;
    };
    expectCovers(f, Eigen::Vector2d(-10, -10), Eigen::Vector2d(60, 60), sd, 1e-6);
}

TEST(FootprintPartitionTest, MazeFloorPartsCoverTheWalls)
{
    const TriangleMesh m = loadMesh(std::string(GBT_SOURCE_DIR) + "/meshes/maze_floor.obj");
    const Footprint f = footprintPartition(m);
    const std::vector<std::array<double, 4>> walls{
        {20, 0, 22, 70}, {40, 30, 42, 100}, {60, 0, 62, 70}, {60, 68, 80, 70}, {80, 30, 82, 100}};
    // Five walls of 140 m^2 and 40 m^2; two of them overlap in a 2 x 2 corner.
    EXPECT_NEAR(f.report.area, 4 * 140.0 + 40.0 - 4.0, 1e-9);
    expectGrownArea(f, m, f.report.area);
    // The third, fourth and fifth walls touch (overlap, shared edge at x = 80): three polygons.
    EXPECT_EQ(f.report.polygons, 3u);
    EXPECT_EQ(f.report.holes, 0u);
    expectCovers(
        f, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100),
        [&](const Eigen::Vector2d &x) { return boxUnionDistance(walls, x); }, 1e-6);
}

TEST(FootprintPartitionTest, ClosedSolidsUseTheirFootprintAndOpenWallsAreThickened)
{
    // The closed L building: its top and bottom faces give exactly the L; its walls (edge-on)
    // need no thickening.
    const Footprint f = footprintPartition(loadMesh(std::string(GBT_SOURCE_DIR) + "/meshes/l_building.obj"));
    EXPECT_EQ(f.report.edgeOn, 0u);
    EXPECT_EQ(f.report.covered, 12u);
    EXPECT_EQ(f.report.polygons, 1u);
    EXPECT_NEAR(f.report.area, 20.0 * 8.0 + 8.0 * 22.0, 1e-9);
    const std::vector<std::array<double, 4>> l{{0, 0, 20, 8}, {0, 0, 8, 30}};
    expectCovers(
        f, Eigen::Vector2d(-2, -2), Eigen::Vector2d(22, 32),
        [&](const Eigen::Vector2d &x) { return boxUnionDistance(l, x); }, 1e-6);

    // The open box (no lid): its walls are thickened by minThickness, half of it outside.
    FootprintOptions options;
    options.minThickness = 0.2;
    const TriangleMesh box = loadMesh(std::string(GBT_SOURCE_DIR) + "/meshes/open_box.obj");
    const Footprint g = footprintPartition(box, options);
    EXPECT_EQ(g.report.edgeOn, 8u);
    Eigen::Vector3d lo, hi;
    box.bounds(lo, hi);
    const double h = 0.5 * options.minThickness;
    const Eigen::Vector2d size = (hi - lo).head<2>();
    EXPECT_NEAR(g.report.area, (size.x() + 2 * h) * (size.y() + 2 * h), 1e-9);
    const std::vector<std::array<double, 4>> footprint{{lo.x(), lo.y(), hi.x(), hi.y()}};
    expectCovers(
        g, lo.head<2>() - Eigen::Vector2d(1, 1), hi.head<2>() + Eigen::Vector2d(1, 1),
        [&](const Eigen::Vector2d &x) { return boxUnionDistance(footprint, x); }, 1.5 * h);
}

TEST(FootprintPartitionTest, EdgeOnWallOverApproximatesItsSegment)
{
    // A vertical wall in the plane y = 5 from x = 0 to 10: its footprint is a segment.
    TriangleMesh m;
    m.vertices = {{0, 5, 0}, {10, 5, 0}, {10, 5, 3}, {0, 5, 3}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    FootprintOptions options;
    options.minThickness = 0.5;
    const Footprint f = footprintPartition(m, options);
    EXPECT_EQ(f.report.edgeOn, 2u);
    EXPECT_NEAR(f.report.area, (10.0 + 0.5) * 0.5, 1e-9);
    for (double x = 0.0; x <= 10.0; x += 0.25)
        EXPECT_TRUE(inAnyPart(f, Eigen::Vector2d(x, 5.0))) << x;
    EXPECT_FALSE(inAnyPart(f, Eigen::Vector2d(5.0, 5.3)));
}

TEST(FootprintPartitionTest, RotatedWallsAreCoveredAtEveryYaw)
{
    // A walls mesh, loaded with a yaw as a scene's rotation_rpy places it: the rotated vertices
    // are rounded, so walls that touched or overlapped exactly now nearly do, and the exact union
    // has slivers narrower than a double's rounding. Open vertical walls of a 20 x 20 room (a
    // 2 m door in the y = 0 wall; edge-on, thickened) and flat floor-plan walls (rectangles in
    // the plane z = 0: overlapping, touching along an edge, meeting at corners).
    TriangleMesh walls;
    const auto addWall = [&](double x0, double y0, double x1, double y1)
    {
        const int b = static_cast<int>(walls.vertices.size());
        walls.vertices.emplace_back(x0, y0, 0.0);
        walls.vertices.emplace_back(x1, y1, 0.0);
        walls.vertices.emplace_back(x1, y1, 3.0);
        walls.vertices.emplace_back(x0, y0, 3.0);
        walls.triangles.push_back({b, b + 1, b + 2});
        walls.triangles.push_back({b, b + 2, b + 3});
    };
    const std::vector<std::array<double, 4>> segments{
        {0, 0, 9, 0}, {11, 0, 20, 0}, {20, 0, 20, 20}, {20, 20, 0, 20}, {0, 20, 0, 0}};
    for (const auto &s : segments)
        addWall(s[0], s[1], s[2], s[3]);
    TriangleMesh plan;
    const std::vector<std::array<double, 4>> boxes{
        {30, 0, 32, 14}, {30, 12, 44, 14}, {44, 0, 46, 20}, {46, 18, 56, 20}, {40, 14, 42, 20}};
    for (const auto &b : boxes)
        addRect(plan, b[0], b[1], b[2], b[3]);
    const std::string wallsFile = test::tempPath("rotated_walls.obj").string();
    const std::string planFile = test::tempPath("rotated_plan.obj").string();
    test::writeObj(walls, wallsFile);
    test::writeObj(plan, planFile);

    FootprintOptions options;
    options.minThickness = 0.2;
    const double h = 0.5 * options.minThickness;
    // Distance from x (mesh frame) to the nearest wall segment.
    const auto wallDistance = [&](const Eigen::Vector2d &x)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const auto &s : segments)
        {
            const Eigen::Vector2d a(s[0], s[1]), b(s[2], s[3]);
            const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            best = std::min(best, (a + t * (b - a) - x).norm());
        }
        return best;
    };
    for (const double yaw : {0.0, 0.1, 0.5, 1.0, M_PI / 3.0, 2.0, 3.0, M_PI})
    {
        MeshPlacement placement;
        placement.rotationRpy = Eigen::Vector3d(0.0, 0.0, yaw);
        placement.translation = Eigen::Vector3d(5.0, -3.0, 0.0);
        const Eigen::Rotation2Dd rotation(yaw);
        const Eigen::Vector2d shift(5.0, -3.0);

        Footprint f;
        ASSERT_NO_THROW(f = footprintPartition(loadMesh(wallsFile, placement), options)) << "yaw " << yaw;
        EXPECT_EQ(f.report.edgeOn, 10u) << "yaw " << yaw;
        EXPECT_NEAR(f.report.area, 2 * (9 + 2 * h) * 2 * h + 3 * (20 + 2 * h) * 2 * h - 4 * (2 * h) * (2 * h), 1e-6)
            << "yaw " << yaw;
        std::mt19937 rng(3);
        int near = 0, far = 0;
        for (int k = 0; k < 20000; ++k)
        {
            const Eigen::Vector2d x = test::randomVector(rng, 2, -1.0, 21.0);
            const Eigen::Vector2d w = shift + rotation * x;
            const double dist = wallDistance(x);
            if (dist < 0.9 * h)
            {
                ++near;
                EXPECT_TRUE(inAnyPart(f, w)) << "yaw " << yaw << ": " << x.transpose();
            }
            else if (dist > 1.5 * h)
            {
                ++far;
                EXPECT_FALSE(inAnyPart(f, w)) << "yaw " << yaw << ": " << x.transpose();
            }
        }
        EXPECT_GT(near, 100);
        EXPECT_GT(far, 1000);

        Footprint g;
        ASSERT_NO_THROW(g = footprintPartition(loadMesh(planFile, placement), options)) << "yaw " << yaw;
        EXPECT_NEAR(g.report.area, 28 + 28 - 4 + 40 + 20 + 12, 1e-6) << "yaw " << yaw;
        int inside = 0;
        for (int k = 0; k < 20000; ++k)
        {
            const Eigen::Vector2d x(28.0 + 30.0 * test::randomVector(rng, 1, 0.0, 1.0)[0],
                                    -2.0 + 24.0 * test::randomVector(rng, 1, 0.0, 1.0)[0]);
            const double sd = boxUnionDistance(boxes, x);
            if (sd < -1e-6)
            {
                ++inside;
                EXPECT_TRUE(inAnyPart(g, shift + rotation * x)) << "yaw " << yaw << ": " << x.transpose();
            }
            else if (sd > 1e-6)
                EXPECT_FALSE(inAnyPart(g, shift + rotation * x)) << "yaw " << yaw << ": " << x.transpose();
        }
        EXPECT_GT(inside, 1000);
    }
}

TEST(FootprintPartitionTest, BadInputIsAnError)
{
    TriangleMesh m;
    addRect(m, 0, 0, 1, 1);
    FootprintOptions bad;
    bad.minThickness = 0.0;
    EXPECT_THROW(footprintPartition(m, bad), std::invalid_argument);
    TriangleMesh dot;
    dot.vertices = {{1, 1, 0}, {1, 1, 1}, {1, 1, 2}};
    dot.triangles = {{0, 1, 2}};
    EXPECT_THROW(footprintPartition(dot), std::invalid_argument);
}
} // namespace gbt::geometry
