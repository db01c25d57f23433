// table.md's "Speed-up" section: one row per ratio and scene with both configurations' solved runs,
// median times to the first solution and the speed-up, a lower bound when the baseline's median is
// an unsolved run; no section without ratios.
#include "bench/Reports.h"

#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using gbt::cli::bench::RunResult;
using gbt::cli::bench::Study;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Study study()
{
    Study s;
    s.name = "speed";
    s.time = 10.0;
    s.runs = 3;
    s.costTimes = {10.0};
    s.scenes = {{"open", "open.yaml", "2D"}, {"narrow", "narrow.yaml", "2D"}};
    s.configs.resize(2);
    s.configs[0].label = "RRBT";
    s.configs[1].label = "SST";
    s.ratios = {{"narrow", "RRBT", "SST"}};
    return s;
}

/// Three runs per scene and configuration: on "narrow" RRBT solves one (3 s), SST all three.
std::vector<RunResult> results()
{
    std::vector<RunResult> out;
    const auto add = [&](const std::string &scene, const std::string &config, std::vector<double> seconds)
    {
        for (std::size_t i = 0; i < seconds.size(); ++i)
        {
            RunResult r;
            r.index = out.size();
            r.scene = scene;
            r.config = config;
            r.seed = static_cast<std::uint32_t>(i + 1);
            r.solved = !std::isnan(seconds[i]);
            r.timeFirst = r.costFirst = r.costFinal = seconds[i];
            r.costAt = {seconds[i]};
            out.push_back(r);
        }
    };
    add("open", "RRBT", {1.0, 1.0, 1.0});
    add("open", "SST", {1.0, 1.0, 1.0});
    add("narrow", "RRBT", {kNaN, 3.0, kNaN});
    add("narrow", "SST", {0.5, 0.25, 0.75});
    return out;
}

std::string tableText(const Study &s)
{
    const std::filesystem::path file = gbt::test::tempPath("speedup_table.md");
    gbt::cli::bench::writeTable(file.string(), s, results());
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}
} // namespace

TEST(MarkdownTablesTest, SpeedUpSectionGivesSolvedRunsMediansAndALowerBound)
{
    const std::string text = tableText(study());
    const auto section = text.find("\n## Speed-up\n");
    ASSERT_NE(section, std::string::npos) << text;
    std::vector<std::string> rows;
    std::istringstream lines(text.substr(section));
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("|", 0) == 0)
            rows.push_back(line);
    ASSERT_EQ(rows.size(), 3u) << text; // header, separator, the one ratio on "narrow"
    EXPECT_NE(rows[0].find("| Scene | Baseline | Configuration |"), std::string::npos) << rows[0];
    // RRBT: 1 of 3 solved, so its median (the middle run) is unsolved: more than 10 s; SST's is
    // 0.5 s; the speed-up is at least 10 / 0.5.
    EXPECT_EQ(rows[2], "| narrow | RRBT | SST | 1/3 | > 10 | 3/3 | 0.5 | ≥ 20× |");
    EXPECT_NE(text.find("more than 10 s"), std::string::npos);
}

TEST(MarkdownTablesTest, NoSpeedUpSectionWithoutRatios)
{
    Study s = study();
    s.ratios.clear();
    const std::string text = tableText(s);
    EXPECT_NE(text.find("| RRBT |"), std::string::npos) << text;
    EXPECT_EQ(text.find("Speed-up"), std::string::npos) << text;
}
