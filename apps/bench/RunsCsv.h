/// \file RunsCsv.h
/// \brief The result of one run of a study and runs.csv, one row per run (docs/bench-format.md).
#pragma once

#include "bench/StudyFile.h"
#include "gbt/io/Provenance.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gbt::cli::bench
{
/// \brief The result of one run (one row of runs.csv). NaN marks "not available".
struct RunResult
{
    /// \brief Run index (RunSpec::index).
    std::size_t index{0};
    /// \brief Scene name.
    std::string scene;
    /// \brief Scene group.
    std::string group;
    /// \brief Configuration label.
    std::string config;
    /// \brief Planner name.
    std::string planner;
    /// \brief Metric name.
    std::string metric;
    /// \brief p_bias used.
    double pBias{0.0};
    /// \brief Seed.
    std::uint32_t seed{0};
    /// \brief A chance-constrained (exact, verified) solution was found.
    bool solved{false};
    /// \brief "exact", "approximate", "timeout", "error: ..." or "crash".
    std::string status;
    /// \brief Seconds to the first solution (NaN if none).
    double timeFirst{0.0};
    /// \brief Cost of the first solution (NaN if none).
    double costFirst{0.0};
    /// \brief Best cost at each of Study::costTimes (NaN before the first solution).
    std::vector<double> costAt;
    /// \brief Best cost at the end of the run (NaN if none).
    double costFinal{0.0};
    /// \brief Planner iterations.
    unsigned long long iterations{0};
    /// \brief Tree vertices at the end.
    unsigned long long treeSize{0};
    /// \brief Seconds spent in the planner's solve().
    double planningTime{0.0};
    /// \brief Wall-clock seconds of the whole run (problem setup, solve, plan extraction).
    double wallTime{0.0};
    /// \brief Peak resident memory of the run's process (MB).
    double memoryMb{0.0};
    /// \brief Best cost over time: (seconds, cost) after each improvement.
    std::vector<std::pair<double, double>> history;
    /// \brief When the run started (UTC, ISO 8601 "YYYY-MM-DDThh:mm:ss").
    std::string started;
    /// \brief The scene file (absolute), its content hash, dt and state layout, gbt's version and
    /// revision (io::Provenance).
    io::Provenance provenance;
    /// \brief The planner's and its space information's OMPL parameters after setup, by name (as
    /// ompl::tools::Benchmark records them; empty if the run failed before).
    std::vector<std::pair<std::string, std::string>> plannerParams;
};

/// \brief The best cost at time \a t from a cost history (NaN if no solution by then).
double costAtTime(const std::vector<std::pair<double, double>> &history, double t);

/// \brief The header line of runs.csv for \a study.
std::string csvHeader(const Study &study);
/// \brief One row of runs.csv.
std::string csvRow(const Study &study, const RunResult &r);
/// \brief Parses a row written by csvRow(). \throws std::invalid_argument naming the column.
RunResult parseCsvRow(const Study &study, const std::string &line);
/// \brief Writes runs.csv. \throws std::runtime_error if the file cannot be written.
void writeRunsCsv(const std::string &path, const Study &study, const std::vector<RunResult> &results);
/// \brief Reads runs.csv. \throws std::invalid_argument (bad header or row, naming the line).
std::vector<RunResult> readRunsCsv(const std::string &path, const Study &study);
} // namespace gbt::cli::bench
