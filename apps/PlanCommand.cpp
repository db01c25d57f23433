// gbt plan: plans a scene and writes the plan and its picture.
#include "CliSupport.h"
#include "Commands.h"
#include "PlanSignals.h"

#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneExport.h"
#include "gbt/io/Svg.h"
#include "gbt/io/Trajectory.h"
#include "gbt/planning/BeliefProblem.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <stdexcept>
#include <system_error>

namespace gbt::cli
{
namespace
{
namespace fs = std::filesystem;

/// \brief The bundled default scene, found relative to the running executable: an installed gbt
/// (<prefix>/bin/gbt) uses <prefix>/share/gbt/examples/scenes/default.yaml, a gbt in its build
/// tree the source tree's examples/scenes/default.yaml (both relative paths are fixed by CMake).
/// \throws std::invalid_argument naming the places looked at if neither exists.
std::string defaultScene()
{
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        throw std::invalid_argument("no scene file given, and the bundled default scene cannot be located (the "
                                    "executable's path is unknown: " +
                                    ec.message() + "); give a scene file");
    const fs::path scene = fs::path("examples") / "scenes" / "default.yaml";
    std::string looked;
    for (const char *data : {GBT_DATA_FROM_INSTALLED_EXE, GBT_DATA_FROM_BUILD_EXE})
    {
        const fs::path candidate = (exe.parent_path() / data / scene).lexically_normal();
        if (fs::is_regular_file(candidate, ec))
            return candidate.string();
        looked += (looked.empty() ? "" : " and ") + candidate.string();
    }
    throw std::invalid_argument("no scene file given, and the bundled default scene is not installed (looked for " +
                                looked + "); give a scene file");
}

struct PlanArgs
{
    std::string scene;
    std::string out{"plan.json"};
    std::string svg{"plan.svg"};
    std::string exportPath;
    std::string trajectory;
    std::string frameId{"map"};
    std::string planner, metric, checker;
    double time{-1.0};
    long long seed{-1};
    double samplingBias{-1.0};
    unsigned long long iterations{0};
    std::vector<std::string> params;
    bool quiet{false};
    /// The options whose values override the scene's (given or not).
    CLI::Option *timeOption{nullptr}, *seedOption{nullptr}, *biasOption{nullptr};
};

/// Every option value is checked before the scene is loaded: a bad value or an output path that
/// cannot be written is an error (exit 2) before any work.
void validate(const PlanArgs &args)
{
    if (args.timeOption->count() > 0 && !(args.time > 0.0))
        throw std::invalid_argument("--time: must be > 0 seconds (got " + std::to_string(args.time) + ")");
    if (args.timeOption->count() > 0 && std::isinf(args.time) && args.iterations == 0)
        throw std::invalid_argument("--time: inf (no time limit) needs an iteration limit, --iterations N with N > 0");
    if (args.seedOption->count() > 0 &&
        (args.seed < 0 || args.seed > static_cast<long long>(std::numeric_limits<std::uint32_t>::max())))
        throw std::invalid_argument("--seed: must be an integer in [0, 4294967295] (0: OMPL picks a random seed; got " +
                                    std::to_string(args.seed) + ")");
    if (args.biasOption->count() > 0 && !(args.samplingBias >= 0.0 && args.samplingBias <= 1.0))
        throw std::invalid_argument("--sampling-bias: must lie in [0, 1] (got " + std::to_string(args.samplingBias) +
                                    ")");
    if (!args.planner.empty())
        requireKnown("--planner", "planner", args.planner, plannerNameList());
    if (!args.metric.empty())
        requireKnown("--metric", "metric", args.metric, metricNameList());
    if (!args.checker.empty())
        requireKnown("--checker", "checker", args.checker, checkerNameList());
    parsePlannerParams(args.params);
    if (!args.out.empty())
        requireWritable("--out", args.out);
    if (!args.svg.empty())
        requireWritable("--svg", args.svg);
    if (!args.exportPath.empty())
    {
        gbt::io::exportFormat(args.exportPath); // a bad extension is an error before planning
        requireWritable("--export", args.exportPath);
    }
    if (!args.trajectory.empty())
    {
        gbt::io::requireTrajectoryPath(args.trajectory);
        requireWritable("--trajectory", args.trajectory);
    }
}

int runPlan(const PlanArgs &args)
{
    validate(args);
    if (args.quiet && ompl::msg::getLogLevel() == ompl::msg::LOG_WARN) // -v keeps OMPL's messages
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); // no progress lines from loading and preprocessing
    gbt::io::Scene scene = gbt::io::loadScene(args.scene.empty() ? defaultScene() : args.scene);
    if (!args.planner.empty())
        scene.planner.name = args.planner;
    if (!args.metric.empty())
        scene.planner.metric = args.metric;
    if (!args.checker.empty())
        scene.checker = args.checker;
    if (args.timeOption->count() > 0)
        scene.planner.time = args.time;
    if (args.seedOption->count() > 0)
        scene.planner.seed = static_cast<std::uint32_t>(args.seed);
    if (args.biasOption->count() > 0)
        scene.planner.samplingBias = args.samplingBias;
    if (scene.planner.seed > 0)
        ompl::RNG::setSeed(scene.planner.seed);

    const auto problem = makeProblem(scene);
    applyPlannerParams(*problem->planner(), parsePlannerParams(args.params), "--param");
    // From here on SIGINT and SIGTERM stop the planner, and the plan found so far is written.
    const StopOnSignal signals;
    std::cerr << "gbt: planning '" << scene.name << "' with " << scene.planner.name << " ("
              << problem->beliefSpace()->getMetric()->name() << ", p_safe " << scene.pSafe << ", " << scene.checker
              << ") for " << seconds(scene.planner.time) << " s"
              << (args.iterations > 0 ? " or " + std::to_string(args.iterations) + " iterations" : std::string())
              << '\n';
    auto progress = [&](const std::string &line)
    {
        if (!args.quiet)
            std::cerr << "gbt: " << line << '\n';
    };
    const gbt::planning::Plan plan =
        problem->solve(scene.planner.time, progress, args.iterations, [&] { return signals.stopRequested(); });
    if (signals.stopRequested())
        std::cerr << "gbt: " << signals.signalName() << ": planning stopped, writing the plan found so far\n";

    const gbt::io::Provenance origin = provenance(scene);
    if (!args.out.empty())
        gbt::io::writePlan(plan, args.out, &origin);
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
    if (!args.trajectory.empty())
    {
        gbt::io::TrajectoryOptions trajectory;
        trajectory.dt = scene.system.dt;
        trajectory.workspaceDim = scene.workspaceDim();
        trajectory.frameId = args.frameId;
        gbt::io::writeTrajectory(plan, trajectory, args.trajectory);
        std::cerr << "gbt: wrote the trajectory to " << args.trajectory << '\n';
    }
    if (!args.exportPath.empty())
    {
        const std::vector<std::string> files = gbt::io::writeSceneExport(scene, &plan, args.exportPath);
        std::cerr << "gbt: exported the scene and plan to " << joinNames(files) << '\n';
    }
    std::cerr << "gbt: " << solvedText(plan.exact, plan.solved) << ", cost " << plan.cost << ", first solution "
              << (plan.timeToFirstSolution >= 0.0 ? seconds(plan.timeToFirstSolution) + " s" : std::string("none"))
              << ", " << plan.iterations << " iterations, tree " << plan.treeSize << ", max collision bound "
              << plan.maxCollisionBound << ", goal miss bound " << plan.goalMissBound << '\n';
    if (!args.out.empty() || wroteSvg)
        std::cerr << "gbt: wrote " << (args.out.empty() ? "" : args.out)
                  << (!args.out.empty() && wroteSvg ? " and " : "") << (wroteSvg ? args.svg : "") << '\n';
    return plan.exact ? kSolved : kNoSolution;
}
} // namespace

Command addPlanCommand(CLI::App &app)
{
    auto args = std::make_shared<PlanArgs>();
    CLI::App *plan = app.add_subcommand("plan", "Plan a scene and write the plan (JSON) and a picture (SVG)");
    plan->add_option("scene", args->scene, "Scene file (YAML); default: the bundled default scene");
    plan->add_option("--out", args->out, "Plan file to write (JSON); empty to skip");
    plan->add_option("--svg", args->svg, "Picture to write (SVG, 2D scenes); empty to skip");
    plan->add_option("--export", args->exportPath,
                     "Export scene and plan for a 3D viewer (.gltf, .glb, .ply, .obj, .dae; 2D at z = 0)");
    plan->add_option("--trajectory", args->trajectory,
                     "Trajectory for robot stacks (.csv, or .yaml/.yml shaped like nav_msgs/Path; "
                     "docs/trajectory-format.md)");
    plan->add_option("--frame-id", args->frameId, "header.frame_id of the YAML trajectory");
    plan->add_option("--planner", args->planner,
                     "Override the scene's planner (planner.name): " + joinNames(plannerNameList()));
    plan->add_option("--metric", args->metric,
                     "Override the scene's metric (planner.metric): " + joinNames(metricNameList()));
    plan->add_option("--checker", args->checker,
                     "Override the scene's checker (chance.checker): " + joinNames(checkerNameList()));
    args->timeOption = plan->add_option(
        "--time", args->time, "Override the scene's planning time (s, > 0; inf: no time limit, needs --iterations)");
    args->seedOption = plan->add_option(
        "--seed", args->seed, "Override the scene's random seed (0 ... 4294967295; 0: OMPL picks a random seed)");
    args->biasOption = plan->add_option("--sampling-bias", args->samplingBias,
                                        "Override the scene's covariance sampling bias p_bias (in [0, 1])");
    plan->add_option("--iterations", args->iterations,
                     "Stop after this many planner iterations (0: no limit), whichever of --time and this comes "
                     "first; with a seed, an iteration-limited run gives the same plan on every machine")
        ->capture_default_str();
    plan->add_option("--param", args->params,
                     "Set a parameter of the planner's OMPL ParamSet, NAME=VALUE (repeatable; an unknown name "
                     "lists the planner's parameters)")
        ->allow_extra_args(false);
    plan->add_flag("-q,--quiet", args->quiet, "No progress lines");

    return {plan, [args] { return runPlan(*args); }};
}
} // namespace gbt::cli
