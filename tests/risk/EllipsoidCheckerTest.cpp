// The ellipsoid checker and the Monte Carlo truth on mesh worlds: a closed L-shaped building
// (exact decomposition, raw surface kept) and an open box (hull fallback), with a robot radius.
#include "gbt/risk/EllipsoidChecker.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"
#include "support/Random.h"

#include <cmath>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <random>
#include <thread>

namespace gbt::risk
{
namespace
{
using geometry::ClosedMesh;
using geometry::ConvexPolytope;
using geometry::ObstacleSet;
using geometry::ObstacleSetPtr;

std::string meshPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}

/// The obstacle set of mesh files as io::sceneObstacles() builds it: inflated parts, and
/// every closed component kept as a ClosedMesh covering its parts.
ObstacleSetPtr meshWorld(const std::vector<std::string> &files, double radius)
{
    std::vector<ConvexPolytope> parts;
    std::vector<ClosedMesh> closed;
    for (const auto &file : files)
    {
        const geometry::TriangleMesh mesh = geometry::loadMesh(meshPath(file));
        const geometry::Decomposition d = geometry::decomposeMesh(mesh);
        const auto components = mesh.components();
        std::size_t next = parts.size();
        for (std::size_t c = 0; c < d.components.size(); ++c)
        {
            std::vector<std::size_t> covered(d.components[c].parts);
            for (auto &j : covered)
                j = next++;
            if (d.components[c].closed)
                closed.emplace_back(components[c], radius, covered);
        }
        for (const auto &p : d.parts)
            parts.push_back(p.inflated(radius));
    }
    return std::make_shared<ObstacleSet>(std::move(parts), 3, std::move(closed));
}

WorkspaceBelief belief(const Eigen::VectorXd &mean, const Eigen::MatrixXd &P)
{
    WorkspaceBelief b;
    b.mean = mean;
    b.P = P;
    return b;
}

/// Beliefs around the obstacles: means uniform in their bounds grown by 6 m, covariances
/// correlated with eigenvalues log-uniform in [0.05, 20] (as the shared checker suite).
std::vector<WorkspaceBelief> beliefsNear(const ObstacleSet &obs, int count, unsigned seed)
{
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, 1e300), hi = Eigen::VectorXd::Constant(3, -1e300);
    for (const auto &p : obs.parts())
    {
        lo = lo.cwiseMin(p.lower());
        hi = hi.cwiseMax(p.upper());
    }
    std::mt19937 rng(seed);
    std::vector<WorkspaceBelief> out;
    for (int i = 0; i < count; ++i)
    {
        Eigen::VectorXd mu(3);
        for (int k = 0; k < 3; ++k)
            mu[k] = std::uniform_real_distribution<double>(lo[k] - 6.0, hi[k] + 6.0)(rng);
        out.push_back(belief(mu, test::randomSpd(rng, 3, 0.05, 20.0)));
    }
    return out;
}

// Family-wise error as in the shared suite: Bonferroni over the cases at alpha = 1e-3.
constexpr double kFamilyAlpha = 1e-3;
constexpr std::size_t kReferenceSamples = 20000;

int countUnsound(const ObstacleSetPtr &obs, const std::vector<WorkspaceBelief> &beliefs, const ChanceChecker &checker)
{
    const double confidence = 1.0 - kFamilyAlpha / static_cast<double>(beliefs.size());
    int unsound = 0;
    for (std::size_t i = 0; i < beliefs.size(); ++i)
    {
        const MonteCarloChecker reference(obs, 0.05, kReferenceSamples, confidence, 500 + i);
        if (checker.collisionBound(beliefs[i]) < reference.estimate(beliefs[i]).lower)
            ++unsound;
    }
    return unsound;
}

class MeshWorldSuite : public ::testing::TestWithParam<std::string>
{
};
} // namespace

TEST_P(MeshWorldSuite, BoundIsSoundAgainstMonteCarloOnMeshes)
{
    const auto world = meshWorld({"l_building.obj", "open_box.obj"}, 0.5);
    ASSERT_EQ(world->closedMeshes().size(), 1u) << "the L building is closed, the open box is not";
    const auto checker = makeChecker(GetParam(), world, 0.05);
    EXPECT_EQ(countUnsound(world, beliefsNear(*world, 80, 31), *checker), 0);
}

TEST_P(MeshWorldSuite, MeanInsideClosedMeshIsUnsafe)
{
    // Mean in the long arm of the L (x in [0, 8], y in [0, 30], z in [0, 20]); the 3-sigma
    // ellipsoid (radius 0.3 m) lies fully inside and touches no triangle of the surface.
    const auto world = meshWorld({"l_building.obj"}, 0.0);
    const auto b = belief(Eigen::Vector3d(4, 20, 10), Eigen::Matrix3d::Identity() * 0.01);
    const auto checker = makeChecker(GetParam(), world, 0.05);
    EXPECT_FALSE(checker->isSafe(b));
    EXPECT_GT(checker->collisionBound(b), 0.99);
}

INSTANTIATE_TEST_SUITE_P(MeshCheckers, MeshWorldSuite, ::testing::ValuesIn(boundCheckerNames()),
                         [](const auto &info) { return info.param; });

TEST(EllipsoidChecker, MeanInsideClosedSurfaceWithoutPartsIsUnsafe)
{
    // Only the raw surface (its parts are covered): FCL alone would see no contact.
    const auto world = meshWorld({"l_building.obj"}, 0.0);
    const EllipsoidChecker checker(world, 0.05);
    const auto b = belief(Eigen::Vector3d(4, 20, 10), Eigen::Matrix3d::Identity() * 0.01);
    EXPECT_FALSE(checker.isSafe(b));
    EXPECT_EQ(checker.freeRadius(b), 0.0);
    EXPECT_EQ(checker.collisionBound(b), 1.0);
}

TEST(EllipsoidChecker, ChiSquareRadiusAndTail)
{
    const auto none2 = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{}, 2);
    const auto none3 = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{}, 3);
    // d = 2: k^2 = -2 ln Delta; d = 3: the 0.95 chi-square quantile is 7.814728.
    EXPECT_NEAR(EllipsoidChecker(none2, 0.05).safeRadius(), std::sqrt(-2.0 * std::log(0.05)), 1e-9);
    EXPECT_NEAR(EllipsoidChecker(none3, 0.05).safeRadius(), std::sqrt(7.814728), 1e-6);
    EXPECT_NEAR(EllipsoidChecker::tail(2.0, 2), std::exp(-2.0), 1e-12);
    EXPECT_EQ(EllipsoidChecker::tail(0.0, 3), 1.0);
}

TEST(EllipsoidChecker, FreeRadiusOfAHalfPlaneWallIsTheMahalanobisDistance)
{
    // Wall x >= 3 (a wide box), mean 0, P = diag(1, 4): the largest free k is 3 (within the
    // bisection tolerance, from below), so the bound is the 2D tail at k = 3.
    const auto obs = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(3, -100), Eigen::Vector2d(10, 100))}, 2);
    const EllipsoidChecker checker(obs, 0.05);
    Eigen::Matrix2d P = Eigen::Vector2d(1.0, 4.0).asDiagonal();
    const auto b = belief(Eigen::Vector2d::Zero(), P);
    const double k = checker.freeRadius(b);
    EXPECT_LE(k, 3.0);
    EXPECT_GE(k, 3.0 - 2e-3);
    EXPECT_TRUE(checker.isSafe(b)); // k_Delta = 2.45 < 3
    EXPECT_LE(checker.collisionBound(b), 0.05);
}

TEST(EllipsoidChecker, RobotRadiusCoversAnElongatedEllipsoid)
{
    // A needle ellipsoid along the diagonal (1, 1, 0) next to the L building's wall y = 0 seen from
    // below: adding r to each semi-axis would not contain E_k + B_r there; the checker must see the
    // contact that the exact inflated solid has.
    const double r = 1.0;
    const auto world = meshWorld({"l_building.obj"}, r);
    const EllipsoidChecker checker(world, 0.05);
    const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized();
    const Eigen::Matrix3d P = 4.0 * u * u.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
    // Mean below the wall y = 0 at x = 10, z = 10; the needle's tip at k = k_Delta reaches
    // y = -h + k_Delta * 2 / sqrt(2), so with h = k_Delta * sqrt(2) + 0.9 the gap is 0.9 < r.
    const double h = checker.safeRadius() * std::sqrt(2.0) + 0.9;
    const auto b = belief(Eigen::Vector3d(10, -h, 10), P);
    EXPECT_FALSE(checker.isSafe(b));
    // With the wall 1.1 away from the tip the inflated solid is not reached (the outer ellipsoid
    // of E_k + B_r reaches 1.01 beyond the tip here).
    const auto far = belief(Eigen::Vector3d(10, -(checker.safeRadius() * std::sqrt(2.0) + 1.1), 10), P);
    EXPECT_TRUE(checker.isSafe(far));
    EXPECT_TRUE(world->closedMeshes()[0].contains(Eigen::Vector3d(10, -0.9, 10).data()));
    EXPECT_FALSE(world->closedMeshes()[0].contains(Eigen::Vector3d(10, -1.1, 10).data()));
}

TEST(EllipsoidChecker, SafeImpliesBoundWithinBudget)
{
    const auto world = meshWorld({"l_building.obj", "open_box.obj"}, 0.5);
    const EllipsoidChecker checker(world, 0.05);
    int safe = 0;
    for (const auto &b : beliefsNear(*world, 200, 41))
        if (checker.isSafe(b))
        {
            ++safe;
            EXPECT_LE(checker.collisionBound(b), 0.05);
        }
    EXPECT_GT(safe, 0) << "the cases should include safe beliefs";
}

TEST(EllipsoidChecker, ConcurrentCallsAgree)
{
    const auto world = meshWorld({"l_building.obj", "open_box.obj"}, 0.5);
    const EllipsoidChecker checker(world, 0.05);
    const auto beliefs = beliefsNear(*world, 40, 43);
    std::vector<double> expected;
    for (const auto &b : beliefs)
        expected.push_back(checker.collisionBound(b));
    std::vector<std::vector<double>> got(4);
    std::vector<std::thread> threads;
    for (auto &g : got)
        threads.emplace_back(
            [&]
            {
                for (const auto &b : beliefs)
                    g.push_back(checker.collisionBound(b));
            });
    for (auto &t : threads)
        t.join();
    for (const auto &g : got)
        EXPECT_EQ(g, expected);
}

TEST(MonteCarloChecker, UsesTheClosedMeshSolid)
{
    // A point 0.4 m outside the wall is inside the solid inflated by 0.5 m and outside the raw one.
    const auto inflated = meshWorld({"l_building.obj"}, 0.5);
    const auto raw = meshWorld({"l_building.obj"}, 0.0);
    const Eigen::Vector3d x(-0.4, 15, 10);
    EXPECT_TRUE(inflated->insideObstacle(x.data()));
    EXPECT_FALSE(raw->insideObstacle(x.data()));
    EXPECT_TRUE(raw->insideObstacle(Eigen::Vector3d(4, 20, 10).data()));
}
} // namespace gbt::risk

namespace gbt::planning
{
TEST(EllipsoidScene, CheckerFromSceneUsesTheRawClosedMesh)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::string yaml = R"(
workspace: {bounds: [[-20, 60], [-20, 60], [0, 30]]}
robot: {radius: 0.5}
system: {model: single_integrator, dt: 0.1, process_noise: 0.01, feedback_gain: 5.0, control_bounds: [-3, 3]}
obstacles:
  - {mesh: {file: ../../meshes/l_building.obj}}
  - {mesh: {file: ../../meshes/open_box.obj}}
  - {box: {min: [30, 0, 0], max: [35, 5, 10]}}
start: {mean: [-10, -10, 5], covariance: 0.25}
goal: {ball: {center: [50, 10, 5], radius: 3}}
chance: {p_safe: 0.95, checker: ellipsoid}
planner: {lambda_max: [4, 4, 4]}
)";
    const io::Scene scene = io::parseScene(yaml, std::string(GBT_SOURCE_DIR) + "/examples/scenes/inline.yaml");
    EXPECT_EQ(scene.checker, "ellipsoid");
    const BeliefProblem problem(io::problemDescription(scene));
    EXPECT_EQ(problem.validityChecker()->checker()->name(), "ellipsoid");
    const auto &obs = *problem.obstacles();
    ASSERT_EQ(obs.closedMeshes().size(), 1u);
    EXPECT_DOUBLE_EQ(obs.closedMeshes()[0].inflation(), 0.5);
    std::size_t covered = 0;
    for (std::size_t j = 0; j < obs.size(); ++j)
        covered += obs.coveredByClosedMesh(j);
    EXPECT_EQ(covered, obs.closedMeshes()[0].parts().size());
    EXPECT_LT(covered, obs.size()) << "the open box's hull and the box stay convex parts";
}
} // namespace gbt::planning
