// gbt bench: a 2-run study writes runs.csv, table.md and an OMPL benchmark log that parse back;
// shards merge to the unsharded run set; bad study files exit with 2 naming the key.
#include "support/Cli.h"
#include "support/TempDir.h"
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using CliResult = gbt::test::CliResult;
using gbt::test::runCli;

fs::path testDir(const std::string &name)
{
    const fs::path dir = gbt::test::tempPath("gbt_bench_test") / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// A tiny study: env1, belief-SST and belief-RRT, 2 seeds, iteration-limited (repeatable).
fs::path writeStudy(const fs::path &dir, const std::string &extra = "")
{
    const fs::path file = dir / "study.in.yaml";
    std::ofstream out(file);
    out << "name: tiny\ntime: 30\nruns: 2\nfirst_seed: 5\nmax_iterations: 8000\ncost_times: [0.25]\n"
        << "scenes:\n  - {file: " << GBT_SOURCE_DIR << "/examples/scenes/env1_open.yaml, group: 2D system}\n"
        << "configs:\n  - {label: \"B-SST (W2, 0.2 p_bias)\", planner: sst, metric: wasserstein, p_bias: 0.2}\n"
        << "  - {label: B-RRT (l2), planner: rrt, metric: euclidean, params: {goal_bias: 0.25}}\n"
        << extra;
    return file;
}

std::vector<std::string> lines(const fs::path &file)
{
    std::ifstream in(file);
    std::vector<std::string> out;
    std::string line;
    while (std::getline(in, line))
        out.push_back(line);
    return out;
}

/// CSV fields (RFC 4180 quotes).
std::vector<std::string> csvFields(const std::string &line)
{
    std::vector<std::string> out{""};
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i)
    {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
            out.back() += line[++i];
        else if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            out.emplace_back();
        else
            out.back() += c;
    }
    return out;
}

bool isNumber(const std::string &s)
{
    if (s.empty())
        return false;
    char *end = nullptr;
    std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
}

using Row = std::map<std::string, std::string>;

std::vector<Row> readCsv(const fs::path &file)
{
    const auto ls = lines(file);
    EXPECT_FALSE(ls.empty());
    if (ls.empty())
        return {};
    const auto header = csvFields(ls[0]);
    std::vector<Row> rows;
    for (std::size_t i = 1; i < ls.size(); ++i)
    {
        const auto f = csvFields(ls[i]);
        EXPECT_EQ(f.size(), header.size()) << "line " << i + 1 << ": " << ls[i];
        Row row;
        for (std::size_t k = 0; k < std::min(f.size(), header.size()); ++k)
            row[header[k]] = f[k];
        rows.push_back(row);
    }
    return rows;
}

std::vector<std::string> split(const std::string &s, const std::string &sep)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    for (std::size_t p = s.find(sep); p != std::string::npos; p = s.find(sep, start))
    {
        out.push_back(s.substr(start, p - start));
        start = p + sep.size();
    }
    out.push_back(s.substr(start));
    return out;
}

/// The leading integer of a line such as "12 properties for each run", with the expected tail.
long leadingCount(const std::string &line, const std::string &tail)
{
    EXPECT_NE(line.find(tail), std::string::npos) << "expected '" << tail << "' in '" << line << "'";
    return std::strtol(line.c_str(), nullptr, 10);
}

/// Checks an OMPL 1.5 benchmark log by the rules of ompl::tools::Benchmark::saveResultsToStream
/// (as ompl_benchmark_statistics.py reads it) and returns runs per planner name.
/// \a common (if not null) gets each planner's common properties, \a header the experiment
/// properties and the "Starting at" value (key "Starting at").
std::map<std::string, std::size_t>
checkOmplLog(const fs::path &file, std::size_t expectedRuns,
             std::map<std::string, std::map<std::string, std::string>> *common = nullptr,
             std::map<std::string, std::string> *header = nullptr)
{
    std::map<std::string, std::map<std::string, std::string>> commonSeen;
    std::map<std::string, std::string> headerSeen;
    const auto ls = lines(file);
    std::size_t i = 0;
    auto next = [&]() -> std::string
    {
        EXPECT_LT(i, ls.size()) << "log ends early";
        return i < ls.size() ? ls[i++] : std::string();
    };
    EXPECT_EQ(next().rfind("gbt version ", 0), 0u); // the library is gbt (the script reads its name here)
    const std::string exp = next();
    EXPECT_EQ(exp.rfind("Experiment ", 0), 0u);
    EXPECT_EQ(split(exp, " ").size(), 2u) << "experiment name must be one word";
    for (long k = leadingCount(next(), " experiment properties"); k > 0; --k)
    {
        const auto kv = split(next(), " = ");
        EXPECT_EQ(kv.size(), 2u) << ls[i - 1];
        EXPECT_EQ(split(kv[0], " ").size(), 2u) << "name TYPE: " << ls[i - 1];
        headerSeen[kv[0]] = kv.back();
    }
    EXPECT_EQ(next().rfind("Running on ", 0), 0u);
    EXPECT_EQ(ls[i].rfind("Starting at ", 0), 0u);
    headerSeen["Starting at"] = next().substr(std::string("Starting at ").size());
    for (int block = 0; block < 2; ++block)
    {
        EXPECT_EQ(next(), "<<<|");
        std::size_t guard = 0;
        while (i < ls.size() && ls[i] != "|>>>" && ++guard < 100)
            ++i;
        EXPECT_EQ(next(), "|>>>");
    }
    EXPECT_EQ(leadingCount(next(), " is the random seed"), 5);
    EXPECT_TRUE(isNumber(split(next(), " ")[0]));
    EXPECT_NE(ls[i - 1].find(" seconds per run"), std::string::npos);
    EXPECT_TRUE(isNumber(split(next(), " ")[0]));
    EXPECT_EQ(static_cast<std::size_t>(leadingCount(next(), " runs per planner")), expectedRuns);
    EXPECT_TRUE(isNumber(split(next(), " ")[0]));
    EXPECT_NE(ls[i - 1].find(" seconds spent to collect the data"), std::string::npos);
    for (long k = leadingCount(next(), " enum type"); k > 0; --k)
        EXPECT_GE(split(next(), "|").size(), 2u);
    std::map<std::string, std::size_t> runsPerPlanner;
    const long planners = leadingCount(next(), " planners");
    for (long p = 0; p < planners; ++p)
    {
        const std::string name = next();
        EXPECT_EQ(name.find(' '), std::string::npos) << "planner name '" << name << "'";
        for (long k = leadingCount(next(), " common properties"); k > 0; --k)
        {
            const auto kv = split(next(), " = ");
            EXPECT_EQ(kv.size(), 2u) << ls[i - 1];
            commonSeen[name][kv[0]] = kv.back();
        }
        const long props = leadingCount(next(), " properties for each run");
        const std::set<std::string> types{"BOOLEAN", "INTEGER", "REAL", "ENUM"};
        std::vector<std::string> names;
        for (long k = 0; k < props; ++k)
        {
            const auto words = split(next(), " ");
            EXPECT_GE(words.size(), 2u);
            EXPECT_EQ(types.count(words.back()), 1u) << "type of '" << ls[i - 1] << "'";
            names.push_back(ls[i - 1]);
        }
        EXPECT_NE(std::find(names.begin(), names.end(), "time REAL"), names.end());
        EXPECT_NE(std::find(names.begin(), names.end(), "solved BOOLEAN"), names.end());
        const long runs = leadingCount(next(), " runs");
        runsPerPlanner[name] = static_cast<std::size_t>(runs);
        for (long r = 0; r < runs; ++r)
        {
            const auto values = split(next(), "; ");
            EXPECT_EQ(values.size(), static_cast<std::size_t>(props) + 1) << ls[i - 1];
            if (values.size() != static_cast<std::size_t>(props) + 1)
                continue;
            EXPECT_EQ(values.back(), "");
            for (long k = 0; k < props; ++k)
                EXPECT_TRUE(values[k].empty() || isNumber(values[k])) << names[k] << ": '" << values[k] << "'";
        }
        std::string line = next();
        if (line != ".")
        {
            const long progress = leadingCount(line, " progress properties for each run");
            for (long k = 0; k < progress; ++k)
                next();
            EXPECT_EQ(leadingCount(next(), " runs"), runs);
            for (long r = 0; r < runs; ++r)
            {
                const auto samples = split(next(), ";");
                EXPECT_GE(samples.size(), 2u);
                EXPECT_EQ(samples.back(), "");
                for (std::size_t s = 0; s + 1 < samples.size(); ++s)
                {
                    const auto v = split(samples[s], ",");
                    EXPECT_EQ(v.size(), static_cast<std::size_t>(progress) + 1) << samples[s];
                    if (v.size() != static_cast<std::size_t>(progress) + 1)
                        continue;
                    for (long k = 0; k < progress; ++k)
                        EXPECT_TRUE(isNumber(v[k]) || v[k] == "inf") << v[k];
                }
            }
            line = next();
        }
        EXPECT_EQ(line, ".");
    }
    EXPECT_EQ(i, ls.size()) << "trailing lines in the log";
    if (common != nullptr)
        *common = commonSeen;
    if (header != nullptr)
        *header = headerSeen;
    return runsPerPlanner;
}

/// The columns of a run that do not depend on the machine's speed.
std::string runKey(const Row &r)
{
    std::string key;
    for (const char *c : {"index", "scene", "config", "seed", "solved", "status", "cost_first", "cost_final",
                          "iterations", "tree_size"})
        key += r.at(c) + "|";
    return key;
}
} // namespace

TEST(BenchCommandTest, TwoRunStudyWritesCsvTableAndOmplLogThatParseBack)
{
    const fs::path dir = testDir("full");
    const fs::path out = dir / "out";
    const std::string ratios = "ratios:\n  - {baseline: B-RRT (l2), config: \"B-SST (W2, 0.2 p_bias)\"}\n";
    const CliResult r =
        runCli("bench " + writeStudy(dir, ratios).string() + " --out-dir " + out.string() + " --threads 2");
    ASSERT_EQ(r.code, 0) << r.output;

    // runs.csv: one row per scene x configuration x seed, every field of its type.
    const auto rows = readCsv(out / "runs.csv");
    ASSERT_EQ(rows.size(), 4u);
    std::map<std::string, std::set<std::string>> seeds;
    std::map<std::string, int> solved;
    for (const Row &row : rows)
    {
        seeds[row.at("config")].insert(row.at("seed"));
        EXPECT_EQ(row.at("scene"), "env1_open");
        EXPECT_EQ(row.at("group"), "2D system");
        for (const char *c : {"index", "p_bias", "seed", "iterations", "tree_size", "planning_time", "wall_time"})
            EXPECT_TRUE(isNumber(row.at(c))) << c << ": '" << row.at(c) << "'";
        EXPECT_LE(std::stoull(row.at("iterations")), 8000u);
        ASSERT_TRUE(row.at("solved") == "0" || row.at("solved") == "1");
        if (row.at("solved") == "1")
        {
            ++solved[row.at("config")];
            EXPECT_EQ(row.at("status"), "exact");
            const double tFirst = std::stod(row.at("time_first")), cFirst = std::stod(row.at("cost_first"));
            const double cFinal = std::stod(row.at("cost_final")), cEnd = std::stod(row.at("cost_at_30"));
            EXPECT_GT(tFirst, 0.0);
            EXPECT_LE(tFirst, std::stod(row.at("planning_time")));
            EXPECT_GE(cFirst, cFinal);
            EXPECT_EQ(cEnd, cFinal);
            // env1 is open: no path is shorter than the straight line to the goal ball's edge.
            EXPECT_GE(cFinal, 80.0 * std::sqrt(2.0) - 10.0);
            EXPECT_FALSE(row.at("cost_history").empty());
        }
        else
            EXPECT_TRUE(row.at("time_first").empty() && row.at("cost_final").empty());
    }
    EXPECT_EQ(seeds["B-SST (W2, 0.2 p_bias)"], (std::set<std::string>{"5", "6"}));
    EXPECT_EQ(seeds["B-RRT (l2)"], (std::set<std::string>{"5", "6"}));

    // table.md: a header, a separator and one row per configuration, with as many cells each; then
    // the speed-up section with the solved runs of both configurations.
    std::vector<std::vector<std::string>> table, speedUp;
    bool inSpeedUp = false;
    for (const std::string &line : lines(out / "table.md"))
        if (line == "## Speed-up")
            inSpeedUp = true;
        else if (line.rfind("|", 0) == 0)
            (inSpeedUp ? speedUp : table).push_back(split(line, "|"));
    ASSERT_EQ(table.size(), 4u);
    ASSERT_EQ(speedUp.size(), 3u);
    EXPECT_EQ(speedUp[2][1], " env1_open ");
    EXPECT_EQ(speedUp[2][2], " B-RRT (l2) ");
    EXPECT_EQ(speedUp[2][4], " " + std::to_string(solved["B-RRT (l2)"]) + "/2 ");
    EXPECT_EQ(speedUp[2][6], " " + std::to_string(solved["B-SST (W2, 0.2 p_bias)"]) + "/2 ");
    EXPECT_NE(r.output.find("speed-up env1_open: B-RRT (l2) / B-SST (W2, 0.2 p_bias) = "), std::string::npos)
        << r.output;
    for (const auto &cells : table)
        EXPECT_EQ(cells.size(), 1u + 1u + 4u + 1u); // leading and trailing empties, label, 4 per scene
    EXPECT_NE(table[0][2].find("env1_open: solved"), std::string::npos);
    for (std::size_t row = 2; row < 4; ++row)
    {
        const std::string label = table[row][1].substr(1, table[row][1].size() - 2);
        ASSERT_EQ(seeds.count(label), 1u) << label;
        EXPECT_EQ(table[row][2], " " + std::to_string(solved[label]) + "/2 ");
        if (solved[label] > 0)
            EXPECT_NE(table[row][5].find_first_of("0123456789"), std::string::npos);
        else
            EXPECT_NE(table[row][5].find("—"), std::string::npos);
    }

    // The OMPL log: structure, and both planners with both runs; provenance, the earliest run's
    // start, and each planner's ParamSet (B-RRT's goal_bias set by the study's params).
    std::map<std::string, std::map<std::string, std::string>> common;
    std::map<std::string, std::string> header;
    const auto runs = checkOmplLog(out / "env1_open.log", 2, &common, &header);
    ASSERT_EQ(runs.size(), 2u);
    for (const auto &[name, n] : runs)
        EXPECT_EQ(n, 2u) << name;
    std::string started = rows.front().at("started");
    for (const Row &row : rows)
    {
        started = std::min(started, row.at("started"));
        EXPECT_EQ(row.at("scene_hash"), header["scene_hash STRING"]);
        EXPECT_EQ(row.at("state_layout"), "x y");
        EXPECT_EQ(row.at("git_revision"), header["git_revision STRING"]);
    }
    EXPECT_EQ(header["Starting at"], started);
    std::ifstream tableFile(out / "table.md");
    const std::string tableText((std::istreambuf_iterator<char>(tableFile)), std::istreambuf_iterator<char>());
    EXPECT_NE(tableText.find("env1_open `" + header["scene_hash STRING"] + "`"), std::string::npos) << tableText;
    EXPECT_EQ(header["scene_hash STRING"].rfind("fnv1a64:", 0), 0u);
    EXPECT_EQ(header["ompl_version STRING"], "1.5.2");
    EXPECT_EQ(common["belief_B-RRT_l2"]["goal_bias"], "0.25");
    EXPECT_EQ(common["belief_B-RRT_l2"]["planner"], "rrt");
    EXPECT_EQ(common["belief_B-RRT_l2"].count("propagation_step_size"), 1u); // the space information's
    EXPECT_TRUE(fs::exists(out / "cost_env1_open.svg"));
    EXPECT_TRUE(fs::exists(out / "study.yaml"));
}

TEST(BenchCommandTest, ShardsMergeToTheUnshardedRunSet)
{
    const fs::path dir = testDir("shards");
    const fs::path study = writeStudy(dir);
    const std::string s = study.string();
    ASSERT_EQ(runCli("bench " + s + " -q --out-dir " + (dir / "all").string()).code, 0);
    ASSERT_EQ(runCli("bench " + s + " -q --shard 0/2 --threads 1 --out-dir " + (dir / "s0").string()).code, 0);
    ASSERT_EQ(runCli("bench " + s + " -q --shard 1/2 --out-dir " + (dir / "s1").string()).code, 0);
    EXPECT_EQ(readCsv(dir / "s0" / "runs.csv").size(), 2u);
    const CliResult merged = runCli("bench --merge " + (dir / "s1").string() + " " + (dir / "s0").string() +
                                    " --out-dir " + (dir / "merged").string());
    ASSERT_EQ(merged.code, 0) << merged.output;

    // Same runs, same seeds, and (iteration-limited runs) the same results, in the same order.
    const auto all = readCsv(dir / "all" / "runs.csv");
    const auto mergedRows = readCsv(dir / "merged" / "runs.csv");
    ASSERT_EQ(all.size(), 4u);
    ASSERT_EQ(mergedRows.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i)
        EXPECT_EQ(runKey(mergedRows[i]), runKey(all[i]));
    checkOmplLog(dir / "merged" / "env1_open.log", 2);

    // A shard alone is an incomplete study: merging it reports failure but still writes.
    const CliResult partial = runCli("bench --merge " + (dir / "s0").string() + " --out-dir " + (dir / "p").string());
    EXPECT_EQ(partial.code, 1) << partial.output;
    EXPECT_NE(partial.output.find("merged 2 of 4 runs"), std::string::npos) << partial.output;
}

TEST(BenchCommandTest, BadStudyExitsWithTwoNamingTheKey)
{
    const fs::path dir = testDir("bad");
    const std::map<std::string, std::string> cases{
        {"  - {planner: nope}\n", "configs[2].planner"},
        {"  - {planner: sst, p_bias: 1.5}\n", "configs[2].p_bias"},
        {"  - {planner: sst, metric: manhattan}\n", "configs[2].metric"},
        {"  - {planner: sst, colour: red}\n", "configs[2].colour"},
        {"  - {planner: rrt, params: {no_such_param: 1}}\n", "configs[2].params: planner"},
        {"  - {planner: rrt, params: [goal_bias]}\n", "configs[2].params"},
        {"ratios:\n  - {baseline: RRBT, config: B-RRT (l2)}\n", "ratios[0].baseline: unknown configuration label"},
        {"ratios:\n  - {scene: env2_narrow_passage, baseline: B-RRT (l2), config: \"B-SST (W2, 0.2 p_bias)\"}\n",
         "ratios[0].scene: unknown scene"},
    };
    for (const auto &[extra, key] : cases)
    {
        const CliResult r = runCli("bench " + writeStudy(dir, extra).string() + " --out-dir " + (dir / "o").string());
        EXPECT_EQ(r.code, 2) << r.output;
        EXPECT_NE(r.output.find(key), std::string::npos) << "expected '" << key << "' in: " << r.output;
    }
    std::ofstream(dir / "count.yaml") << "runs: 0\nscenes: [a.yaml]\nconfigs: [{planner: sst}]\n";
    CliResult r = runCli("bench " + (dir / "count.yaml").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("count.yaml: runs: "), std::string::npos) << r.output;
    r = runCli("bench " + writeStudy(dir).string() + " --shard 2/2 --out-dir " + (dir / "o").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
}
