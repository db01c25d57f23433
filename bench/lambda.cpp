// lambda_max: auto (planning::autoLambdaMax) in 3D grid worlds of 10^2 .. 10^5 boxes, against the
// implementation before it used the culling world (kept below as the reference, unchanged: the
// plain sum of bounds over all parts and a linear point-in-part scan, linear bisection).
#include "common.h"

#include "gbt/io/SceneProblem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"

#include <benchmark/benchmark.h>
#include <cmath>

namespace gbt
{
namespace
{
/// The UAV scene (3D single integrator) with its workspace set to the grid world of \a n boxes.
io::Scene gridScene(std::size_t n)
{
    io::Scene scene = io::loadScene(bench::sourcePath("examples/scenes/uav3d_mesh_single.yaml"));
    scene.obstacles.clear();
    const double extent = bench::kGridCell * bench::cellsPerAxis(n, 3);
    scene.workspaceLower = Eigen::VectorXd::Zero(3);
    scene.workspaceUpper = Eigen::VectorXd::Constant(3, extent);
    return scene;
}

/// autoLambdaMax() as it was before issue 10 (position axes only).
Eigen::VectorXd referenceAutoLambdaMax(const io::Scene &scene, const geometry::ObstacleSetPtr &obstacles,
                                       unsigned gridPerAxis)
{
    const unsigned d = scene.workspaceDim();
    const double delta = 1.0 - scene.pSafe;
    const risk::SumOfBoundsChecker checker(obstacles, delta);
    const unsigned g = std::max(2u, d == 3 ? std::min(gridPerAxis, 21u) : gridPerAxis);
    const Eigen::VectorXd lo = scene.workspaceLower, hi = scene.workspaceUpper;
    std::vector<risk::WorkspaceVector> means;
    const unsigned total = d == 2 ? g * g : g * g * g;
    for (unsigned k = 0; k < total; ++k)
    {
        risk::WorkspaceVector x(d);
        unsigned r = k;
        for (unsigned i = 0; i < d; ++i)
        {
            x[i] = lo[i] + (hi[i] - lo[i]) * ((r % g) + 0.5) / g;
            r /= g;
        }
        if (!checker.obstacles()->containsPoint(x.data()))
            means.push_back(x);
    }
    constexpr double eps = 1e-6;
    auto safeSomewhere = [&](unsigned axis, double lambda)
    {
        risk::WorkspaceBelief b;
        b.P = risk::WorkspaceMatrix::Identity(d, d) * eps;
        b.P(axis, axis) = lambda;
        for (const auto &x : means)
        {
            b.mean = x;
            double bound = checker.collisionBound(b);
            for (unsigned i = 0; i < d && bound <= delta; ++i)
            {
                const double s = std::sqrt(b.P(i, i));
                bound += risk::normalCdf((lo[i] - x[i]) / s) + risk::normalCdf((x[i] - hi[i]) / s);
            }
            if (bound <= delta)
                return true;
        }
        return false;
    };
    Eigen::VectorXd lambdaMax(d);
    for (unsigned axis = 0; axis < d; ++axis)
    {
        double a = eps, b = (hi[axis] - lo[axis]) * (hi[axis] - lo[axis]);
        for (int k = 0; k < 60 && safeSomewhere(axis, b); ++k)
            b *= 2.0;
        for (int k = 0; k < 50 && b - a > 1e-3 * a; ++k)
        {
            const double mid = 0.5 * (a + b);
            (safeSomewhere(axis, mid) ? a : b) = mid;
        }
        lambdaMax[axis] = b;
    }
    return lambdaMax;
}

/// One lambda_max: auto of the grid world of state.range(0) boxes; Reference = the code before.
template <bool Reference> void BM_AutoLambdaMax(benchmark::State &state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const io::Scene scene = gridScene(n);
    const auto obstacles = bench::gridWorld(bench::GridShape::Box3D, n);
    obstacles->world(); // the culling world is built by the obstacle set, before lambda_max
    Eigen::VectorXd lm;
    for (auto _ : state)
    {
        lm = Reference ? referenceAutoLambdaMax(scene, obstacles, 41)
                       : planning::autoLambdaMax(io::problemDescription(scene), obstacles, 41, {});
        benchmark::DoNotOptimize(lm.data());
    }
    state.counters["parts"] = static_cast<double>(n);
    for (int i = 0; i < 3; ++i)
        state.counters["lambda_" + std::string(1, "xyz"[i])] = lm[i];
}
BENCHMARK_TEMPLATE(BM_AutoLambdaMax, true)
    ->Name("BM_AutoLambdaMax_Reference")
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_TEMPLATE(BM_AutoLambdaMax, false)
    ->Name("BM_AutoLambdaMax_Culled")
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
} // namespace
} // namespace gbt
