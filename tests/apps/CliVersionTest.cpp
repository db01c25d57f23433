// The gbt command line without a subcommand: --version, the help, -v after the subcommand, and the
// bundled default scene found relative to the executable.
#include "support/Cli.h"
#include "support/TempDir.h"

#include <filesystem>
#include <gtest/gtest.h>
#include <regex>

namespace
{
namespace fs = std::filesystem;
using gbt::test::runCli;
} // namespace

TEST(CliVersionTest, VersionNamesGbtRevisionAndLibraries)
{
    const auto r = runCli("--version");
    EXPECT_EQ(r.code, 0) << r.output;
    // "gbt 0.1.0 (git <revision>, <build type>)" then the libraries with their versions.
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(^gbt \d+\.\d+\.\d+ \(git [^,\s]+, \w*\)\n)"))) << r.output;
    for (const char *library : {"OMPL", "FCL", "CGAL", "assimp", "Eigen"})
        EXPECT_TRUE(std::regex_search(r.output, std::regex(std::string(library) + R"( \d+\.\d+)")))
            << library << " in " << r.output;
}

TEST(CliVersionTest, BareGbtPrintsHelpWithSubcommandsAndExitCodes)
{
    const auto r = runCli("");
    EXPECT_EQ(r.code, 0) << r.output;
    for (const char *word : {"plan", "simulate", "check", "bench", "decompose", "--version", "Exit codes"})
        EXPECT_NE(r.output.find(word), std::string::npos) << word << " in " << r.output;
    // Nothing was planned.
    EXPECT_EQ(r.output.find("gbt: planning"), std::string::npos) << r.output;
}

TEST(CliVersionTest, SubcommandHelpShowsDefaultsAndExitCodes)
{
    const auto r = runCli("plan --help");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("Exit codes"), std::string::npos) << r.output;
    // Defaults are shown, the "take the scene's value" markers are not.
    EXPECT_NE(r.output.find("=plan.json"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("=-1"), std::string::npos) << r.output;
    const auto sim = runCli("simulate --help");
    EXPECT_NE(sim.output.find("=10000"), std::string::npos) << sim.output;
}

TEST(CliVersionTest, VerboseFlagWorksAfterTheSubcommand)
{
    // OMPL's informational messages appear only with -v; here -v follows the subcommand.
    const fs::path dir = gbt::test::tempPath("gbt_cli_version_test");
    fs::create_directories(dir);
    const std::string scene = std::string(GBT_SOURCE_DIR) + "/examples/scenes/env1_open.yaml";
    const std::string args = scene + " --time 0.2 -q --out " + (dir / "v.json").string() + " --svg ''";
    const auto verbose = runCli("plan " + args + " -v");
    EXPECT_TRUE(verbose.code == 0 || verbose.code == 3) << verbose.output;
    EXPECT_NE(verbose.output.find("Info:"), std::string::npos) << verbose.output;
    const auto quiet = runCli("plan " + args);
    EXPECT_TRUE(quiet.code == 0 || quiet.code == 3) << quiet.output;
    EXPECT_EQ(quiet.output.find("Info:"), std::string::npos) << quiet.output;
}

TEST(CliVersionTest, DefaultSceneIsFoundFromAnotherFolder)
{
    // The default scene is located relative to the executable, not the working directory.
    const fs::path dir = gbt::test::tempPath("gbt_cli_default_scene");
    fs::create_directories(dir);
    const fs::path previous = fs::current_path();
    fs::current_path(dir);
    const auto r = runCli("plan --time 0.2 -q --out d.json --svg ''");
    fs::current_path(previous);
    EXPECT_TRUE(r.code == 0 || r.code == 3) << r.output;
    EXPECT_NE(r.output.find("'default'"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "d.json"));
}
