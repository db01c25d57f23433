// The median time to the first solution with unsolved runs (a lower bound once one enters it) and the
// speed-up of a baseline over a configuration: exact, lower bound, upper bound, unknown.
#include "bench/Statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using gbt::cli::bench::FirstSolutionMedian;
using gbt::cli::bench::RunResult;
using gbt::cli::bench::SpeedUp;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLimit = 10.0;

/// A run of \a config on \a scene; solved if \a seconds is not NaN (the harness's unsolved row).
RunResult run(const std::string &scene, const std::string &config, std::uint32_t seed, double seconds)
{
    RunResult r;
    r.scene = scene;
    r.config = config;
    r.seed = seed;
    r.solved = !std::isnan(seconds);
    r.status = r.solved ? "exact" : "timeout";
    r.timeFirst = seconds;
    return r;
}

/// The runs of one cell with these times to the first solution (NaN: unsolved).
std::vector<RunResult> runs(const std::vector<double> &seconds, const std::string &config = "c",
                            const std::string &scene = "s")
{
    std::vector<RunResult> out;
    for (std::size_t i = 0; i < seconds.size(); ++i)
        out.push_back(run(scene, config, static_cast<std::uint32_t>(i + 1), seconds[i]));
    return out;
}

FirstSolutionMedian median(const std::vector<RunResult> &results)
{
    std::vector<const RunResult *> ptrs;
    for (const RunResult &r : results)
        ptrs.push_back(&r);
    return gbt::cli::bench::medianTimeFirst(ptrs, kLimit);
}

/// The plain median of \a v.
double plainMedian(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return 0.5 * (v[(n - 1) / 2] + v[n / 2]);
}

std::vector<RunResult> concat(std::vector<RunResult> a, const std::vector<RunResult> &b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
} // namespace

TEST(StatisticsTest, MedianOfSolvedRunsIsThePlainMedian)
{
    const FirstSolutionMedian odd = median(runs({3.0, 1.0, 2.0}));
    EXPECT_EQ(odd.runs, 3u);
    EXPECT_EQ(odd.solved, 3u);
    EXPECT_DOUBLE_EQ(odd.seconds, 2.0);
    EXPECT_FALSE(odd.lowerBound);
    const FirstSolutionMedian even = median(runs({4.0, 1.0, 3.0, 2.0}));
    EXPECT_DOUBLE_EQ(even.seconds, 2.5);
    EXPECT_FALSE(even.lowerBound);
    EXPECT_EQ(gbt::cli::bench::medianText(even), "2.5");
}

TEST(StatisticsTest, UnsolvedRunsSortLastAndMakeTheMedianALowerBoundOnlyWhenTheyEnterIt)
{
    // Two of five unsolved: the median is the third solved run, exactly.
    FirstSolutionMedian m = median(runs({kNaN, 3.0, 1.0, kNaN, 2.0}));
    EXPECT_EQ(m.solved, 3u);
    EXPECT_EQ(m.runs, 5u);
    EXPECT_DOUBLE_EQ(m.seconds, 3.0);
    EXPECT_FALSE(m.lowerBound);
    // The middle run unsolved: more than the time limit.
    m = median(runs({kNaN, 1.0, kNaN}));
    EXPECT_EQ(m.solved, 1u);
    EXPECT_DOUBLE_EQ(m.seconds, kLimit);
    EXPECT_TRUE(m.lowerBound);
    EXPECT_EQ(gbt::cli::bench::medianText(m), "> 10");
    // One of the two middle runs unsolved: more than the mean of the other and the limit.
    m = median(runs({2.0, kNaN, 1.0, kNaN}));
    EXPECT_DOUBLE_EQ(m.seconds, 0.5 * (2.0 + kLimit));
    EXPECT_TRUE(m.lowerBound);
    // A solved run a little after the limit (timing overshoot) still sorts before the unsolved.
    m = median(runs({kLimit + 0.5, kNaN, 1.0}));
    EXPECT_DOUBLE_EQ(m.seconds, kLimit + 0.5);
    EXPECT_FALSE(m.lowerBound);
    // No runs: nothing.
    m = median({});
    EXPECT_TRUE(std::isnan(m.seconds));
    EXPECT_EQ(gbt::cli::bench::medianText(m), "—");
}

TEST(StatisticsTest, LowerBoundMedianNeverExceedsTheMedianOfAnyLaterUnsolvedTimes)
{
    // Whatever times >= the limit the unsolved runs would have taken, the median is at least the
    // reported one, and equal to it when the median is not a lower bound.
    std::mt19937 rng(20261223);
    std::uniform_real_distribution<double> solvedTime(0.0, kLimit), later(kLimit, 5.0 * kLimit);
    std::bernoulli_distribution unsolved(0.4);
    std::uniform_int_distribution<int> size(1, 9);
    int bounds = 0, exact = 0;
    for (int trial = 0; trial < 500; ++trial)
    {
        std::vector<double> seconds(static_cast<std::size_t>(size(rng)));
        for (double &t : seconds)
            t = unsolved(rng) ? kNaN : solvedTime(rng);
        const FirstSolutionMedian m = median(runs(seconds));
        for (int fill = 0; fill < 5; ++fill)
        {
            std::vector<double> completed = seconds;
            for (double &t : completed)
                if (std::isnan(t))
                    t = later(rng);
            const double truth = plainMedian(completed);
            if (m.lowerBound)
                EXPECT_LE(m.seconds, truth) << "trial " << trial;
            else
                EXPECT_DOUBLE_EQ(m.seconds, truth) << "trial " << trial;
        }
        ++(m.lowerBound ? bounds : exact);
    }
    EXPECT_GT(bounds, 50); // both cases exercised
    EXPECT_GT(exact, 50);
}

TEST(StatisticsTest, SpeedUpIsExactOrABoundAsTheMediansAre)
{
    using gbt::cli::bench::ratioText;
    using gbt::cli::bench::speedUp;
    // Both medians known: 4 / 0.5.
    const auto baseSolved = runs({4.0, 3.0, 5.0}, "RRBT");
    const auto fast = runs({0.5, 0.25, 0.75}, "SST");
    SpeedUp s = speedUp(concat(baseSolved, fast), "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(s.bound, SpeedUp::Bound::Exact);
    EXPECT_DOUBLE_EQ(s.ratio, 4.0 / 0.5);
    EXPECT_EQ(ratioText(s), "8×");
    s = speedUp(concat(baseSolved, runs({0.002, 0.001, 0.003}, "SST")), "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(ratioText(s), "2000×"); // 4 / 0.002, no exponent

    // The baseline's median unsolved: at least limit / 0.5.
    const auto baseUnsolved = runs({kNaN, 3.0, kNaN}, "RRBT");
    s = speedUp(concat(baseUnsolved, fast), "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(s.bound, SpeedUp::Bound::AtLeast);
    EXPECT_DOUBLE_EQ(s.ratio, kLimit / 0.5);
    EXPECT_EQ(s.base.solved, 1u);
    EXPECT_EQ(s.other.solved, 3u);
    EXPECT_EQ(ratioText(s), "≥ 20×");

    // The configuration's median unsolved: at most 4 / limit, and the cell says so.
    const auto slow = runs({kNaN, kNaN, 0.5}, "SST");
    s = speedUp(concat(baseSolved, slow), "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(s.bound, SpeedUp::Bound::AtMost);
    EXPECT_DOUBLE_EQ(s.ratio, 4.0 / kLimit);
    EXPECT_EQ(ratioText(s).rfind("≤ 0.4× (upper bound", 0), 0u) << ratioText(s);

    // Both unsolved, or a cell without runs: unknown.
    s = speedUp(concat(baseUnsolved, slow), "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(s.bound, SpeedUp::Bound::Unknown);
    EXPECT_TRUE(std::isnan(s.ratio));
    EXPECT_EQ(ratioText(s).rfind("unknown", 0), 0u) << ratioText(s);
    s = speedUp(baseSolved, "s", "RRBT", "SST", kLimit);
    EXPECT_EQ(s.bound, SpeedUp::Bound::Unknown);
    EXPECT_EQ(s.other.runs, 0u);
}

TEST(StatisticsTest, SpeedUpsCoverTheNamedSceneOrEveryScene)
{
    gbt::cli::bench::Study study;
    study.time = kLimit;
    study.scenes = {{"a", "a.yaml", ""}, {"b", "b.yaml", ""}};
    study.ratios = {{"b", "RRBT", "SST"}, {"", "SST", "RRBT"}};
    std::vector<RunResult> results;
    for (const std::string scene : {"a", "b"})
    {
        const double base = scene == "a" ? 2.0 : 6.0;
        results = concat(results, runs({base}, "RRBT", scene));
        results = concat(results, runs({1.0}, "SST", scene));
    }
    const auto all = gbt::cli::bench::speedUps(study, results);
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].scene, "b");
    EXPECT_DOUBLE_EQ(all[0].ratio, 6.0);
    EXPECT_EQ(all[1].scene, "a");
    EXPECT_EQ(all[1].baseline, "SST");
    EXPECT_DOUBLE_EQ(all[1].ratio, 1.0 / 2.0);
    EXPECT_EQ(all[2].scene, "b");
    EXPECT_DOUBLE_EQ(all[2].ratio, 1.0 / 6.0);
    const std::string line = gbt::cli::bench::speedUpLine(all[0]);
    EXPECT_NE(line.find("b: RRBT / SST = 6×"), std::string::npos) << line;
    EXPECT_NE(line.find("1/1 solved"), std::string::npos) << line;
}
