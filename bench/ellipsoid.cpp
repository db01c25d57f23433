// Micro-benchmarks of the ellipsoid checker (FCL) next to sum_of_bounds: the narrow passage (2D
// boxes) and the forest mesh world (3D, closed meshes kept as raw surfaces, robot radius 0.5 m).
#include "common.h"

#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/EllipsoidChecker.h"

#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>
#include <vector>

namespace
{
using namespace gbt;
using bench::kInputs;

constexpr std::size_t kMask = kInputs - 1;

struct World
{
    geometry::ObstacleSetPtr obstacles;
    std::vector<risk::WorkspaceBelief> beliefs;
};

/// The narrow passage's two boxes; means near the gap in [40,53]x[45,85], sigma 0.2 .. 2 m.
const World &passage()
{
    static const World w = []
    {
        World out;
        out.obstacles = io::sceneObstacles(bench::narrowPassageScene());
        std::mt19937_64 rng(41);
        for (std::size_t k = 0; k < kInputs; ++k)
            out.beliefs.push_back({bench::randomInBox(rng, Eigen::Vector2d(40, 45), Eigen::Vector2d(53, 85)),
                                   bench::randomSpd(rng, 2, 0.04, 4.0)});
        return out;
    }();
    return w;
}

/// The forest mesh (six trees, 12 closed components); means among the trees in [5,95]^2 x [0,20].
const World &forest()
{
    static const World w = []
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        World out;
        out.obstacles = io::sceneObstacles(io::loadScene(bench::sourcePath("examples/scenes/uav3d_forest.yaml")));
        std::mt19937_64 rng(42);
        for (std::size_t k = 0; k < kInputs; ++k)
            out.beliefs.push_back({bench::randomInBox(rng, Eigen::Vector3d(5, 5, 0), Eigen::Vector3d(95, 95, 20)),
                                   bench::randomSpd(rng, 3, 0.04, 4.0)});
        return out;
    }();
    return w;
}

template <bool Bound> void run(benchmark::State &state, const risk::ChanceChecker &checker, const World &w)
{
    std::size_t i = 0;
    for (auto _ : state)
    {
        const auto &b = w.beliefs[i++ & kMask];
        if constexpr (Bound)
        {
            double r = checker.collisionBound(b);
            benchmark::DoNotOptimize(r);
        }
        else
        {
            bool r = checker.isSafe(b);
            benchmark::DoNotOptimize(r);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <bool Bound> void BM_Ellipsoid_Passage(benchmark::State &state)
{
    const risk::EllipsoidChecker checker(passage().obstacles, 0.05);
    run<Bound>(state, checker, passage());
}
template <bool Bound> void BM_Ellipsoid_Forest(benchmark::State &state)
{
    const risk::EllipsoidChecker checker(forest().obstacles, 0.05);
    run<Bound>(state, checker, forest());
}
template <bool Bound> void BM_SumOfBounds_Forest(benchmark::State &state)
{
    const risk::SumOfBoundsChecker checker(forest().obstacles, 0.05);
    run<Bound>(state, checker, forest());
}
BENCHMARK_TEMPLATE(BM_Ellipsoid_Passage, false)->Name("BM_Ellipsoid_Passage_IsSafe");
BENCHMARK_TEMPLATE(BM_Ellipsoid_Passage, true)->Name("BM_Ellipsoid_Passage_CollisionBound");
BENCHMARK_TEMPLATE(BM_Ellipsoid_Forest, false)->Name("BM_Ellipsoid_Forest_IsSafe");
BENCHMARK_TEMPLATE(BM_Ellipsoid_Forest, true)->Name("BM_Ellipsoid_Forest_CollisionBound");
BENCHMARK_TEMPLATE(BM_SumOfBounds_Forest, false)->Name("BM_SumOfBounds_Forest_IsSafe");
BENCHMARK_TEMPLATE(BM_SumOfBounds_Forest, true)->Name("BM_SumOfBounds_Forest_CollisionBound");
} // namespace
