/// \file Reports.h
/// \brief The reports of a study written from its runs: Markdown tables (table.md, pbias.md),
/// OMPL benchmark logs (<scene>.log) and cost-over-time plots (cost_<scene>.svg).
#pragma once

#include "bench/RunsCsv.h"

#include <string>
#include <vector>

namespace gbt::cli::bench
{
/// \brief Writes the Table I shaped Markdown table(s): one per scene group, rows = configurations,
/// columns = per scene: solved runs, time to first solution, cost of the first solution and
/// cost at the time limit (mean +- standard error over solved runs; within 10 % of the column's
/// best in bold); then, if the study has ratios, the "Speed-up" section: per ratio and scene the
/// solved runs and median times to the first solution of both configurations and their ratio.
void writeTable(const std::string &path, const Study &study, const std::vector<RunResult> &results);
/// \brief Writes the cost-vs-p_bias table (the paper's Fig. 3) if some planner and metric appear
/// with two or more p_bias values; returns whether it wrote one.
bool writePbiasTable(const std::string &path, const Study &study, const std::vector<RunResult> &results);
/// \brief Writes one OMPL benchmark log per scene (DIR/<scene>.log), in the format of OMPL 1.5's
/// ompl::tools::Benchmark::saveResultsToStream that ompl_benchmark_statistics.py and Planner Arena
/// read; returns the paths.
std::vector<std::string> writeOmplLogs(const std::string &dir, const Study &study,
                                       const std::vector<RunResult> &results);
/// \brief Writes DIR/cost_<scene>.svg: mean best cost over time per configuration with a
/// +- s.e.m. band, over the runs solved by that time; returns the paths.
std::vector<std::string> writeCostPlots(const std::string &dir, const Study &study,
                                        const std::vector<RunResult> &results);
} // namespace gbt::cli::bench
