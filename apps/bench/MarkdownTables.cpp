// The Markdown reports of a study: the Table I shaped table.md and the cost-vs-p_bias pbias.md.
#include "bench/Reports.h"
#include "bench/Statistics.h"
#include "bench/Text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace gbt::cli::bench
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The "Speed-up" section of table.md (Study::ratios), if the study asks for one.
void writeSpeedUps(std::ostream &o, const Study &study, const std::vector<RunResult> &results)
{
    if (study.ratios.empty())
        return;
    const std::string limit = timeLabel(study.time);
    o << "\n## Speed-up\n\nMedian time to the first solution of the baseline over that of the configuration, "
         "from the runs of this study. An unsolved run has no solution within the "
      << limit << " s limit: its time counts as more than " << limit
      << " s, so a median that takes in an unsolved run is a lower bound (> m), and the speed-up is then a lower "
         "bound (≥) if it is the baseline's median, an upper bound (≤) if it is the configuration's.\n\n"
         "| Scene | Baseline | Configuration | Baseline: solved | Baseline: median time 1st (s) | "
         "Configuration: solved | Configuration: median time 1st (s) | Speed-up |\n"
         "|---|---|---|---:|---:|---:|---:|---:|\n";
    for (const SpeedUp &s : speedUps(study, results))
        o << "| " << s.scene << " | " << s.baseline << " | " << s.config << " | " << solvedCount(s.base) << " | "
          << medianText(s.base) << " | " << solvedCount(s.other) << " | " << medianText(s.other) << " | "
          << ratioText(s) << " |\n";
}
} // namespace

void writeTable(const std::string &path, const Study &study, const std::vector<RunResult> &results)
{
    std::ostringstream o;
    const std::string limit = timeLabel(study.time);
    o << "# " << study.name << "\n\n";
    o << study.runs << " runs per cell (seeds " << study.firstSeed << "–" << study.firstSeed + study.runs - 1 << "), "
      << limit << " s per run"
      << (study.maxIterations ? ", at most " + std::to_string(study.maxIterations) + " iterations" : "")
      << ". Solved: runs with a chance-constrained solution. Other entries: mean ± standard error of the mean "
         "over the solved runs; bold: within 10 % of the best (lowest) mean of the column.\n";
    // Provenance (from the runs; every run of a scene records the same): gbt and the scene files.
    std::string made;
    for (const StudyScene &s : study.scenes)
        for (const RunResult &r : results)
            if (r.scene == s.name)
            {
                if (made.empty())
                    o << "\ngbt " << r.provenance.gbtVersion << " (git " << r.provenance.gitRevision << ").";
                made += (made.empty() ? " Scenes: " : "; ") + s.name + " `" + r.provenance.sceneHash + "` (dt " +
                        formatNumber(r.provenance.dt, 6) + " s)";
                break;
            }
    o << made << (made.empty() ? "" : ".\n");
    for (const std::string &g : groups(study))
    {
        std::vector<const StudyScene *> scenes;
        for (const StudyScene &s : study.scenes)
            if (s.group == g)
                scenes.push_back(&s);
        o << "\n## " << (g.empty() ? "Scenes" : g) << "\n\n| Algorithm |";
        for (const StudyScene *s : scenes)
            o << ' ' << s->name << ": solved | " << s->name << ": time 1st (s) | " << s->name << ": cost 1st | "
              << s->name << ": cost (" << limit << " s) |";
        o << "\n|---|";
        for (std::size_t i = 0; i < scenes.size(); ++i)
            o << "---:|---:|---:|---:|";
        o << '\n';
        // stats[config][scene][metric]
        std::vector<std::vector<std::array<Stat, 3>>> stats(study.configs.size());
        std::vector<std::vector<std::string>> solved(study.configs.size());
        for (std::size_t c = 0; c < study.configs.size(); ++c)
            for (const StudyScene *s : scenes)
            {
                const auto rs = cell(results, s->name, study.configs[c].label);
                std::vector<double> t1, c1, cT;
                std::size_t ok = 0;
                for (const RunResult *r : rs)
                    if (r->solved)
                    {
                        ++ok;
                        t1.push_back(r->timeFirst);
                        c1.push_back(r->costFirst);
                        cT.push_back(r->costFinal);
                    }
                stats[c].push_back({stat(t1), stat(c1), stat(cT)});
                solved[c].push_back(std::to_string(ok) + "/" + std::to_string(rs.size()));
            }
        for (std::size_t c = 0; c < study.configs.size(); ++c)
        {
            o << "| " << study.configs[c].label << " |";
            for (std::size_t s = 0; s < scenes.size(); ++s)
            {
                o << ' ' << solved[c][s] << " |";
                for (int m = 0; m < 3; ++m)
                {
                    double best = kNaN;
                    for (std::size_t k = 0; k < study.configs.size(); ++k)
                        if (stats[k][s][m].n > 0 && (std::isnan(best) || stats[k][s][m].mean < best))
                            best = stats[k][s][m].mean;
                    const Stat &st = stats[c][s][m];
                    const bool bold = st.n > 0 && st.mean <= best + 0.1 * std::abs(best);
                    o << ' ' << statText(st, bold) << " |";
                }
            }
            o << '\n';
        }
    }
    writeSpeedUps(o, study, results);
    writeFile(path, o.str());
}

bool writePbiasTable(const std::string &path, const Study &study, const std::vector<RunResult> &results)
{
    std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> byPlanner;
    std::vector<std::pair<std::string, std::string>> order;
    for (std::size_t c = 0; c < study.configs.size(); ++c)
    {
        const StudyConfig &cfg = study.configs[c];
        if (!cfg.pBias)
            continue;
        const auto key = std::make_pair(cfg.planner, cfg.metric);
        if (byPlanner.count(key) == 0)
            order.push_back(key);
        byPlanner[key].push_back(c);
    }
    std::ostringstream o;
    bool any = false;
    const std::string limit = timeLabel(study.time);
    for (const auto &key : order)
    {
        std::vector<std::size_t> cs = byPlanner[key];
        std::set<double> distinct;
        for (std::size_t c : cs)
            distinct.insert(*study.configs[c].pBias);
        if (distinct.size() < 2)
            continue;
        if (!any)
            o << "# " << study.name << ": cost vs p_bias\n\nBest cost after " << limit
              << " s (mean ± standard error of the mean over the solved runs) and solved runs, per p_bias.\n";
        any = true;
        std::stable_sort(cs.begin(), cs.end(),
                         [&](std::size_t a, std::size_t b)
                         { return *study.configs[a].pBias < *study.configs[b].pBias; });
        o << "\n## " << key.first << " (" << key.second << ")\n\n| p_bias |";
        for (const StudyScene &s : study.scenes)
            o << ' ' << s.name << ": cost (" << limit << " s) | " << s.name << ": solved |";
        o << "\n|---:|";
        for (std::size_t i = 0; i < study.scenes.size(); ++i)
            o << "---:|---:|";
        o << '\n';
        for (std::size_t c : cs)
        {
            o << "| " << pBiasText(*study.configs[c].pBias) << " |";
            for (const StudyScene &s : study.scenes)
            {
                const auto rs = cell(results, s.name, study.configs[c].label);
                std::vector<double> cT;
                for (const RunResult *r : rs)
                    if (r->solved)
                        cT.push_back(r->costFinal);
                o << ' ' << statText(stat(cT), false) << " | " << cT.size() << "/" << rs.size() << " |";
            }
            o << '\n';
        }
    }
    if (any)
        writeFile(path, o.str());
    return any;
}
} // namespace gbt::cli::bench
