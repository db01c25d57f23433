// Closed-loop Monte Carlo execution: 10 000 rollouts of a 300-step 2D plan (target <= 2 s on
// this machine's two cores).
#include "common.h"

#include "gbt/sim/ClosedLoopSimulator.h"

#include <benchmark/benchmark.h>

namespace gbt::bench
{
namespace
{
/// A 300-step plan in the narrow-passage scene: constant control (2.5, 0.5) m/s from the start,
/// which enters the measurement region [50, 100] x [0, 30] halfway.
planning::Plan straightPlan(unsigned steps)
{
    planning::BeliefProblem &problem = narrowPassageProblem();
    const io::Scene &scene = narrowPassageScene();
    const unsigned n = scene.system.stateDim();
    using Space = belief::BeliefStateSpace;
    std::vector<double> x(Space::beliefValueCount(n), 0.0), next(x.size());
    Eigen::Map<Eigen::VectorXd>(x.data(), n) = scene.startMean;
    Space::setSigma(x.data(), n, scene.startCovariance);
    const Eigen::Vector2d u(2.5, 0.5);
    planning::Plan plan;
    auto record = [&](unsigned k)
    {
        planning::PlanState s;
        s.step = k;
        s.mean = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
        s.sigma = Space::sigmaOf(x.data(), n);
        s.lambda = Space::lambdaOf(x.data(), n);
        plan.states.push_back(s);
    };
    record(0);
    for (unsigned k = 1; k <= steps; ++k)
    {
        problem.propagator()->step(x.data(), u.data(), next.data());
        x.swap(next);
        record(k);
    }
    plan.controls.push_back({u, steps});
    return plan;
}
} // namespace

void BM_Simulate10000x300(benchmark::State &state)
{
    const sim::ClosedLoopSimulator simulator(narrowPassageScene(), straightPlan(300));
    sim::SimulationOptions options;
    options.rollouts = 10000;
    options.threads = static_cast<unsigned>(state.range(0));
    double seconds = 0.0;
    for (auto _ : state)
    {
        const sim::SimulationReport r = simulator.run(options);
        seconds = r.seconds;
        benchmark::DoNotOptimize(r.pathwise.hits);
    }
    state.counters["threads"] = static_cast<double>(options.threads);
    state.counters["seconds_per_run"] = seconds;
    state.counters["ns_per_rollout_step"] = 1e9 * seconds / (10000.0 * 300.0);
}
BENCHMARK(BM_Simulate10000x300)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
} // namespace gbt::bench
