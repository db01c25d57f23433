// The gbt command line: plans chance-constrained paths in Gaussian belief space.
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/Svg.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/PlannerFactory.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#ifndef GBT_DEFAULT_SCENE
#define GBT_DEFAULT_SCENE "examples/scenes/default.yaml"
#endif

namespace
{
/// Exit codes of the gbt command line.
enum ExitCode : int
{
    kSolved = 0,
    kFailure = 1,
    kBadInput = 2,
    kNoSolution = 3,
    kConstraintViolated = 4,
};

struct PlanArgs
{
    std::string scene{GBT_DEFAULT_SCENE};
    std::string out{"plan.json"};
    std::string svg{"plan.svg"};
    std::string planner, metric;
    double time{-1.0};
    long long seed{-1};
    double samplingBias{-1.0};
    bool quiet{false};
};

int runPlan(const PlanArgs &args)
{
    gbt::io::Scene scene = gbt::io::loadScene(args.scene);
    if (!args.planner.empty())
        scene.planner.name = args.planner;
    if (!args.metric.empty())
        scene.planner.metric = args.metric;
    if (args.time > 0.0)
        scene.planner.time = args.time;
    if (args.seed >= 0)
        scene.planner.seed = static_cast<std::uint32_t>(args.seed);
    if (args.samplingBias >= 0.0)
        scene.planner.samplingBias = args.samplingBias;
    if (scene.planner.seed > 0)
        ompl::RNG::setSeed(scene.planner.seed);

    gbt::planning::BeliefProblem problem(scene);
    std::cerr << "gbt: planning '" << scene.name << "' with " << scene.planner.name << " ("
              << problem.beliefSpace()->getMetric()->name() << ", p_safe " << scene.pSafe << ", " << scene.checker
              << ") for " << scene.planner.time << " s\n";
    auto progress = [&](const std::string &line)
    {
        if (!args.quiet)
            std::cerr << "gbt: " << line << '\n';
    };
    const gbt::planning::Plan plan = problem.solve(scene.planner.time, progress);

    if (!args.out.empty())
        gbt::io::writePlan(plan, args.out);
    bool wroteSvg = false;
    if (!args.svg.empty())
    {
        if (scene.workspaceDim() == 2)
        {
            gbt::io::writeSvg(scene, &plan, args.svg);
            wroteSvg = true;
        }
        else
            std::cerr << "gbt: no SVG for a 3D scene\n";
    }
    std::cerr << "gbt: " << (plan.exact ? "solved" : "no solution") << ", cost " << plan.cost << ", first solution "
              << plan.timeToFirstSolution << " s, " << plan.iterations << " iterations, tree " << plan.treeSize
              << ", max collision bound " << plan.maxCollisionBound << ", goal miss bound " << plan.goalMissBound
              << '\n';
    if (!args.out.empty() || wroteSvg)
        std::cerr << "gbt: wrote " << (args.out.empty() ? "" : args.out)
                  << (!args.out.empty() && wroteSvg ? " and " : "") << (wroteSvg ? args.svg : "") << '\n';
    return plan.exact ? kSolved : kNoSolution;
}
struct SimulateArgs
{
    std::string scene;
    std::string plan;
    std::size_t rollouts{10000};
    std::uint64_t seed{1};
    std::string svg;
    std::size_t draw{20};
    unsigned threads{0};
};

int runSimulate(const SimulateArgs &args)
{
    const gbt::io::Scene scene = gbt::io::loadScene(args.scene);
    gbt::planning::Plan plan;
    try
    {
        plan = gbt::io::readPlan(args.plan);
    }
    catch (const std::runtime_error &e)
    {
        throw std::invalid_argument(e.what()); // a missing or broken plan file is bad input
    }
    const gbt::sim::ClosedLoopSimulator simulator(scene, plan);
    gbt::sim::SimulationOptions options;
    options.rollouts = args.rollouts;
    options.seed = args.seed;
    options.threads = args.threads;
    options.keepTrajectories = args.svg.empty() ? 0 : args.draw;
    std::cerr << "gbt: simulating " << args.rollouts << " closed-loop rollouts of " << plan.states.size() << " steps\n";
    const gbt::sim::SimulationReport r = simulator.run(options);
    const double delta = 1.0 - scene.pSafe;
    const auto &worst = r.steps[r.worstStep];
    double plannedMax = 0.0;
    for (const auto &s : r.steps)
        plannedMax = std::max(plannedMax, s.plannedBound);
    std::printf("rollouts                        %zu (%.2f s)\n", args.rollouts, r.seconds);
    std::printf("chance constraint Delta         %.4f per step\n", delta);
    std::printf("planned max per-step bound      %.5f\n", plannedMax);
    std::printf("simulated max per-step freq.    %.5f  [%.5f, %.5f] at step %u (planned bound there %.5f)\n",
                worst.collision.estimate, worst.collision.lower, worst.collision.upper, worst.step, worst.plannedBound);
    std::printf("simulated path-wise freq.       %.5f  [%.5f, %.5f]\n", r.pathwise.estimate, r.pathwise.lower,
                r.pathwise.upper);
    std::printf("simulated goal-miss freq.       %.5f  [%.5f, %.5f] (planned bound %.5f)\n", r.goalMiss.estimate,
                r.goalMiss.lower, r.goalMiss.upper, plan.goalMissBound);
    std::printf("intervals: two-sided 99%% Clopper-Pearson\n");
    if (!args.svg.empty())
    {
        if (scene.workspaceDim() != 2)
            std::cerr << "gbt: no SVG for a 3D scene\n";
        else
        {
            gbt::io::SvgOptions svg;
            svg.rollouts = &r.trajectories;
            gbt::io::writeSvg(scene, &plan, args.svg, svg);
            std::cerr << "gbt: wrote " << args.svg << '\n';
        }
    }
    const bool violated = worst.collision.lower > delta || r.goalMiss.lower > delta;
    if (violated)
        std::cerr << "gbt: the execution violates the chance constraint (lower confidence limit above Delta)\n";
    return violated ? kConstraintViolated : kSolved;
}
} // namespace

int main(int argc, char **argv)
{
    CLI::App app{"gbt: chance-constrained motion planning in Gaussian belief space"};
    app.require_subcommand(0, 1);
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "Show OMPL's log messages");

    PlanArgs planArgs;
    CLI::App *plan = app.add_subcommand("plan", "Plan a scene and write the plan (JSON) and a picture (SVG)");
    plan->add_option("scene", planArgs.scene, "Scene file (YAML); default: the bundled default scene");
    plan->add_option("--out", planArgs.out, "Plan file to write (JSON); empty to skip");
    plan->add_option("--svg", planArgs.svg, "Picture to write (SVG, 2D scenes); empty to skip");
    plan->add_option("--planner", planArgs.planner, "Planner: sst, rrt, est, kpiece1, pdst, ompl_sst");
    plan->add_option("--metric", planArgs.metric, "Metric: wasserstein or euclidean");
    plan->add_option("--time", planArgs.time, "Planning time in seconds");
    plan->add_option("--seed", planArgs.seed, "Random seed (positive)");
    plan->add_option("--sampling-bias", planArgs.samplingBias, "Covariance sampling bias p_bias in [0, 1]");
    plan->add_flag("-q,--quiet", planArgs.quiet, "No progress lines");

    SimulateArgs simArgs;
    CLI::App *simulate = app.add_subcommand("simulate", "Execute a plan in closed loop (Monte Carlo) and report "
                                                        "empirical collision and goal-miss frequencies");
    simulate->add_option("scene", simArgs.scene, "Scene file (YAML)")->required();
    simulate->add_option("plan", simArgs.plan, "Plan file (JSON) from gbt plan")->required();
    simulate->add_option("--rollouts", simArgs.rollouts, "Number of rollouts");
    simulate->add_option("--seed", simArgs.seed, "Random seed");
    simulate->add_option("--threads", simArgs.threads, "Worker threads (0: all cores)");
    simulate->add_option("--svg", simArgs.svg, "Picture of the plan with some rollouts (2D)");
    simulate->add_option("--draw", simArgs.draw, "Rollouts drawn in the picture");

    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        const int code = app.exit(e);
        return code == 0 ? kSolved : kBadInput;
    }
    ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);

    try
    {
        if (*simulate)
            return runSimulate(simArgs);
        if (*plan || app.get_subcommands().empty())
            return runPlan(planArgs);
    }
    catch (const gbt::io::SceneError &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kBadInput;
    }
    catch (const std::invalid_argument &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kBadInput;
    }
    catch (const std::exception &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kFailure;
    }
    return kSolved;
}
