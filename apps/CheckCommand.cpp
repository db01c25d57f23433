// gbt check: checker conservatism. Every checker's bound against a Monte Carlo truth on sampled
// beliefs of a scene (and the states of a plan), with the time per check.
#include "CliSupport.h"
#include "Commands.h"

#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/sim/CheckerComparison.h"
#include "gbt/util/Progress.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace gbt::cli
{
namespace
{
struct CheckArgs
{
    std::string scene;
    std::string plan;
    std::string csv;
    std::string csvAll;
    std::size_t samples{200};
    std::size_t mcSamples{100000};
    std::uint32_t seed{1};
    bool control{false};
    bool force{false};
};

/// A deliberately unsound control (only with --control): the probability that the mean itself
/// is in collision, 0 or 1. It shows that the unsound count can be non-zero.
class MeanOnlyControl : public risk::ChanceChecker
{
public:
    using ChanceChecker::ChanceChecker;
    std::string name() const override { return "control_mean_only"; }
    double collisionBound(const risk::WorkspaceBelief &b) const override
    {
        return obstacles_->insideObstacle(b.mean.data()) ? 1.0 : 0.0;
    }
};

/// Reads the plan of --plan and checks that it was made on the scene file given.
planning::Plan readCheckedPlan(const io::Scene &scene, const std::string &path, bool force)
{
    planning::Plan plan;
    io::Provenance origin;
    try
    {
        plan = io::readPlan(path, &origin);
    }
    catch (const std::runtime_error &e)
    {
        throw std::invalid_argument(e.what()); // a missing or broken plan file is bad input
    }
    checkPlanScene(origin, path, scene, force);
    const unsigned n = scene.system.stateDim();
    for (const auto &s : plan.states)
        if (s.mean.size() != n || s.sigma.rows() != n || s.lambda.rows() != n)
            throw std::invalid_argument(path + ": plan state " + std::to_string(s.step) +
                                        " does not match the scene's state dimension " + std::to_string(n));
    return plan;
}

std::ofstream openCsv(const std::string &path)
{
    std::ofstream out(path);
    if (!out)
        throw std::invalid_argument("cannot write '" + path + "'");
    out.precision(10);
    return out;
}

int runCheck(const CheckArgs &args)
{
    if (args.samples == 0 && args.plan.empty())
        throw std::invalid_argument("--samples must be positive (or give --plan)");
    if (args.mcSamples == 0)
        throw std::invalid_argument("--mc-samples must be positive");
    for (const auto &[option, path] : {std::pair{"--csv", &args.csv}, std::pair{"--csv-all", &args.csvAll}})
        if (!path->empty())
            requireWritable(option, *path);
    const io::Scene scene = io::loadScene(args.scene);
    // The plan is read (and its scene checked) before the sampling and the Monte Carlo truth.
    planning::Plan plan;
    if (!args.plan.empty())
        plan = readCheckedPlan(scene, args.plan, args.force);

    sim::CheckerComparisonOptions options;
    options.samples = args.samples;
    options.mcSamples = args.mcSamples;
    options.seed = args.seed;
    options.progress = util::omplProgressSink();
    if (args.control)
        options.extraCheckers.push_back([](const geometry::ObstacleSetPtr &obstacles, double delta)
                                        { return std::make_shared<MeanOnlyControl>(obstacles, delta); });
    const sim::CheckerComparison result = sim::compareCheckers(scene, args.plan.empty() ? nullptr : &plan, options);
    const auto &beliefs = result.beliefs;

    std::size_t withHits = 0;
    for (const auto &b : beliefs)
        withHits += b.truth.hits > 0;
    const geometry::ObstacleSetPtr &obstacles = result.obstacles;
    std::printf("scene                 %s (%uD, %zu convex parts, %zu closed meshes)\n", scene.name.c_str(),
                scene.workspaceDim(), obstacles->size(), obstacles->closedMeshes().size());
    std::printf("beliefs               %zu (%zu with Monte Carlo hits), Delta %.4g\n", beliefs.size(), withHits,
                1.0 - scene.pSafe);
    std::printf("truth                 monte_carlo, %zu samples, Clopper-Pearson at %.6f per belief\n", args.mcSamples,
                result.confidence);
    std::printf("%-18s %12s %12s %12s %12s %8s %10s\n", "checker", "mean_bound", "mean_mc", "ratio_mean",
                "ratio_median", "unsound", "cpu_us");
    for (const auto &r : result.rows)
        std::printf("%-18s %12.4g %12.4g %12.4g %12.4g %8zu %10.3f\n", r.checker.c_str(), r.meanBound, r.meanTruth,
                    r.meanRatio, r.medianRatio, r.unsound, 1e6 * r.secondsPerCheck);
    std::printf("ratio = bound / Monte Carlo estimate over the beliefs with hits; unsound = bound below the lower "
                "confidence limit;\ncpu_us = thread CPU time per collisionBound call (fastest of %d passes)\n",
                options.timingPasses);

    if (!args.csv.empty())
    {
        std::ofstream out = openCsv(args.csv);
        out << "checker,beliefs,mean_bound,mean_mc,mean_ratio,median_ratio,ratio_beliefs,unsound,us_per_check\n";
        for (const auto &r : result.rows)
            out << r.checker << ',' << beliefs.size() << ',' << r.meanBound << ',' << r.meanTruth << ',' << r.meanRatio
                << ',' << r.medianRatio << ',' << r.ratioCount << ',' << r.unsound << ',' << 1e6 * r.secondsPerCheck
                << '\n';
        std::cerr << "gbt: wrote " << args.csv << '\n';
    }
    if (!args.csvAll.empty())
    {
        std::ofstream out = openCsv(args.csvAll);
        out << "belief,source,checker,mean,bound,mc_estimate,mc_lower,mc_upper,unsound\n";
        for (const auto &r : result.rows)
            for (std::size_t i = 0; i < beliefs.size(); ++i)
            {
                const auto &b = beliefs[i];
                out << i << ',' << b.source << ',' << r.checker << ',';
                for (Eigen::Index k = 0; k < b.belief.mean.size(); ++k)
                    out << (k > 0 ? ";" : "") << b.belief.mean[k];
                out << ',' << r.bounds[i] << ',' << b.truth.estimate << ',' << b.truth.lower << ',' << b.truth.upper
                    << ',' << (r.bounds[i] < b.truth.lower ? 1 : 0) << '\n';
            }
        std::cerr << "gbt: wrote " << args.csvAll << '\n';
    }
    return kSolved;
}
} // namespace

Command addCheckCommand(CLI::App &app)
{
    auto args = std::make_shared<CheckArgs>();
    CLI::App *check = app.add_subcommand("check", "Checker conservatism: each checker's bound against a Monte Carlo "
                                                  "truth on sampled beliefs, with the time per check");
    check->add_option("scene", args->scene, "Scene file (YAML)")->required();
    check->add_option("--samples", args->samples,
                      "Random beliefs (means uniform in the bounds, kept if outside the obstacles and within 3 sigma "
                      "of an obstacle part's box; "
                      "covariances from the scene's lambda range)");
    check->add_option("--plan", args->plan, "Plan file (JSON): its states are checked too");
    check->add_option("--csv", args->csv, "CSV file, one row per checker");
    check->add_option("--csv-all", args->csvAll, "CSV file, one row per checker and belief");
    check->add_option("--mc-samples", args->mcSamples, "Monte Carlo samples per belief (the truth)");
    check->add_option("--seed", args->seed, "Random seed");
    check->add_flag("--control", args->control, "Add a deliberately unsound control checker (mean only)");
    check->add_flag("--force", args->force,
                    "Use --plan even if it records another scene file's hash than SCENE's (with a warning)");
    return {check, [args] { return runCheck(*args); }};
}
} // namespace gbt::cli
