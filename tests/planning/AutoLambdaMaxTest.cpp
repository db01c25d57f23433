// lambda_max: auto uses the planner's own sum_of_bounds checker, culled through the obstacle set's
// CollisionWorld in worlds of 16 parts or more: its answer follows the culled bound's closed form.
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

namespace gbt::planning
{
TEST(AutoLambdaMaxTest, CulledWorldFollowsTheCulledBound)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    io::Scene scene = io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/env1_open.yaml");
    // A wall across the workspace, y in [40, 60], as 20 boxes 5 m wide (culled: >= 16 parts).
    for (int k = 0; k < 20; ++k)
        scene.obstacles.push_back({geometry::Region::box(Eigen::Vector2d(5 * k, 40), Eigen::Vector2d(5 * k + 5, 60))});
    const Eigen::VectorXd lm = autoLambdaMax(io::problemDescription(scene), 41);
    // At the best mean y = 20 with variance lambda on y, the first culling box (tail alpha = 0.1
    // Delta) meets one wall box (the one at the mean's x) and not all 20, so that box's bound is
    // alpha + Phi(-20 / sigma) (the wall box's face y = 40) plus leaving the workspace,
    // Phi(-20 / sigma) + Phi(-80 / sigma): it is <= Delta iff sigma <= 20 / z,
    // z = Phi^-1(1 - 0.45 Delta) (the far exit term is below 1e-9 of Delta there). The checker
    // returns the smallest bound over a ladder of larger boxes with smaller tails, so its bound is
    // at most this one (lambda_max at least the value it gives) and at least the two terms every
    // larger box keeps, 2 Phi(-20 / sigma) (lambda_max at most (20 / z0)^2, z0 = Phi^-1(1 - Delta / 2)).
    // The grid's cell centres lie within h / 2 of y = 20.
    const double delta = 1.0 - scene.pSafe, z = risk::normalQuantile(1.0 - 0.45 * delta), h = 100.0 / 41.0;
    const double z0 = risk::normalQuantile(1.0 - 0.5 * delta);
    EXPECT_GE(lm[1], ((20.0 - h / 2) / z) * ((20.0 - h / 2) / z));
    EXPECT_LE(lm[1], 1.001 * (20.0 / z0) * (20.0 / z0));
    // Along x at y = 20 no wall box is met by the first box: alpha + 2 Phi(-50 / sigma) <= Delta
    // (centre x = 50) gives the lower limit; the exit terms 2 Phi(-50 / sigma) alone the upper one.
    const double hx = 100.0 / 41.0;
    EXPECT_GE(lm[0], ((50.0 - hx / 2) / z) * ((50.0 - hx / 2) / z));
    EXPECT_LE(lm[0], 1.001 * (50.0 / z0) * (50.0 / z0));
}

TEST(AutoLambdaMaxTest, ReturnedValueIsUnsafeEverywhereAndJustBelowIsSafeSomewhere)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    io::Scene scene = io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/uav3d_mesh_single.yaml");
    scene.obstacles.clear();
    // 64 boxes in a 4 x 4 x 4 grid of 25 x 25 x 7.5 m cells over the 100 x 100 x 30 workspace.
    std::vector<geometry::ConvexPolytope> parts;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k)
                parts.push_back(geometry::ConvexPolytope::box(Eigen::Vector3d(25 * i + 5, 25 * j + 8, 7.5 * k + 2),
                                                              Eigen::Vector3d(25 * i + 15, 25 * j + 14, 7.5 * k + 4)));
    const auto obstacles = std::make_shared<geometry::ObstacleSet>(parts, 3);
    const unsigned g = 9;
    const Eigen::VectorXd lm = autoLambdaMax(io::problemDescription(scene), obstacles, g, {});
    // The definition, checked over the same grid with the planner's checker.
    const auto checker = risk::makeChecker("sum_of_bounds", obstacles, 1.0 - scene.pSafe);
    const Eigen::VectorXd lo = scene.workspaceLower, hi = scene.workspaceUpper;
    auto bound = [&](const Eigen::Vector3d &x, unsigned axis, double lambda)
    {
        risk::WorkspaceBelief b;
        b.mean = x;
        b.P = risk::WorkspaceMatrix::Identity(3, 3) * 1e-6;
        b.P(axis, axis) = lambda;
        double p = checker->collisionBound(b);
        for (unsigned i = 0; i < 3; ++i)
        {
            const double s = std::sqrt(b.P(i, i));
            p += risk::normalCdf((lo[i] - x[i]) / s) + risk::normalCdf((x[i] - hi[i]) / s);
        }
        return p;
    };
    for (unsigned axis = 0; axis < 3; ++axis)
    {
        bool safeBelow = false;
        for (unsigned a = 0; a < g; ++a)
            for (unsigned b = 0; b < g; ++b)
                for (unsigned c = 0; c < g; ++c)
                {
                    const Eigen::Vector3d x(lo[0] + (hi[0] - lo[0]) * (a + 0.5) / g,
                                            lo[1] + (hi[1] - lo[1]) * (b + 0.5) / g,
                                            lo[2] + (hi[2] - lo[2]) * (c + 0.5) / g);
                    if (obstacles->containsPoint(x.data()))
                        continue;
                    EXPECT_GT(bound(x, axis, lm[axis]), 1.0 - scene.pSafe)
                        << "axis " << axis << " at " << x.transpose();
                    safeBelow = safeBelow || bound(x, axis, lm[axis] / 1.001) <= 1.0 - scene.pSafe;
                }
        EXPECT_TRUE(safeBelow) << "axis " << axis << ": lambda_max / 1.001 = " << lm[axis] / 1.001;
    }
}
} // namespace gbt::planning
