// The corpus of hard meshes (scripts/generate_corpus.py, the small ones committed under meshes/):
// every point of every mesh's surface lies in some part (sampled on every triangle), points known
// to be free (inside the open room and the trap, between the city's buildings, in the notches of
// the solids) lie in no part, and points inside the closed solids lie in some part.
//
// Expected to fail before thin-shell covers of open meshes and repair (duplicate removal and
// orientation) are in: with the `hull` fallback the open room and the trap become one convex part
// each (their insides are not free), and the double-sided L (inconsistently oriented once its
// duplicates are dropped) becomes its hull, which fills its notch.
//
// Every part of every bundled mesh (and of the synthetic meshes of tests/support) has the vertices
// of its halfspaces, in its box, and is written by the export: expected to fail before parts grown
// by a margin had their vertices recomputed (the cracked cube, whose repair moves it by 1 mm, had
// none on its pushed faces, and every other part missed the 1e-9 push).
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/MeshRepair.h"
#include "support/PartChecks.h"
#include "support/SyntheticMeshes.h"

#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <iostream>
#include <random>

namespace gbt::geometry
{
namespace
{
std::string corpusPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name + ".obj";
}

/// A decomposed corpus mesh with its parts in a CollisionWorld for point queries.
struct Decomposed
{
    TriangleMesh mesh;
    Decomposition decomposition;
    std::unique_ptr<CollisionWorld> world;

    Decomposed(const std::string &name, const DecompositionOptions &options, const RepairOptions &repair = {})
      : mesh(loadMesh(corpusPath(name), MeshPlacement{}, repair)), decomposition(decomposeMesh(mesh, options)),
        world(std::make_unique<CollisionWorld>(decomposition.parts, 3, nullptr))
    {
    }

    /// True if x lies in some part (closed parts).
    bool covered(const Eigen::Vector3d &x) const
    {
        return !world->forEachOverlap(x.data(), x.data(),
                                      [&](std::size_t j) { return !decomposition.parts[j].contains(x); });
    }
};

/// Points on every triangle: its vertices, edge midpoints, centroid and three random points
/// (barycentric, fixed seed).
std::vector<Eigen::Vector3d> surfaceSamples(const TriangleMesh &mesh)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::Vector3d> out;
    for (const auto &t : mesh.triangles)
    {
        const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        for (const Eigen::Vector3d &p : {a, b, c, Eigen::Vector3d((a + b) / 2), Eigen::Vector3d((b + c) / 2),
                                         Eigen::Vector3d((c + a) / 2), Eigen::Vector3d((a + b + c) / 3)})
            out.push_back(p);
        for (int k = 0; k < 3; ++k)
        {
            double s = u(rng), r = u(rng);
            if (s + r > 1.0)
            {
                s = 1.0 - s;
                r = 1.0 - r;
            }
            out.push_back(a + s * (b - a) + r * (c - a));
        }
    }
    return out;
}

struct CoverCase
{
    std::string mesh;
    MeshFallback fallback;
    /// Closed components of more faces get the fast cover.
    std::size_t maxExactFaces{DecompositionOptions{}.maxExactFaces};
};

/// The world's tower (168 faces) beyond the exact budget, as the 30k-triangle world's tower (11 040
/// faces) is with the default one: its exact decomposition (256 parts) takes seconds.
constexpr std::size_t kWorldExactFaces = 100;

class CorpusSurface : public ::testing::TestWithParam<CoverCase>
{
};
} // namespace

TEST_P(CorpusSurface, EveryPointOfTheSurfaceLiesInSomePart)
{
    DecompositionOptions options;
    options.fallback = GetParam().fallback;
    options.maxExactFaces = GetParam().maxExactFaces;
    const Decomposed d(GetParam().mesh, options);
    ASSERT_FALSE(d.decomposition.parts.empty());
    const auto samples = surfaceSamples(d.mesh);
    std::size_t missed = 0;
    for (const auto &x : samples)
        if (!d.covered(x) && ++missed <= 5)
            ADD_FAILURE() << "surface point " << x.transpose() << " lies in no part";
    EXPECT_EQ(missed, 0u) << "of " << samples.size() << " samples on " << d.mesh.triangles.size() << " triangles";
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, CorpusSurface,
    ::testing::Values(CoverCase{"double_sided", MeshFallback::Hull}, CoverCase{"cracked", MeshFallback::Hull},
                      CoverCase{"room_walls", MeshFallback::Hull}, CoverCase{"trap", MeshFallback::Hull},
                      CoverCase{"twisted_small", MeshFallback::Hull}, CoverCase{"city_small", MeshFallback::Hull},
                      CoverCase{"world_small", MeshFallback::Hull, kWorldExactFaces},
                      CoverCase{"double_sided", MeshFallback::Slabs}, CoverCase{"cracked", MeshFallback::Slabs},
                      CoverCase{"room_walls", MeshFallback::Slabs}, CoverCase{"trap", MeshFallback::Slabs},
                      CoverCase{"city_small", MeshFallback::Slabs},
                      CoverCase{"world_small", MeshFallback::Slabs, kWorldExactFaces}),
    [](const auto &info)
    { return info.param.mesh + (info.param.fallback == MeshFallback::Hull ? "_hull" : "_slabs"); });

// The trap (open, double-sided): its chamber and its exit tunnel are free space, the walls are
// 2 m or more away from these points.
TEST(CorpusTest, TrapInsideIsFree)
{
    const Decomposed d("trap", {});
    for (const Eigen::Vector3d x : {Eigen::Vector3d(14, 14, 7), Eigen::Vector3d(3, 25, 2), Eigen::Vector3d(31, 15, 7)})
        EXPECT_FALSE(d.covered(x)) << x.transpose() << " (" << d.decomposition.parts.size() << " parts, method "
                                   << d.decomposition.components.front().method << ")";
}

// The same with the slabs fallback asked for explicitly (works before thin-shell defaults).
TEST(CorpusTest, TrapInsideIsFreeWithSlabs)
{
    DecompositionOptions options;
    options.fallback = MeshFallback::Slabs;
    const Decomposed d("trap", options);
    for (const Eigen::Vector3d x : {Eigen::Vector3d(14, 14, 7), Eigen::Vector3d(3, 25, 2), Eigen::Vector3d(31, 15, 7)})
        EXPECT_FALSE(d.covered(x)) << x.transpose();
    // The walls themselves (off the sampled points): a point 1 cm inside the x = 0 wall's slab.
    EXPECT_TRUE(d.covered(Eigen::Vector3d(0.01, 7.3, 5.1)));
}

// The open room (walls as planes, no ceiling): its middle is free.
TEST(CorpusTest, OpenRoomInsideIsFree)
{
    const Decomposed d("room_walls", {});
    EXPECT_FALSE(d.covered(Eigen::Vector3d(10, 10, 2.5))) << d.decomposition.components.front().method;
}

// The double-sided L: once its duplicates are dropped and it is oriented it is a closed solid, so
// its notch (x, y > 8; the point tried lies inside its convex hull) is free and its arms are covered.
TEST(CorpusTest, DoubleSidedSolidKeepsItsNotchFree)
{
    const Decomposed d("double_sided", {});
    EXPECT_TRUE(d.covered(Eigen::Vector3d(4, 20, 5)));
    EXPECT_TRUE(d.covered(Eigen::Vector3d(15, 4, 5)));
    EXPECT_FALSE(d.covered(Eigen::Vector3d(11, 11, 5))) << d.decomposition.components.front().method;
}

// The cracked cube (1 mm crack, T-junctions). The default weld tolerance (1e-4 of the 17 m
// diagonal, 1.7 mm) closes it into one solid whose inside is covered; a tolerance below the crack
// (1e-6) leaves its two halves open shells, covered as slabs.
TEST(CorpusTest, CrackedCubeInsideIsCoveredOnceTheCrackIsWelded)
{
    const Decomposed d("cracked", {});
    EXPECT_TRUE(d.covered(Eigen::Vector3d(5, 5, 5)));
    EXPECT_TRUE(d.covered(Eigen::Vector3d(9.9, 0.1, 9.9)));
    RepairOptions tight;
    tight.weldTolerance = 1e-6;
    const Decomposed open("cracked", {}, tight);
    EXPECT_FALSE(open.covered(Eigen::Vector3d(5, 5, 5)));
}

// The twisted star prism (closed, non-convex): its core is covered, the space between its arms is
// free (at the ring z = 20 / 6, at radius 8 on the bisector of two arm tips: the outline passes
// there at radius 5).
TEST(CorpusTest, TwistedSolidCoreCoveredNotchFree)
{
    const Decomposed d("twisted_small", {});
    EXPECT_TRUE(d.covered(Eigen::Vector3d(10, 10, 10)));
    const double z = 20.0 / 6.0, a = 2.0 * M_PI / 12.0 + (M_PI / 2.0) * z / 10.0;
    EXPECT_FALSE(d.covered(Eigen::Vector3d(10 + 8 * std::cos(a), 10 + 8 * std::sin(a), z)));
}

// The city: every lot corner (16 i, 16 j) is at least 2.5 m from every building, at any height;
// buildings are covered.
TEST(CorpusTest, CityStreetsAreFree)
{
    const Decomposed d("city_small", {});
    for (int i = 1; i < 8; ++i)
        for (int j = 1; j < 8; ++j)
            for (double z : {1.0, 7.0})
                EXPECT_FALSE(d.covered(Eigen::Vector3d(16.0 * i, 16.0 * j, z))) << i << ", " << j << ", " << z;
    // The first building's footprint starts at (2.5, 2.5) and is at least 6 x 6 m, 8 m tall.
    EXPECT_TRUE(d.covered(Eigen::Vector3d(4, 4, 4)));
}

// The world (a 3 x 3 city and a twisted tower centred at (16, 64), the small one of the 30k-triangle
// world of the benchmarks): its streets, the street between the city and the tower, and the space
// between the tower's arms are free; the buildings and the tower's core are covered. The tower
// gets the fast cover (beyond the exact budget, as in the large world).
TEST(CorpusTest, WorldStreetsAndTowerNotchesAreFree)
{
    DecompositionOptions options;
    options.maxExactFaces = kWorldExactFaces;
    const Decomposed d("world_small", options);
    for (int i = 1; i < 3; ++i)
        for (int j = 1; j <= 3; ++j)
            for (double z : {1.0, 7.0})
                EXPECT_FALSE(d.covered(Eigen::Vector3d(16.0 * i, 16.0 * j, z))) << i << ", " << j << ", " << z;
    EXPECT_TRUE(d.covered(Eigen::Vector3d(4, 4, 4)));
    const Eigen::Vector3d centre(16, 64, 0);
    EXPECT_TRUE(d.covered(centre + Eigen::Vector3d(0, 0, 10)));
    // At the ring z = 20 / 6, radius 8 on the bisector of two arm tips (the outline passes at 5).
    const double z = 20.0 / 6.0, a = 2.0 * M_PI / 12.0 + (M_PI / 2.0) * z / 10.0;
    EXPECT_FALSE(d.covered(centre + Eigen::Vector3d(8 * std::cos(a), 8 * std::sin(a), z)));
    ASSERT_EQ(d.decomposition.components.size(), 10u);
    EXPECT_EQ(d.decomposition.components.back().triangles, 168u);
    EXPECT_EQ(d.decomposition.components.back().method.rfind("cover", 0), 0u)
        << d.decomposition.components.back().method;
}
} // namespace gbt::geometry

namespace gbt::geometry
{
// Culling soundness needs every inflated part's bounding box (what CollisionWorld stores) to hold
// every point within the radius of the part: here the corners of the parts moved by r along each
// axis, for the exact parts of the city (decomposed with their faces pushed out by 1e-9 of the
// mesh size) and the trap's slabs.
TEST(CorpusTest, InflatedPartBoxesHoldEveryPointWithinTheRadius)
{
    DecompositionOptions options;
    options.fallback = MeshFallback::Slabs;
    for (const char *name : {"city_small", "trap"})
    {
        const Decomposed d(name, options);
        const double r = 0.5;
        std::size_t bad = 0;
        for (std::size_t j = 0; j < d.decomposition.parts.size(); ++j)
        {
            const ConvexPolytope &p = d.decomposition.parts[j];
            const ConvexPolytope q = p.inflated(r);
            for (const auto &v : p.vertices())
                for (int k = 0; k < 3; ++k)
                    for (double s : {-r, r})
                    {
                        Eigen::Vector3d x = v;
                        x[k] += s;
                        const bool inBox = (x.array() >= q.lower().array() - 1e-9).all() &&
                                           (x.array() <= q.upper().array() + 1e-9).all();
                        if ((!inBox || !q.contains(x)) && ++bad <= 3)
                            ADD_FAILURE() << name << " part " << j << ": " << x.transpose() << " in box " << inBox
                                          << ", in part " << q.contains(x) << "; box " << q.lower().transpose()
                                          << " .. " << q.upper().transpose();
                    }
        }
        EXPECT_EQ(bad, 0u) << name;
    }
}
} // namespace gbt::geometry

namespace gbt::geometry
{
// Every part of every mesh under meshes/ (the corpus and the other bundled meshes), decomposed as
// `gbt decompose` does (repaired, the faces pushed out by the repair's displacement; with the
// slabs fallback, with the hull fallback if a component is open, and with the fast cover for every
// closed component), and of its 2D footprint; and every part of the synthetic meshes of
// tests/support, with the repair's displacement as the margin: its vertices are those of its
// halfspaces, its box holds them, and the export writes it (test::partDefect).
TEST(CorpusTest, EveryPartHasTheVerticesOfItsFacesInItsBoxAndExports)
{
    CacheSettings off;
    off.enabled = false;
    DecompositionCache cache(off);
    std::vector<std::string> files;
    for (const auto &entry : std::filesystem::directory_iterator(std::string(GBT_SOURCE_DIR) + "/meshes"))
        if (entry.path().extension() == ".obj")
            files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 11u);
    test::PartStats stats;
    double largestMargin = 0.0;
    for (const std::string &file : files)
    {
        const std::string name = std::filesystem::path(file).stem().string();
        DecompositionOptions options;
        const MeshDecomposition slabs = cache.decomposeFile(file, {}, {}, options);
        largestMargin = std::max(largestMargin, slabs.repair.maxDisplacement);
        test::checkParts(slabs.decomposition.parts, name + " (slabs)", stats);
        const auto &reports = slabs.decomposition.components;
        if (std::any_of(reports.begin(), reports.end(), [](const ComponentReport &r) { return !r.closed; }))
        {
            options.fallback = MeshFallback::Hull;
            test::checkParts(cache.decomposeFile(file, {}, {}, options).decomposition.parts, name + " (hull)", stats);
        }
        if (std::any_of(reports.begin(), reports.end(), [](const ComponentReport &r) { return r.closed; }))
        {
            options.fallback = MeshFallback::Slabs;
            options.maxExactFaces = 1;
            options.coverResolution = 16;
            test::checkParts(cache.decomposeFile(file, {}, {}, options).decomposition.parts, name + " (cover)", stats);
        }
        test::checkParts(cache.footprintFile(file, {}, {}, {}).footprint.parts, name + " (2D)", stats);
    }
    const std::vector<std::pair<std::string, TriangleMesh>> synthetic{
        {"trap", test::doubleSidedTrap(10.0, 5)},
        {"cracked cube", test::crackedCube(1e-4, 3)},
        {"twisted star", test::twistedStar(5, 4, 1.0, 0.3)},
        {"octahedron", test::displacedOctahedron(Eigen::Vector3d(1, 2, 3), 10.0, 1e-3, 7)}};
    for (const auto &[name, original] : synthetic)
    {
        TriangleMesh m = original;
        const RepairReport repair = repairMesh(m);
        largestMargin = std::max(largestMargin, repair.maxDisplacement);
        for (MeshFallback fallback : {MeshFallback::Slabs, MeshFallback::Hull})
        {
            DecompositionOptions options;
            options.fallback = fallback;
            options.margin = repair.maxDisplacement;
            test::checkParts(decomposeMesh(m, options).parts, name, stats);
        }
    }
    std::cout << "[          ] " << stats.parts << " parts checked (" << stats.bruteForced
              << " against every corner of their faces), largest repair margin " << largestMargin << " m\n";
    EXPECT_EQ(stats.defective, 0u) << "of " << stats.parts << " parts";
    for (const auto &d : stats.defects)
        ADD_FAILURE() << d;
}
} // namespace gbt::geometry
