/// \file Cli.h
/// \brief Runs the gbt command line from the tests.
#pragma once

#include <string>

namespace gbt::test
{
/// \brief Exit code and combined stdout + stderr of one gbt run.
struct CliResult
{
    /// \brief Exit code (-1 if the process did not exit normally).
    int code;
    /// \brief Everything it printed.
    std::string output;
};

/// \brief `gbt plan` options that end planning after an iteration limit rather than a time limit
/// (600 s, which the limit reaches long before): with a seed, a run finds the same plan on every
/// machine. 2000 iterations solve env3_block (seed 3) and the default scene several times over.
constexpr const char *kPlanIterations = " --iterations 2000 --time 600 ";

/// \brief Runs the gbt executable (GBT_CLI) with \a args (a shell-quoted argument string).
CliResult runCli(const std::string &args);
} // namespace gbt::test
