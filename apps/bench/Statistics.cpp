// Summary statistics of a study's runs.
#include "bench/Statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gbt::cli::bench
{
Stat stat(const std::vector<double> &values)
{
    Stat s;
    double sum = 0.0;
    for (double v : values)
        if (!std::isnan(v))
        {
            sum += v;
            ++s.n;
        }
    if (s.n == 0)
        return s;
    s.mean = sum / static_cast<double>(s.n);
    if (s.n < 2)
        return s;
    double ss = 0.0;
    for (double v : values)
        if (!std::isnan(v))
            ss += (v - s.mean) * (v - s.mean);
    s.sem = std::sqrt(ss / static_cast<double>(s.n - 1)) / std::sqrt(static_cast<double>(s.n));
    return s;
}

std::string statText(const Stat &s, bool bold)
{
    if (s.n == 0)
        return "—";
    char buf[96];
    if (std::isnan(s.sem))
        std::snprintf(buf, sizeof buf, "%.4g", s.mean);
    else
        std::snprintf(buf, sizeof buf, "%.4g ± %.2g", s.mean, s.sem);
    return bold ? std::string("**") + buf + "**" : std::string(buf);
}

/// The results of one scene and configuration.
std::vector<const RunResult *> cell(const std::vector<RunResult> &results, const std::string &scene,
                                    const std::string &config)
{
    std::vector<const RunResult *> out;
    for (const RunResult &r : results)
        if (r.scene == scene && r.config == config)
            out.push_back(&r);
    std::sort(out.begin(), out.end(), [](const RunResult *a, const RunResult *b) { return a->seed < b->seed; });
    return out;
}

std::vector<std::string> groups(const Study &study)
{
    std::vector<std::string> out;
    for (const StudyScene &s : study.scenes)
        if (std::find(out.begin(), out.end(), s.group) == out.end())
            out.push_back(s.group);
    return out;
}
} // namespace gbt::cli::bench
