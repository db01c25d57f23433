// Planner-level benchmarks: belief-SST iterations per second, tree size and memory per tree node
// on the narrow-passage scene, and a deterministic OMPL oc::SST baseline on a plain 2D space.
#include "common.h"

#include "gbt/belief/BeliefMetric.h"
#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefSST.h"

#include <benchmark/benchmark.h>
#include <chrono>
#include <limits>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

namespace
{
using namespace gbt;

/// W2 that counts its calls (diagnostics only: adds one virtual call per distance).
class CountingMetric : public belief::BeliefMetric
{
public:
    std::string name() const override { return inner_->name(); }
    double distance(const double *mu1, const double *P1, const double *mu2, const double *P2, unsigned n) const override
    {
        ++calls_;
        return inner_->distance(mu1, P1, mu2, P2, n);
    }
    unsigned keyDim(unsigned n) const override { return inner_->keyDim(n); }
    void key(const double *mu, const double *P, unsigned n, double *k) const override { inner_->key(mu, P, n, k); }
    unsigned long long calls() const { return calls_; }

private:
    belief::BeliefMetricPtr inner_{belief::makeMetric("wasserstein")};
    mutable unsigned long long calls_{0};
};

/// Plans the narrow-passage scene with planner \a name for state.range(0) seconds and reports
/// iterations per second, tree size and the memory growth per tree node. The memory is measured
/// after solve() has returned (the planner keeps its tree until the next solve()), with free
/// heap pages returned to the OS first, as (a) RSS from /proc/self/statm and (b) heap bytes in
/// use from mallinfo2; both include the witnesses and the nearest-neighbour structures, which
/// is the real cost of a node.
/// With \a countDistances the space's metric is wrapped to report distance calls per iteration.
void runBeliefPlanner(benchmark::State &state, const std::string &name, bool countDistances = false)
{
    const double seconds = static_cast<double>(state.range(0));
    for (auto _ : state)
    {
        planning::BeliefProblem problem(io::problemDescription(bench::narrowPassageScene()));
        if (name != problem.description().planner.name)
            problem.setPlanner(name);
        std::shared_ptr<CountingMetric> counting;
        if (countDistances)
        {
            counting = std::make_shared<CountingMetric>();
            problem.beliefSpace()->setMetric(counting);
        }
        bench::trimHeap();
        const std::size_t rss0 = bench::residentBytes(), heap0 = bench::heapBytesInUse();

        double planningTime = 0.0, firstSolution = -1.0, cost = 0.0;
        unsigned long long iterations = 0, treeSize = 0;
        bool exact = false;
        const double cpu0 = bench::threadCpuSeconds();
        {
            const planning::Plan plan = problem.solve(seconds);
            planningTime = plan.planningTime;
            iterations = plan.iterations;
            treeSize = plan.treeSize;
            firstSolution = plan.timeToFirstSolution;
            exact = plan.exact;
            cost = plan.cost;
        }
        const double cpuSeconds = bench::threadCpuSeconds() - cpu0;
        bench::trimHeap();
        const std::size_t rss1 = bench::residentBytes(), heap1 = bench::heapBytesInUse();
        state.SetIterationTime(planningTime);

        const auto *sst = dynamic_cast<const planning::BeliefSST *>(problem.planner().get());
        const double nodes = static_cast<double>(std::max<unsigned long long>(1, treeSize));
        state.counters["iterations"] = static_cast<double>(iterations);
        state.counters["iterations_per_s"] = static_cast<double>(iterations) / planningTime;
        state.counters["iterations_per_cpu_s"] = static_cast<double>(iterations) / cpuSeconds;
        state.counters["tree_size"] = static_cast<double>(treeSize);
        if (sst != nullptr)
            state.counters["active_nodes"] = static_cast<double>(sst->activeSize());
        state.counters["bytes_per_node"] = (static_cast<double>(rss1) - static_cast<double>(rss0)) / nodes;
        state.counters["heap_bytes_per_node"] = (static_cast<double>(heap1) - static_cast<double>(heap0)) / nodes;
        state.counters["exact"] = exact ? 1.0 : 0.0;
        state.counters["time_to_first_s"] = firstSolution;
        state.counters["cost"] = cost;
        if (counting)
            state.counters["distances_per_iteration"] =
                static_cast<double>(counting->calls()) / static_cast<double>(std::max(1ULL, iterations));
    }
}

/// gbt's belief-SST (with working pruning) on env2_narrow_passage.yaml.
void BM_BeliefSST_NarrowPassage(benchmark::State &state)
{
    runBeliefPlanner(state, "sst");
}
BENCHMARK(BM_BeliefSST_NarrowPassage)
    ->ArgName("seconds")
    ->Arg(5)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// Diagnostics for BM_BeliefSST_NarrowPassage: the same run with W2 calls counted
/// (distances_per_iteration). Slower than the real run: the wrapper is not a WassersteinMetric,
/// so BeliefStateSpace::distance also leaves its inline 2x2 path.
void BM_BeliefSST_NarrowPassage_CountDistances(benchmark::State &state)
{
    runBeliefPlanner(state, "sst", true);
}
BENCHMARK(BM_BeliefSST_NarrowPassage_CountDistances)
    ->ArgName("seconds")
    ->Arg(2)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// The scenes of BM_BeliefSST_Scene and BM_BeliefSST_SceneIterations, by state.range(0).
const char *const kScenes[] = {"env2_narrow_passage", "uav3d_mesh_single", "uav3d_double_integrator", "uav3d_window"};

/// Plans scene state.range(0) of kScenes with belief-SST for up to \a seconds and, if
/// \a maxIterations > 0, at most that many iterations; reports iterations per CPU second, tree
/// size, W2 evaluations per iteration (the planner's own count) and heap bytes per node.
void runScene(benchmark::State &state, double seconds, unsigned long long maxIterations)
{
    const std::string file = bench::sourcePath(std::string("examples/scenes/") + kScenes[state.range(0)] + ".yaml");
    for (auto _ : state)
    {
        planning::BeliefProblem problem(io::problemDescription(io::loadScene(file)));
        problem.setPlanner("sst");
        bench::trimHeap();
        const std::size_t heap0 = bench::heapBytesInUse();
        const double cpu0 = bench::threadCpuSeconds();
        const planning::Plan plan = problem.solve(seconds, {}, maxIterations);
        const double cpu = bench::threadCpuSeconds() - cpu0;
        bench::trimHeap();
        const std::size_t heap1 = bench::heapBytesInUse();
        state.SetIterationTime(plan.planningTime);
        const auto *sst = dynamic_cast<const planning::BeliefSST *>(problem.planner().get());
        const double iterations = static_cast<double>(std::max<unsigned long long>(1, plan.iterations));
        state.counters["iterations"] = iterations;
        state.counters["iterations_per_cpu_s"] = iterations / cpu;
        state.counters["tree_size"] = static_cast<double>(plan.treeSize);
        state.counters["distances_per_iteration"] = static_cast<double>(sst->distanceEvaluations()) / iterations;
        state.counters["active_nodes"] = static_cast<double>(sst->activeSize());
        state.counters["witnesses"] = static_cast<double>(sst->witnessCount());
        state.counters["heap_bytes_per_node"] = (static_cast<double>(heap1) - static_cast<double>(heap0)) /
                                                static_cast<double>(std::max<std::size_t>(1, plan.treeSize));
        state.counters["exact"] = plan.exact ? 1.0 : 0.0;
        state.counters["time_to_first_s"] = plan.timeToFirstSolution;
    }
}

/// Belief-SST iteration rates per state dimension in one run (ratios are what matter on a loaded
/// machine): state.range(0) selects the scene (0: env2_narrow_passage, 2D; 1: uav3d_mesh_single,
/// 3D single integrator; 2: uav3d_double_integrator, 6D; 3: uav3d_window, 3D localize-then-pass),
/// state.range(1) the seconds.
void BM_BeliefSST_Scene(benchmark::State &state)
{
    runScene(state, static_cast<double>(state.range(1)), 0);
}
BENCHMARK(BM_BeliefSST_Scene)
    ->ArgNames({"scene", "seconds"})
    ->Args({0, 5})
    ->Args({1, 5})
    ->Args({2, 5})
    ->Args({3, 5})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// BM_BeliefSST_Scene with a fixed number of planner iterations, state.range(1) thousands, instead
/// of a fixed time: run alone (one benchmark per process, OMPL's seed fixed in main()), the same
/// tree is grown on any machine, so a loaded machine changes the rate but not the work measured.
void BM_BeliefSST_SceneIterations(benchmark::State &state)
{
    runScene(state, 600.0, static_cast<unsigned long long>(state.range(1)) * 1000ULL);
}
BENCHMARK(BM_BeliefSST_SceneIterations)
    ->ArgNames({"scene", "kiloiterations"})
    ->Args({0, 400})
    ->Args({1, 100})
    ->Args({2, 30})
    ->Args({3, 100})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// OMPL 1.5.2's own control SST on the same belief problem. It never prunes
/// (docs/dependencies.md), so its tree only grows: compare iteration rates with that in mind.
void BM_OmplSST_BeliefNarrowPassage(benchmark::State &state)
{
    runBeliefPlanner(state, "ompl_sst");
}
BENCHMARK(BM_OmplSST_BeliefNarrowPassage)
    ->ArgName("seconds")
    ->Arg(5)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// x+ = x + duration u on a plain RealVectorStateSpace (the deterministic single integrator).
class PointPropagator : public ompl::control::StatePropagator
{
public:
    using ompl::control::StatePropagator::StatePropagator;
    void propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                   ompl::base::State *result) const override
    {
        const double *x = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
        const double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
        double *y = result->as<ompl::base::RealVectorStateSpace::StateType>()->values;
        y[0] = x[0] + duration * u[0];
        y[1] = x[1] + duration * u[1];
    }
};

/// Deterministic baseline: OMPL's oc::SST on the narrow passage as a plain 2D point problem
/// (RealVectorStateSpace, Euclidean distance, point-in-box validity, goal ball (90, 90) r 10).
/// oc::SST never prunes in OMPL 1.5.2, so its tree grows without bound; iterations are counted
/// as calls of the termination condition (once per iteration in oc::SST::solve).
void BM_OmplSST_Deterministic2D(benchmark::State &state)
{
    const double seconds = static_cast<double>(state.range(0));
    for (auto _ : state)
    {
        auto space = std::make_shared<ompl::base::RealVectorStateSpace>(2);
        space->setBounds(0.0, 100.0);
        auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space, 2);
        ompl::base::RealVectorBounds cbounds(2);
        cbounds.setLow(-10.0);
        cbounds.setHigh(10.0);
        cspace->setBounds(cbounds);
        auto si = std::make_shared<ompl::control::SpaceInformation>(space, cspace);
        si->setStatePropagator(std::make_shared<PointPropagator>(si));
        si->setStateValidityChecker(
            [&si](const ompl::base::State *s)
            {
                const double *x = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
                const bool inBand = x[1] >= 50.0 && x[1] <= 80.0;
                const bool inObstacle = inBand && ((x[0] >= 0.0 && x[0] <= 43.0) || (x[0] >= 50.0 && x[0] <= 100.0));
                return si->satisfiesBounds(s) && !inObstacle;
            });
        si->setPropagationStepSize(0.1);
        si->setMinMaxControlDuration(1, 20);
        si->setup();

        auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
        ompl::base::ScopedState<ompl::base::RealVectorStateSpace> start(space), goal(space);
        start[0] = 10.0;
        start[1] = 10.0;
        goal[0] = 90.0;
        goal[1] = 90.0;
        pdef->setStartAndGoalStates(start, goal, 10.0);

        auto planner = std::make_shared<ompl::control::SST>(si);
        planner->setGoalBias(0.05);
        planner->setSelectionRadius(5.0);
        planner->setPruningRadius(1.0);
        planner->setProblemDefinition(pdef);
        planner->setup();

        bench::trimHeap();
        const std::size_t rss0 = bench::residentBytes(), heap0 = bench::heapBytesInUse();
        unsigned long long calls = 0;
        const double cpu0 = bench::threadCpuSeconds();
        const auto t0 = std::chrono::steady_clock::now();
        const auto end = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(seconds));
        const ompl::base::PlannerTerminationCondition ptc(
            [&]
            {
                ++calls;
                return std::chrono::steady_clock::now() >= end;
            });
        const ompl::base::PlannerStatus status = planner->solve(ptc);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpuSeconds = bench::threadCpuSeconds() - cpu0;
        bench::trimHeap();
        const std::size_t rss1 = bench::residentBytes(), heap1 = bench::heapBytesInUse();
        state.SetIterationTime(elapsed);

        ompl::base::PlannerData data(si);
        planner->getPlannerData(data);
        const double nodes = static_cast<double>(std::max(1u, data.numVertices()));
        state.counters["iterations"] = static_cast<double>(calls);
        state.counters["iterations_per_s"] = static_cast<double>(calls) / elapsed;
        state.counters["iterations_per_cpu_s"] = static_cast<double>(calls) / cpuSeconds;
        state.counters["tree_size"] = static_cast<double>(data.numVertices());
        state.counters["bytes_per_node"] = (static_cast<double>(rss1) - static_cast<double>(rss0)) / nodes;
        state.counters["heap_bytes_per_node"] = (static_cast<double>(heap1) - static_cast<double>(heap0)) / nodes;
        state.counters["exact"] = status == ompl::base::PlannerStatus::EXACT_SOLUTION ? 1.0 : 0.0;
    }
}
BENCHMARK(BM_OmplSST_Deterministic2D)
    ->ArgName("seconds")
    ->Arg(5)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// x+ = A x + B u, the nominal dynamics of a scene's linear system, on a RealVectorStateSpace.
class LinearPropagator : public ompl::control::StatePropagator
{
public:
    LinearPropagator(const ompl::control::SpaceInformationPtr &si, const model::LinearSystem &sys)
      : ompl::control::StatePropagator(si), A_(sys.A), B_(sys.B)
    {
    }
    void propagate(const ompl::base::State *state, const ompl::control::Control *control, double /*duration*/,
                   ompl::base::State *result) const override
    {
        const auto n = A_.rows(), m = B_.cols();
        Eigen::Map<const Eigen::VectorXd> x(state->as<ompl::base::RealVectorStateSpace::StateType>()->values, n);
        Eigen::Map<const Eigen::VectorXd> u(control->as<ompl::control::RealVectorControlSpace::ControlType>()->values,
                                            m);
        Eigen::Map<Eigen::VectorXd>(result->as<ompl::base::RealVectorStateSpace::StateType>()->values, n) =
            A_ * x + B_ * u;
    }

private:
    Eigen::MatrixXd A_, B_;
};

/// The scene's goal for a point: the position lies in the convex goal polytope (W frame).
class PointGoal : public ompl::base::GoalSampleableRegion
{
public:
    PointGoal(const ompl::base::SpaceInformationPtr &si, geometry::ConvexPolytope goal, unsigned d)
      : ompl::base::GoalSampleableRegion(si), goal_(std::move(goal)), d_(d)
    {
        setThreshold(0.0);
    }
    /// Largest face violation a_i^T x - b_i (0 inside).
    double distanceGoal(const ompl::base::State *st) const override
    {
        Eigen::Map<const Eigen::VectorXd> x(st->as<ompl::base::RealVectorStateSpace::StateType>()->values, d_);
        return std::max(0.0, (goal_.normals() * x - goal_.offsets()).maxCoeff());
    }
    /// Uniform in the goal polytope (rejection from its bounding box); other axes uniform in bounds.
    void sampleGoal(ompl::base::State *st) const override
    {
        auto *v = st->as<ompl::base::RealVectorStateSpace::StateType>()->values;
        const auto &b = si_->getStateSpace()->as<ompl::base::RealVectorStateSpace>()->getBounds();
        for (unsigned i = d_; i < b.low.size(); ++i)
            v[i] = rng_.uniformReal(b.low[i], b.high[i]);
        do
        {
            for (unsigned i = 0; i < d_; ++i)
                v[i] = rng_.uniformReal(goal_.lower()[i], goal_.upper()[i]);
        } while (distanceGoal(st) > 0.0);
    }
    unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

private:
    geometry::ConvexPolytope goal_;
    unsigned d_;
    mutable ompl::RNG rng_;
};

struct RateResult
{
    double iterationsPerCpuSecond{0.0};
    double treeSize{0.0};
    bool exact{false};
};

/// OMPL's oc::SST on the deterministic version of \a scene: the nominal mean dynamics x+ = A x + B u
/// on a plain RealVectorStateSpace with the scene's bounds, control bounds, steps per control and
/// SST settings, point validity against the same inflated obstacle parts and the point-in-goal test.
RateResult deterministicSst(const io::Scene &scene, double seconds)
{
    const model::LinearSystem &sys = scene.system;
    const unsigned n = sys.stateDim(), d = scene.workspaceDim();
    auto space = std::make_shared<ompl::base::RealVectorStateSpace>(n);
    ompl::base::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < n; ++i)
    {
        bounds.setLow(i, i < d ? scene.workspaceLower[i] : scene.velocityLower[i - d]);
        bounds.setHigh(i, i < d ? scene.workspaceUpper[i] : scene.velocityUpper[i - d]);
    }
    space->setBounds(bounds);
    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space, sys.controlDim());
    ompl::base::RealVectorBounds cbounds(sys.controlDim());
    for (unsigned i = 0; i < sys.controlDim(); ++i)
    {
        cbounds.setLow(i, scene.controlLower[i]);
        cbounds.setHigh(i, scene.controlUpper[i]);
    }
    cspace->setBounds(cbounds);
    auto si = std::make_shared<ompl::control::SpaceInformation>(space, cspace);
    si->setStatePropagator(std::make_shared<LinearPropagator>(si, sys));
    const auto obstacles = std::make_shared<geometry::ObstacleSet>(io::inflatedObstacleParts(scene), d);
    ompl::control::SpaceInformation *raw = si.get();
    si->setStateValidityChecker(
        [raw, obstacles](const ompl::base::State *s)
        {
            return raw->satisfiesBounds(s) &&
                   !obstacles->containsPoint(s->as<ompl::base::RealVectorStateSpace::StateType>()->values);
        });
    si->setPropagationStepSize(sys.dt);
    si->setMinMaxControlDuration(scene.minSteps, scene.maxSteps);
    si->setup();

    auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
    ompl::base::ScopedState<ompl::base::RealVectorStateSpace> start(space);
    for (unsigned i = 0; i < n; ++i)
        start[i] = scene.startMean[i];
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<PointGoal>(si, geometry::convexParts(scene.goal, false).front(), d));

    auto planner = std::make_shared<ompl::control::SST>(si);
    planner->setGoalBias(scene.planner.goalBias);
    planner->setSelectionRadius(scene.planner.selectionRadius);
    planner->setPruningRadius(scene.planner.pruningRadius);
    planner->setProblemDefinition(pdef);
    planner->setup();

    unsigned long long calls = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                            std::chrono::duration<double>(seconds));
    const ompl::base::PlannerTerminationCondition ptc(
        [&]
        {
            ++calls;
            return std::chrono::steady_clock::now() >= end;
        });
    const double cpu0 = bench::threadCpuSeconds();
    const ompl::base::PlannerStatus status = planner->solve(ptc);
    const double cpu = bench::threadCpuSeconds() - cpu0;
    ompl::base::PlannerData data(si);
    planner->getPlannerData(data);
    return {static_cast<double>(calls) / cpu, static_cast<double>(data.numVertices()),
            status == ompl::base::PlannerStatus::EXACT_SOLUTION};
}

/// A belief planner on \a scene for \a seconds: iterations per CPU second of this thread.
RateResult beliefRate(const io::Scene &scene, const std::string &planner, double seconds)
{
    planning::BeliefProblem problem(io::problemDescription(scene));
    problem.setPlanner(planner);
    const double cpu0 = bench::threadCpuSeconds();
    const planning::Plan plan = problem.solve(seconds);
    const double cpu = bench::threadCpuSeconds() - cpu0;
    return {static_cast<double>(plan.iterations) / cpu, static_cast<double>(plan.treeSize), plan.exact};
}

/// Belief overhead per iteration on the narrow passage (env2_narrow_passage.yaml): the same
/// algorithm, OMPL 1.5.2's oc::SST, once on the belief problem (ompl_sst: Kalman + feedback
/// propagation, chance constraint per step, W2 nearest neighbours) and once on the deterministic
/// problem (nominal mean dynamics, point collision, Euclidean distance), state.range(0) seconds
/// each; and gbt's belief-SST (which prunes, so its tree stays smaller) for reference.
/// belief_over_deterministic = belief iterations per CPU second / deterministic ones (target >= 0.5).
void BM_BeliefOverhead_NarrowPassage(benchmark::State &state)
{
    const double seconds = static_cast<double>(state.range(0));
    for (auto _ : state)
    {
        const io::Scene &scene = bench::narrowPassageScene();
        const RateResult det = deterministicSst(scene, seconds);
        const RateResult bel = beliefRate(scene, "ompl_sst", seconds);
        const RateResult sst = beliefRate(scene, "sst", seconds);
        state.SetIterationTime(3.0 * seconds);
        state.counters["deterministic_iterations_per_cpu_s"] = det.iterationsPerCpuSecond;
        state.counters["deterministic_tree_size"] = det.treeSize;
        state.counters["deterministic_exact"] = det.exact ? 1.0 : 0.0;
        state.counters["belief_iterations_per_cpu_s"] = bel.iterationsPerCpuSecond;
        state.counters["belief_tree_size"] = bel.treeSize;
        state.counters["belief_exact"] = bel.exact ? 1.0 : 0.0;
        state.counters["belief_over_deterministic"] = bel.iterationsPerCpuSecond / det.iterationsPerCpuSecond;
        state.counters["belief_sst_iterations_per_cpu_s"] = sst.iterationsPerCpuSecond;
        state.counters["belief_sst_tree_size"] = sst.treeSize;
        state.counters["belief_sst_over_deterministic"] = sst.iterationsPerCpuSecond / det.iterationsPerCpuSecond;
    }
}
BENCHMARK(BM_BeliefOverhead_NarrowPassage)
    ->ArgName("seconds")
    ->Arg(5)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
} // namespace
