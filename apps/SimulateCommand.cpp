// gbt simulate: executes a plan in closed loop and reports empirical frequencies.
#include "CliSupport.h"
#include "Commands.h"

#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/Svg.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

namespace gbt::cli
{
namespace
{
struct SimulateArgs
{
    std::string scene;
    std::string plan;
    std::size_t rollouts{10000};
    std::uint64_t seed{1};
    std::string svg;
    std::size_t draw{20};
    unsigned threads{0};
    bool force{false};
};

int runSimulate(const SimulateArgs &args)
{
    if (args.rollouts == 0)
        throw std::invalid_argument("--rollouts: must be positive");
    if (!args.svg.empty())
        requireWritable("--svg", args.svg);
    const gbt::io::Scene scene = gbt::io::loadScene(args.scene);
    gbt::planning::Plan plan;
    gbt::io::Provenance origin;
    try
    {
        plan = gbt::io::readPlan(args.plan, &origin);
    }
    catch (const std::runtime_error &e)
    {
        throw std::invalid_argument(e.what()); // a missing or broken plan file is bad input
    }
    checkPlanScene(origin, args.plan, scene, args.force);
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
    std::printf("rollouts                        %zu (%s s)\n", args.rollouts, seconds(r.seconds).c_str());
    // The frequency the plan's risk allocation bounds by Delta: the worst step's (per_step) or
    // the path-wise one (path: the probability of a collision at any step).
    const bool pathRisk = plan.pathRisk;
    const gbt::risk::MonteCarloEstimate &judged = pathRisk ? r.pathwise : worst.collision;
    std::printf("chance constraint Delta         %.4f %s\n", delta,
                pathRisk ? "over the path (risk: path)" : "per step");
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
    const bool violated = judged.lower > delta || r.goalMiss.lower > delta;
    if (violated)
        std::cerr << "gbt: the execution violates the chance constraint (lower confidence limit of the "
                  << (judged.lower > delta ? (pathRisk ? "path-wise" : "max per-step") : "goal-miss")
                  << " frequency above Delta)\n";
    return violated ? kConstraintViolated : kSolved;
}
} // namespace

Command addSimulateCommand(CLI::App &app)
{
    auto args = std::make_shared<SimulateArgs>();
    CLI::App *simulate = app.add_subcommand("simulate", "Execute a plan in closed loop (Monte Carlo) and report "
                                                        "empirical collision and goal-miss frequencies");
    simulate->add_option("scene", args->scene, "Scene file (YAML)")->required();
    simulate->add_option("plan", args->plan, "Plan file (JSON) from gbt plan")->required();
    simulate->add_option("--rollouts", args->rollouts, "Number of rollouts");
    simulate->add_option("--seed", args->seed, "Random seed");
    simulate->add_option("--threads", args->threads, "Worker threads (0: all cores)");
    simulate->add_option("--svg", args->svg, "Picture of the plan with some rollouts (2D)");
    simulate->add_option("--draw", args->draw, "Rollouts drawn in the picture");
    simulate->add_flag("--force", args->force,
                       "Simulate even if the plan records another scene file's hash than SCENE's (with a warning)");

    return {simulate, [args] { return runSimulate(*args); }};
}
} // namespace gbt::cli
