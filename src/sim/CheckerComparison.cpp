/// \file CheckerComparison.cpp
/// \brief Checker conservatism against a Monte Carlo truth (the algorithm of `gbt check`).
#include "gbt/sim/CheckerComparison.h"

#include "gbt/belief/CovarianceSampler.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <stdexcept>
#include <time.h>

namespace gbt::sim
{
namespace
{
/// A sampled mean is kept within this many of the belief's largest standard deviations of some
/// obstacle part's bounding box, so that the collision probabilities are informative.
constexpr double kNearSigmas = 3.0;
/// Draws per wanted belief before giving up on the "near obstacles" filter.
constexpr std::size_t kMaxTriesPerBelief = 1000;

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

std::vector<CheckedBelief> sampleBeliefs(const io::Scene &scene, const problem::ProblemDescription &description,
                                         const geometry::ObstacleSetPtr &obstaclesPtr,
                                         const CheckerComparisonOptions &options)
{
    const geometry::ObstacleSet &obstacles = *obstaclesPtr;
    const unsigned d = scene.workspaceDim();
    belief::CovarianceSamplingOptions cov;
    Eigen::VectorXd lambdaMax = scene.planner.lambdaMax;
    if (lambdaMax.size() == 0)
    {
        try
        {
            lambdaMax = planning::autoLambdaMax(description, obstaclesPtr);
        }
        catch (const planning::SetupError &e)
        {
            throw io::SceneError(scene.sourcePath, e.key(), e.reason()); // reported at the scene's key
        }
    }
    cov.lambdaMax = lambdaMax.head(d);
    cov.lambdaLow = Eigen::VectorXd::Constant(d, scene.planner.lambdaLow);
    cov.pBias = scene.planner.samplingBias;
    const belief::CovarianceSampler sampler(cov);
    ompl::RNG rng(options.seed);

    std::vector<CheckedBelief> out;
    const std::size_t maxTries = options.samples * kMaxTriesPerBelief;
    for (std::size_t tries = 0; out.size() < options.samples && tries < maxTries; ++tries)
    {
        CheckedBelief k;
        k.source = "random";
        k.belief.mean.resize(d);
        for (unsigned i = 0; i < d; ++i)
            k.belief.mean[i] = rng.uniformReal(scene.workspaceLower[i], scene.workspaceUpper[i]);
        k.belief.P.resize(d, d);
        sampler.sample(rng, k.belief.P.data());
        const double sigmaMax = std::sqrt(k.belief.P.diagonal().maxCoeff() * d); // >= largest std. dev.
        if (obstacles.insideObstacle(k.belief.mean.data()))
            continue; // a mean inside an obstacle is trivially unsafe for every checker
        bool near = obstacles.size() == 0;
        for (std::size_t j = 0; j < obstacles.size() && !near; ++j)
            near = boxDistance(obstacles.parts()[j], k.belief.mean) <= kNearSigmas * sigmaMax;
        if (near)
            out.push_back(std::move(k));
    }
    if (out.size() < options.samples)
        OMPL_WARN("gbt: only %zu of %zu sampled beliefs are near an obstacle after %zu draws", out.size(),
                  options.samples, maxTries);
    return out;
}

std::vector<CheckedBelief> planBeliefs(const io::Scene &scene, const planning::Plan &plan)
{
    const unsigned d = scene.workspaceDim(), n = scene.system.stateDim();
    std::vector<CheckedBelief> out;
    for (const auto &s : plan.states)
    {
        if (s.mean.size() != n || s.sigma.rows() != n || s.lambda.rows() != n)
            throw std::invalid_argument("plan state " + std::to_string(s.step) +
                                        " does not match the scene's state dimension " + std::to_string(n));
        CheckedBelief k;
        k.source = "plan:" + std::to_string(s.step);
        k.belief.mean = s.mean.head(d);
        k.belief.P = (s.sigma + s.lambda).topLeftCorner(d, d);
        out.push_back(std::move(k));
    }
    return out;
}

void summarise(CheckerRow &row, const std::vector<CheckedBelief> &beliefs)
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
    row.meanRatio = row.medianRatio = std::numeric_limits<double>::quiet_NaN();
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
} // namespace

CheckerComparison compareCheckers(const io::Scene &scene, const planning::Plan *plan,
                                  const CheckerComparisonOptions &options)
{
    if (options.mcSamples == 0)
        throw std::invalid_argument("mc_samples must be positive");
    const double delta = 1.0 - scene.pSafe;
    const problem::ProblemDescription description = io::problemDescription(scene);
    const geometry::ObstacleSetPtr obstacles = description.obstacleSet();

    CheckerComparison result;
    result.obstacles = obstacles;
    result.beliefs = sampleBeliefs(scene, description, obstacles, options);
    if (plan != nullptr)
        for (auto &b : planBeliefs(scene, *plan))
            result.beliefs.push_back(std::move(b));
    if (result.beliefs.empty())
        throw std::invalid_argument("no beliefs to check");

    result.confidence = 1.0 - options.familyAlpha / static_cast<double>(result.beliefs.size());
    const risk::MonteCarloChecker truth(obstacles, delta, options.mcSamples, result.confidence, options.seed);
    util::Progress progress("Monte Carlo truth", result.beliefs.size(), options.progress, "beliefs");
    for (auto &b : result.beliefs)
    {
        b.truth = truth.estimate(b.belief);
        progress.advance();
    }
    progress.finish();

    std::vector<risk::ChanceCheckerPtr> checkers;
    for (const std::string &name : options.checkers)
    {
        try
        {
            checkers.push_back(risk::makeChecker(name, obstacles, delta));
        }
        catch (const std::domain_error &e)
        {
            OMPL_WARN("gbt: skipping %s: %s", name.c_str(), e.what());
        }
    }
    for (const auto &make : options.extraCheckers)
        checkers.push_back(make(obstacles, delta));
    for (const risk::ChanceCheckerPtr &checker : checkers)
    {
        CheckerRow row;
        row.checker = checker->name();
        row.bounds.resize(result.beliefs.size());
        // Thread CPU time, the fastest of the passes: the machine may be shared, and neither
        // waiting for a core nor the other passes' disturbances should count.
        double seconds = std::numeric_limits<double>::infinity();
        for (int pass = 0; pass < std::max(options.timingPasses, 1); ++pass)
        {
            const double t0 = threadCpuSeconds();
            for (std::size_t i = 0; i < result.beliefs.size(); ++i)
                row.bounds[i] = checker->collisionBound(result.beliefs[i].belief);
            seconds = std::min(seconds, threadCpuSeconds() - t0);
        }
        row.secondsPerCheck = seconds / static_cast<double>(result.beliefs.size());
        summarise(row, result.beliefs);
        result.rows.push_back(std::move(row));
    }
    return result;
}
} // namespace gbt::sim
