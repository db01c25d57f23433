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

FirstSolutionMedian medianTimeFirst(const std::vector<const RunResult *> &runs, double timeLimit)
{
    FirstSolutionMedian m;
    m.runs = runs.size();
    // (unsolved, seconds): unsolved runs sort last, whatever a solved run's time.
    std::vector<std::pair<bool, double>> times;
    for (const RunResult *r : runs)
    {
        const bool solved = r->solved && !std::isnan(r->timeFirst);
        m.solved += solved ? 1 : 0;
        times.emplace_back(!solved, solved ? r->timeFirst : timeLimit);
    }
    if (times.empty())
        return m;
    std::sort(times.begin(), times.end());
    const std::size_t n = times.size();
    const auto &hi = times[n / 2];
    const auto &lo = times[(n - 1) / 2];
    m.seconds = 0.5 * (lo.second + hi.second);
    m.lowerBound = lo.first || hi.first;
    return m;
}

std::string solvedCount(const FirstSolutionMedian &m)
{
    return std::to_string(m.solved) + "/" + std::to_string(m.runs);
}

std::string medianText(const FirstSolutionMedian &m)
{
    if (m.runs == 0)
        return "—";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%.4g", m.lowerBound ? "> " : "", m.seconds);
    return buf;
}

SpeedUp speedUp(const std::vector<RunResult> &results, const std::string &scene, const std::string &baseline,
                const std::string &config, double timeLimit)
{
    SpeedUp s;
    s.scene = scene;
    s.baseline = baseline;
    s.config = config;
    s.base = medianTimeFirst(cell(results, scene, baseline), timeLimit);
    s.other = medianTimeFirst(cell(results, scene, config), timeLimit);
    if (s.base.runs == 0 || s.other.runs == 0 || !(s.other.seconds > 0.0) || (s.base.lowerBound && s.other.lowerBound))
        return s;
    s.ratio = s.base.seconds / s.other.seconds;
    s.bound = s.base.lowerBound    ? SpeedUp::Bound::AtLeast
              : s.other.lowerBound ? SpeedUp::Bound::AtMost
                                   : SpeedUp::Bound::Exact;
    return s;
}

std::vector<SpeedUp> speedUps(const Study &study, const std::vector<RunResult> &results)
{
    std::vector<SpeedUp> out;
    for (const StudyRatio &r : study.ratios)
        for (const StudyScene &scene : study.scenes)
            if (r.scene.empty() || r.scene == scene.name)
                out.push_back(speedUp(results, scene.name, r.baseline, r.config, study.time));
    return out;
}

std::string ratioText(const SpeedUp &s)
{
    char buf[64];
    // 3 significant digits, without an exponent for large ratios.
    std::snprintf(buf, sizeof buf, s.ratio >= 1000.0 ? "%.0f×" : "%.3g×", s.ratio);
    switch (s.bound)
    {
    case SpeedUp::Bound::Exact:
        return buf;
    case SpeedUp::Bound::AtLeast:
        return std::string("≥ ") + buf;
    case SpeedUp::Bound::AtMost:
        return std::string("≤ ") + buf + " (upper bound: unsolved runs in the configuration's median)";
    case SpeedUp::Bound::Unknown:
        break;
    }
    if (s.base.runs == 0 || s.other.runs == 0)
        return "— (no runs)";
    if (s.base.lowerBound && s.other.lowerBound)
        return "unknown (unsolved runs in both medians)";
    return "—";
}

std::string speedUpLine(const SpeedUp &s)
{
    const auto side = [](const FirstSolutionMedian &m) { return medianText(m) + " s, " + solvedCount(m) + " solved"; };
    return "speed-up " + s.scene + ": " + s.baseline + " / " + s.config + " = " + ratioText(s) +
           " (median time to first solution " + side(s.base) + " / " + side(s.other) + ")";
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
