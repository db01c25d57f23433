// RRBT benchmarks: the planner on the three paper environments (time to the first solution,
// cost after the budget, iterations and belief nodes), and its two inner routines (steering and
// epsilon-dominance).
#include "common.h"

#include "gbt/io/SceneProblem.h"
#include "gbt/planning/RRBT.h"

#include <benchmark/benchmark.h>
#include <ompl/util/RandomNumbers.h>

namespace
{
using namespace gbt;

const char *const kScenes[] = {"env1_open", "env2_narrow_passage", "env3_block"};

/// Plans scene state.range(0) (0 = env1, 1 = env2, 2 = env3) with \a planner for state.range(1)
/// seconds, seed 1.
void runPlanner(benchmark::State &state, const std::string &planner)
{
    const std::string scene = kScenes[state.range(0)];
    const double seconds = static_cast<double>(state.range(1));
    for (auto _ : state)
    {
        io::Scene s = io::loadScene(bench::sourcePath("examples/scenes/" + scene + ".yaml"));
        s.planner.name = planner;
        ompl::RNG::setSeed(s.planner.seed);
        planning::BeliefProblem problem(io::problemDescription(s));
        const double cpu0 = bench::threadCpuSeconds();
        const planning::Plan plan = problem.solve(seconds);
        const double cpu = bench::threadCpuSeconds() - cpu0;
        state.SetIterationTime(plan.planningTime);
        state.SetLabel(scene);
        state.counters["exact"] = plan.exact ? 1.0 : 0.0;
        state.counters["time_to_first_s"] = plan.timeToFirstSolution;
        state.counters["cost"] = plan.cost;
        state.counters["iterations"] = static_cast<double>(plan.iterations);
        state.counters["iterations_per_cpu_s"] = static_cast<double>(plan.iterations) / cpu;
        state.counters["tree_size"] = static_cast<double>(plan.treeSize);
    }
}

void BM_RRBT_Environment(benchmark::State &state)
{
    runPlanner(state, "rrbt");
}
BENCHMARK(BM_RRBT_Environment)
    ->ArgNames({"env", "seconds"})
    ->Args({0, 10})
    ->Args({1, 10})
    ->Args({2, 10})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// belief-SST on the same runs, for comparison.
void BM_BeliefSST_Environment(benchmark::State &state)
{
    runPlanner(state, "sst");
}
BENCHMARK(BM_BeliefSST_Environment)
    ->ArgNames({"env", "seconds"})
    ->Args({0, 10})
    ->Args({1, 10})
    ->Args({2, 10})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// RRBT::steer between random free states 10 m apart on average: state.range(0) = 0 for the 2D
/// single integrator (env2), 1 for the 3D double integrator (uav3d_double_integrator).
void BM_RRBT_Steer(benchmark::State &state)
{
    const std::string scene = state.range(0) == 0 ? "env2_narrow_passage" : "uav3d_double_integrator";
    io::Scene s = io::loadScene(bench::sourcePath("examples/scenes/" + scene + ".yaml"));
    s.planner.name = "rrbt";
    planning::BeliefProblem problem(io::problemDescription(s));
    auto rrbt = std::dynamic_pointer_cast<planning::RRBT>(problem.planner());
    rrbt->setup();
    const auto &bounds = problem.beliefSpace()->getBounds();
    const unsigned n = problem.beliefSpace()->stateDim();
    std::mt19937_64 rng(5);
    std::vector<Eigen::VectorXd> from, to;
    const Eigen::VectorXd lo = Eigen::Map<const Eigen::VectorXd>(bounds.low.data(), n);
    const Eigen::VectorXd hi = Eigen::Map<const Eigen::VectorXd>(bounds.high.data(), n);
    for (std::size_t i = 0; i < bench::kInputs; ++i)
    {
        const Eigen::VectorXd a = bench::randomInBox(rng, lo, hi);
        from.push_back(a);
        to.push_back(a + 0.1 * (bench::randomInBox(rng, lo, hi) - a));
    }
    std::size_t i = 0, ok = 0;
    for (auto _ : state)
    {
        planning::RRBT::Edge e;
        ok += rrbt->steer(from[i].data(), to[i].data(), e) ? 1 : 0;
        benchmark::DoNotOptimize(e);
        i = (i + 1) % bench::kInputs;
    }
    state.SetLabel(scene);
    state.counters["success_rate"] = static_cast<double>(ok) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RRBT_Steer)->ArgName("double_integrator")->Arg(0)->Arg(1);

/// RRBT::dominates for n x n beliefs (n = state.range(0)).
void BM_RRBT_Dominates(benchmark::State &state)
{
    const auto n = static_cast<unsigned>(state.range(0));
    std::mt19937_64 rng(3);
    std::vector<Eigen::MatrixXd> S, L;
    for (std::size_t i = 0; i < bench::kInputs; ++i)
    {
        S.push_back(bench::randomSpd(rng, n, 0.1, 2.0));
        L.push_back(bench::randomSpd(rng, n, 0.1, 2.0));
    }
    std::size_t i = 0;
    for (auto _ : state)
    {
        const std::size_t j = (i + 1) % bench::kInputs;
        benchmark::DoNotOptimize(
            planning::RRBT::dominates(S[i].data(), L[i].data(), 1.0, S[j].data(), L[j].data(), 2.0, n, 0.01));
        i = j;
    }
}
BENCHMARK(BM_RRBT_Dominates)->ArgName("n")->Arg(2)->Arg(4)->Arg(6);
} // namespace
