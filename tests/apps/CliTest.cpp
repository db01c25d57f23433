// The gbt command line: exit codes, files written, errors naming the key.
#include "support/Cli.h"
#include "support/TempDir.h"
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

namespace
{
namespace fs = std::filesystem;
using Result = gbt::test::CliResult;
using gbt::test::runCli;

std::string scene(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml";
}

fs::path tempDir()
{
    const fs::path dir = gbt::test::tempPath("gbt_cli_test");
    fs::create_directories(dir);
    return dir;
}
} // namespace

TEST(CliTest, PlansSceneAndWritesPlanAndPicture)
{
    const fs::path dir = tempDir();
    const fs::path json = dir / "p.json", svg = dir / "p.svg";
    fs::remove(json);
    fs::remove(svg);
    const Result r = runCli("plan " + scene("env3_block") + gbt::test::kPlanIterations + "--seed 3 -q --out " +
                            json.string() + " --svg " + svg.string());
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(fs::exists(json));
    ASSERT_TRUE(fs::exists(svg));
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    EXPECT_TRUE(j.at("solved").get<bool>());
    EXPECT_EQ(j.at("status"), "exact");
    EXPECT_EQ(j.at("seed").get<int>(), 3);
    EXPECT_LE(j.at("max_collision_bound").get<double>(), 0.05);
    EXPECT_GT(j.at("states").size(), 1u);
}

TEST(CliTest, DefaultSceneIsPlannedWithoutArguments)
{
    const fs::path dir = tempDir();
    const Result r = runCli(std::string("plan") + gbt::test::kPlanIterations + "-q --out " + (dir / "d.json").string() +
                            " --svg " + (dir / "d.svg").string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("'default'"), std::string::npos) << r.output;
}

TEST(CliTest, BadSceneExitsTwoNamingTheKey)
{
    const fs::path bad = tempDir() / "bad.yaml";
    {
        std::ofstream out(bad);
        out << "workspace: {bounds: [[0, 100], [0, 100]]}\nrobot: {radius: -1}\n";
    }
    const Result r = runCli("plan " + bad.string() + " --out '' --svg ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("robot.radius"), std::string::npos) << r.output;
}

TEST(CliTest, MissingSceneExitsTwo)
{
    const Result r = runCli("plan /nonexistent/scene.yaml --out '' --svg ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/scene.yaml"), std::string::npos) << r.output;
}

TEST(CliTest, UnknownPlannerExitsTwo)
{
    const Result r = runCli("plan " + scene("env3_block") + " --planner nope --out '' --svg ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("planner"), std::string::npos) << r.output;
}

TEST(CliTest, NoSolutionExitsThree)
{
    // Infeasible by construction, so the outcome does not depend on the machine's speed: a wall
    // spans the whole workspace between the start and the goal. An iteration limit ends the run.
    const fs::path dir = tempDir();
    const fs::path sceneFile = dir / "walled_off.yaml", json = dir / "none.json";
    {
        std::ofstream out(sceneFile);
        out << "name: walled_off\n"
               "workspace: {bounds: [[0, 20], [0, 10]]}\n"
               "system: {model: single_integrator, dt: 0.1, process_noise: 0.01, feedback_gain: 7.0,\n"
               "         control_bounds: [-5, 5], steps: [1, 10]}\n"
               "obstacles:\n"
               "  - {box: {min: [9, -1], max: [11, 11]}}\n"
               "start: {mean: [2, 5], covariance: 0.01}\n"
               "goal: {ball: {center: [18, 5], radius: 1.5}}\n"
               "chance: {p_safe: 0.95}\n";
    }
    const Result r = runCli("plan " + sceneFile.string() + " --iterations 2000 --time 600 --seed 1 -q --svg '' --out " +
                            json.string());
    EXPECT_EQ(r.code, 3) << r.output;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    EXPECT_FALSE(j.at("solved").get<bool>());
    EXPECT_NE(j.at("status"), "exact");
    EXPECT_EQ(j.at("iterations").get<long>(), 2000);
}

TEST(CliTest, BadOptionExitsTwo)
{
    EXPECT_EQ(runCli("plan --time notanumber").code, 2);
}

TEST(CliTest, SimulatesAPlan)
{
    const fs::path dir = tempDir();
    const fs::path json = dir / "s.json", svg = dir / "s.svg";
    const auto planned = runCli("plan " + scene("env3_block") + gbt::test::kPlanIterations +
                                "--seed 3 -q --svg '' --out " + json.string());
    ASSERT_EQ(planned.code, 0) << planned.output;
    const Result r = runCli("simulate " + scene("env3_block") + " " + json.string() + " --rollouts 500 --svg " +
                            svg.string() + " --draw 5");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("simulated max per-step freq."), std::string::npos) << r.output;
    std::ifstream in(svg);
    std::stringstream text;
    text << in.rdbuf();
    std::size_t rollouts = 0;
    for (std::size_t pos = 0; (pos = text.str().find("class=\"rollout\"", pos)) != std::string::npos; ++pos)
        ++rollouts;
    EXPECT_EQ(rollouts, 5u);
}

TEST(CliTest, SimulateRejectsBrokenPlanFile)
{
    const fs::path bad = tempDir() / "broken.json";
    {
        std::ofstream out(bad);
        out << "{\"states\": 3}";
    }
    const Result r = runCli("simulate " + scene("env3_block") + " " + bad.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("broken.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("missing key"), std::string::npos) << r.output;
}
