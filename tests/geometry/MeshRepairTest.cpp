// Mesh repair: cracked, double-sided and T-junction meshes are closed; open ones stay open;
// the repaired surface stays within maxDisplacement of the original one.
#include "gbt/geometry/MeshRepair.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/MeshLoader.h"
#include "support/SyntheticMeshes.h"

#include <gtest/gtest.h>

namespace gbt::geometry
{
using test::inSomePart;

TEST(MeshRepairTest, CrackedCubeWithTJunctionsAndDuplicatesIsClosed)
{
    const TriangleMesh original = test::crackedCube(1e-10, 3);
    // As given, it is neither connected nor closed.
    EXPECT_FALSE(original.isClosed());
    EXPECT_GT(original.components().size(), 1u);

    TriangleMesh m = original;
    const RepairReport r = repairMesh(m);
    ASSERT_EQ(r.components.size(), 1u);
    const ComponentRepair &c = r.components[0];
    EXPECT_TRUE(c.closed) << c.summary();
    EXPECT_TRUE(c.closedByRepair);
    EXPECT_EQ(c.tJunctions, 4u) << c.summary(); // the -y face's four edge midpoints
    EXPECT_EQ(c.duplicates, 2u) << c.summary(); // the +z face's second copy
    EXPECT_GT(c.mergedPoints, 0u);
    EXPECT_TRUE(m.isClosed());
    EXPECT_NEAR(m.signedVolume(), 1.0, 1e-6);
    EXPECT_LE(r.maxDisplacement, 2.0 * r.tolerance + 1e-12);

    // Decomposed like a closed solid; every point of the original surface is covered.
    DecompositionOptions o;
    o.margin = r.maxDisplacement;
    const Decomposition d = decomposeMesh(m, o);
    ASSERT_EQ(d.components.size(), 1u);
    EXPECT_TRUE(d.components[0].closed);
    EXPECT_EQ(d.components[0].method, "convex");
    EXPECT_EQ(test::uncoveredSurfaceSamples(original, d.parts, 100, 5), 0u);
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(0.5, 0.5, 0.5)));
}

TEST(MeshRepairTest, DefaultWeldClosesAMillimetreCrackAndKeepsNearbySolidsApart)
{
    // meshes/cracked.obj: a 10 m cube (diagonal 17.3 m) whose +x face is 1 mm off the rest (6e-5 of
    // the diagonal) and whose top face makes T-junctions. The default tolerance closes it.
    RepairReport r;
    const TriangleMesh cracked = loadMesh(std::string(GBT_SOURCE_DIR) + "/meshes/cracked.obj", {}, {}, &r);
    ASSERT_EQ(r.components.size(), 1u);
    EXPECT_TRUE(r.components[0].closed) << r.components[0].summary();
    EXPECT_TRUE(cracked.isClosed());

    // Two closed 10 m cubes 2 cm apart (8e-4 of the pair's 24.5 m diagonal, 8 tolerances): they stay
    // two closed solids, and the slot between them stays free.
    TriangleMesh pair;
    for (double x0 : {0.0, 10.02})
    {
        const int b = static_cast<int>(pair.vertices.size());
        for (int k = 0; k < 8; ++k)
            pair.vertices.emplace_back(x0 + (k & 1 ? 10.0 : 0.0), k & 2 ? 10.0 : 0.0, k & 4 ? 10.0 : 0.0);
        for (const auto &t : std::vector<std::array<int, 3>>{{0, 2, 1},
                                                             {1, 2, 3},
                                                             {4, 5, 6},
                                                             {5, 7, 6},
                                                             {0, 1, 4},
                                                             {1, 5, 4},
                                                             {2, 6, 3},
                                                             {3, 6, 7},
                                                             {0, 4, 2},
                                                             {2, 4, 6},
                                                             {1, 3, 5},
                                                             {3, 7, 5}})
            pair.triangles.push_back({b + t[0], b + t[1], b + t[2]});
    }
    const RepairReport p = repairMesh(pair);
    ASSERT_EQ(p.components.size(), 2u);
    for (const auto &c : p.components)
    {
        EXPECT_TRUE(c.closed) << c.summary();
        EXPECT_EQ(c.mergedPoints, 0u) << c.summary();
    }
    DecompositionOptions o;
    o.margin = p.maxDisplacement;
    const Decomposition d = decomposeMesh(pair, o);
    EXPECT_FALSE(inSomePart(d.parts, Eigen::Vector3d(10.01, 5.0, 5.0)));
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(9.99, 5.0, 5.0)));
    EXPECT_TRUE(inSomePart(d.parts, Eigen::Vector3d(10.03, 5.0, 5.0)));
}

TEST(MeshRepairTest, WithoutRepairTheCrackedCubeIsOpen)
{
    TriangleMesh m = test::crackedCube(1e-10, 3);
    RepairOptions o;
    o.enabled = false;
    const RepairReport r = repairMesh(m, o);
    for (const auto &c : r.components)
        EXPECT_FALSE(c.closed);
}

TEST(MeshRepairTest, DoubleSidedTrapStaysOpenWithItsExit)
{
    TriangleMesh m = test::doubleSidedTrap(10.0, 11);
    const std::size_t before = m.triangles.size();
    const RepairReport r = repairMesh(m);
    ASSERT_EQ(r.components.size(), 1u);
    EXPECT_FALSE(r.components[0].closed);
    EXPECT_EQ(r.components[0].holesFilled, 0u); // the exit is far larger than max_hole_size
    EXPECT_EQ(m.triangles.size(), before / 2);  // front/back pairs
    EXPECT_EQ(r.components[0].duplicates, before / 2);
}

TEST(MeshRepairTest, SmallHoleIsFilledOnlyWithinTheLimits)
{
    // The trap's exit is 10/11 m wide in a world of diagonal 17.3 m: closed when asked to.
    for (double size : {1e-3, 0.1})
    {
        TriangleMesh m = test::doubleSidedTrap(10.0, 11);
        RepairOptions o;
        o.maxHoleSize = size;
        const RepairReport r = repairMesh(m, o);
        ASSERT_EQ(r.components.size(), 1u);
        EXPECT_EQ(r.components[0].closed, size > 0.01) << r.components[0].summary();
        EXPECT_EQ(r.components[0].holesFilled, size > 0.01 ? 1u : 0u);
    }
}

TEST(MeshRepairTest, InwardClosedSolidIsFlipped)
{
    TriangleMesh m = test::twistedStar(5, 4, 1.0, 0.3);
    for (auto &t : m.triangles)
        std::swap(t[1], t[2]);
    const RepairReport r = repairMesh(m);
    ASSERT_EQ(r.components.size(), 1u);
    EXPECT_TRUE(r.components[0].closed);
    EXPECT_EQ(r.components[0].flipped, m.triangles.size());
    EXPECT_GT(m.signedVolume(), 0.0);
}

TEST(MeshRepairTest, BadOptionsThrow)
{
    TriangleMesh m = test::twistedStar(5, 4, 1.0, 0.3);
    RepairOptions o;
    o.weldTolerance = -1.0;
    EXPECT_THROW(repairMesh(m, o), std::invalid_argument);
}
} // namespace gbt::geometry
