// Broadphase culling: one chance check (same belief size) in worlds of 10 .. 100 000 disjoint parts,
// the plain sum of bounds (linear in N) against the culled one (grows with the parts near the
// belief), the culled check in the corpus city (scripts/generate_corpus.py), and the mean-segment
// test between propagation steps.
#include "common.h"

#include "gbt/geometry/CollisionWorld.h"
#include "gbt/risk/Checkers.h"

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <cmath>
#include <limits>

namespace gbt
{
namespace
{
using bench::cellsPerAxis;
using bench::dimensionOf;
using bench::kInputs;
using Shape = bench::GridShape;
constexpr std::size_t kMask = kInputs - 1;
constexpr double kCell = bench::kGridCell;

geometry::ObstacleSetPtr world(Shape shape, std::size_t n)
{
    return bench::gridWorld(shape, n);
}

/// kInputs beliefs with means uniform over the world and sigma 0.2 .. 2 m (the same in every world).
std::vector<risk::WorkspaceBelief> beliefs(Shape shape, std::size_t n)
{
    const unsigned d = dimensionOf(shape);
    const double extent = kCell * cellsPerAxis(n, d);
    std::mt19937_64 rng(77);
    std::vector<risk::WorkspaceBelief> out(kInputs);
    for (auto &b : out)
    {
        b.mean = bench::randomInBox(rng, Eigen::VectorXd::Zero(d), Eigen::VectorXd::Constant(d, extent));
        b.P = bench::randomSpd(rng, d, 0.04, 4.0);
    }
    return out;
}

/// One isSafe() (what the planner calls) through the base class; state.range(0) = parts.
template <Shape S, bool Culled> void BM_ChanceCheck(benchmark::State &state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const auto obstacles = world(S, n);
    const auto bs = beliefs(S, n);
    risk::ChanceCheckerPtr checker;
    if (Culled)
        checker = std::make_shared<risk::CulledSumOfBoundsChecker>(obstacles, 0.05, 0.1);
    else
        checker = std::make_shared<risk::SumOfBoundsChecker>(obstacles, 0.05);
    std::size_t safe = 0;
    for (const auto &b : bs)
        safe += checker->isSafe(b) ? 1 : 0;
    // Parts whose box meets the culling ellipsoid's box (what the culled checker evaluates).
    const double k = risk::CulledSumOfBoundsChecker(obstacles, 0.05, 0.1).radius();
    std::size_t near = 0;
    for (const auto &b : bs)
    {
        Eigen::VectorXd lo(b.mean), hi(b.mean);
        for (Eigen::Index r = 0; r < lo.size(); ++r)
        {
            lo[r] -= k * std::sqrt(b.P(r, r));
            hi[r] += k * std::sqrt(b.P(r, r));
        }
        near += obstacles->world().overlapping(lo.data(), hi.data()).size();
    }
    std::size_t i = 0;
    for (auto _ : state)
    {
        bool r = checker->isSafe(bs[i++ & kMask]);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(kInputs);
    state.counters["near_parts"] = static_cast<double>(near) / static_cast<double>(kInputs);
}

#define GBT_CULLING_SIZES ->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box2D, false)->Name("BM_Culling_Box2D_Plain") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box2D, true)->Name("BM_Culling_Box2D_Culled") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Polygon2D, false)->Name("BM_Culling_Polygon2D_Plain") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Polygon2D, true)->Name("BM_Culling_Polygon2D_Culled") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box3D, false)->Name("BM_Culling_Box3D_Plain") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box3D, true)->Name("BM_Culling_Box3D_Culled") GBT_CULLING_SIZES;

/// The culled check in the corpus city (1 024 buildings, 136 272 triangles; its parts from the
/// decomposition cache after the first run): beliefs uniform over the city's bounds (streets and
/// buildings, to 10 m above the roofs), sigma 0.2 .. 2 m as above. Compare with
/// BM_Culling_Box3D_Culled/10 (target: within 3x).
void BM_Culling_City_Culled(benchmark::State &state)
{
    const std::string path = bench::corpusMeshPath("city");
    if (path.empty())
    {
        state.SkipWithError("city.obj not generated (needs Python 3 at configure time)");
        return;
    }
    const auto obstacles = std::make_shared<geometry::ObstacleSet>(bench::corpusParts(path), 3);
    Eigen::VectorXd lo(3), hi(3);
    lo.setConstant(std::numeric_limits<double>::infinity());
    hi.setConstant(-std::numeric_limits<double>::infinity());
    for (const auto &p : obstacles->parts())
    {
        lo = lo.cwiseMin(p.lower());
        hi = hi.cwiseMax(p.upper());
    }
    hi[2] += 10.0;
    std::mt19937_64 rng(77);
    std::vector<risk::WorkspaceBelief> bs(kInputs);
    for (auto &b : bs)
    {
        b.mean = bench::randomInBox(rng, lo, hi);
        b.P = bench::randomSpd(rng, 3, 0.04, 4.0);
    }
    const risk::CulledSumOfBoundsChecker checker(obstacles, 0.05, 0.1);
    std::size_t safe = 0;
    for (const auto &b : bs)
        safe += checker.isSafe(b) ? 1 : 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        bool r = checker.isSafe(bs[i++ & kMask]);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["parts"] = static_cast<double>(obstacles->size());
    state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(kInputs);
}
BENCHMARK(BM_Culling_City_Culled);

// Crossover of plain and culled (CheckerOptions::cullingMinParts).
#define GBT_CROSSOVER_SIZES ->RangeMultiplier(2)->Range(4, 256)
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box2D, false)->Name("BM_Crossover_Box2D_Plain") GBT_CROSSOVER_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box2D, true)->Name("BM_Crossover_Box2D_Culled") GBT_CROSSOVER_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box3D, false)->Name("BM_Crossover_Box3D_Plain") GBT_CROSSOVER_SIZES;
BENCHMARK_TEMPLATE(BM_ChanceCheck, Shape::Box3D, true)->Name("BM_Crossover_Box3D_Culled") GBT_CROSSOVER_SIZES;

/// The mean-segment test between two steps (CollisionWorld::segmentHits): segments from the
/// beliefs' means, 0.5 .. 2 m long (one step at 5 .. 20 m/s, dt = 0.1 s).
template <Shape S> void BM_SegmentCheck(benchmark::State &state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const auto obstacles = world(S, n);
    const auto bs = beliefs(S, n);
    const geometry::CollisionWorld &w = obstacles->world();
    const unsigned d = dimensionOf(S);
    std::mt19937_64 rng(5);
    std::vector<Eigen::VectorXd> ends(kInputs);
    for (std::size_t k = 0; k < kInputs; ++k)
    {
        Eigen::VectorXd dir = bench::randomInBox(rng, Eigen::VectorXd::Constant(d, -1.0), Eigen::VectorXd::Ones(d));
        ends[k] = Eigen::VectorXd(bs[k].mean) +
                  (0.5 + 1.5 * std::uniform_real_distribution<double>()(rng)) * dir.normalized();
    }
    std::size_t i = 0, hits = 0;
    for (auto _ : state)
    {
        const std::size_t k = i++ & kMask;
        const bool r = w.segmentHits(bs[k].mean.data(), ends[k].data());
        hits += r ? 1 : 0;
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK_TEMPLATE(BM_SegmentCheck, Shape::Box2D)->Name("BM_SegmentCheck_Box2D") GBT_CULLING_SIZES;
BENCHMARK_TEMPLATE(BM_SegmentCheck, Shape::Box3D)->Name("BM_SegmentCheck_Box3D") GBT_CULLING_SIZES;
} // namespace
} // namespace gbt
