// Parts built with a margin (a repair's displacement, or the 1e-9 push of mesh parts) or an
// inflation: their vertices are those of the pushed halfspaces, their box contains them, the
// export writes them, and they contain every point within the margin of what they cover.
//
// Expected to fail before the vertices of pushed parts are recomputed from their faces: the hull
// of a closed convex component, a slab of the shell and a footprint polygon pushed their faces
// out by the margin but kept the corners of the unpushed ones, so no vertex lay on a face, the
// export (gbt decompose --out) wrote nothing, and the box (from the vertices) missed the margin:
// culling could skip a part whose margin a belief overlaps.
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/FootprintPartition.h"
#include "gbt/geometry/SolidCover.h"
#include "gbt/geometry/SurfaceShell.h"
#include "support/PartChecks.h"
#include "support/SyntheticMeshes.h"
#include "support/TempDir.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <random>

namespace gbt::geometry
{
namespace
{
/// The displacement of the finding (a world whose repair moved the surface by 0.0587 m).
constexpr double kMargin = 0.0587;

void expectConsistent(const std::vector<ConvexPolytope> &parts, const std::string &label)
{
    test::PartStats stats;
    test::checkParts(parts, label, stats);
    EXPECT_EQ(stats.defective, 0u) << label << ": " << stats.defective << " of " << stats.parts << " parts";
    for (const auto &d : stats.defects)
        ADD_FAILURE() << d;
}

/// True if x lies in the part and in its box.
bool inPartAndBox(const ConvexPolytope &p, const Eigen::VectorXd &x)
{
    return p.contains(x) && (x.array() >= p.lower().array()).all() && (x.array() <= p.upper().array()).all();
}

/// Points within 0.999 \a r of \a points: each moved by that much along every axis direction and
/// along random unit directions (seeded).
std::vector<Eigen::VectorXd> nearPoints(const std::vector<Eigen::VectorXd> &points, double r, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::vector<Eigen::VectorXd> out;
    for (const auto &p : points)
    {
        const auto d = p.size();
        for (Eigen::Index k = 0; k < d; ++k)
            for (double s : {-1.0, 1.0})
                out.push_back(p + 0.999 * r * s * Eigen::VectorXd::Unit(d, k));
        for (int k = 0; k < 8; ++k)
        {
            Eigen::VectorXd u(d);
            for (Eigen::Index i = 0; i < d; ++i)
                u[i] = g(rng);
            out.push_back(p + 0.999 * r * u.normalized());
        }
    }
    return out;
}

/// How many of \a points lie in no part and its box.
std::size_t outside(const std::vector<ConvexPolytope> &parts, const std::vector<Eigen::VectorXd> &points)
{
    std::size_t n = 0;
    for (const auto &x : points)
        n += std::none_of(parts.begin(), parts.end(), [&](const ConvexPolytope &p) { return inPartAndBox(p, x); });
    return n;
}

std::vector<Eigen::VectorXd> asDynamic(const std::vector<Eigen::Vector3d> &v)
{
    return std::vector<Eigen::VectorXd>(v.begin(), v.end());
}
} // namespace

// Hulls with a margin: random clouds, a sliver tetrahedron (sharp corners, whose pushed faces alone
// would make long spikes) and a turned cube. Each contains every point within the margin of its
// points (in the part and in its box), and its box is no larger than the points' box grown by the
// margin (the spikes are cut).
TEST(PartMarginTest, HullWithMarginHasTheVerticesOfItsPushedFaces)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Coordinates drawn one at a time (the order of evaluation of a call's arguments is unspecified).
    auto draw = [&](const Eigen::Vector3d &scale)
    {
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k)
            v[k] = scale[k] * u(rng);
        return v;
    };
    std::vector<std::vector<Eigen::Vector3d>> clouds;
    for (int c = 0; c < 6; ++c)
    {
        std::vector<Eigen::Vector3d> pts;
        const Eigen::Vector3d centre = draw(Eigen::Vector3d(100, 100, 10));
        for (int k = 0; k < 20; ++k)
            pts.push_back(centre + draw(Eigen::Vector3d(3, 2, 1)));
        clouds.push_back(pts);
    }
    clouds.push_back({{0, 0, 0}, {10, 0, 0}, {10, 0.01, 0}, {5, 0.005, 0.02}});
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    std::vector<Eigen::Vector3d> cube;
    for (int k = 0; k < 8; ++k)
        cube.push_back(turn * Eigen::Vector3d(k & 1, (k >> 1) & 1, (k >> 2) & 1) + Eigen::Vector3d(7, 8, 9));
    clouds.push_back(cube);
    for (std::size_t c = 0; c < clouds.size(); ++c)
    {
        const ConvexPolytope p = hullWithMargin(clouds[c], kMargin);
        expectConsistent({p}, "cloud " + std::to_string(c));
        EXPECT_EQ(outside({p}, nearPoints(asDynamic(clouds[c]), kMargin, 1)), 0u) << "cloud " << c;
        Eigen::Vector3d lo = clouds[c].front(), hi = clouds[c].front();
        for (const auto &x : clouds[c])
        {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        EXPECT_TRUE((p.lower().array() >= lo.array() - kMargin - 1e-9).all()) << "cloud " << c;
        EXPECT_TRUE((p.upper().array() <= hi.array() + kMargin + 1e-9).all()) << "cloud " << c;
    }
}

// The shell's slabs with a margin: a tilted quad (two coplanar triangles, one slab), a sliver
// triangle and a triangle of zero area (two equal corners: a box around its segment).
TEST(PartMarginTest, ShellSlabsHaveTheVerticesOfTheirPushedFaces)
{
    TriangleMesh m;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    for (const Eigen::Vector3d &v :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 0, 0), Eigen::Vector3d(4, 3, 0), Eigen::Vector3d(0, 3, 0),
          Eigen::Vector3d(10, 0, 5), Eigen::Vector3d(20, 0, 5), Eigen::Vector3d(20, 0.05, 5), Eigen::Vector3d(30, 0, 0),
          Eigen::Vector3d(32, 2, 2), Eigen::Vector3d(30, 0, 0)})
        m.vertices.push_back(turn * v);
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    std::size_t degenerate = 0;
    const std::vector<ConvexPolytope> slabs = surfaceShell(m, 0.1, kMargin, &degenerate);
    ASSERT_EQ(slabs.size(), 3u);
    EXPECT_EQ(degenerate, 1u);
    expectConsistent(slabs, "shell");
    EXPECT_EQ(outside(slabs, nearPoints(asDynamic(m.vertices), kMargin, 2)), 0u);
}

// A footprint polygon with a margin (a sliver with a sharp corner, and collinear corners).
TEST(PartMarginTest, CoveringPolygonHasTheVerticesOfItsPushedFaces)
{
    const std::vector<Eigen::Vector2d> sliver{{0, 0}, {10, 0}, {10, 0.02}},
        square{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}};
    for (const auto &poly : {sliver, square})
    {
        const ConvexPolytope p = coveringConvexPolygon(poly, kMargin);
        expectConsistent({p}, "polygon");
        EXPECT_EQ(outside({p}, nearPoints(std::vector<Eigen::VectorXd>(poly.begin(), poly.end()), kMargin, 3)), 0u);
    }
}

// The fast cover's boxes with a margin (pushed as boxes: consistent already).
TEST(PartMarginTest, SolidCoverBoxesHaveTheirCorners)
{
    SolidCoverOptions o;
    o.resolution = 8;
    o.margin = kMargin;
    const TriangleMesh star = test::twistedStar(5, 4, 1.0, 0.3);
    const std::vector<ConvexPolytope> boxes = solidCover(star, o);
    expectConsistent(boxes, "cover");
    EXPECT_EQ(outside(boxes, nearPoints(asDynamic(star.vertices), kMargin, 4)), 0u);
}

// The finding: a closed convex component that repair moves (the copies of its corners welded back
// by up to 0.0587 m), decomposed through the cache as `gbt decompose` does (the margin raised to
// the repair's displacement): its hull with that margin has consistent vertices (computed and read
// back from the cache), covers the surface as it was before repair, and a box query in the margin
// beyond the hull's own box finds the part, raw and inflated by a robot radius.
TEST(PartMarginTest, RepairedConvexComponentHullCoversTheMarginInItsBox)
{
    const std::filesystem::path dir = test::tempPath("part_margin");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const TriangleMesh original = test::displacedOctahedron(Eigen::Vector3d(500, 400, 300), 400.0, kMargin, 11);
    const std::string file = (dir / "octahedron.obj").string();
    test::writeObj(original, file);
    CacheSettings settings;
    settings.directory = (dir / "cache").string();
    DecompositionCache cache(settings);
    for (bool expectHit : {false, true})
    {
        bool hit = !expectHit;
        const MeshDecomposition m = cache.decomposeFile(file, {}, {}, {}, &hit);
        EXPECT_EQ(hit, expectHit);
        EXPECT_NEAR(m.repair.maxDisplacement, kMargin, 1e-4);
        ASSERT_EQ(m.decomposition.components.size(), 1u);
        EXPECT_EQ(m.decomposition.components[0].method, "convex");
        const std::vector<ConvexPolytope> &parts = m.decomposition.parts;
        ASSERT_EQ(parts.size(), 1u);
        expectConsistent(parts, hit ? "cached hull" : "hull");
        // The surface before repair (every copy of every corner) and points within the margin of
        // the repaired corners.
        EXPECT_EQ(outside(parts, asDynamic(original.vertices)), 0u);
        EXPECT_EQ(outside(parts, nearPoints(asDynamic(m.mesh.vertices), kMargin, 5)), 0u);
        // Beyond the repaired hull's own box along +x, within the margin: culling must not skip it.
        Eigen::Vector3d extreme = m.mesh.vertices.front();
        for (const auto &v : m.mesh.vertices)
            extreme = v.x() > extreme.x() ? v : extreme;
        const Eigen::Vector3d shell = extreme + Eigen::Vector3d(0.9 * kMargin, 0, 0);
        const CollisionWorld world(parts, 3, nullptr);
        EXPECT_EQ(world.overlapping(shell.data(), shell.data()).size(), 1u) << "the box misses the margin";
        const double r = 0.5;
        const ConvexPolytope grown = parts.front().inflated(r);
        expectConsistent({grown}, "inflated hull");
        EXPECT_TRUE(inPartAndBox(grown, extreme + Eigen::Vector3d(0.99 * (kMargin + r), 0, 0)));
    }
}
} // namespace gbt::geometry
