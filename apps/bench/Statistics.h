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
/// \brief The results of one scene and configuration, sorted by seed.
std::vector<const RunResult *> cell(const std::vector<RunResult> &results, const std::string &scene,
                                    const std::string &config);
/// \brief The scene groups of the study in order of first appearance.
std::vector<std::string> groups(const Study &study);
} // namespace gbt::cli::bench
