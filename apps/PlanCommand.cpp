// gbt plan: plans a scene and writes the plan and its picture.
#include "Commands.h"

#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneExport.h"
#include "gbt/io/Svg.h"
#include "gbt/io/Trajectory.h"
#include "gbt/planning/BeliefProblem.h"

#include <filesystem>
#include <iostream>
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
    std::string planner, metric;
    double time{-1.0};
    long long seed{-1};
    double samplingBias{-1.0};
    bool quiet{false};
};

int runPlan(const PlanArgs &args)
{
    if (args.quiet && ompl::msg::getLogLevel() == ompl::msg::LOG_WARN) // -v keeps OMPL's messages
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); // no progress lines from loading and preprocessing
    gbt::io::Scene scene = gbt::io::loadScene(args.scene.empty() ? defaultScene() : args.scene);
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

    if (!args.exportPath.empty())
        gbt::io::exportFormat(args.exportPath); // a bad extension is an error before planning
    if (!args.trajectory.empty())
        gbt::io::requireTrajectoryPath(args.trajectory);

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
        gbt::io::writeSceneExport(scene, &plan, args.exportPath);
        std::cerr << "gbt: exported the scene and plan to " << args.exportPath << '\n';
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
    plan->add_option("--planner", args->planner, "Planner: sst, rrt, est, kpiece1, pdst, ompl_sst, rrbt");
    plan->add_option("--metric", args->metric, "Metric: wasserstein or euclidean");
    plan->add_option("--time", args->time, "Planning time in seconds");
    plan->add_option("--seed", args->seed, "Random seed (positive)");
    plan->add_option("--sampling-bias", args->samplingBias, "Covariance sampling bias p_bias in [0, 1]");
    plan->add_flag("-q,--quiet", args->quiet, "No progress lines");

    return {plan, [args] { return runPlan(*args); }};
}
} // namespace gbt::cli
