/// \file CheckerComparison.h
/// \brief Checker conservatism: every checker's bound against a Monte Carlo truth on sampled
/// beliefs of a scene (and the states of a plan), with the time per check (what `gbt check`
/// reports; used by the Python module's gbt.check).
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/planning/Plan.h"
#include "gbt/risk/Checkers.h"
#include "gbt/util/Progress.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gbt::sim
{
/// \brief Options of compareCheckers().
struct CheckerComparisonOptions
{
    /// \brief Random beliefs: means uniform in the bounds, kept if outside every obstacle and within
    /// 3 of the belief's largest standard deviations of an obstacle part's box; covariances from the
    /// scene's lambda range (belief::CovarianceSampler).
    std::size_t samples{200};
    /// \brief Monte Carlo samples per belief (the truth); must be positive.
    std::size_t mcSamples{100000};
    /// \brief Seed of the belief sampling and of the Monte Carlo truth.
    std::uint32_t seed{1};
    /// \brief Checkers compared (a checker that cannot handle the scene, e.g. the ellipsoid
    /// checker on some worlds, is skipped with a warning).
    std::vector<std::string> checkers{risk::boundCheckerNames()};
    /// \brief Further checkers, built for the scene's obstacle set and budget Delta and compared
    /// after the named ones (e.g. the deliberately unsound control of `gbt check --control`).
    std::vector<std::function<risk::ChanceCheckerPtr(const geometry::ObstacleSetPtr &, double)>> extraCheckers;
    /// \brief Family-wise error of the Monte Carlo intervals: each belief's interval has two-sided
    /// confidence 1 - alpha / N (Bonferroni).
    double familyAlpha{1e-3};
    /// \brief Passes over the beliefs per checker; the fastest gives the time per check.
    int timingPasses{3};
    /// \brief Receives progress lines (Monte Carlo truth: beliefs done / total).
    util::ProgressSink progress;
};

/// \brief One belief checked.
struct CheckedBelief
{
    /// \brief The belief (W frame).
    risk::WorkspaceBelief belief;
    /// \brief "random" or "plan:<step>".
    std::string source;
    /// \brief The Monte Carlo truth with its interval.
    risk::MonteCarloEstimate truth;
};

/// \brief One checker's results.
struct CheckerRow
{
    /// \brief Checker name.
    std::string checker;
    /// \brief Its bound per belief (same order as CheckerComparison::beliefs).
    std::vector<double> bounds;
    /// \brief Thread CPU seconds per collisionBound() call (fastest pass).
    double secondsPerCheck{0.0};
    /// \brief Mean bound and mean Monte Carlo estimate over the beliefs.
    double meanBound{0.0}, meanTruth{0.0};
    /// \brief Mean and median of bound / estimate over the beliefs with hits (NaN if none).
    double meanRatio{0.0}, medianRatio{0.0};
    /// \brief Beliefs with hits (those the ratios are over).
    std::size_t ratioCount{0};
    /// \brief Beliefs whose bound is below the truth's lower confidence limit.
    std::size_t unsound{0};
};

/// \brief The result of compareCheckers().
struct CheckerComparison
{
    /// \brief The beliefs checked.
    std::vector<CheckedBelief> beliefs;
    /// \brief One row per checker.
    std::vector<CheckerRow> rows;
    /// \brief Two-sided confidence of each belief's Monte Carlo interval.
    double confidence{0.0};
    /// \brief The scene's obstacle set as checked (convex parts and closed meshes).
    geometry::ObstacleSetPtr obstacles;
};

/// \brief Compares the checkers on random beliefs of \a scene plus, if \a plan is given, its states.
/// \throws std::invalid_argument for zero mcSamples, no beliefs, or a plan that does not fit the
/// scene's state dimension; io::SceneError for a broken obstacle, and at the key "obstacles" when no mean of the
/// workspace satisfies the chance constraint (lambda_max auto).
CheckerComparison compareCheckers(const io::Scene &scene, const planning::Plan *plan,
                                  const CheckerComparisonOptions &options = {});
} // namespace gbt::sim
