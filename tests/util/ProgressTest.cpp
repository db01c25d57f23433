#include "gbt/util/Progress.h"

#include <gtest/gtest.h>
#include <string>
#include <thread>
#include <vector>

namespace
{
TEST(Progress, ReportsAtMostOncePerPeriodAndAFinalLine)
{
    std::vector<std::string> lines;
    gbt::util::Progress progress(
        "task", 4, [&](const std::string &l) { lines.push_back(l); }, "units", 0.05);
    progress.advance();
    EXPECT_TRUE(lines.empty()); // the period has not passed yet
    std::this_thread::sleep_for(std::chrono::milliseconds(80));
    progress.advance();
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("task: 2/4 units"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("ETA"), std::string::npos) << lines[0];
    progress.advance(2);
    progress.finish();
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NE(lines[1].find("4/4 units done in"), std::string::npos) << lines[1];
    progress.finish();
    EXPECT_EQ(lines.size(), 2u); // finish() reports once
}

TEST(Progress, SilentForAShortTaskAndWithoutSink)
{
    std::vector<std::string> lines;
    gbt::util::Progress progress("short", 2, [&](const std::string &l) { lines.push_back(l); });
    progress.advance(2);
    progress.finish();
    EXPECT_TRUE(lines.empty());
    gbt::util::Progress silent("none", 1, nullptr);
    silent.advance();
    silent.finish();
    EXPECT_EQ(silent.done(), 1u);
}

TEST(Progress, CountsFromManyThreads)
{
    gbt::util::Progress progress("parallel", 4000, nullptr);
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t)
        workers.emplace_back(
            [&]
            {
                for (int i = 0; i < 1000; ++i)
                    progress.advance();
            });
    for (auto &w : workers)
        w.join();
    EXPECT_EQ(progress.done(), 4000u);
}
} // namespace
