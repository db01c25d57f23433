// Convex decomposition: parts cover the mesh, exact decompositions keep the volume, fallbacks
// over-approximate.
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/ClosedMesh.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/MeshRepair.h"
#include "gbt/geometry/SolidCover.h"
#include "support/SyntheticMeshes.h"

#include <gtest/gtest.h>
#include <random>

namespace gbt::geometry
{
namespace
{
std::string meshPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}

using test::inSomePart;

/// Samples the box [lo, hi]: every point of the solid must lie in a part (cover); counts the
/// points that lie in a part but not in the solid (the over-approximation). Returns the fraction
/// of samples inside some part.
double insideFraction(const std::vector<ConvexPolytope> &parts, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi,
                      int n, std::mt19937 &rng, const std::function<bool(const Eigen::Vector3d &)> &inMesh,
                      int *outsideMeshButInPart)
{
    std::uniform_real_distribution<double> u(0, 1);
    int inside = 0;
    *outsideMeshButInPart = 0;
    for (int k = 0; k < n; ++k)
    {
        const Eigen::Vector3d x = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
        const bool part = inSomePart(parts, x);
        const bool mesh = inMesh(x);
        EXPECT_TRUE(part || !mesh) << "a point of the solid lies in no part: " << x.transpose();
        if (part && !mesh)
            ++*outsideMeshButInPart;
        inside += part;
    }
    return static_cast<double>(inside) / n;
}
} // namespace

TEST(ConvexDecompositionTest, LShapedBuildingIsDecomposedExactly)
{
    const TriangleMesh m = loadMesh(meshPath("l_building.obj"));
    const Decomposition d = decomposeMesh(m);
    ASSERT_EQ(d.components.size(), 1u);
    EXPECT_EQ(d.components[0].method, "exact");
    EXPECT_GE(d.parts.size(), 2u); // non-convex: at least two convex parts
    // Point-in-L test for the solid; the parts must cover it and add (almost) nothing: the only
    // extra volume is the 1e-9 face margin, so no sample may fall in a part outside the L.
    auto inL = [](const Eigen::Vector3d &x)
    {
        const bool foot = (x.x() >= 0 && x.x() <= 20 && x.y() >= 0 && x.y() <= 8) ||
                          (x.x() >= 0 && x.x() <= 8 && x.y() >= 0 && x.y() <= 30);
        return foot && x.z() >= 0 && x.z() <= 20;
    };
    std::mt19937 rng(4);
    int extra = 0;
    insideFraction(d.parts, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(21, 31, 21), 50000, rng, inL, &extra);
    EXPECT_EQ(extra, 0);
}

TEST(ConvexDecompositionTest, ForestComponentsAreConvexAlready)
{
    const Decomposition d = decomposeMesh(loadMesh(meshPath("forest.obj")));
    ASSERT_EQ(d.components.size(), 12u);
    for (const auto &c : d.components)
    {
        EXPECT_EQ(c.method, "convex");
        EXPECT_EQ(c.parts, 1u); // boxes and octahedra are convex
    }
}

TEST(ConvexDecompositionTest, OpenMeshFallbacksOverApproximate)
{
    const TriangleMesh open = loadMesh(meshPath("open_box.obj"));
    // Points on the open box's surface must lie in some part, for both fallbacks.
    for (MeshFallback f : {MeshFallback::Hull, MeshFallback::Slabs})
    {
        DecompositionOptions o;
        o.fallback = f;
        const Decomposition d = decomposeMesh(open, o);
        ASSERT_EQ(d.components.size(), 1u);
        EXPECT_FALSE(d.components[0].closed);
        EXPECT_NE(d.components[0].method.find(f == MeshFallback::Hull ? "hull" : "slabs"), std::string::npos);
        EXPECT_EQ(test::uncoveredSurfaceSamples(open, d.parts, 50, 8), 0u);
    }
}

TEST(ConvexDecompositionTest, PlanarMeshFallsBackToSlabs)
{
    const Decomposition d = decomposeMesh(loadMesh(meshPath("maze_floor.obj")));
    for (const auto &c : d.components)
        EXPECT_NE(c.method.find("slabs"), std::string::npos) << c.method;
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(21, 35, 0.0)));
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(21, 35, 0.04)));
    EXPECT_FALSE(inSomePart(d.parts, Eigen::Vector3d(21, 35, 0.06))); // half of the 0.1 m thickness
}

TEST(ConvexDecompositionTest, OpenBoxShellMergesCoplanarTriangles)
{
    const Decomposition d = decomposeMesh(loadMesh(meshPath("open_box.obj")));
    ASSERT_EQ(d.components.size(), 1u);
    EXPECT_EQ(d.components[0].method, "not closed, slabs");
    EXPECT_EQ(d.parts.size(), 5u);                                 // one slab per wall and floor
    EXPECT_FALSE(inSomePart(d.parts, Eigen::Vector3d(50, 50, 5))); // the inside stays free
}

TEST(ConvexDecompositionTest, DoubleSidedTrapKeepsItsInteriorFreeAndItsSurfaceCovered)
{
    const TriangleMesh original = test::doubleSidedTrap(10.0, 11);
    TriangleMesh m = original;
    const RepairReport r = repairMesh(m);
    DecompositionOptions o;
    o.margin = r.maxDisplacement;
    const Decomposition d = decomposeMesh(m, o);
    ASSERT_EQ(d.components.size(), 1u);
    EXPECT_FALSE(d.components[0].closed);
    EXPECT_EQ(d.components[0].method, "not closed, slabs");
    // Slabs of 0.1 m: the inside (0.05 m and more from the walls) and the exit are free.
    for (const Eigen::Vector3d &x : {Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(0.06, 5, 5),
                                     Eigen::Vector3d(9.94, 9.94, 9.94), Eigen::Vector3d(10, 5, 5)})
        EXPECT_FALSE(inSomePart(d.parts, x)) << x.transpose();
    EXPECT_EQ(test::uncoveredSurfaceSamples(original, d.parts, 10, 2), 0u);
    // The hull (the former default) fills the trap.
    o.fallback = MeshFallback::Hull;
    EXPECT_TRUE(inSomePart(decomposeMesh(m, o).parts, Eigen::Vector3d(5, 5, 5)));
}

TEST(ConvexDecompositionTest, LargeNonConvexSolidGetsASoundCover)
{
    const TriangleMesh star = test::twistedStar(8, 60, 4.0, 1.5);
    ASSERT_TRUE(star.isClosed());
    ASSERT_GT(star.triangles.size(), DecompositionOptions{}.maxExactFaces);
    const Decomposition d = decomposeMesh(star);
    ASSERT_EQ(d.components.size(), 1u);
    EXPECT_TRUE(d.components[0].closed);
    EXPECT_NE(d.components[0].method.find("cover (1920 faces > max_exact_faces 1000)"), std::string::npos)
        << d.components[0].method;
    const ClosedMesh solid(star, 0.0, {});
    // Every point of the solid is covered; points farther than a cell diagonal are not.
    const double cell = 4.0 / 64.0;
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0, 1);
    int inside = 0, outsideCovered = 0;
    for (int k = 0; k < 5000; ++k)
    {
        const Eigen::Vector3d x(-1.2 + 2.4 * u(rng), -1.2 + 2.4 * u(rng), -0.2 + 4.4 * u(rng));
        const bool covered = inSomePart(d.parts, x);
        if (solid.solidContains(x.data()))
        {
            ++inside;
            ASSERT_TRUE(covered) << x.transpose();
        }
        else if (covered)
        {
            // Outside the solid, a covered cell touches the surface (its box grown by 1e-6):
            // x lies within one (grown) cell diagonal of it, plus the 1e-9 face margin.
            ++outsideCovered;
            EXPECT_LE(test::distanceToSurface(star, x), std::sqrt(3.0) * cell * (1.0 + 1e-6) + 1e-8) << x.transpose();
        }
    }
    EXPECT_GT(inside, 250);
    EXPECT_GT(outsideCovered, 0); // the cover over-approximates
    EXPECT_EQ(test::uncoveredSurfaceSamples(star, d.parts, 2, 10), 0u);
}

TEST(ConvexDecompositionTest, ExactBudgetInSecondsFallsBackToTheCover)
{
    DecompositionOptions o;
    o.exactSeconds = 0.0;
    const Decomposition d = decomposeMesh(loadMesh(meshPath("l_building.obj")), o);
    ASSERT_EQ(d.components.size(), 1u);
    // No time left at all: the cover (the budget is checked before the component starts, and
    // some time has always passed).
    EXPECT_NE(d.components[0].method.find("exact_seconds"), std::string::npos) << d.components[0].method;
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(4, 25, 10)));
}

TEST(ConvexDecompositionTest, ParallelOutputDoesNotDependOnTheThreads)
{
    TriangleMesh m = loadMesh(meshPath("forest.obj"));
    const TriangleMesh trap = test::doubleSidedTrap(10.0, 5);
    const int base = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), trap.vertices.begin(), trap.vertices.end());
    for (const auto &t : trap.triangles)
        m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    repairMesh(m);
    DecompositionOptions one, many;
    one.threads = 1;
    many.threads = 4;
    const Decomposition a = decomposeMesh(m, one), b = decomposeMesh(m, many);
    ASSERT_EQ(a.parts.size(), b.parts.size());
    ASSERT_EQ(a.components.size(), b.components.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i)
    {
        EXPECT_EQ(a.parts[i].normals(), b.parts[i].normals());
        EXPECT_EQ(a.parts[i].offsets(), b.parts[i].offsets());
    }
    for (std::size_t c = 0; c < a.components.size(); ++c)
        EXPECT_EQ(a.components[c].method, b.components[c].method);
}

TEST(ConvexDecompositionTest, ExactDecompositionsRunConcurrently)
{
    // Three copies of the L-shaped building, side by side: three non-convex closed components whose
    // exact (Nef) decompositions run on three threads at once, with the same parts as on one.
    const TriangleMesh l = loadMesh(meshPath("l_building.obj"));
    TriangleMesh m;
    for (int k = 0; k < 3; ++k)
    {
        const int base = static_cast<int>(m.vertices.size());
        for (const auto &v : l.vertices)
            m.vertices.push_back(v + Eigen::Vector3d(40.0 * k, 0.0, 0.0));
        for (const auto &t : l.triangles)
            m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
    DecompositionOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const Decomposition a = decomposeMesh(m, one), b = decomposeMesh(m, three);
    ASSERT_EQ(b.components.size(), 3u);
    for (const auto &c : b.components)
        EXPECT_EQ(c.method, "exact");
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i)
    {
        EXPECT_EQ(a.parts[i].normals(), b.parts[i].normals());
        EXPECT_EQ(a.parts[i].offsets(), b.parts[i].offsets());
    }
}

TEST(ConvexDecompositionTest, HullOfPoints)
{
    const ConvexPolytope h = convexHull3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}});
    EXPECT_EQ(h.numFaces(), 4u);
    EXPECT_TRUE(h.contains(Eigen::Vector3d(0.2, 0.2, 0.2)));
    EXPECT_FALSE(h.contains(Eigen::Vector3d(0.5, 0.5, 0.5)));
    EXPECT_THROW(convexHull3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
}
} // namespace gbt::geometry
