/// \file Statistics.h
/// \brief Summary statistics of a study's runs (mean and standard error of the mean) and the
/// selection of runs by scene, configuration and group.
#pragma once

#include "bench/RunsCsv.h"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace gbt::cli::bench
{
/// \brief Mean and standard error of the mean of the non-NaN values of a sample.
struct Stat
{
    /// \brief Number of non-NaN values.
    std::size_t n{0};
    /// \brief Their mean (NaN if n = 0).
    double mean{std::numeric_limits<double>::quiet_NaN()};
    /// \brief Standard error of the mean, s / sqrt(n) with the n - 1 sample deviation (NaN if n < 2).
    double sem{std::numeric_limits<double>::quiet_NaN()};
};

/// \brief The statistics of \a values (NaN entries are left out).
Stat stat(const std::vector<double> &values);
/// \brief "mean ± sem" (4 and 2 significant digits), "mean" if n = 1, "—" if n = 0; in Markdown bold if \a bold.
std::string statText(const Stat &s, bool bold);
/// \brief The median time to the first solution of a set of runs. An unsolved run (any run without a
/// solution: timeout, approximate, error, crash) found none within the time limit T, so its time is
/// at least T: it sorts after every solved run and enters the median as T. A median that takes in an
/// unsolved run (the middle run, or one of the two middle runs) is then only a lower bound.
struct FirstSolutionMedian
{
    /// \brief Runs.
    std::size_t runs{0};
    /// \brief Solved runs.
    std::size_t solved{0};
    /// \brief The median (s); NaN if there are no runs.
    double seconds{std::numeric_limits<double>::quiet_NaN()};
    /// \brief The median takes in an unsolved run: the true median is larger than \a seconds.
    bool lowerBound{false};
};

/// \brief The median time to the first solution of \a runs with the time limit \a timeLimit.
FirstSolutionMedian medianTimeFirst(const std::vector<const RunResult *> &runs, double timeLimit);
/// \brief "k/n": solved runs of all runs.
std::string solvedCount(const FirstSolutionMedian &m);
/// \brief "1.234" (4 significant digits), "> 3" for a lower bound, "—" without runs.
std::string medianText(const FirstSolutionMedian &m);

/// \brief A speed-up of one scene: the median time to the first solution of the baseline over that
/// of the configuration, with what the medians' bounds make of it.
struct SpeedUp
{
    /// \brief How far the ratio is known.
    enum class Bound
    {
        /// \brief Both medians are known: the ratio is.
        Exact,
        /// \brief The baseline's median is a lower bound: the ratio is at least \a ratio.
        AtLeast,
        /// \brief The configuration's median is a lower bound: the ratio is at most \a ratio.
        AtMost,
        /// \brief Both medians are lower bounds, or a cell has no runs: nothing is known.
        Unknown
    };
    /// \brief Scene name.
    std::string scene;
    /// \brief Baseline's label.
    std::string baseline;
    /// \brief Configuration's label.
    std::string config;
    /// \brief The baseline's median.
    FirstSolutionMedian base;
    /// \brief The configuration's median.
    FirstSolutionMedian other;
    /// \brief base.seconds / other.seconds (NaN if Unknown).
    double ratio{std::numeric_limits<double>::quiet_NaN()};
    /// \brief How far \a ratio is known.
    Bound bound{Bound::Unknown};
};

/// \brief The speed-up of \a baseline over \a config on \a scene.
SpeedUp speedUp(const std::vector<RunResult> &results, const std::string &scene, const std::string &baseline,
                const std::string &config, double timeLimit);
/// \brief The study's speed-ups (Study::ratios): one per entry and scene, in file order, then scene order.
std::vector<SpeedUp> speedUps(const Study &study, const std::vector<RunResult> &results);
/// \brief The ratio as reported: "12.3×", "≥ 12.3×", "≤ 0.5× (...)", "unknown (...)" (3 significant
/// digits, whole numbers from 1000).
std::string ratioText(const SpeedUp &s);
/// \brief One line for the log: "speed-up SCENE: BASELINE / CONFIG = RATIO (median time to first
/// solution M s, k/n solved / M s, k/n solved)".
std::string speedUpLine(const SpeedUp &s);

/// \brief The results of one scene and configuration, sorted by seed.
std::vector<const RunResult *> cell(const std::vector<RunResult> &results, const std::string &scene,
                                    const std::string &config);
/// \brief The scene groups of the study in order of first appearance.
std::vector<std::string> groups(const Study &study);
} // namespace gbt::cli::bench
