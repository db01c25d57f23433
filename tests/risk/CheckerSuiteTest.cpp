// The shared suite every chance checker must pass: soundness against a Monte Carlo reference
// on random beliefs (correlated covariances included) and random convex worlds in 2D and 3D.
#include "gbt/risk/Checkers.h"
#include "support/MeshWorld.h"
#include "support/Random.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <string>

namespace gbt::risk
{
namespace
{
using geometry::ConvexPolytope;
using geometry::ObstacleSet;
using geometry::ObstacleSetPtr;

/// A random convex polygon: a regular k-gon, stretched and rotated, around centre c.
ConvexPolytope randomConvexPolygon(std::mt19937 &rng, const Eigen::Vector2d &c)
{
    std::uniform_int_distribution<int> sides(3, 8);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int k = sides(rng);
    const double sx = 1.0 + 6.0 * u(rng), sy = 1.0 + 6.0 * u(rng), th = 2.0 * M_PI * u(rng);
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(th).toRotationMatrix();
    std::vector<Eigen::Vector2d> v;
    for (int i = 0; i < k; ++i)
    {
        const double a = 2.0 * M_PI * i / k;
        v.push_back(c + R * Eigen::Vector2d(sx * std::cos(a), sy * std::sin(a)));
    }
    return ConvexPolytope::convexPolygon(v);
}

struct Case
{
    ObstacleSetPtr obstacles;
    WorkspaceBelief belief;
};

/// Random worlds of 1-4 parts near a random belief whose covariance is correlated and whose
/// eigenvalues span [0.05, 20].
std::vector<Case> randomCases(unsigned d, int count, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> parts(1, 4);
    std::vector<Case> cases;
    for (int c = 0; c < count; ++c)
    {
        Case k;
        const Eigen::VectorXd mu = test::randomVector(rng, d, -5.0, 5.0);
        std::vector<ConvexPolytope> polys;
        const int np = parts(rng);
        for (int j = 0; j < np; ++j)
        {
            const Eigen::VectorXd centre = mu + test::randomVector(rng, d, -8.0, 8.0);
            if (d == 2 && j % 2 == 1)
                polys.push_back(randomConvexPolygon(rng, centre));
            else if (d == 3 && j % 2 == 1)
                polys.push_back(ConvexPolytope::inscribedInBall(centre, 1.0 + 4.0 * std::abs(centre[0] - mu[0]) / 8.0));
            else
            {
                const Eigen::VectorXd half = test::randomVector(rng, d, 0.5, 4.0);
                polys.push_back(ConvexPolytope::box(centre - half, centre + half));
            }
        }
        k.obstacles = std::make_shared<ObstacleSet>(std::move(polys), d);
        k.belief.mean = mu;
        k.belief.P = test::randomSpd(rng, d, 0.05, 20.0);
        cases.push_back(std::move(k));
    }
    return cases;
}

/// Beliefs in the inflation shell of a mesh world of 20 parts (>= 16: the planner's sum of bounds
/// culls) inflated by the robot radius 0.5: means 0.8 r outside a raw part's box, within r of
/// it; position standard deviations 0.01 to 0.5 m.
std::vector<Case> shellCases(unsigned d, int count, unsigned seed)
{
    constexpr double r = 0.5;
    std::mt19937 rng(seed);
    const auto raw = d == 2 ? test::meshWorld2D(rng, 20) : test::meshWorld3D(rng, 20);
    std::vector<ConvexPolytope> parts;
    for (const auto &p : raw)
        parts.push_back(p.inflated(r));
    const auto obstacles = std::make_shared<ObstacleSet>(std::move(parts), d);
    std::vector<Case> cases;
    for (int c = 0; c < count; ++c)
    {
        Case k;
        k.obstacles = obstacles;
        k.belief.mean = test::shellPoint(rng, raw[static_cast<std::size_t>(c) % raw.size()], r, 0.8);
        k.belief.P = test::randomSpd(rng, static_cast<int>(d), 1e-4, 0.25);
        cases.push_back(std::move(k));
    }
    return cases;
}

// Family-wise error: each reference interval has two-sided confidence 1 - alpha / cases, so the
// probability that any true probability lies below its reference lower limit is at most alpha
// (Bonferroni); a sound bound is then below the lower limit only with that probability.
constexpr double kFamilyAlpha = 1e-3;
constexpr std::size_t kReferenceSamples = 20000;

/// Counts the cases whose bound lies below the Monte Carlo reference's lower confidence limit.
int countUnsound(const std::vector<Case> &cases, const std::function<ChanceCheckerPtr(const ObstacleSetPtr &)> &make)
{
    const double confidence = 1.0 - kFamilyAlpha / static_cast<double>(cases.size());
    int unsound = 0;
    for (std::size_t i = 0; i < cases.size(); ++i)
    {
        const auto &c = cases[i];
        const auto checker = make(c.obstacles);
        const MonteCarloChecker reference(c.obstacles, 0.05, kReferenceSamples, confidence, 1000 + i);
        const MonteCarloEstimate mc = reference.estimate(c.belief);
        if (checker->collisionBound(c.belief) < mc.lower)
            ++unsound;
    }
    return unsound;
}

/// Blackmore's bound with the covariance's diagonal only, as in the paper's original code:
/// unsound for correlated covariances. Used to show that the suite can fail.
class DiagonalOnlyChecker : public ChanceChecker
{
public:
    using ChanceChecker::ChanceChecker;
    std::string name() const override { return "diagonal_only"; }
    double collisionBound(const WorkspaceBelief &b) const override
    {
        WorkspaceBelief diag = b;
        diag.P = b.P.diagonal().asDiagonal();
        const SumOfBoundsChecker inner(obstacles_, delta_);
        return inner.collisionBound(diag);
    }
};

struct SegmentCase
{
    ObstacleSetPtr obstacles;
    WorkspaceSegment segment;
};

/// Random steps among 1-4 random parts: the earlier end N(mu, P1), the later end
/// x2 = mu + v + M (x1 - mu) + w with M = I + a random orthogonal matrix times 0.25 and
/// w ~ N(0, Q) (the law of a closed-loop step: P2 = M P1 M^T + Q, Cov(x2, x1) = M P1), a
/// displacement v of up to 6 m per axis, so that many segments pass parts their ends avoid.
std::vector<SegmentCase> randomSegmentCases(unsigned d, int count, unsigned seed)
{
    std::mt19937 rng(seed);
    std::vector<SegmentCase> cases;
    for (const Case &c : randomCases(d, count, seed))
    {
        SegmentCase k;
        k.obstacles = c.obstacles;
        k.segment.from = c.belief;
        k.segment.from.P = test::randomSpd(rng, static_cast<int>(d), 0.01, 4.0);
        const Eigen::MatrixXd M =
            Eigen::MatrixXd::Identity(d, d) + 0.25 * test::randomOrthogonal(rng, static_cast<int>(d));
        const Eigen::MatrixXd Q = test::randomSpd(rng, static_cast<int>(d), 0.001, 0.5);
        k.segment.to.mean = c.belief.mean + test::randomVector(rng, static_cast<int>(d), -6.0, 6.0);
        const Eigen::MatrixXd P1 = k.segment.from.P;
        const Eigen::MatrixXd P2 = M * P1 * M.transpose() + Q;
        k.segment.to.P = 0.5 * (P2 + P2.transpose());
        k.segment.cross = M * P1;
        cases.push_back(std::move(k));
    }
    return cases;
}

/// True if the segment [a, b] meets the convex part j = {a_i^T x <= b_i} (clipping the segment's
/// parameter interval [0, 1] face by face).
bool segmentMeetsPart(const ObstacleSet &obs, std::size_t j, const Eigen::VectorXd &a, const Eigen::VectorXd &b)
{
    double lo = 0.0, hi = 1.0;
    for (std::size_t f = obs.faceBegin(j); f < obs.faceBegin(j + 1) && lo <= hi; ++f)
    {
        const Eigen::Map<const Eigen::VectorXd> n(obs.normal(f), obs.dimension());
        const double at = n.dot(a), slope = n.dot(b - a), rhs = obs.offset(f) - at; // slope t <= rhs
        if (slope > 0.0)
            hi = std::min(hi, rhs / slope);
        else if (slope < 0.0)
            lo = std::max(lo, rhs / slope);
        else if (rhs < 0.0)
            return false;
    }
    return lo <= hi;
}

/// Monte Carlo reference of P(the segment between the two jointly Gaussian ends meets a part).
MonteCarloEstimate segmentReference(const SegmentCase &c, std::size_t samples, double confidence, unsigned seed)
{
    const auto d = c.segment.from.mean.size();
    Eigen::MatrixXd joint(2 * d, 2 * d);
    joint << c.segment.from.P, c.segment.cross.transpose(), c.segment.cross, c.segment.to.P;
    const Eigen::LLT<Eigen::MatrixXd> llt(joint);
    EXPECT_EQ(llt.info(), Eigen::Success);
    const Eigen::MatrixXd L = llt.matrixL();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::size_t hits = 0;
    Eigen::VectorXd z(2 * d);
    for (std::size_t s = 0; s < samples; ++s)
    {
        for (Eigen::Index i = 0; i < 2 * d; ++i)
            z[i] = normal(rng);
        const Eigen::VectorXd x = L * z;
        const Eigen::VectorXd a = c.segment.from.mean + x.head(d), b = c.segment.to.mean + x.tail(d);
        for (std::size_t j = 0; j < c.obstacles->size(); ++j)
            if (segmentMeetsPart(*c.obstacles, j, a, b))
            {
                ++hits;
                break;
            }
    }
    return clopperPearson(hits, samples, confidence);
}

/// Counts the segment cases whose bound lies below the reference's lower confidence limit
/// (Bonferroni over the cases, as countUnsound()); \a hitCases receives the cases with a
/// reference estimate above 1e-3 (where a bound can be caught).
int countUnsoundSegments(const std::vector<SegmentCase> &cases, const std::function<double(const SegmentCase &)> &bound,
                         int *hitCases = nullptr)
{
    const double confidence = 1.0 - kFamilyAlpha / static_cast<double>(cases.size());
    int unsound = 0;
    for (std::size_t i = 0; i < cases.size(); ++i)
    {
        const MonteCarloEstimate mc = segmentReference(cases[i], kReferenceSamples, confidence, 3000 + i);
        if (hitCases != nullptr && mc.estimate > 1e-3)
            ++*hitCases;
        if (bound(cases[i]) < mc.lower)
            ++unsound;
    }
    return unsound;
}

class CheckerSuite : public ::testing::TestWithParam<std::string>
{
protected:
    ChanceCheckerPtr make(const ObstacleSetPtr &obstacles, double delta = 0.05) const
    {
        CheckerOptions options;
        options.monteCarloSamples = 20000;
        options.seed = 7;
        // "sum_of_bounds_culled": the broadphase-culled sum of bounds, forced on these small worlds,
        // with a tail alpha = 1e-3 Delta below the zero-hit Monte Carlo limit that
        // FarFromObstaclesIsSafe compares with (CullingTest covers the default tail share).
        if (GetParam() == "sum_of_bounds_culled")
        {
            options.cullingMinParts = 1;
            options.cullingTailShare = 1e-3;
            return makeChecker("sum_of_bounds", obstacles, delta, options);
        }
        return makeChecker(GetParam(), obstacles, delta, options);
    }
    /// No case's segment bound below its reference, and at least \a minHits cases near enough to a
    /// part for an unsound bound to be caught.
    void expectSoundSegments(const std::vector<SegmentCase> &cases, int minHits) const
    {
        int hit = 0;
        EXPECT_EQ(countUnsoundSegments(
                      cases, [this](const SegmentCase &c) { return make(c.obstacles)->segmentBound(c.segment); }, &hit),
                  0);
        EXPECT_GT(hit, minHits) << "too few cases near the parts to test anything";
    }
};
} // namespace

TEST_P(CheckerSuite, BoundIsSoundAgainstMonteCarlo2D)
{
    const auto cases = randomCases(2, 150, 11);
    EXPECT_EQ(countUnsound(cases, [this](const ObstacleSetPtr &o) { return make(o); }), 0);
}

TEST_P(CheckerSuite, BoundIsSoundAgainstMonteCarlo3D)
{
    const auto cases = randomCases(3, 100, 12);
    EXPECT_EQ(countUnsound(cases, [this](const ObstacleSetPtr &o) { return make(o); }), 0);
}

TEST_P(CheckerSuite, InflationShellOfMeshWorldIsSound2D)
{
    EXPECT_EQ(countUnsound(shellCases(2, 60, 14), [this](const ObstacleSetPtr &o) { return make(o); }), 0);
}

TEST_P(CheckerSuite, InflationShellOfMeshWorldIsSound3D)
{
    EXPECT_EQ(countUnsound(shellCases(3, 60, 15), [this](const ObstacleSetPtr &o) { return make(o); }), 0);
}

TEST_P(CheckerSuite, NonFiniteOrNonSpdBeliefIsUnsafe)
{
    // A NaN or infinite mean or covariance entry, or a covariance that is not symmetric positive
    // definite, must give bound 1 and unsafe through the checker itself (not only because a state
    // space's bounds check runs first), in an empty world, a world far from the belief, and a
    // world that the planner culls.
    for (unsigned d : {2u, 3u})
    {
        std::mt19937 rng(60 + d);
        std::vector<ConvexPolytope> far{
            ConvexPolytope::box(Eigen::VectorXd::Constant(d, 10.0), Eigen::VectorXd::Constant(d, 12.0))};
        std::vector<ConvexPolytope> mesh;
        for (const auto &p : d == 2 ? test::meshWorld2D(rng, 20) : test::meshWorld3D(rng, 20))
            mesh.push_back(p.inflated(0.5));
        const std::vector<ObstacleSetPtr> worlds{std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{}, d),
                                                 std::make_shared<ObstacleSet>(std::move(far), d),
                                                 std::make_shared<ObstacleSet>(std::move(mesh), d)};
        const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
        WorkspaceBelief valid;
        valid.mean = WorkspaceVector::Constant(d, -5.0);
        valid.P = WorkspaceMatrix::Identity(d, d) * 0.01;
        std::vector<std::pair<std::string, WorkspaceBelief>> bad;
        auto add = [&](const std::string &what, const std::function<void(WorkspaceBelief &)> &edit)
        {
            WorkspaceBelief b = valid;
            edit(b);
            bad.emplace_back(what, b);
        };
        add("NaN mean", [&](WorkspaceBelief &b) { b.mean[0] = nan; });
        add("+inf mean", [&](WorkspaceBelief &b) { b.mean[1] = inf; });
        add("-inf mean", [&](WorkspaceBelief &b) { b.mean[0] = -inf; });
        add("NaN variance", [&](WorkspaceBelief &b) { b.P(0, 0) = nan; });
        add("NaN covariance", [&](WorkspaceBelief &b) { b.P(0, 1) = b.P(1, 0) = nan; });
        add("infinite variance", [&](WorkspaceBelief &b) { b.P(1, 1) = inf; });
        add("indefinite", [&](WorkspaceBelief &b) { b.P(0, 1) = b.P(1, 0) = 0.02; });
        add("negative definite", [&](WorkspaceBelief &b) { b.P = -b.P; });
        add("zero", [&](WorkspaceBelief &b) { b.P.setZero(); });
        add("singular", [&](WorkspaceBelief &b) { b.P(0, 0) = 0.0; });
        add("not symmetric", [&](WorkspaceBelief &b) { b.P(0, 1) = 0.005; });
        for (std::size_t w = 0; w < worlds.size(); ++w)
        {
            const auto checker = make(worlds[w]);
            EXPECT_TRUE(checker->isSafe(valid)) << d << "D world " << w << ": the control belief must be safe";
            for (const auto &[what, b] : bad)
            {
                double bound = -1.0;
                bool safe = true;
                EXPECT_NO_THROW(bound = checker->collisionBound(b)) << d << "D world " << w << ": " << what;
                EXPECT_NO_THROW(safe = checker->isSafe(b)) << d << "D world " << w << ": " << what;
                EXPECT_EQ(bound, 1.0) << d << "D world " << w << ": " << what;
                EXPECT_FALSE(safe) << d << "D world " << w << ": " << what;
            }
        }
    }
}

TEST_P(CheckerSuite, BoundIsAProbability)
{
    for (const auto &c : randomCases(2, 50, 13))
    {
        const double b = make(c.obstacles)->collisionBound(c.belief);
        EXPECT_GE(b, 0.0);
        EXPECT_LE(b, 1.0);
    }
}

TEST_P(CheckerSuite, NoObstaclesIsSafe)
{
    const auto empty = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{}, 2);
    WorkspaceBelief b;
    b.mean = WorkspaceVector::Zero(2);
    b.P = WorkspaceMatrix::Identity(2, 2);
    const auto checker = make(empty);
    // Exact checkers give 0; the Monte Carlo bound is the upper limit for zero hits.
    EXPECT_LE(checker->collisionBound(b), clopperPearson(0, 20000, 0.99).upper);
    EXPECT_TRUE(checker->isSafe(b));
}

TEST_P(CheckerSuite, MeanInsideObstacleIsUnsafe)
{
    const auto obs = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1))}, 2);
    WorkspaceBelief b;
    b.mean = WorkspaceVector::Zero(2);
    b.P = WorkspaceMatrix::Identity(2, 2) * 0.01;
    EXPECT_FALSE(make(obs)->isSafe(b));
}

TEST_P(CheckerSuite, FarFromObstaclesIsSafe)
{
    const auto obs = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(10, 10), Eigen::Vector2d(12, 12))}, 2);
    WorkspaceBelief b;
    b.mean = WorkspaceVector::Zero(2);
    b.P = WorkspaceMatrix::Identity(2, 2);
    EXPECT_TRUE(make(obs)->isSafe(b));
    EXPECT_LE(make(obs)->collisionBound(b), clopperPearson(0, 20000, 0.99).upper);
}

TEST_P(CheckerSuite, SegmentBoundIsSoundAgainstMonteCarlo2D)
{
    expectSoundSegments(randomSegmentCases(2, 120, 31), 20);
}

TEST_P(CheckerSuite, SegmentBoundIsSoundAgainstMonteCarlo3D)
{
    expectSoundSegments(randomSegmentCases(3, 80, 32), 10);
}

TEST_P(CheckerSuite, SegmentBoundCoversTheLaterEndAndAgreesWithItsBudgetTest)
{
    for (unsigned d : {2u, 3u})
        for (const SegmentCase &c : randomSegmentCases(d, 60, 40 + d))
        {
            const auto checker = make(c.obstacles);
            const double segment = checker->segmentBound(c.segment);
            EXPECT_GE(segment, 0.0);
            EXPECT_LE(segment, 1.0);
            // The segment's face bounds are never below the later end's (the plain sums); the
            // culled sums may charge different tails and the ellipsoid and Monte Carlo checkers
            // bound the end another way, so for them only both being sound is asserted (above).
            if (GetParam() == "sum_of_bounds" || GetParam() == "blackmore")
                EXPECT_GE(segment, checker->collisionBound(c.segment.to) * (1.0 - 1e-9)) << d;
            if (segment < 0.5)
                for (double budget : {0.5 * segment, 2.0 * segment + 1e-12})
                    EXPECT_EQ(checker->segmentWithinBudget(c.segment, budget), segment <= budget) << d << " " << budget;
        }
}

TEST_P(CheckerSuite, NonFiniteSegmentIsUnsafe)
{
    const auto obstacles = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2))}, 2);
    const auto checker = make(obstacles);
    WorkspaceSegment s;
    s.from.mean = WorkspaceVector::Constant(2, -5.0);
    s.from.P = WorkspaceMatrix::Identity(2, 2) * 0.01;
    s.to = s.from;
    s.cross = s.from.P;
    EXPECT_TRUE(checker->segmentWithinBudget(s, 0.05));
    for (int what = 0; what < 3; ++what)
    {
        WorkspaceSegment bad = s;
        if (what == 0)
            bad.cross(0, 1) = std::numeric_limits<double>::quiet_NaN();
        else if (what == 1)
            bad.to.mean[0] = std::numeric_limits<double>::infinity();
        else
            bad.from.P(0, 0) = -1.0;
        EXPECT_EQ(checker->segmentBound(bad), 1.0) << what;
        EXPECT_FALSE(checker->segmentWithinBudget(bad, 0.05)) << what;
    }
}

/// Every registered checker, plus the culled sum of bounds forced on the suite's small worlds.
std::vector<std::string> suiteCheckers()
{
    std::vector<std::string> names = checkerNames();
    names.push_back("sum_of_bounds_culled");
    return names;
}

INSTANTIATE_TEST_SUITE_P(AllCheckers, CheckerSuite, ::testing::ValuesIn(suiteCheckers()),
                         [](const auto &info) { return info.param; });

TEST(CheckerRegistry, EveryNameBuildsTheCheckerOfThatName)
{
    const auto obstacles = std::make_shared<ObstacleSet>(
        std::vector<ConvexPolytope>{ConvexPolytope::box(Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2))}, 2);
    ASSERT_FALSE(checkerNames().empty());
    EXPECT_EQ(defaultCheckerName(), "sum_of_bounds");
    for (const CheckerInfo &info : checkerRegistry())
    {
        EXPECT_FALSE(info.description.empty()) << info.name;
        EXPECT_EQ(makeChecker(info.name, obstacles, 0.05)->name(), info.name);
    }
    try
    {
        makeChecker("optimistic", obstacles, 0.05);
        FAIL() << "an unknown name must throw";
    }
    catch (const std::invalid_argument &e)
    {
        for (const std::string &name : checkerNames())
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
}

TEST(CheckerSuiteControl, DiagonalOnlyBoundIsCaughtAsUnsound)
{
    // A 45-degree face 3 m from the mean and a covariance correlated along the face normal:
    // true sigma along the normal is sqrt(1.95) = 1.40, the diagonal-only sigma is 1.
    const Eigen::Vector2d n = Eigen::Vector2d(1, 1).normalized(), t = Eigen::Vector2d(1, -1).normalized();
    const std::vector<Eigen::Vector2d> diamond{3 * n - 10 * t, 3 * n + 10 * t, 23 * n + 10 * t, 23 * n - 10 * t};
    Case c;
    c.obstacles = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{ConvexPolytope::convexPolygon(diamond)}, 2);
    c.belief.mean = WorkspaceVector::Zero(2);
    c.belief.P.resize(2, 2);
    c.belief.P << 1.0, 0.95, 0.95, 1.0;
    auto makeDiag = [](const ObstacleSetPtr &o) { return std::make_shared<DiagonalOnlyChecker>(o, 0.05); };
    EXPECT_EQ(countUnsound({c}, makeDiag), 1);
    EXPECT_EQ(countUnsound({c}, [](const ObstacleSetPtr &o) { return makeChecker("sum_of_bounds", o, 0.05); }), 0);
}

TEST(CheckerSuiteControl, DiagonalOnlyIsUnsoundOnRandomCorrelatedCases)
{
    auto makeDiag = [](const ObstacleSetPtr &o) { return std::make_shared<DiagonalOnlyChecker>(o, 0.05); };
    EXPECT_GT(countUnsound(randomCases(2, 150, 11), makeDiag), 0);
}

TEST(CheckerSuiteControl, PointBoundOfTheLaterEndIsCaughtAsUnsoundForSegments)
{
    // The per-step bound alone (the later end's belief) ignores the motion between the steps.
    const auto cases = randomSegmentCases(2, 120, 31);
    EXPECT_GT(
        countUnsoundSegments(cases, [](const SegmentCase &c)
                             { return makeChecker("sum_of_bounds", c.obstacles, 0.05)->collisionBound(c.segment.to); }),
        0);
    // So does the union bound of the two ends' beliefs: a segment can cross a part both ends avoid.
    EXPECT_GT(countUnsoundSegments(cases,
                                   [](const SegmentCase &c)
                                   {
                                       const auto k = makeChecker("sum_of_bounds", c.obstacles, 0.05);
                                       return k->collisionBound(c.segment.from) + k->collisionBound(c.segment.to);
                                   }),
              0);
}

TEST(CheckerOrder, SumOfBoundsNeverMoreConservativeThanBlackmore)
{
    for (unsigned d : {2u, 3u})
        for (const auto &c : randomCases(d, 300, 21 + d))
            for (double delta : {0.01, 0.05, 0.2})
            {
                const SumOfBoundsChecker sob(c.obstacles, delta);
                const BlackmoreChecker bm(c.obstacles, delta);
                EXPECT_LE(sob.collisionBound(c.belief), bm.collisionBound(c.belief) + 1e-15);
                if (bm.isSafe(c.belief))
                    EXPECT_TRUE(sob.isSafe(c.belief));
                EXPECT_EQ(sob.isSafe(c.belief), sob.collisionBound(c.belief) <= delta);
                // Blackmore's erfinv test and its bound agree away from the threshold.
                const double b = bm.collisionBound(c.belief);
                if (std::abs(b - delta) > 1e-9)
                    EXPECT_EQ(bm.isSafe(c.belief), b <= delta) << b;
            }
}

TEST(MonteCarloChecker, MatchesExactBoxProbability)
{
    // Axis-aligned box, diagonal covariance: P = prod_i [Phi((hi - mu) / s) - Phi((lo - mu) / s)].
    const Eigen::Vector2d lo(0.5, -1.0), hi(2.0, 1.5);
    const auto obs = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{ConvexPolytope::box(lo, hi)}, 2);
    WorkspaceBelief b;
    b.mean = WorkspaceVector::Zero(2);
    b.P = WorkspaceMatrix::Zero(2, 2);
    b.P(0, 0) = 1.0;
    b.P(1, 1) = 0.25;
    const double exact = (std::erfc(-hi[0] / std::sqrt(2.0)) - std::erfc(-lo[0] / std::sqrt(2.0))) / 2.0 *
                         (std::erfc(-hi[1] / 0.5 / std::sqrt(2.0)) - std::erfc(-lo[1] / 0.5 / std::sqrt(2.0))) / 2.0;
    const MonteCarloChecker mc(obs, 0.05, 200000, 0.999, 3);
    const auto e = mc.estimate(b);
    EXPECT_LE(e.lower, exact);
    EXPECT_GE(e.upper, exact);
    EXPECT_EQ(mc.estimate(b).hits, e.hits) << "estimates must be repeatable";
}

TEST(MonteCarloChecker, ClopperPearsonEdgeCases)
{
    const auto none = clopperPearson(0, 100, 0.95);
    EXPECT_EQ(none.lower, 0.0);
    EXPECT_NEAR(none.upper, 1.0 - std::pow(0.025, 1.0 / 100.0), 1e-12);
    const auto all = clopperPearson(100, 100, 0.95);
    EXPECT_EQ(all.upper, 1.0);
    EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / 100.0), 1e-12);
    EXPECT_THROW(clopperPearson(3, 2, 0.95), std::invalid_argument);
}

TEST(CheckerFactory, RejectsBadSettings)
{
    const auto obs = std::make_shared<ObstacleSet>(std::vector<ConvexPolytope>{}, 2);
    EXPECT_THROW(makeChecker("nope", obs, 0.05), std::invalid_argument);
    EXPECT_THROW(makeChecker("sum_of_bounds", obs, 0.0), std::invalid_argument);
    EXPECT_THROW(makeChecker("sum_of_bounds", obs, 1.0), std::invalid_argument);
    EXPECT_THROW(makeChecker("sum_of_bounds", nullptr, 0.05), std::invalid_argument);
}
} // namespace gbt::risk
