// gbt check: the CSV it writes, that no sound checker is reported unsound (while the deliberately
// unsound control is), and bad-input exit codes.
#include "gbt/risk/ChanceChecker.h"
#include "support/Cli.h"
#include "support/TempDir.h"
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <sstream>
#include <sys/wait.h>

namespace
{
namespace fs = std::filesystem;
using Result = gbt::test::CliResult;
using gbt::test::runCli;

fs::path tempDir()
{
    const fs::path dir = gbt::test::tempPath("gbt_check_test");
    fs::create_directories(dir);
    return dir;
}

std::string scene(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml";
}

/// The CSV as rows of column name -> value, keyed by the first column.
std::map<std::string, std::map<std::string, std::string>> readCsv(const fs::path &path)
{
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> header;
    std::map<std::string, std::map<std::string, std::string>> rows;
    auto split = [](const std::string &s)
    {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string cell;
        while (std::getline(ss, cell, ','))
            out.push_back(cell);
        return out;
    };
    if (std::getline(in, line))
        header = split(line);
    while (std::getline(in, line))
    {
        const auto cells = split(line);
        if (cells.size() != header.size())
            continue;
        for (std::size_t i = 0; i < cells.size(); ++i)
            rows[cells[0]][header[i]] = cells[i];
    }
    return rows;
}

void expectOnlyControlUnsound(const fs::path &csv, std::size_t beliefs)
{
    const auto rows = readCsv(csv);
    std::vector<std::string> names = gbt::risk::boundCheckerNames();
    ASSERT_EQ(rows.size(), names.size() + 1) << "every planning bound and the control";
    names.push_back("control_mean_only");
    for (const std::string &name : names)
    {
        ASSERT_TRUE(rows.count(name)) << name;
        const auto &r = rows.at(name);
        EXPECT_EQ(std::stoul(r.at("beliefs")), beliefs) << name;
        const double bound = std::stod(r.at("mean_bound")), mc = std::stod(r.at("mean_mc"));
        EXPECT_GE(bound, 0.0);
        EXPECT_LE(bound, 1.0);
        EXPECT_GT(mc, 0.0) << "the sampled beliefs should be near obstacles";
        EXPECT_GT(std::stod(r.at("us_per_check")), 0.0);
        if (std::string(name) == "control_mean_only")
            EXPECT_GT(std::stoul(r.at("unsound")), 0u) << "the control must be caught";
        else
            EXPECT_EQ(std::stoul(r.at("unsound")), 0u) << name;
    }
}
} // namespace

TEST(CheckCommand, TwoDimensionalSceneWithPlanStates)
{
    const fs::path dir = tempDir();
    const fs::path plan = dir / "p.json", csv = dir / "c.csv", all = dir / "all.csv";
    const auto planned = runCli("plan " + scene("env3_block") + gbt::test::kPlanIterations +
                                "--seed 3 -q --svg '' --out " + plan.string());
    ASSERT_EQ(planned.code, 0) << planned.output;
    fs::remove(csv);
    const Result r = runCli("check " + scene("env3_block") + " --samples 40 --mc-samples 20000 --control --plan " +
                            plan.string() + " --csv " + csv.string() + " --csv-all " + all.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("ellipsoid"), std::string::npos) << r.output;
    const auto rows = readCsv(csv);
    ASSERT_TRUE(rows.count("sum_of_bounds")) << r.output;
    const std::size_t beliefs = std::stoul(rows.at("sum_of_bounds").at("beliefs"));
    EXPECT_GT(beliefs, 40u) << "the plan's states are added to the 40 random beliefs";
    expectOnlyControlUnsound(csv, beliefs);
    // One row per checker and belief, plus the header.
    std::ifstream in(all);
    std::size_t lines = 0;
    for (std::string line; std::getline(in, line);)
        ++lines;
    EXPECT_EQ(lines, 4 * beliefs + 1);
}

TEST(CheckCommand, ThreeDimensionalMeshScene)
{
    const fs::path csv = tempDir() / "mesh.csv";
    fs::remove(csv);
    const Result r =
        runCli("check " + scene("uav3d_forest") + " --samples 40 --mc-samples 20000 --control --csv " + csv.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("closed meshes"), std::string::npos) << r.output;
    expectOnlyControlUnsound(csv, 40);
}

TEST(CheckCommand, BadInputExitsTwo)
{
    EXPECT_EQ(runCli("check /nonexistent/scene.yaml").code, 2);
    EXPECT_EQ(runCli("check " + scene("env3_block") + " --samples 0").code, 2);
    EXPECT_EQ(runCli("check " + scene("env3_block") + " --mc-samples 0").code, 2);
    EXPECT_EQ(runCli("check " + scene("env3_block") + " --samples many").code, 2);
    const Result r = runCli("check " + scene("env3_block") + " --samples 5 --plan /nonexistent/plan.json");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/plan.json"), std::string::npos) << r.output;
    EXPECT_EQ(runCli("check").code, 2) << "the scene is required";
}

TEST(CheckCommand, AWorldWithoutASafeMeanNamesTheObstacles)
{
    // lambda_max auto finds no mean of the workspace that satisfies the chance constraint: the
    // planning setup error is reported at the scene key "obstacles" (exit 2).
    const fs::path file = tempDir() / "blocked.yaml";
    std::ofstream(file) << "name: blocked\n"
                           "workspace: {bounds: [[0, 10], [0, 10]]}\n"
                           "system: {model: single_integrator, dt: 0.1, process_noise: 0.01, feedback_gain: 5,\n"
                           "         control_bounds: [-1, 1]}\n"
                           "obstacles:\n"
                           "  - {box: {min: [-1, -1], max: [11, 11]}}\n"
                           "start: {mean: [1, 1], covariance: 0.1}\n"
                           "goal: {box: {min: [8, 8], max: [9, 9]}}\n";
    const Result r = runCli("check " + file.string() + " --samples 2 --mc-samples 100");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(file.string() + ": obstacles: no mean in the workspace satisfies the chance constraint"),
              std::string::npos)
        << r.output;
}
