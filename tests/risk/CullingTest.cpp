// Broadphase-culled sum of bounds against the plain sum and a Monte Carlo reference, on seeded
// random worlds of many parts around random correlated beliefs (2D and 3D).
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"
#include "support/MeshWorld.h"
#include "support/Random.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

namespace gbt::risk
{
namespace
{
using geometry::ConvexPolytope;
using geometry::ObstacleSet;
using geometry::ObstacleSetPtr;

/// Boxes and inscribed-ball polytopes, \a count of them in [0, 60]^d.
ObstacleSetPtr randomWorld(std::mt19937 &rng, unsigned d, int count)
{
    std::vector<ConvexPolytope> parts;
    for (int j = 0; j < count; ++j)
    {
        const Eigen::VectorXd c = test::randomVector(rng, d, 0.0, 60.0);
        if (j % 2 == 1)
            parts.push_back(ConvexPolytope::inscribedInBall(c, 0.3 + std::abs(c[0] - 30.0) / 20.0));
        else
        {
            const Eigen::VectorXd half = test::randomVector(rng, d, 0.2, 2.0);
            parts.push_back(ConvexPolytope::box(c - half, c + half));
        }
    }
    return std::make_shared<ObstacleSet>(std::move(parts), d);
}

WorkspaceBelief randomBelief(std::mt19937 &rng, unsigned d)
{
    WorkspaceBelief b;
    b.mean = test::randomVector(rng, d, 0.0, 60.0);
    b.P = test::randomSpd(rng, d, 0.01, 4.0);
    return b;
}

constexpr double kDelta = 0.05;
constexpr double kShare = 0.1;

/// A mesh world of 20 parts (>= 16, so that the planner culls) inflated by the robot radius.
struct InflatedMeshWorld
{
    std::vector<ConvexPolytope> raw;
    ObstacleSetPtr obstacles;
};

InflatedMeshWorld inflatedMeshWorld(std::mt19937 &rng, unsigned d, double r)
{
    InflatedMeshWorld w;
    w.raw = d == 2 ? test::meshWorld2D(rng, 20) : test::meshWorld3D(rng, 20);
    std::vector<ConvexPolytope> parts;
    for (const auto &p : w.raw)
        parts.push_back(p.inflated(r));
    w.obstacles = std::make_shared<ObstacleSet>(std::move(parts), d);
    return w;
}

constexpr double kRobotRadius = 0.5;
} // namespace

TEST(Culling, RadiusIsTheChiSquareQuantileOfTheTail)
{
    std::mt19937 rng(1);
    for (unsigned d : {2u, 3u})
    {
        const CulledSumOfBoundsChecker c(randomWorld(rng, d, 10), kDelta, kShare);
        EXPECT_DOUBLE_EQ(c.tail(), kShare * kDelta);
        // 2 dof: P(chi2 > k^2) = exp(-k^2 / 2) in closed form.
        if (d == 2)
            EXPECT_NEAR(std::exp(-c.radius() * c.radius() / 2.0), kShare * kDelta, 1e-12);
        else
            EXPECT_NEAR(c.radius() * c.radius(), chiSquareQuantile(3, 1.0 - kShare * kDelta), 1e-12);
    }
}

TEST(Culling, AgreesWithThePlainSumWithinAlpha)
{
    // culled <= plain + alpha always (the near parts are a subset); it may be lower, where far
    // parts' face bounds are loose, but never below the truth (next test).
    for (unsigned d : {2u, 3u})
    {
        std::mt19937 rng(10 + d);
        int culledSome = 0;
        for (int w = 0; w < 6; ++w)
        {
            const auto obstacles = randomWorld(rng, d, 400);
            const SumOfBoundsChecker plain(obstacles, kDelta);
            const CulledSumOfBoundsChecker culled(obstacles, kDelta, kShare);
            for (int i = 0; i < 200; ++i)
            {
                const WorkspaceBelief b = randomBelief(rng, d);
                const double pb = plain.collisionBound(b), cb = culled.collisionBound(b);
                EXPECT_LE(cb, pb + culled.tail() + 1e-12) << d << "D world " << w << " belief " << i;
                EXPECT_GE(cb, 0.0);
                EXPECT_LE(cb, 1.0);
                EXPECT_EQ(culled.isSafe(b), cb <= kDelta);
                culledSome += cb != pb ? 1 : 0;
            }
        }
        EXPECT_GT(culledSome, 100) << "the worlds must be large enough for culling to matter";
    }
}

TEST(Culling, BoundIsSoundAgainstMonteCarlo)
{
    // Bonferroni over the cases as in CheckerSuiteTest: a sound bound lies below its reference's
    // lower limit only with family-wise probability 1e-3.
    constexpr int kCases = 120;
    const double confidence = 1.0 - 1e-3 / kCases;
    for (unsigned d : {2u, 3u})
    {
        std::mt19937 rng(20 + d);
        const auto obstacles = randomWorld(rng, d, 300);
        const CulledSumOfBoundsChecker culled(obstacles, kDelta, kShare);
        int unsound = 0, nonzero = 0;
        for (int i = 0; i < kCases; ++i)
        {
            WorkspaceBelief b = randomBelief(rng, d);
            b.P *= 4.0; // wide beliefs reach several parts
            const MonteCarloChecker reference(obstacles, kDelta, 20000, confidence, 500 + i);
            const MonteCarloEstimate mc = reference.estimate(b);
            nonzero += mc.hits > 0 ? 1 : 0;
            if (culled.collisionBound(b) < mc.lower)
                ++unsound;
        }
        EXPECT_EQ(unsound, 0) << d << "D";
        EXPECT_GT(nonzero, kCases / 4) << "the beliefs must meet obstacles to test anything";
    }
}

TEST(Culling, FarBeliefCostsOnlyTheTailFloorAndNearWorldIsThePlainSum)
{
    const auto obstacles = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(10, 10), Eigen::Vector2d(11, 11)),
                                    ConvexPolytope::box(Eigen::Vector2d(12, 10), Eigen::Vector2d(13, 11))},
        2);
    const CulledSumOfBoundsChecker culled(obstacles, kDelta, kShare);
    const SumOfBoundsChecker plain(obstacles, kDelta);
    WorkspaceBelief b;
    b.mean = WorkspaceVector::Zero(2);
    b.P = WorkspaceMatrix::Identity(2, 2);
    // Nothing near: the grown box's tail floor, not alpha (path-wise risk adds these up).
    EXPECT_DOUBLE_EQ(culled.collisionBound(b), culled.minTail());
    EXPECT_LT(culled.minTail(), 1e-5 * culled.tail());
    b.P = WorkspaceMatrix::Identity(2, 2) * 100.0; // E's box covers both parts: nothing culled
    EXPECT_DOUBLE_EQ(culled.collisionBound(b), plain.collisionBound(b));
    b.mean = (WorkspaceVector(2) << 10.5, 10.5).finished(); // mean inside a part
    b.P = WorkspaceMatrix::Identity(2, 2) * 0.01;
    EXPECT_FALSE(culled.isSafe(b));
}

TEST(Culling, FactoryCullsLargeWorldsOnly)
{
    std::mt19937 rng(3);
    const auto small = randomWorld(rng, 2, static_cast<int>(CheckerOptions::kDefaultCullingMinParts) - 1);
    const auto large = randomWorld(rng, 2, static_cast<int>(CheckerOptions::kDefaultCullingMinParts));
    const auto s = makeChecker("sum_of_bounds", small, kDelta);
    const auto l = makeChecker("sum_of_bounds", large, kDelta);
    EXPECT_NE(dynamic_cast<const SumOfBoundsChecker *>(s.get()), nullptr);
    EXPECT_NE(dynamic_cast<const CulledSumOfBoundsChecker *>(l.get()), nullptr);
    EXPECT_EQ(l->name(), "sum_of_bounds");
    CheckerOptions never;
    never.cullingMinParts = 0;
    EXPECT_NE(dynamic_cast<const SumOfBoundsChecker *>(makeChecker("sum_of_bounds", large, kDelta, never).get()),
              nullptr);
    CheckerOptions bad;
    bad.cullingTailShare = 1.0;
    EXPECT_THROW(makeChecker("sum_of_bounds", large, kDelta, bad), std::invalid_argument);
    EXPECT_THROW(CulledSumOfBoundsChecker(large, kDelta, 0.0), std::invalid_argument);
}
} // namespace gbt::risk

namespace gbt::risk
{
TEST(Culling, ShellBeliefsInInflatedMeshWorldsAreSound)
{
    // Means between a mesh part and its inflated boundary (0.8 r outside the part's own box),
    // with covariances small enough (sigma 0.01 to 0.15 m) that the culling ellipsoid's box does
    // not reach the raw part: culling must use the inflated part's box. Bonferroni over both
    // dimensions' cases as in Culling.BoundIsSoundAgainstMonteCarlo.
    constexpr int kCases = 60;
    const double confidence = 1.0 - 1e-3 / (2 * kCases);
    for (unsigned d : {2u, 3u})
    {
        std::mt19937 rng(40 + d);
        const InflatedMeshWorld w = inflatedMeshWorld(rng, d, kRobotRadius);
        const CulledSumOfBoundsChecker culled(w.obstacles, kDelta, kShare);
        int unsound = 0;
        double worstBound = 0.0, worstLower = 0.0;
        for (int i = 0; i < kCases; ++i)
        {
            WorkspaceBelief b;
            b.mean = test::shellPoint(rng, w.raw[static_cast<std::size_t>(i) % w.raw.size()], kRobotRadius, 0.8);
            b.P = test::randomSpd(rng, static_cast<int>(d), 1e-4, 0.0225);
            const MonteCarloChecker reference(w.obstacles, kDelta, 20000, confidence, 700 + i);
            const MonteCarloEstimate mc = reference.estimate(b);
            const double bound = culled.collisionBound(b);
            if (bound < mc.lower)
            {
                if (++unsound == 1 || mc.lower - bound > worstLower - worstBound)
                {
                    worstBound = bound;
                    worstLower = mc.lower;
                }
            }
        }
        EXPECT_EQ(unsound, 0) << d << "D: of " << kCases << " shell beliefs; worst: bound " << worstBound
                              << " below the Monte Carlo lower limit " << worstLower;
    }
}

TEST(Culling, SegmentThroughInflationShellHitsThePart)
{
    // The segment test (the planner's thin-wall rule) against sampled points: a segment with a
    // point inside an inflated part must be reported, whether or not it meets the raw part's box.
    for (unsigned d : {2u, 3u})
    {
        std::mt19937 rng(50 + d);
        const InflatedMeshWorld w = inflatedMeshWorld(rng, d, kRobotRadius);
        const geometry::CollisionWorld &world = w.obstacles->world();
        int withInside = 0, missed = 0;
        auto check = [&](const Eigen::VectorXd &a, const Eigen::VectorXd &b)
        {
            bool inside = false;
            for (int s = 0; s <= 200 && !inside; ++s)
            {
                const Eigen::VectorXd x = a + (b - a) * (s / 200.0);
                inside = w.obstacles->containsPoint(x.data());
            }
            withInside += inside ? 1 : 0;
            missed += inside && !world.segmentHits(a.data(), b.data()) ? 1 : 0;
        };
        for (std::size_t j = 0; j < w.raw.size(); ++j)
            for (int k = 0; k < 10; ++k)
            {
                // Through a shell point (inside the inflated part), 0.05 r either side.
                const Eigen::VectorXd x = test::shellPoint(rng, w.raw[j], kRobotRadius, 0.8);
                const Eigen::VectorXd t = 0.05 * kRobotRadius * test::randomVector(rng, d, -1.0, 1.0).normalized();
                check(x - t, x + t);
                // A random segment of up to 3 m near the part.
                const Eigen::VectorXd c = 0.5 * (w.raw[j].lower() + w.raw[j].upper());
                const Eigen::VectorXd a = c + test::randomVector(rng, d, -4.0, 4.0);
                check(a, a + test::randomVector(rng, d, -1.5, 1.5));
            }
        EXPECT_GT(withInside, static_cast<int>(w.raw.size()) * 10) << "the segments must reach the parts";
        EXPECT_EQ(missed, 0) << d << "D: " << missed << " of " << withInside
                             << " segments with a sampled point inside an inflated part were not reported";
    }
}
} // namespace gbt::risk
