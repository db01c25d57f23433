// The strict command line: option values and output paths are checked before any work (exit 2),
// --param sets planner parameters, and a plan made on another scene file is refused.
#include "support/Cli.h"
#include "support/TempDir.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using gbt::test::runCli;

std::string scene(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml";
}

fs::path tempDir()
{
    const fs::path dir = gbt::test::tempPath("gbt_cli_strict_test");
    fs::create_directories(dir);
    return dir;
}
} // namespace

TEST(CliStrictTest, BadValuesAndUnwritableOutputsExitTwoBeforePlanning)
{
    const std::string plan = "plan " + scene("env3_block") + " --svg '' ";
    const std::vector<std::pair<std::string, std::string>> cases{
        {"--time 0", "--time"},
        {"--time -3", "--time"},
        {"--seed -1", "--seed"},
        {"--seed 4294967296", "--seed"},
        {"--sampling-bias 1.5", "--sampling-bias"},
        {"--planner nope", "known: sst"},
        {"--metric manhattan", "known: wasserstein"},
        {"--checker nope", "known: sum_of_bounds"},
        {"--param range", "name=value"},
        {"--out /nonexistent-gbt-dir/p.json", "/nonexistent-gbt-dir"},
        {"--export /nonexistent-gbt-dir/p.glb", "/nonexistent-gbt-dir"},
    };
    for (const auto &[args, expected] : cases)
    {
        const bool out = args.rfind("--out", 0) == 0;
        const gbt::test::CliResult r = runCli(plan + args + (out ? "" : " --out ''"));
        EXPECT_EQ(r.code, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find(expected), std::string::npos) << args << ": " << r.output;
        EXPECT_EQ(r.output.find("gbt: planning"), std::string::npos) << args << ": planned before the check";
    }
    // Unsigned options refuse negative values (CLI11 alone reads -5 as 2^64 - 5).
    const gbt::test::CliResult simulate =
        runCli("simulate " + scene("env3_block") + " /nonexistent-gbt-dir/p.json --rollouts -5");
    EXPECT_EQ(simulate.code, 2) << simulate.output;
    EXPECT_NE(simulate.output.find("--rollouts"), std::string::npos) << simulate.output;
    const gbt::test::CliResult bench =
        runCli("bench " + std::string(GBT_SOURCE_DIR) + "/examples/bench/quick.yaml --time -1 --out-dir " +
               (tempDir() / "b").string());
    EXPECT_EQ(bench.code, 2) << bench.output;
    EXPECT_NE(bench.output.find("--time"), std::string::npos) << bench.output;
}

TEST(CliStrictTest, ParamSetsPlannerParametersAndRefusesUnknownNamesAndBadValues)
{
    const std::string plan = "plan " + scene("env3_block") + " -q --time 0.3 --svg '' --out '' ";
    gbt::test::CliResult r = runCli(plan + "--param no_such_param=1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no_such_param"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("its parameters: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("goal_bias"), std::string::npos) << r.output;
    r = runCli(plan + "--param goal_bias=abc");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("bad value 'abc'"), std::string::npos) << r.output;
    // Repeatable, one value each: the scene after --param is still the scene.
    r = runCli("plan --param goal_bias=0.2 --param intermediate_states=1 " + scene("env3_block") +
               " -q --planner rrt --time 0.3 --svg '' --out ''");
    EXPECT_NE(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("'env3_block'"), std::string::npos) << r.output;
}

TEST(CliStrictTest, PlanOfAnotherSceneFileIsRefusedUnlessForced)
{
    const fs::path dir = tempDir();
    const fs::path json = dir / "p.json", edited = dir / "edited.yaml";
    const auto planned = runCli("plan " + scene("env3_block") + gbt::test::kPlanIterations +
                                "--seed 3 -q --svg '' --out " + json.string());
    ASSERT_EQ(planned.code, 0) << planned.output;
    std::ifstream in(json);
    const auto doc = nlohmann::json::parse(in);
    const auto &p = doc.at("provenance");
    EXPECT_EQ(p.at("scene_file"), fs::canonical(scene("env3_block")).string());
    EXPECT_EQ(p.at("scene_hash").get<std::string>().rfind("fnv1a64:", 0), 0u);
    EXPECT_EQ(p.at("state_layout"), (std::vector<std::string>{"x", "y"}));
    EXPECT_GT(p.at("dt").get<double>(), 0.0);
    EXPECT_FALSE(p.at("git_revision").get<std::string>().empty());

    fs::copy_file(scene("env3_block"), edited, fs::copy_options::overwrite_existing);
    std::ofstream(edited, std::ios::app) << "# edited\n";
    const std::string hash = p.at("scene_hash");
    for (const std::string command :
         {"simulate " + edited.string() + " " + json.string() + " --rollouts 50",
          "check " + edited.string() + " --plan " + json.string() + " --samples 1 --mc-samples 200"})
    {
        gbt::test::CliResult r = runCli(command);
        EXPECT_EQ(r.code, 2) << command << ": " << r.output;
        EXPECT_NE(r.output.find(hash), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(edited.string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(p.at("scene_file").get<std::string>()), std::string::npos) << r.output;
        r = runCli(command + " --force");
        EXPECT_NE(r.code, 2) << command << ": " << r.output;
        EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
    }
}

TEST(CliStrictTest, ParamValuesOutsideTheDeclaredRangeAreRefused)
{
    const std::string plan = "plan " + scene("env3_block") + " -q --time 0.3 --svg '' --out '' ";
    gbt::test::CliResult r = runCli(plan + "--param goal_bias=5");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--param: bad value '5' for parameter 'goal_bias'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(range 0.:.05:1.)"), std::string::npos) << r.output;
    r = runCli(plan + "--param sigma_dominance=2");
    EXPECT_EQ(r.code, 2) << r.output;
    r = runCli(plan + "--param goal_bias=-0.1");
    EXPECT_EQ(r.code, 2) << r.output;
    r = runCli(plan + "--param goal_bias=1 --param sigma_dominance=true");
    EXPECT_NE(r.code, 2) << r.output;
}

TEST(CliStrictTest, IterationLimitGivesTheSamePlanEveryRun)
{
    const fs::path dir = tempDir();
    std::vector<nlohmann::json> plans;
    for (int run = 0; run < 2; ++run)
    {
        const fs::path out = dir / ("iterations" + std::to_string(run) + ".json");
        const gbt::test::CliResult r = runCli("plan " + scene("env3_block") +
                                              " --time 600 --iterations 300 --seed 4 --svg '' --out " + out.string());
        ASSERT_NE(r.code, 2) << r.output;
        EXPECT_NE(r.output.find("for 600.000 s or 300 iterations"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(", 300 iterations, "), std::string::npos) << r.output;
        nlohmann::json plan = nlohmann::json::parse(std::ifstream(out));
        for (const char *key : {"planning_time", "time_to_first_solution", "cost_history", "provenance"})
            plan.erase(key);
        plans.push_back(plan);
    }
    EXPECT_EQ(plans[0], plans[1]);
    EXPECT_EQ(plans[0]["iterations"], 300);
}

TEST(CliStrictTest, PlanningSetupErrorsNameTheSceneKey)
{
    // A start inside the block: planning's SetupError at "start" is reported at that key of the
    // scene file, exit 2; so is a planner that cannot track path-wise risk ("chance.risk").
    std::ifstream in(scene("env3_block"));
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string start = "start: {mean: [10, 10], covariance: 5.0}";
    ASSERT_NE(yaml.find(start), std::string::npos);
    const fs::path file = tempDir() / "start_in_block.yaml";
    std::ofstream(file) << std::string(yaml).replace(yaml.find(start), start.size(),
                                                     "start: {mean: [60, 65], covariance: 5.0}");
    gbt::test::CliResult r = runCli("plan " + file.string() + " -q --time 0.2 --svg '' --out ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(file.string() + ": start: the start belief violates the chance constraint"),
              std::string::npos)
        << r.output;

    const std::string chance = "chance: {p_safe: 0.95";
    ASSERT_NE(yaml.find(chance), std::string::npos);
    const fs::path pathRisk = tempDir() / "path_risk.yaml";
    std::ofstream(pathRisk) << yaml.replace(yaml.find(chance), chance.size(), "chance: {risk: path, p_safe: 0.95");
    r = runCli("plan " + pathRisk.string() + " -q --time 0.2 --svg '' --out '' --planner rrt");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(pathRisk.string() + ": chance.risk: path-wise risk needs"), std::string::npos) << r.output;
}

namespace
{
/// env1_open.yaml with \a from replaced by \a to, written to \a name in the test folder.
std::string editedScene(const std::string &name, const std::string &from, const std::string &to)
{
    std::ifstream in(scene("env1_open"));
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    EXPECT_NE(yaml.find(from), std::string::npos) << from;
    if (yaml.find(from) != std::string::npos)
        yaml.replace(yaml.find(from), from.size(), to);
    const fs::path file = tempDir() / name;
    std::ofstream(file) << yaml;
    return file.string();
}
} // namespace

TEST(CliStrictTest, ExtremeSceneNumbersExitTwoNamingTheKey)
{
    // Bounds whose extent hi - lo overflows (or whose squares would) are refused at their key;
    // so is a goal ball too small to have an inside at its centre, and a mesh file that is a folder.
    const std::vector<std::tuple<std::string, std::string, std::string>> cases{
        {"workspace: {bounds: [[0, 100], [0, 100]]}", "workspace: {bounds: [[-1e308, 1e308], [-1e308, 1e308]]}",
         "workspace.bounds"},
        {"workspace: {bounds: [[0, 100], [0, 100]]}", "workspace: {bounds: [[-1e307, 1e307], [-1e307, 1e307]]}",
         "workspace.bounds"},
        {"control_bounds: [-10, 10]", "control_bounds: [-1e308, 1e308]", "system.control_bounds"},
        {"goal: {ball: {center: [90, 90], radius: 10}}", "goal: {ball: {center: [90, 90], radius: 1e-300}}",
         "goal.ball.radius"},
        {"obstacles: []", "obstacles: [{mesh: {file: " + std::string(GBT_SOURCE_DIR) + "/meshes}}]", "is a directory"},
    };
    int k = 0;
    for (const auto &[from, to, expected] : cases)
    {
        const std::string file = editedScene("extreme" + std::to_string(k++) + ".yaml", from, to);
        const gbt::test::CliResult r = runCli("plan " + file + " -q --iterations 100 --svg '' --out ''");
        EXPECT_EQ(r.code, 2) << to << ": " << r.output;
        EXPECT_NE(r.output.find(expected), std::string::npos) << to << ": " << r.output;
    }
}

TEST(CliStrictTest, HugeAndInfiniteTimesRunTheIterationLimit)
{
    // Times beyond the int64 nanoseconds of a clock (about 9.2e9 s) and --time inf plan until
    // the iteration limit; an infinite time without one is refused.
    const fs::path json = tempDir() / "huge_time.json";
    const std::string planTime = editedScene("huge_time.yaml", "time: 10", "time: 1e10");
    for (const std::string &args : {scene("env1_open") + " --time 1e10", scene("env1_open") + " --time 1e300",
                                    scene("env1_open") + " --time inf", planTime})
    {
        fs::remove(json);
        const gbt::test::CliResult r = runCli("plan " + args + " --iterations 300 -q --svg '' --out " + json.string());
        EXPECT_TRUE(r.code == 0 || r.code == 3) << args << ": " << r.output;
        std::ifstream in(json);
        ASSERT_TRUE(in.good()) << args << ": " << r.output;
        EXPECT_EQ(nlohmann::json::parse(in)["iterations"], 300) << args;
    }
    const gbt::test::CliResult r = runCli("plan " + scene("env1_open") + " --time inf -q --svg '' --out ''");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--time"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--iterations"), std::string::npos) << r.output;
}

TEST(CliStrictTest, UnwritableOutputPathsExitTwoBeforePlanning)
{
    // /proc/<new file> passes a permission check (a folder root may write to) but cannot be created.
    const std::string plan = "plan " + scene("env1_open") + " -q --iterations 10 ";
    for (const std::string &option : {"--out /proc/gbt_p.json", "--svg /proc/gbt_p.svg", "--trajectory /proc/gbt_t.csv",
                                      "--export /proc/gbt_e.glb"})
    {
        const std::string others = std::string(option.rfind("--out", 0) == 0 ? "" : " --out ''") +
                                   (option.rfind("--svg", 0) == 0 ? "" : " --svg ''");
        const gbt::test::CliResult r = runCli(plan + option + others);
        EXPECT_EQ(r.code, 2) << option << ": " << r.output;
        EXPECT_NE(r.output.find(option.substr(0, option.find(' '))), std::string::npos) << option << ": " << r.output;
        EXPECT_NE(r.output.find("/proc/gbt_"), std::string::npos) << option << ": " << r.output;
        EXPECT_EQ(r.output.find("gbt: planning"), std::string::npos) << option << ": planned before the check";
    }
    // The check leaves no file behind where none was, and an existing file as it was.
    const fs::path fresh = tempDir() / "fresh.json", kept = tempDir() / "kept.json";
    fs::remove(fresh);
    std::ofstream(kept) << "kept";
    const gbt::test::CliResult r = runCli("plan /nonexistent-gbt-dir/scene.yaml -q --svg '' --out " + fresh.string() +
                                          " --trajectory " + kept.string() + ".csv");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("/nonexistent-gbt-dir/scene.yaml"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_FALSE(fs::exists(kept.string() + ".csv"));
    const gbt::test::CliResult again =
        runCli("plan /nonexistent-gbt-dir/scene.yaml -q --svg '' --out " + kept.string());
    EXPECT_EQ(again.code, 2) << again.output;
    std::ifstream in(kept);
    std::string text;
    std::getline(in, text);
    EXPECT_EQ(text, "kept");
}
