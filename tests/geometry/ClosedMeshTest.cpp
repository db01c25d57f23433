// ClosedMesh: the exact solid behind a closed mesh's convex parts (point in mesh, inflation by the
// robot radius), and the ObstacleSet's checks of the parts it covers.
#include "gbt/geometry/ClosedMesh.h"

#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/ObstacleSet.h"
#include "support/Random.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <stdexcept>

namespace gbt::geometry
{
namespace
{
std::string meshPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}
} // namespace

TEST(ClosedMesh, PointInMeshEqualsExactPartsContainment)
{
    const TriangleMesh mesh = loadMesh(meshPath("l_building.obj"));
    const Decomposition d = decomposeMesh(mesh);
    ASSERT_EQ(d.components.size(), 1u);
    ASSERT_EQ(d.components[0].method, "exact");
    const ClosedMesh solid(mesh, 0.0, {});
    std::mt19937 rng(5);
    int inside = 0;
    for (int i = 0; i < 5000; ++i)
    {
        const Eigen::VectorXd x = test::randomVector(rng, 3, -2.0, 32.0);
        bool inParts = false;
        for (const auto &p : d.parts)
            inParts = inParts || p.contains(x);
        EXPECT_EQ(solid.solidContains(x.data()), inParts) << x.transpose();
        inside += inParts;
    }
    EXPECT_GT(inside, 100);
}

TEST(ClosedMesh, InflatedSolidIsTheMinkowskiSum)
{
    // The L building is the union of the boxes [0,20]x[0,8]x[0,20] and [0,8]x[0,30]x[0,20]: a point
    // is within r of it iff it is within r of one of the boxes (faces, edges and corners alike).
    const double r = 1.5;
    const ClosedMesh solid(loadMesh(meshPath("l_building.obj")), r, {});
    auto boxDistance = [](const Eigen::Vector3d &x, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
    { return (lo - x).cwiseMax(x - hi).cwiseMax(0.0).norm(); };
    std::mt19937 rng(6);
    int near = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const Eigen::Vector3d x = test::randomVector(rng, 3, -3.0, 33.0);
        const double dist = std::min(boxDistance(x, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 8, 20)),
                                     boxDistance(x, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(8, 30, 20)));
        if (std::abs(dist - r) < 1e-9)
            continue;
        EXPECT_EQ(solid.contains(x.data()), dist <= r) << x.transpose() << " at distance " << dist;
        near += dist > 0.0 && dist <= r;
    }
    EXPECT_GT(near, 500);
}

TEST(ClosedMesh, RejectsOpenSurfaces)
{
    const TriangleMesh open = loadMesh(meshPath("open_box.obj"));
    EXPECT_THROW(ClosedMesh(open, 0.0, {}), std::invalid_argument);
    const TriangleMesh closed = loadMesh(meshPath("l_building.obj"));
    EXPECT_THROW(ClosedMesh(closed, -1.0, {}), std::invalid_argument);
    EXPECT_THROW(ObstacleSet({}, 3, {ClosedMesh(closed, 0.0, {3})}), std::invalid_argument);
}
} // namespace gbt::geometry
