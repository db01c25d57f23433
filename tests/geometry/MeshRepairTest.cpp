// Mesh repair: cracked, double-sided and T-junction meshes are closed; open ones stay open;
// the repaired surface stays within maxDisplacement of the original one.
#include "gbt/geometry/MeshRepair.h"
#include "gbt/geometry/ConvexDecomposition.h"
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
