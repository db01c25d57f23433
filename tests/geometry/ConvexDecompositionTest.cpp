// Convex decomposition: parts cover the mesh, exact decompositions keep the volume, fallbacks
// over-approximate.
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/MeshLoader.h"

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

bool inSomePart(const std::vector<ConvexPolytope> &parts, const Eigen::Vector3d &x)
{
    for (const auto &p : parts)
        if (p.contains(x))
            return true;
    return false;
}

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
        EXPECT_EQ(c.method, "exact");
        EXPECT_EQ(c.parts, 1u); // boxes and octahedra are convex
    }
}

TEST(ConvexDecompositionTest, OpenMeshFallbacksOverApproximate)
{
    const TriangleMesh open = loadMesh(meshPath("open_box.obj"));
    // Points on the open box's surface must lie in some part, for both fallbacks.
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(0, 1);
    for (MeshFallback f : {MeshFallback::Hull, MeshFallback::Slabs})
    {
        DecompositionOptions o;
        o.fallback = f;
        const Decomposition d = decomposeMesh(open, o);
        ASSERT_EQ(d.components.size(), 1u);
        EXPECT_FALSE(d.components[0].closed);
        EXPECT_NE(d.components[0].method.find(f == MeshFallback::Hull ? "hull" : "slabs"), std::string::npos);
        for (const auto &t : open.triangles)
            for (int k = 0; k < 50; ++k)
            {
                double a = u(rng), b = u(rng);
                if (a + b > 1)
                {
                    a = 1 - a;
                    b = 1 - b;
                }
                const Eigen::Vector3d &p0 = open.vertices[static_cast<std::size_t>(t[0])];
                const Eigen::Vector3d x = p0 + a * (open.vertices[static_cast<std::size_t>(t[1])] - p0) +
                                          b * (open.vertices[static_cast<std::size_t>(t[2])] - p0);
                EXPECT_TRUE(inSomePart(d.parts, x)) << x.transpose();
            }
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

TEST(ConvexDecompositionTest, HullOfPoints)
{
    const ConvexPolytope h = convexHull3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}});
    EXPECT_EQ(h.numFaces(), 4u);
    EXPECT_TRUE(h.contains(Eigen::Vector3d(0.2, 0.2, 0.2)));
    EXPECT_FALSE(h.contains(Eigen::Vector3d(0.5, 0.5, 0.5)));
    EXPECT_THROW(convexHull3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
}
} // namespace gbt::geometry
