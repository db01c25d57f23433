// A problem description built in code (no scene file): joining obstacle sets keeps each closed
// mesh on its own parts, BeliefProblem plans it, and planning's setup errors name the field.
#include "gbt/problem/ProblemDescription.h"

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/Region.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/SetupError.h"
#include "support/Ompl.h"

#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <ompl/util/Console.h>
#include <string>
#include <utility>
#include <vector>

namespace gbt::problem
{
namespace
{
geometry::ObstacleSetPtr boxes(const std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> &corners, unsigned d,
                               std::vector<geometry::ClosedMesh> closed = {})
{
    std::vector<geometry::ConvexPolytope> parts;
    for (const auto &[lo, hi] : corners)
        parts.push_back(geometry::convexParts(geometry::Region::box(lo, hi), true).front());
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), d, std::move(closed));
}

/// Environment-1-like problem in code: 20 x 20 m, single integrator, one wall, start and goal.
ProblemDescription codeProblem()
{
    ProblemDescription p;
    p.name = "in-code";
    p.workspaceLower = Eigen::Vector2d(0, 0);
    p.workspaceUpper = Eigen::Vector2d(20, 20);
    p.system = model::singleIntegrator(2, 0.1, 0.001 * Eigen::Matrix2d::Identity(), 7.0 * Eigen::Matrix2d::Identity());
    p.controlLower = Eigen::Vector2d::Constant(-10);
    p.controlUpper = Eigen::Vector2d::Constant(10);
    p.minSteps = 1;
    p.maxSteps = 10;
    p.obstacles = {boxes({{Eigen::Vector2d(9, 0), Eigen::Vector2d(11, 12)}}, 2)};
    p.startMean = Eigen::Vector2d(3, 3);
    p.startCovariance = 0.01 * Eigen::Matrix2d::Identity();
    p.goal =
        geometry::convexParts(geometry::Region::box(Eigen::Vector2d(15, 2), Eigen::Vector2d(19, 6)), false).front();
    p.planner.lambdaMax = Eigen::Vector2d::Constant(1.0);
    p.planner.lambdaLow = 0.01;
    return p;
}

/// codeProblem() with a double integrator: position and velocity, velocity bounds +-5 m/s.
ProblemDescription secondOrderProblem()
{
    ProblemDescription p = codeProblem();
    p.system = model::doubleIntegrator(2, 0.1, 0.001 * Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity(),
                                       Eigen::Matrix2d::Identity());
    p.velocityLower = Eigen::Vector2d::Constant(-5);
    p.velocityUpper = Eigen::Vector2d::Constant(5);
    p.startMean = Eigen::Vector4d(3, 3, 0, 0);
    p.startCovariance = 0.01 * Eigen::Matrix4d::Identity();
    p.planner.lambdaMax = Eigen::Vector4d::Constant(1.0);
    return p;
}

/// The key of the planning::SetupError that building \a p throws ("no error" if none).
std::string setupErrorKey(ProblemDescription p)
{
    try
    {
        planning::BeliefProblem problem(std::move(p));
    }
    catch (const planning::SetupError &e)
    {
        EXPECT_FALSE(e.reason().empty());
        EXPECT_EQ(std::string(e.what()), e.key() + ": " + e.reason());
        return e.key();
    }
    return std::string("no error");
}

TEST(ProblemDescriptionTest, JoinedObstaclesKeepEachClosedMeshOnItsParts)
{
    const geometry::TriangleMesh building = geometry::loadMesh(std::string(GBT_SOURCE_DIR) + "/meshes/l_building.obj");
    const auto a = boxes(
        {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)}, {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(3, 1, 1)}},
        3);
    const auto b =
        boxes({{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 30, 20)}}, 3, {geometry::ClosedMesh(building, 0.0, {0})});
    const geometry::ObstacleSetPtr joined = joinObstacles({a, b}, 3);
    ASSERT_EQ(joined->size(), 3u);
    ASSERT_EQ(joined->closedMeshes().size(), 1u);
    EXPECT_EQ(joined->closedMeshes()[0].parts(), std::vector<std::size_t>{2});
    EXPECT_FALSE(joined->coveredByClosedMesh(0));
    EXPECT_TRUE(joined->coveredByClosedMesh(2));
    // The L building's notch (x, y in (8, 20) x (8, 30)) is in the covering box, not in the solid.
    EXPECT_FALSE(joined->insideObstacle(Eigen::Vector3d(15, 20, 10).data()));
    EXPECT_TRUE(joined->insideObstacle(Eigen::Vector3d(2.5, 0.5, 0.5).data()));
    EXPECT_THROW(joinObstacles({a, nullptr}, 3), std::invalid_argument);
    EXPECT_THROW(joinObstacles({a}, 2), std::invalid_argument);
}

TEST(ProblemDescriptionTest, AProblemBuiltInCodePlans)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    test::reseedOmpl(3);
    planning::BeliefProblem problem(codeProblem());
    const planning::Plan plan = problem.solve(600.0, {}, 3000);
    ASSERT_TRUE(plan.exact) << "after " << plan.iterations << " iterations";
    EXPECT_TRUE(plan.verified);
    EXPECT_EQ(plan.scene, "in-code");
    EXPECT_LE(plan.maxCollisionBound, 0.05);
}

TEST(ProblemDescriptionTest, SetupErrorsNameTheField)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    auto keyOf = [](ProblemDescription p)
    {
        try
        {
            planning::BeliefProblem problem(std::move(p));
        }
        catch (const planning::SetupError &e)
        {
            EXPECT_FALSE(e.reason().empty());
            EXPECT_EQ(std::string(e.what()), e.key() + ": " + e.reason());
            return e.key();
        }
        return std::string("no error");
    };
    ProblemDescription p = codeProblem();
    p.startMean = Eigen::Vector3d(3, 3, 0);
    EXPECT_EQ(keyOf(p), "start.mean");
    p = codeProblem();
    p.startMean = Eigen::Vector2d(10, 5); // inside the wall
    EXPECT_EQ(keyOf(p), "start");
    p = codeProblem();
    p.startMean = Eigen::Vector2d(30, 5);
    EXPECT_EQ(keyOf(p), "start.mean");
    p = codeProblem();
    p.startCovariance = Eigen::Matrix3d::Identity();
    EXPECT_EQ(keyOf(p), "start.covariance");
    p = codeProblem();
    p.planner.lambdaMax = Eigen::Vector3d::Ones();
    EXPECT_EQ(keyOf(p), "planner.lambda_max");
    p = codeProblem();
    p.controlUpper = Eigen::Vector3d::Ones();
    EXPECT_EQ(keyOf(p), "system.control_bounds");
    p = codeProblem();
    p.planner.name = "rrt";
    p.chance.pathRisk = true;
    EXPECT_EQ(keyOf(p), "chance.risk");
    p = codeProblem();
    p.planner.name = "no-such-planner";
    EXPECT_EQ(keyOf(p), "planner.name");
    p = codeProblem();
    p.obstacles.push_back(nullptr);
    EXPECT_EQ(keyOf(p), "obstacles");
    p = codeProblem();
    p.goal =
        geometry::convexParts(geometry::Region::box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), false).front();
    EXPECT_EQ(keyOf(p), "goal");
}

TEST(ProblemDescriptionTest, BadNumbersAreSetupErrorsNamingTheField)
{
    // What the Python module lets code set: NaN, inverted or overflowing bounds, a NaN start, a
    // covariance that is not SPD, a bad step or step range. Each is a SetupError at its key,
    // never an assertion or a crash in OMPL or the planner.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<std::function<void(ProblemDescription &)>, std::string>> cases{
        {[&](ProblemDescription &p) { p.controlLower[0] = nan; }, "system.control_bounds"},
        {[&](ProblemDescription &p) { p.controlUpper[1] = inf; }, "system.control_bounds"},
        {[](ProblemDescription &p) { p.controlLower[0] = 11.0; }, "system.control_bounds"},
        {[](ProblemDescription &p) { p.controlLower = Eigen::Vector2d::Constant(-1e308); }, "system.control_bounds"},
        {[](ProblemDescription &p) { p.controlUpper = Eigen::Vector2d::Constant(1e308); }, "system.control_bounds"},
        {[&](ProblemDescription &p) { p.workspaceLower[1] = nan; }, "workspace.bounds"},
        {[](ProblemDescription &p) { p.workspaceLower[0] = 25.0; }, "workspace.bounds"},
        {[](ProblemDescription &p) { p.workspaceUpper[0] = 0.0; }, "workspace.bounds"},
        {[](ProblemDescription &p)
         {
             p.workspaceLower = Eigen::Vector2d::Constant(-1e308);
             p.workspaceUpper = Eigen::Vector2d::Constant(1e308);
         },
         "workspace.bounds"},
        {[](ProblemDescription &p)
         {
             p.workspaceLower = Eigen::Vector2d::Constant(-1e307);
             p.workspaceUpper = Eigen::Vector2d::Constant(1e307);
         },
         "workspace.bounds"},
        {[&](ProblemDescription &p) { p.startMean[0] = nan; }, "start.mean"},
        {[&](ProblemDescription &p) { p.startCovariance(0, 0) = nan; }, "start.covariance"},
        {[](ProblemDescription &p) { p.startCovariance = -Eigen::Matrix2d::Identity(); }, "start.covariance"},
        {[](ProblemDescription &p) { p.startCovariance(0, 1) = 1.0; }, "start.covariance"},
        {[](ProblemDescription &p) { p.system.dt = 0.0; }, "system.dt"},
        {[&](ProblemDescription &p) { p.system.dt = nan; }, "system.dt"},
        {[](ProblemDescription &p) { p.minSteps = 0; }, "system.steps"},
        {[](ProblemDescription &p) { p.minSteps = 11; }, "system.steps"},
        {[](ProblemDescription &p) { p.chance.pSafe = 1.5; }, "chance.p_safe"},
        {[&](ProblemDescription &p) { p.chance.pSafe = nan; }, "chance.p_safe"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k)
    {
        ProblemDescription p = codeProblem();
        cases[k].first(p);
        EXPECT_EQ(setupErrorKey(p), cases[k].second) << "case " << k;
    }
    const std::vector<std::function<void(ProblemDescription &)>> velocity{
        [&](ProblemDescription &p) { p.velocityLower[0] = nan; },
        [](ProblemDescription &p) { p.velocityLower[1] = 6.0; },
        [](ProblemDescription &p)
        {
            p.velocityLower = Eigen::Vector2d::Constant(-1e308);
            p.velocityUpper = Eigen::Vector2d::Constant(1e308);
        },
    };
    for (std::size_t k = 0; k < velocity.size(); ++k)
    {
        ProblemDescription p = secondOrderProblem();
        velocity[k](p);
        EXPECT_EQ(setupErrorKey(p), "system.velocity_bounds") << "case " << k;
    }
    EXPECT_EQ(setupErrorKey(secondOrderProblem()), "no error");
}

TEST(ProblemDescriptionTest, HugeAndInfiniteTimeLimitsRunTheIterationLimit)
{
    // A time limit beyond the int64 nanoseconds of the clock (about 9.2e9 s) is no limit: the
    // iteration limit ends planning. An infinite time needs one.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    test::reseedOmpl(3);
    planning::BeliefProblem problem(codeProblem());
    for (const double seconds : {1e10, 1e300, std::numeric_limits<double>::infinity()})
        EXPECT_EQ(problem.solve(seconds, {}, 50).iterations, 50u) << seconds;
    EXPECT_THROW(problem.solve(std::numeric_limits<double>::infinity()), std::invalid_argument);
    EXPECT_THROW(problem.solve(std::numeric_limits<double>::quiet_NaN(), {}, 50), std::invalid_argument);
}
} // namespace
} // namespace gbt::problem
