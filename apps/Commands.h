/// \file Commands.h
/// \brief The subcommands of the gbt command line: each adds itself to the CLI11 app and returns
/// the function that runs it once the arguments are parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace gbt::cli
{
/// \brief Exit codes of the gbt command line.
enum ExitCode : int
{
    kSolved = 0,
    kFailure = 1,
    kBadInput = 2,
    kNoSolution = 3,
    kConstraintViolated = 4,
};

/// \brief A registered subcommand: its CLI11 app and the function that runs it (returns the exit code).
struct Command
{
    /// \brief The subcommand's parser.
    CLI::App *app{nullptr};
    /// \brief Runs the command with the parsed arguments; throws on bad input.
    std::function<int()> run;
};

/// \brief `gbt plan SCENE`: plans a scene, writes the plan (JSON) and a picture (SVG).
Command addPlanCommand(CLI::App &app);
/// \brief `gbt simulate SCENE PLAN`: closed-loop Monte Carlo execution of a plan.
Command addSimulateCommand(CLI::App &app);
/// \brief `gbt check SCENE`: checker conservatism (bound vs Monte Carlo, time per check).
Command addCheckCommand(CLI::App &app);
/// \brief `gbt bench STUDY`: runs a benchmark study and writes CSV, Markdown, OMPL logs and plots.
Command addBenchCommand(CLI::App &app);
/// \brief `gbt decompose MESH`: convex decomposition of a mesh, its report and the parts as a mesh.
Command addDecomposeCommand(CLI::App &app);
} // namespace gbt::cli
