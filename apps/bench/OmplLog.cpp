// OMPL benchmark logs of a study, one per scene, in the format of OMPL 1.5.2's
// ompl::tools::Benchmark::saveResultsToStream.
#include "bench/Reports.h"
#include "bench/Statistics.h"
#include "bench/Text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>
#include <sstream>
#include <unistd.h>

namespace gbt::cli::bench
{
namespace
{
namespace fs = std::filesystem;
} // namespace

std::vector<std::string> writeOmplLogs(const std::string &dir, const Study &study,
                                       const std::vector<RunResult> &results)
{
    using ompl::base::PlannerStatus;
    std::vector<std::string> paths;
    char host[256] = "UNKNOWN";
    if (gethostname(host, sizeof host) != 0)
        std::snprintf(host, sizeof host, "UNKNOWN");
    host[sizeof host - 1] = '\0';
    std::string cpu = "unknown";
    {
        std::ifstream info("/proc/cpuinfo");
        std::string line;
        unsigned cores = 0;
        while (std::getline(info, line))
            if (line.rfind("model name", 0) == 0)
            {
                ++cores;
                const auto colon = line.find(':');
                if (colon != std::string::npos)
                    cpu = line.substr(colon + 2);
            }
        cpu += ", " + std::to_string(cores) + " logical cores";
    }
    // Planner names as OMPL writes them: no spaces (the statistics script makes SQL table names).
    std::vector<std::string> names;
    for (const StudyConfig &c : study.configs)
    {
        std::string n = "belief_" + sanitise(c.label);
        while (std::find(names.begin(), names.end(), n) != names.end())
            n += "_";
        names.push_back(n);
    }
    for (const StudyScene &s : study.scenes)
    {
        double total = 0.0;
        std::size_t maxRuns = 0;
        for (const StudyConfig &c : study.configs)
        {
            const auto rs = cell(results, s.name, c.label);
            maxRuns = std::max(maxRuns, rs.size());
            for (const RunResult *r : rs)
                total += r->wallTime;
        }
        // The experiment's provenance and real start time: from its runs (the earliest start).
        io::Provenance origin;
        std::string started;
        for (const StudyConfig &c : study.configs)
            for (const RunResult *r : cell(results, s.name, c.label))
            {
                if (origin.gbtVersion.empty())
                    origin = r->provenance;
                if (!r->started.empty() && (started.empty() || r->started < started))
                    started = r->started;
            }
        std::string layout;
        for (const std::string &name : origin.stateLayout)
            layout += (layout.empty() ? "" : " ") + name;
        // OMPL's statistics script reads the library's name and version from the first line.
        std::ostringstream o;
        o << "gbt version " << (origin.gbtVersion.empty() ? "unknown" : origin.gbtVersion) << '\n';
        o << "Experiment " << sanitise(study.name + "_" + s.name) << '\n';
        const std::vector<std::pair<std::string, std::string>> experiment{
            {"dt REAL", formatNumber(origin.dt)},
            {"git_revision STRING", origin.gitRevision},
            {"ompl_version STRING", std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) +
                                        "." + std::to_string(OMPL_PATCH_VERSION)},
            {"scene_file STRING", origin.scenePath},
            {"scene_hash STRING", origin.sceneHash},
            {"state_layout STRING", layout}};
        o << experiment.size() << " experiment properties\n";
        for (const auto &[name, value] : experiment)
            o << name << " = " << value << '\n';
        o << "Running on " << host << '\n';
        o << "Starting at " << (started.empty() ? "UNKNOWN" : started) << '\n';
        o << "<<<|\ngbt bench: scene " << s.name << " (" << s.file << "), group '" << s.group
          << "'\nEach run is a separate process, single-threaded, seeded with its own seed.\n"
          << "No memory limit; 'memory' is the peak resident set of the run's process.\n|>>>\n";
        o << "<<<|\n" << cpu << "\n|>>>\n";
        o << study.firstSeed << " is the random seed\n";
        o << formatNumber(study.time) << " seconds per run\n";
        o << "0 MB per run\n";
        o << maxRuns << " runs per planner\n";
        o << formatNumber(total) << " seconds spent to collect the data\n";
        o << "1 enum type\nstatus";
        for (int i = 0; i < PlannerStatus::TYPE_COUNT; ++i)
            o << '|' << PlannerStatus(static_cast<PlannerStatus::StatusType>(i)).asString();
        o << '\n';
        o << study.configs.size() << " planners\n";
        for (std::size_t c = 0; c < study.configs.size(); ++c)
        {
            const StudyConfig &cfg = study.configs[c];
            const auto rs = cell(results, s.name, cfg.label);
            o << names[c] << '\n';
            // As ompl::tools::Benchmark: the planner's and its space information's ParamSet after
            // setup (from the first run that got that far), sorted by name, with the configuration.
            std::map<std::string, std::string> common{{"label", cfg.label},
                                                      {"metric", cfg.metric},
                                                      {"p_bias", cfg.pBias ? pBiasText(*cfg.pBias) : "scene"},
                                                      {"planner", cfg.planner}};
            for (const RunResult *r : rs)
                if (!r->plannerParams.empty())
                {
                    for (const auto &[name, value] : r->plannerParams)
                        common.emplace(name, value);
                    break;
                }
            o << common.size() << " common properties\n";
            for (const auto &[name, value] : common)
                o << name << " = " << value << '\n';
            // Sorted by name, as ompl::tools::Benchmark writes them.
            o << "12 properties for each run\n"
                 "approximate solution BOOLEAN\nbest cost REAL\ncorrect solution BOOLEAN\n"
                 "first solution cost REAL\nfirst solution time REAL\ngraph states INTEGER\niterations INTEGER\n"
                 "memory REAL\nseed INTEGER\nsolved BOOLEAN\nstatus ENUM\ntime REAL\n";
            o << rs.size() << " runs\n";
            for (const RunResult *r : rs)
            {
                int status = PlannerStatus::UNKNOWN;
                if (r->status == "exact")
                    status = PlannerStatus::EXACT_SOLUTION;
                else if (r->status == "approximate")
                    status = PlannerStatus::APPROXIMATE_SOLUTION;
                else if (r->status == "timeout")
                    status = PlannerStatus::TIMEOUT;
                else if (r->status.rfind("crash", 0) == 0)
                    status = PlannerStatus::CRASH;
                // solved: a chance-constrained (exact, verified) path, as in runs.csv; an
                // approximate path only sets "approximate solution".
                o << (r->status == "approximate" ? 1 : 0) << "; " << formatNumber(r->costFinal) << "; "
                  << (r->solved ? 1 : 0) << "; " << formatNumber(r->costFirst) << "; " << formatNumber(r->timeFirst)
                  << "; " << r->treeSize << "; " << r->iterations << "; " << formatNumber(r->memoryMb, 6) << "; "
                  << r->seed << "; " << (r->solved ? 1 : 0) << "; " << status << "; " << formatNumber(r->planningTime)
                  << "; \n";
            }
            o << "2 progress properties for each run\nbest cost REAL\ntime REAL\n";
            o << rs.size() << " runs\n";
            const auto samples = static_cast<std::size_t>(std::floor(study.time / study.progressPeriod + 1e-9));
            for (const RunResult *r : rs)
            {
                for (std::size_t k = 0; k <= samples; ++k)
                {
                    const double t = static_cast<double>(k) * study.progressPeriod;
                    const double c = costAtTime(r->history, t);
                    o << (std::isnan(c) ? std::string("inf") : formatNumber(c)) << ',' << formatNumber(t) << ",;";
                }
                o << '\n';
            }
            o << ".\n";
        }
        const std::string path = (fs::path(dir) / (s.name + ".log")).string();
        writeFile(path, o.str());
        paths.push_back(path);
    }
    return paths;
}
} // namespace gbt::cli::bench
