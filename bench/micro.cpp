// Micro-benchmarks of the per-call kernels of belief planning: the W2 metric, one propagation
// step, one chance-constraint check and one covariance sample. Every benchmark cycles through
// kInputs precomputed random inputs, so that branches and caches see realistic variety.
#include "common.h"

#include "gbt/belief/BeliefMetric.h"
#include "gbt/belief/BeliefNeighbors.h"
#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/belief/CovarianceSampler.h"
#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/model/MeasurementModel.h"
#include "gbt/risk/BeliefValidityChecker.h"
#include "gbt/risk/Checkers.h"

#include <benchmark/benchmark.h>
#include <map>
#include <memory>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/datastructures/NearestNeighborsGNAT.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <vector>

namespace
{
using namespace gbt;
using bench::kInputs;

constexpr std::size_t kMask = kInputs - 1;

// ---------------------------------------------------------------------------------------------
// 1. 2-Wasserstein distance
// ---------------------------------------------------------------------------------------------

/// kInputs pairs (mu1, P1, mu2, P2) of dimension n, packed back to back.
struct BeliefPairs
{
    unsigned n;
    std::size_t stride;
    std::vector<double> data;

    explicit BeliefPairs(unsigned dim, std::uint64_t seed) : n(dim), stride(2 * dim + 2 * dim * dim)
    {
        std::mt19937_64 rng(seed);
        const Eigen::VectorXd lo = Eigen::VectorXd::Zero(n), hi = Eigen::VectorXd::Constant(n, 100.0);
        data.resize(kInputs * stride);
        for (std::size_t k = 0; k < kInputs; ++k)
        {
            double *p = data.data() + k * stride;
            Eigen::Map<Eigen::VectorXd>(p, n) = bench::randomInBox(rng, lo, hi);
            Eigen::Map<Eigen::MatrixXd>(p + n, n, n) = bench::randomSpd(rng, n, 0.01, 10.0);
            Eigen::Map<Eigen::VectorXd>(p + n + n * n, n) = bench::randomInBox(rng, lo, hi);
            Eigen::Map<Eigen::MatrixXd>(p + 2 * n + n * n, n, n) = bench::randomSpd(rng, n, 0.01, 10.0);
        }
    }
    const double *mu1(std::size_t k) const { return data.data() + k * stride; }
    const double *P1(std::size_t k) const { return mu1(k) + n; }
    const double *mu2(std::size_t k) const { return mu1(k) + n + n * n; }
    const double *P2(std::size_t k) const { return mu1(k) + 2 * n + n * n; }
};

void BM_W2Distance(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    const BeliefPairs pairs(n, 11 + n);
    // Called through the base class, as BeliefStateSpace::distance does.
    const belief::BeliefMetricPtr metric = belief::makeMetric("wasserstein");
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        double d = metric->distance(pairs.mu1(k), pairs.P1(k), pairs.mu2(k), pairs.P2(k), n);
        benchmark::DoNotOptimize(d);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_W2Distance)->ArgName("n")->Arg(2)->Arg(3)->Arg(4)->Arg(6);

/// The general eigen-solver path of tr((P1^1/2 P2 P1^1/2)^1/2), for comparison with the fast
/// paths that distance() takes for n = 2 (closed form) and n = 3 (fixed-size 3x3 eigen solver).
void BM_W2TraceSqrtGeneral(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    const BeliefPairs pairs(n, 11 + n);
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        double t = belief::WassersteinMetric::traceSqrtProductGeneral(pairs.P1(k), pairs.P2(k), n);
        benchmark::DoNotOptimize(t);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_W2TraceSqrtGeneral)->ArgName("n")->Arg(2)->Arg(3)->Arg(6);

/// WassersteinMetric::traceSqrtProduct for n = 6 (fixed-size eigen solver): compare with
/// BM_W2TraceSqrtGeneral/n:6 (the dynamic-size path that n = 6 took before).
void BM_W2TraceSqrt(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    const BeliefPairs pairs(n, 11 + n);
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        double t = belief::WassersteinMetric::traceSqrtProduct(pairs.P1(k), pairs.P2(k), n);
        benchmark::DoNotOptimize(t);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_W2TraceSqrt)->ArgName("n")->Arg(6);

/// belief::WassersteinQuery: prepare() for one query (an eigen decomposition and a Cholesky
/// factor), then the per-candidate lowerBoundSquared() (two diagonal sums) that lets the
/// neighbour searches skip exact W2; compare the latter with BM_W2Distance at the same n.
/// state.range(1) = 0: the bound per candidate; 1: prepare() per query.
void BM_W2LowerBound(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    const bool prepare = state.range(1) != 0;
    const BeliefPairs pairs(n, 11 + n);
    belief::WassersteinQuery query;
    query.prepare(pairs.mu1(0), pairs.P1(0), n);
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        if (prepare)
        {
            query.prepare(pairs.mu1(k), pairs.P1(k), n);
            benchmark::ClobberMemory();
        }
        else
        {
            double b = query.lowerBoundSquared(pairs.mu2(k), pairs.P2(k));
            benchmark::DoNotOptimize(b);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_W2LowerBound)->ArgNames({"n", "prepare"})->Args({3, 0})->Args({6, 0})->Args({3, 1})->Args({6, 1});

/// BeliefStateSpace::distance: Sigma + Lambda of both states, then W2 (what GNAT calls).
void BM_BeliefSpaceDistance(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    belief::BeliefStateSpace space(n, n, belief::makeMetric("wasserstein"));
    std::mt19937_64 rng(23);
    const Eigen::VectorXd lo = Eigen::VectorXd::Zero(n), hi = Eigen::VectorXd::Constant(n, 100.0);
    std::vector<ompl::base::State *> states(2 * kInputs);
    for (auto &s : states)
    {
        s = space.allocState();
        auto *b = s->as<belief::BeliefStateSpace::StateType>();
        Eigen::Map<Eigen::VectorXd>(b->mean(), n) = bench::randomInBox(rng, lo, hi);
        b->setSigma(n, bench::randomSpd(rng, n, 0.01, 10.0));
        b->setLambda(n, bench::randomSpd(rng, n, 0.001, 1.0));
    }
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        double d = space.distance(states[2 * k], states[2 * k + 1]);
        benchmark::DoNotOptimize(d);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    for (auto *s : states)
        space.freeState(s);
}
BENCHMARK(BM_BeliefSpaceDistance)->ArgName("n")->Arg(2)->Arg(6);

// ---------------------------------------------------------------------------------------------
// 2. One propagation step
// ---------------------------------------------------------------------------------------------

/// A BeliefPropagator with the space information it needs.
struct PropagatorFixture
{
    std::shared_ptr<belief::BeliefStateSpace> space;
    ompl::control::SpaceInformationPtr si;
    std::shared_ptr<model::BeliefPropagator> propagator;
};

PropagatorFixture makeFixture(const model::LinearSystem &system, std::vector<model::MeasurementRegion> regions,
                              const Eigen::VectorXd &stateLo, const Eigen::VectorXd &stateHi, double uMax)
{
    PropagatorFixture f;
    const unsigned n = system.stateDim(), m = system.controlDim();
    f.space = std::make_shared<belief::BeliefStateSpace>(n, system.workspaceDim, belief::makeMetric("wasserstein"));
    ompl::base::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < n; ++i)
    {
        bounds.setLow(i, stateLo[i]);
        bounds.setHigh(i, stateHi[i]);
    }
    f.space->setBounds(bounds);
    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(f.space, m);
    ompl::base::RealVectorBounds cbounds(m);
    cbounds.setLow(-uMax);
    cbounds.setHigh(uMax);
    cspace->setBounds(cbounds);
    f.si = std::make_shared<ompl::control::SpaceInformation>(f.space, cspace);
    f.propagator = std::make_shared<model::BeliefPropagator>(
        f.si, system, std::make_shared<model::MeasurementModel>(std::move(regions)));
    return f;
}

/// Single integrator 2D of the narrow-passage scene: dt 0.1, Q = 0.04 I, k = 7 1/s, measured
/// with R = 0.01 I in [50,100]x[0,30].
const PropagatorFixture &singleIntegrator2D()
{
    static const PropagatorFixture f = []
    {
        const auto sys =
            model::singleIntegrator(2, 0.1, 0.04 * Eigen::Matrix2d::Identity(), 7.0 * Eigen::Matrix2d::Identity());
        model::MeasurementRegion region{geometry::Region::box(Eigen::Vector2d(50, 0), Eigen::Vector2d(100, 30)),
                                        0.01 * Eigen::Matrix2d::Identity()};
        return makeFixture(sys, {region}, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100), 10.0);
    }();
    return f;
}

/// Double integrator 3D (n = 6) of the UAV scene: dt 0.1, Q = diag(0.0025 I, 0.01 I), discrete
/// LQR with weights I and 0.1 I, position measured with R = 0.25 I for z >= 12.
const PropagatorFixture &doubleIntegrator3D()
{
    static const PropagatorFixture f = []
    {
        Eigen::VectorXd q(6);
        q << 0.0025, 0.0025, 0.0025, 0.01, 0.01, 0.01;
        const auto sys = model::doubleIntegrator(3, 0.1, q.asDiagonal(), Eigen::MatrixXd::Identity(6, 6),
                                                 0.1 * Eigen::MatrixXd::Identity(3, 3));
        model::MeasurementRegion region{geometry::Region::box(Eigen::Vector3d(0, 0, 12), Eigen::Vector3d(100, 100, 30)),
                                        0.25 * Eigen::Matrix3d::Identity()};
        Eigen::VectorXd lo(6), hi(6);
        lo << 0, 0, 0, -5, -5, -5;
        hi << 100, 100, 30, 5, 5, 5;
        return makeFixture(sys, {region}, lo, hi, 3.0);
    }();
    return f;
}

/// Runs step() over kInputs random beliefs with means in [meanLo, meanHi] and controls in
/// [-uMax, uMax]; the boxes are chosen so that the next mean stays on one side of the region.
void runStep(benchmark::State &state, const PropagatorFixture &f, const Eigen::VectorXd &meanLo,
             const Eigen::VectorXd &meanHi, double uMax, double sigmaMax)
{
    const auto &sys = f.propagator->system();
    const unsigned n = sys.stateDim(), m = sys.controlDim();
    const std::size_t stride = belief::BeliefStateSpace::beliefValueCount(n);
    std::mt19937_64 rng(31 + n);
    std::vector<double> in(kInputs * stride), u(kInputs * m), out(stride);
    const Eigen::VectorXd uLo = Eigen::VectorXd::Constant(m, -uMax), uHi = Eigen::VectorXd::Constant(m, uMax);
    for (std::size_t k = 0; k < kInputs; ++k)
    {
        double *b = in.data() + k * stride;
        Eigen::Map<Eigen::VectorXd>(b, n) = bench::randomInBox(rng, meanLo, meanHi);
        belief::BeliefStateSpace::setSigma(b, n, bench::randomSpd(rng, n, 0.001, sigmaMax));
        belief::BeliefStateSpace::setLambda(b, n, bench::randomSpd(rng, n, 0.0001, 0.1 * sigmaMax));
        Eigen::Map<Eigen::VectorXd>(u.data() + k * m, m) = bench::randomInBox(rng, uLo, uHi);
    }
    // Check that the inputs are on the intended side of the measurement region.
    std::size_t measured = 0;
    for (std::size_t k = 0; k < kInputs; ++k)
    {
        f.propagator->step(in.data() + k * stride, u.data() + k * m, out.data());
        if (f.propagator->measurements()->noiseAt(out.data()) != nullptr)
            ++measured;
    }
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        f.propagator->step(in.data() + k * stride, u.data() + k * m, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["measured_fraction"] = static_cast<double>(measured) / static_cast<double>(kInputs);
}

void BM_PropagateStep2D_InRegion(benchmark::State &state)
{
    runStep(state, singleIntegrator2D(), Eigen::Vector2d(52, 2), Eigen::Vector2d(98, 28), 10.0, 5.0);
}
BENCHMARK(BM_PropagateStep2D_InRegion);

void BM_PropagateStep2D_OutOfRegion(benchmark::State &state)
{
    runStep(state, singleIntegrator2D(), Eigen::Vector2d(2, 2), Eigen::Vector2d(48, 98), 10.0, 5.0);
}
BENCHMARK(BM_PropagateStep2D_OutOfRegion);

void BM_PropagateStep6D_InRegion(benchmark::State &state)
{
    Eigen::VectorXd lo(6), hi(6);
    lo << 2, 2, 14, -5, -5, -5;
    hi << 98, 98, 28, 5, 5, 5;
    runStep(state, doubleIntegrator3D(), lo, hi, 3.0, 1.0);
}
BENCHMARK(BM_PropagateStep6D_InRegion);

void BM_PropagateStep6D_OutOfRegion(benchmark::State &state)
{
    Eigen::VectorXd lo(6), hi(6);
    lo << 2, 2, 1, -5, -5, -5;
    hi << 98, 98, 10, 5, 5, 5;
    runStep(state, doubleIntegrator3D(), lo, hi, 3.0, 1.0);
}
BENCHMARK(BM_PropagateStep6D_OutOfRegion);

// ---------------------------------------------------------------------------------------------
// 3. One chance-constraint check
// ---------------------------------------------------------------------------------------------

/// The two boxes of the narrow passage, [0,43]x[50,80] and [50,100]x[50,80].
geometry::ObstacleSetPtr narrowPassageObstacles()
{
    std::vector<geometry::ConvexPolytope> parts;
    parts.push_back(geometry::ConvexPolytope::box(Eigen::Vector2d(0, 50), Eigen::Vector2d(43, 80)));
    parts.push_back(geometry::ConvexPolytope::box(Eigen::Vector2d(50, 50), Eigen::Vector2d(100, 80)));
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), 2);
}

/// kInputs position beliefs near the gap: means in [40,53]x[45,85], sigma 0.2 .. 2 m.
std::vector<risk::WorkspaceBelief> beliefsNearGap()
{
    std::mt19937_64 rng(41);
    std::vector<risk::WorkspaceBelief> beliefs(kInputs);
    for (auto &b : beliefs)
    {
        b.mean = bench::randomInBox(rng, Eigen::Vector2d(40, 45), Eigen::Vector2d(53, 85));
        b.P = bench::randomSpd(rng, 2, 0.04, 4.0);
    }
    return beliefs;
}

enum class CheckKind
{
    IsSafe,
    CollisionBound
};

template <class Checker, CheckKind Kind> void BM_Check(benchmark::State &state)
{
    const Checker checker(narrowPassageObstacles(), 0.05);
    const auto beliefs = beliefsNearGap();
    std::size_t safe = 0;
    for (const auto &b : beliefs)
        safe += checker.isSafe(b) ? 1 : 0;
    // Called through the base class, as BeliefValidityChecker does.
    const risk::ChanceChecker &base = checker;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        if constexpr (Kind == CheckKind::IsSafe)
        {
            bool r = base.isSafe(beliefs[k]);
            benchmark::DoNotOptimize(r);
        }
        else
        {
            double r = base.collisionBound(beliefs[k]);
            benchmark::DoNotOptimize(r);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(kInputs);
}
BENCHMARK_TEMPLATE(BM_Check, risk::SumOfBoundsChecker, CheckKind::IsSafe)->Name("BM_SumOfBounds_IsSafe");
BENCHMARK_TEMPLATE(BM_Check, risk::SumOfBoundsChecker, CheckKind::CollisionBound)
    ->Name("BM_SumOfBounds_CollisionBound");
BENCHMARK_TEMPLATE(BM_Check, risk::BlackmoreChecker, CheckKind::IsSafe)->Name("BM_Blackmore_IsSafe");
BENCHMARK_TEMPLATE(BM_Check, risk::BlackmoreChecker, CheckKind::CollisionBound)->Name("BM_Blackmore_CollisionBound");

/// kInputs steps near the gap: the earlier end as beliefsNearGap(), the later end up to 1 m away
/// (one step of dt 0.1 at up to 10 m/s per axis) with the narrow passage's closed loop,
/// x2 - mu2 = 0.3 (x1 - mu1) + w, w ~ N(0, 0.04 I): P2 = 0.09 P1 + 0.04 I, Cov(x2, x1) = 0.3 P1.
std::vector<risk::WorkspaceSegment> segmentsNearGap()
{
    std::mt19937_64 rng(59);
    const auto beliefs = beliefsNearGap();
    std::vector<risk::WorkspaceSegment> segments(kInputs);
    for (std::size_t k = 0; k < kInputs; ++k)
    {
        auto &s = segments[k];
        s.from = beliefs[k];
        s.to.mean = s.from.mean + bench::randomInBox(rng, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
        s.to.P = 0.09 * s.from.P + 0.04 * risk::WorkspaceMatrix::Identity(2, 2);
        s.cross = 0.3 * s.from.P;
    }
    return segments;
}

/// The step's segment test (ChanceChecker::segmentWithinBudget, union bounds first) and its tight
/// bound (segmentBound, bivariate) of the sum of bounds near the gap, beside BM_SumOfBounds_IsSafe.
template <CheckKind Kind> void BM_SumOfBoundsSegment(benchmark::State &state)
{
    const risk::SumOfBoundsChecker checker(narrowPassageObstacles(), 0.05);
    const auto segments = segmentsNearGap();
    std::size_t safe = 0;
    for (const auto &s : segments)
        safe += checker.segmentWithinBudget(s, 0.05) ? 1 : 0;
    const risk::ChanceChecker &base = checker;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        if constexpr (Kind == CheckKind::IsSafe)
        {
            bool r = base.segmentWithinBudget(segments[k], 0.05);
            benchmark::DoNotOptimize(r);
        }
        else
        {
            double r = base.segmentBound(segments[k]);
            benchmark::DoNotOptimize(r);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(kInputs);
}
BENCHMARK_TEMPLATE(BM_SumOfBoundsSegment, CheckKind::IsSafe)->Name("BM_SumOfBounds_SegmentWithinBudget");
BENCHMARK_TEMPLATE(BM_SumOfBoundsSegment, CheckKind::CollisionBound)->Name("BM_SumOfBounds_SegmentBound");

/// \a n square obstacles of side 2 m scattered uniformly over [0,100]^2 (fixed seed).
geometry::ObstacleSetPtr scatteredSquares(std::size_t n)
{
    std::mt19937_64 rng(43);
    std::vector<geometry::ConvexPolytope> parts;
    for (std::size_t j = 0; j < n; ++j)
    {
        const Eigen::VectorXd lo = bench::randomInBox(rng, Eigen::Vector2d(0, 0), Eigen::Vector2d(98, 98));
        parts.push_back(geometry::ConvexPolytope::box(lo, lo + Eigen::Vector2d(2, 2)));
    }
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), 2);
}

/// One chance check (SumOfBoundsChecker::isSafe, through the base class) against state.range(0)
/// scattered 2 m squares: 10 parts (a sparse scene) and 1 000 (a decomposed mesh world, about one
/// part per 10 m^2). Position beliefs anywhere in [0,100]^2, sigma 0.2 .. 2 m; the broadphase
/// skips parts whose box misses the belief's ellipsoid box, so the cost grows with the parts
/// nearby, not with all parts.
void BM_SumOfBounds_Parts(benchmark::State &state)
{
    const risk::SumOfBoundsChecker checker(scatteredSquares(static_cast<std::size_t>(state.range(0))), 0.05);
    std::mt19937_64 rng(47);
    std::vector<risk::WorkspaceBelief> beliefs(kInputs);
    std::size_t safe = 0;
    for (auto &b : beliefs)
    {
        b.mean = bench::randomInBox(rng, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100));
        b.P = bench::randomSpd(rng, 2, 0.04, 4.0);
        safe += checker.isSafe(b) ? 1 : 0;
    }
    const risk::ChanceChecker &base = checker;
    std::size_t i = 0;
    for (auto _ : state)
    {
        bool r = base.isSafe(beliefs[i++ & kMask]);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(kInputs);
}
BENCHMARK(BM_SumOfBounds_Parts)->ArgName("parts")->Arg(10)->Arg(1000);

/// Random full beliefs of the narrow-passage problem (means in [lo, hi]).
std::vector<ompl::base::State *> sceneStates(const planning::BeliefProblem &problem, const Eigen::Vector2d &lo,
                                             const Eigen::Vector2d &hi, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const auto &si = problem.spaceInformation();
    std::vector<ompl::base::State *> states(kInputs);
    for (auto &s : states)
    {
        s = si->allocState();
        auto *b = s->as<belief::BeliefStateSpace::StateType>();
        Eigen::Map<Eigen::Vector2d>(b->mean()) = bench::randomInBox(rng, lo, hi);
        b->setSigma(2, bench::randomSpd(rng, 2, 0.03, 3.0));
        b->setLambda(2, bench::randomSpd(rng, 2, 0.001, 1.0));
    }
    return states;
}

/// BeliefValidityChecker::isValid on the narrow-passage problem: bounds, position marginal and
/// the scene's checker (sum_of_bounds), i.e. the check the planner makes after every step.
void BM_ValidityChecker_IsValid2D(benchmark::State &state)
{
    auto &problem = bench::narrowPassageProblem();
    const auto states = sceneStates(problem, Eigen::Vector2d(40, 45), Eigen::Vector2d(53, 85), 43);
    const ompl::base::StateValidityChecker &checker = *problem.validityChecker();
    std::size_t valid = 0;
    for (auto *s : states)
        valid += checker.isValid(s) ? 1 : 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        bool r = checker.isValid(states[i++ & kMask]);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(kInputs);
    for (auto *s : states)
        problem.spaceInformation()->freeState(s);
}
BENCHMARK(BM_ValidityChecker_IsValid2D);

/// One step of the planner's inner loop on the narrow-passage problem: propagate() for one dt
/// and si->isValid() of the result, with beliefs anywhere in the workspace.
void BM_PropagateAndCheck2D(benchmark::State &state)
{
    auto &problem = bench::narrowPassageProblem();
    const auto &si = problem.spaceInformation();
    const auto states = sceneStates(problem, Eigen::Vector2d(1, 1), Eigen::Vector2d(99, 99), 47);
    std::mt19937_64 rng(53);
    std::vector<ompl::control::Control *> controls(kInputs);
    for (auto &c : controls)
    {
        c = si->allocControl();
        Eigen::Map<Eigen::Vector2d> u(c->as<ompl::control::RealVectorControlSpace::ControlType>()->values);
        u = bench::randomInBox(rng, Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));
    }
    ompl::base::State *next = si->allocState();
    const auto propagator = si->getStatePropagator();
    const double dt = si->getPropagationStepSize();
    std::size_t i = 0, valid = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        propagator->propagate(states[k], controls[k], dt, next);
        valid += si->isValid(next) ? 1 : 0;
    }
    benchmark::DoNotOptimize(valid);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
    si->freeState(next);
    for (auto *c : controls)
        si->freeControl(c);
    for (auto *s : states)
        si->freeState(s);
}
BENCHMARK(BM_PropagateAndCheck2D);

// ---------------------------------------------------------------------------------------------
// 4. One covariance sample
// ---------------------------------------------------------------------------------------------

void BM_CovarianceSample(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    belief::CovarianceSamplingOptions options;
    options.lambdaMax = Eigen::VectorXd::Constant(n, 10.0);
    options.lambdaLow = Eigen::VectorXd::Constant(n, 0.5);
    options.pBias = 0.2;
    const belief::CovarianceSampler sampler(options);
    ompl::RNG rng(61);
    std::vector<double> P(n * n);
    for (auto _ : state)
    {
        sampler.sample(rng, P.data());
        benchmark::DoNotOptimize(P.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CovarianceSample)->ArgName("n")->Arg(2)->Arg(6);

/// BeliefStateSampler::sampleUniform of the narrow-passage problem (mean + covariance), what
/// the planner draws every iteration that is not goal-biased.
void BM_BeliefSampleUniform2D(benchmark::State &state)
{
    auto &problem = bench::narrowPassageProblem();
    const auto &si = problem.spaceInformation();
    auto sampler = si->allocStateSampler();
    ompl::base::State *s = si->allocState();
    for (auto _ : state)
    {
        sampler->sampleUniform(s);
        benchmark::DoNotOptimize(s->as<belief::BeliefStateSpace::StateType>()->values);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    si->freeState(s);
}
BENCHMARK(BM_BeliefSampleUniform2D);

// ---------------------------------------------------------------------------------------------
// 5. Nearest-neighbour query over belief states with the W2 metric
// ---------------------------------------------------------------------------------------------

/// \a count random beliefs of the narrow-passage problem (std::mt19937_64 with \a seed): means
/// uniform in [0,100]^2, Sigma and Lambda random SPD with eigenvalues 0.03..3 and 0.001..1.
std::vector<ompl::base::State *> sampledBeliefs(std::size_t count, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const auto &si = bench::narrowPassageProblem().spaceInformation();
    std::vector<ompl::base::State *> states(count);
    for (auto &s : states)
    {
        s = si->allocState();
        auto *b = s->as<belief::BeliefStateSpace::StateType>();
        Eigen::Map<Eigen::Vector2d>(b->mean()) =
            bench::randomInBox(rng, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100));
        b->setSigma(2, bench::randomSpd(rng, 2, 0.03, 3.0));
        b->setLambda(2, bench::randomSpd(rng, 2, 0.001, 1.0));
    }
    return states;
}

/// A nearest-neighbour structure of that kind over \a nodes sampled beliefs, built once per size
/// (Google Benchmark calls the function several times) and kept to the end of the process.
template <class NN> NN &beliefNN(std::size_t nodes)
{
    static std::map<std::size_t, std::unique_ptr<NN>> cache;
    auto &slot = cache[nodes];
    if (!slot)
    {
        const auto &space = bench::narrowPassageProblem().beliefSpace();
        slot = std::make_unique<NN>();
        slot->setDistanceFunction([space](ompl::base::State *const &a, ompl::base::State *const &b)
                                  { return space->distance(a, b); });
        slot->add(sampledBeliefs(nodes, 71));
    }
    return *slot;
}

/// NearestNeighbors::nearest over state.range(0) belief states with BeliefStateSpace::distance (W2 of
/// Sigma + Lambda, the planner's metric), queries from the same distribution.
template <class NN> void BM_NearestBelief(benchmark::State &state)
{
    NN &nn = beliefNN<NN>(static_cast<std::size_t>(state.range(0)));
    const auto queries = sampledBeliefs(kInputs, 73);
    std::size_t i = 0;
    for (auto _ : state)
    {
        ompl::base::State *r = nn.nearest(queries[i++ & kMask]);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["nodes"] = static_cast<double>(nn.size());
    const auto &si = bench::narrowPassageProblem().spaceInformation();
    for (auto *q : queries)
        si->freeState(q);
}
BENCHMARK_TEMPLATE(BM_NearestBelief, ompl::NearestNeighborsGNAT<ompl::base::State *>)
    ->Name("BM_NearestBelief_GNAT")
    ->ArgName("nodes")
    ->Arg(10000)
    ->Arg(100000);
BENCHMARK_TEMPLATE(BM_NearestBelief, ompl::NearestNeighborsLinear<ompl::base::State *>)
    ->Name("BM_NearestBelief_Linear")
    ->ArgName("nodes")
    ->Arg(10000)
    ->Arg(100000);

/// belief::BeliefNeighbors (grid over the means, W2 lower-bound keys, exact) on the same beliefs and
/// queries as BM_NearestBelief_GNAT: nearest() and, as belief-SST's witness search does,
/// nearestWithin(1) (state.range(1) = 1).
void BM_NearestBelief_Grid(benchmark::State &state)
{
    const auto nodes = static_cast<std::size_t>(state.range(0));
    const bool withinOne = state.range(1) == 1;
    const auto &space = bench::narrowPassageProblem().beliefSpace();
    static std::map<std::size_t, std::vector<ompl::base::State *>> cache;
    auto &states = cache[nodes];
    if (states.empty())
        states = sampledBeliefs(nodes, 71);
    belief::BeliefNeighbors<ompl::base::State *> index(space.get(), withinOne ? 1.0 : 5.0);
    for (auto *s : states)
        index.add(s, s);
    const auto queries = sampledBeliefs(kInputs, 73);
    std::size_t i = 0;
    for (auto _ : state)
    {
        ompl::base::State *r = nullptr;
        double d = 0.0;
        if (withinOne)
            index.nearestWithin(queries[i++ & kMask], 1.0, r, d);
        else
            index.nearest(queries[i++ & kMask], r);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["nodes"] = static_cast<double>(index.size());
    state.counters["distances_per_query"] = static_cast<double>(index.distanceEvaluations()) /
                                            static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
    const auto &si = bench::narrowPassageProblem().spaceInformation();
    for (auto *q : queries)
        si->freeState(q);
}
BENCHMARK(BM_NearestBelief_Grid)->ArgNames({"nodes", "within1"})->Args({10000, 0})->Args({100000, 0})->Args({10000, 1});
} // namespace

namespace
{
/// A belief space of dimension n over a [0,100]^2 x [0,30] workspace (n = 2: the first two axes;
/// n = 6: position then velocity in [-5, 5]), W2, as the 2D, 3D and 6D planner scenes.
std::shared_ptr<belief::BeliefStateSpace> sceneLikeSpace(unsigned n)
{
    const unsigned d = std::min(n, 3u);
    auto space = std::make_shared<belief::BeliefStateSpace>(n, d, belief::makeMetric("wasserstein"));
    ompl::base::RealVectorBounds b(n);
    for (unsigned i = 0; i < n; ++i)
    {
        b.low[i] = i < d ? 0.0 : -5.0;
        b.high[i] = i < d ? (i < 2 ? 100.0 : 30.0) : 5.0;
    }
    space->setBounds(b);
    return space;
}

/// \a count beliefs of \a space: means uniform in the bounds, Sigma with eigenvalues in
/// [sLo, sHi], Lambda in [0.001, lHi] (lHi = 0: Lambda = 0, as a sample).
std::vector<ompl::base::State *> sceneLikeBeliefs(const belief::BeliefStateSpace &space, std::size_t count, double sLo,
                                                  double sHi, double lHi, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const unsigned n = space.stateDim();
    const auto &b = space.getBounds();
    const Eigen::VectorXd lo = Eigen::Map<const Eigen::VectorXd>(b.low.data(), n);
    const Eigen::VectorXd hi = Eigen::Map<const Eigen::VectorXd>(b.high.data(), n);
    std::vector<ompl::base::State *> states(count);
    for (auto &s : states)
    {
        s = space.allocState();
        auto *v = s->as<belief::BeliefStateSpace::StateType>();
        Eigen::Map<Eigen::VectorXd>(v->mean(), n) = bench::randomInBox(rng, lo, hi);
        v->setSigma(n, bench::randomSpd(rng, n, sLo, sHi));
        v->setLambda(n, lHi > 0.0 ? bench::randomSpd(rng, n, 0.001, lHi) : Eigen::MatrixXd::Zero(n, n));
    }
    return states;
}

/// belief::BeliefNeighbors queries as belief-SST makes them, per state dimension n = state.range(0)
/// (2, 3, 6) over 20 000 tree-like beliefs (Sigma eigenvalues 0.01..1, Lambda 0.001..0.5) of
/// sceneLikeSpace(n): query state.range(1) = 0: bestWithin(5) by cost (the selection) falling back
/// to nearest() as the planner does, with sample-like queries (Sigma eigenvalues 0.1..5, Lambda 0);
/// 1: nearestWithin(1) (the witness search, index with cells of 1) with tree-like queries; 2: as 0
/// with large samples (Sigma eigenvalues 1..300, as lambda_max auto draws them in the UAV scenes,
/// whose selection ball is mostly empty: the nearest() fallback).
/// distances_per_query: exact metric evaluations per query; keys_per_query: keys compared.
void runBeliefNeighbors(benchmark::State &state, std::size_t count)
{
    const auto n = static_cast<unsigned>(state.range(0));
    const bool witness = state.range(1) == 1, large = state.range(1) == 2;
    auto space = sceneLikeSpace(n);
    const auto nodes = sceneLikeBeliefs(*space, count, 0.01, 1.0, 0.5, 81);
    std::vector<double> cost(nodes.size());
    std::mt19937_64 rng(82);
    for (auto &c : cost)
        c = std::uniform_real_distribution<double>(0.0, 300.0)(rng);
    belief::BeliefNeighbors<std::size_t> index(space.get(), witness ? 1.0 : 5.0);
    for (std::size_t k = 0; k < nodes.size(); ++k)
        index.add(k, nodes[k]);
    const auto queries = witness ? sceneLikeBeliefs(*space, kInputs, 0.01, 1.0, 0.5, 83)
                                 : sceneLikeBeliefs(*space, kInputs, large ? 1.0 : 0.1, large ? 300.0 : 5.0, 0.0, 83);
    const auto evaluations0 = index.distanceEvaluations();
    const auto keys0 = index.keysScanned();
    std::size_t i = 0;
    for (auto _ : state)
    {
        std::size_t r = 0;
        double d = 0.0;
        const ompl::base::State *q = queries[i++ & kMask];
        if (witness)
            index.nearestWithin(q, 1.0, r, d);
        else if (!index.bestWithin(
                     q, 5.0, [&](std::size_t a, std::size_t b) { return cost[a] < cost[b]; }, r))
            index.nearest(q, r);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["distances_per_query"] = static_cast<double>(index.distanceEvaluations() - evaluations0) /
                                            static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
    state.counters["keys_per_query"] = static_cast<double>(index.keysScanned() - keys0) /
                                       static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
    for (auto *s : nodes)
        space->freeState(s);
    for (auto *s : queries)
        space->freeState(s);
}

void BM_BeliefNeighbors(benchmark::State &state)
{
    runBeliefNeighbors(state, 20000);
}
BENCHMARK(BM_BeliefNeighbors)
    ->ArgNames({"n", "witness"})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Args({6, 0})
    ->Args({2, 1})
    ->Args({3, 1})
    ->Args({6, 1})
    ->Args({3, 2})
    ->Args({6, 2});

/// BM_BeliefNeighbors over 100 000 beliefs: the tree sizes of 10 s 6D runs, where the cells hold
/// five times the items.
void BM_BeliefNeighbors100k(benchmark::State &state)
{
    runBeliefNeighbors(state, 100000);
}
BENCHMARK(BM_BeliefNeighbors100k)->ArgNames({"n", "witness"})->Args({6, 0})->Args({6, 1})->Args({6, 2});
} // namespace
