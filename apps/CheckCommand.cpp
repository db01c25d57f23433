// gbt check: checker conservatism. Every checker's bound against a Monte Carlo truth on sampled
// beliefs of a scene (and the states of a plan), with the time per check.
#include "CliSupport.h"
#include "Commands.h"

#include "gbt/belief/CovarianceSampler.h"
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/risk/Checkers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <ompl/util/RandomNumbers.h>
#include <time.h>

namespace gbt::cli
{
namespace
{
/// Family-wise error of the Monte Carlo intervals: each belief's interval has two-sided
/// confidence 1 - alpha / N (Bonferroni), so a sound checker is reported unsound on any of the N
/// beliefs with probability at most alpha.
constexpr double kFamilyAlpha = 1e-3;
/// A sampled mean is kept if it lies outside every obstacle and within this many of the belief's
/// largest standard deviations of some obstacle part's bounding box, so that the collision
/// probabilities are informative.
constexpr double kNearSigmas = 3.0;
/// Passes over the beliefs per checker for the time per check.
constexpr int kTimingPasses = 3;
/// Draws per wanted belief before giving up on the "near obstacles" filter.
constexpr int kMaxTriesPerBelief = 1000;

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

struct Belief
{
    risk::WorkspaceBelief b;
    std::string source; // "random" or "plan:<step>"
    risk::MonteCarloEstimate truth;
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

double threadCpuSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double boxDistance(const geometry::ConvexPolytope &p, const risk::WorkspaceVector &x)
{
    double s = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i)
    {
        const double e = std::max({p.lower()[i] - x[i], 0.0, x[i] - p.upper()[i]});
        s += e * e;
    }
    return std::sqrt(s);
}

std::vector<Belief> sampleBeliefs(const io::Scene &scene, const geometry::ObstacleSetPtr &obstaclesPtr,
                                  const CheckArgs &args)
{
    const geometry::ObstacleSet &obstacles = *obstaclesPtr;
    const unsigned d = scene.workspaceDim();
    belief::CovarianceSamplingOptions cov;
    Eigen::VectorXd lambdaMax = scene.planner.lambdaMax;
    if (lambdaMax.size() == 0)
        lambdaMax = planning::autoLambdaMax(scene, obstaclesPtr);
    cov.lambdaMax = lambdaMax.head(d);
    cov.lambdaLow = Eigen::VectorXd::Constant(d, scene.planner.lambdaLow);
    cov.pBias = scene.planner.samplingBias;
    const belief::CovarianceSampler sampler(cov);
    ompl::RNG rng(args.seed);

    std::vector<Belief> out;
    const std::size_t maxTries = args.samples * kMaxTriesPerBelief;
    for (std::size_t tries = 0; out.size() < args.samples && tries < maxTries; ++tries)
    {
        Belief k;
        k.source = "random";
        k.b.mean.resize(d);
        for (unsigned i = 0; i < d; ++i)
            k.b.mean[i] = rng.uniformReal(scene.workspaceLower[i], scene.workspaceUpper[i]);
        k.b.P.resize(d, d);
        sampler.sample(rng, k.b.P.data());
        const double sigmaMax = std::sqrt(k.b.P.diagonal().maxCoeff() * d); // >= largest std. dev.
        if (obstacles.insideObstacle(k.b.mean.data()))
            continue; // a mean inside an obstacle is trivially unsafe for every checker
        bool near = obstacles.size() == 0;
        for (std::size_t j = 0; j < obstacles.size() && !near; ++j)
            near = boxDistance(obstacles.parts()[j], k.b.mean) <= kNearSigmas * sigmaMax;
        if (near)
            out.push_back(std::move(k));
    }
    if (out.size() < args.samples)
        std::cerr << "gbt: only " << out.size() << " of " << args.samples
                  << " sampled beliefs are near an obstacle after " << maxTries << " draws\n";
    return out;
}

std::vector<Belief> planBeliefs(const io::Scene &scene, const std::string &path, bool force)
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
    const unsigned d = scene.workspaceDim(), n = scene.system.stateDim();
    std::vector<Belief> out;
    for (const auto &s : plan.states)
    {
        if (s.mean.size() != n || s.sigma.rows() != n || s.lambda.rows() != n)
            throw std::invalid_argument(path + ": plan state " + std::to_string(s.step) +
                                        " does not match the scene's state dimension " + std::to_string(n));
        Belief k;
        k.source = "plan:" + std::to_string(s.step);
        k.b.mean = s.mean.head(d);
        k.b.P = (s.sigma + s.lambda).topLeftCorner(d, d);
        out.push_back(std::move(k));
    }
    return out;
}

struct Row
{
    std::string checker;
    std::vector<double> bounds;
    double seconds{0.0};
    double meanBound{0.0}, meanTruth{0.0}, meanRatio{0.0}, medianRatio{0.0};
    std::size_t ratioCount{0}, unsound{0};
};

void summarise(Row &row, const std::vector<Belief> &beliefs)
{
    std::vector<double> ratios;
    for (std::size_t i = 0; i < beliefs.size(); ++i)
    {
        row.meanBound += row.bounds[i];
        row.meanTruth += beliefs[i].truth.estimate;
        if (row.bounds[i] < beliefs[i].truth.lower)
            ++row.unsound;
        if (beliefs[i].truth.hits > 0) // the ratio is undefined where no sample collided
            ratios.push_back(row.bounds[i] / beliefs[i].truth.estimate);
    }
    const auto n = static_cast<double>(beliefs.size());
    row.meanBound /= n;
    row.meanTruth /= n;
    row.ratioCount = ratios.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row.meanRatio = row.medianRatio = nan;
    if (!ratios.empty())
    {
        double sum = 0.0;
        for (double r : ratios)
            sum += r;
        row.meanRatio = sum / static_cast<double>(ratios.size());
        std::sort(ratios.begin(), ratios.end());
        const std::size_t m = ratios.size() / 2;
        row.medianRatio = ratios.size() % 2 == 1 ? ratios[m] : 0.5 * (ratios[m - 1] + ratios[m]);
    }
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
    const std::vector<Belief> fromPlan =
        args.plan.empty() ? std::vector<Belief>{} : planBeliefs(scene, args.plan, args.force);
    const double delta = 1.0 - scene.pSafe;
    const geometry::ObstacleSetPtr obstacles = planning::sceneObstacles(scene);

    std::vector<Belief> beliefs = sampleBeliefs(scene, obstacles, args);
    beliefs.insert(beliefs.end(), fromPlan.begin(), fromPlan.end());
    if (beliefs.empty())
        throw std::invalid_argument("no beliefs to check");

    const double confidence = 1.0 - kFamilyAlpha / static_cast<double>(beliefs.size());
    const risk::MonteCarloChecker truth(obstacles, delta, args.mcSamples, confidence, args.seed);
    std::cerr << "gbt: Monte Carlo truth for " << beliefs.size() << " beliefs (" << args.mcSamples
              << " samples each)\n";
    for (std::size_t i = 0; i < beliefs.size(); ++i)
    {
        beliefs[i].truth = truth.estimate(beliefs[i].b);
        if ((i + 1) % 50 == 0)
            std::cerr << "gbt: " << i + 1 << " / " << beliefs.size() << '\n';
    }

    std::vector<risk::ChanceCheckerPtr> checkers;
    for (const std::string &name : risk::boundCheckerNames())
    {
        try
        {
            checkers.push_back(risk::makeChecker(name, obstacles, delta));
        }
        catch (const std::domain_error &e)
        {
            std::cerr << "gbt: skipping " << name << ": " << e.what() << '\n';
        }
    }
    if (args.control)
        checkers.push_back(std::make_shared<MeanOnlyControl>(obstacles, delta));

    std::vector<Row> rows;
    for (const auto &c : checkers)
    {
        Row row;
        row.checker = c->name();
        row.bounds.resize(beliefs.size());
        // Thread CPU time, the fastest of kTimingPasses passes: the machine may be shared, and
        // neither waiting for a core nor the other passes' disturbances should count.
        row.seconds = std::numeric_limits<double>::infinity();
        for (int pass = 0; pass < kTimingPasses; ++pass)
        {
            const double t0 = threadCpuSeconds();
            for (std::size_t i = 0; i < beliefs.size(); ++i)
                row.bounds[i] = c->collisionBound(beliefs[i].b);
            row.seconds = std::min(row.seconds, threadCpuSeconds() - t0);
        }
        summarise(row, beliefs);
        rows.push_back(std::move(row));
    }

    std::size_t withHits = 0;
    for (const auto &b : beliefs)
        withHits += b.truth.hits > 0;
    std::printf("scene                 %s (%uD, %zu convex parts, %zu closed meshes)\n", scene.name.c_str(),
                scene.workspaceDim(), obstacles->size(), obstacles->closedMeshes().size());
    std::printf("beliefs               %zu (%zu with Monte Carlo hits), Delta %.4g\n", beliefs.size(), withHits, delta);
    std::printf("truth                 monte_carlo, %zu samples, Clopper-Pearson at %.6f per belief\n", args.mcSamples,
                confidence);
    std::printf("%-18s %12s %12s %12s %12s %8s %10s\n", "checker", "mean_bound", "mean_mc", "ratio_mean",
                "ratio_median", "unsound", "cpu_us");
    for (const auto &r : rows)
        std::printf("%-18s %12.4g %12.4g %12.4g %12.4g %8zu %10.3f\n", r.checker.c_str(), r.meanBound, r.meanTruth,
                    r.meanRatio, r.medianRatio, r.unsound, 1e6 * r.seconds / static_cast<double>(beliefs.size()));
    std::printf("ratio = bound / Monte Carlo estimate over the beliefs with hits; unsound = bound below the lower "
                "confidence limit;\ncpu_us = thread CPU time per collisionBound call (fastest of %d passes)\n",
                kTimingPasses);

    if (!args.csv.empty())
    {
        std::ofstream out = openCsv(args.csv);
        out << "checker,beliefs,mean_bound,mean_mc,mean_ratio,median_ratio,ratio_beliefs,unsound,us_per_check\n";
        for (const auto &r : rows)
            out << r.checker << ',' << beliefs.size() << ',' << r.meanBound << ',' << r.meanTruth << ',' << r.meanRatio
                << ',' << r.medianRatio << ',' << r.ratioCount << ',' << r.unsound << ','
                << 1e6 * r.seconds / static_cast<double>(beliefs.size()) << '\n';
        std::cerr << "gbt: wrote " << args.csv << '\n';
    }
    if (!args.csvAll.empty())
    {
        std::ofstream out = openCsv(args.csvAll);
        out << "belief,source,checker,mean,bound,mc_estimate,mc_lower,mc_upper,unsound\n";
        for (const auto &r : rows)
            for (std::size_t i = 0; i < beliefs.size(); ++i)
            {
                const auto &b = beliefs[i];
                out << i << ',' << b.source << ',' << r.checker << ',';
                for (Eigen::Index k = 0; k < b.b.mean.size(); ++k)
                    out << (k > 0 ? ";" : "") << b.b.mean[k];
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
