// gbt bench: runs a study (scenes x planner configurations x seeds) and writes runs.csv, a Table I
// shaped Markdown table, OMPL benchmark logs and cost-over-time plots; merges sharded studies.
//
// Every run is its own process, forked from the harness: it seeds OMPL (ompl::RNG::setSeed) with
// the run's seed before its problem is built, plans single-threaded and writes its result row to
// a file that the harness collects. So a run's random streams depend on its seed only, not on the
// number of workers, the shard or the order of runs (OMPL's seed generator is process-global, and
// the planners' and samplers' RNGs take their seeds from it when they are created), and a planner
// that crashes loses one run, not the study. Runs with a time limit still depend on the machine's
// speed and load; runs with max_iterations (and a generous time) are exactly repeatable.
#include "CliSupport.h"
#include "Commands.h"

#include "bench/Statistics.h"
#include "bench/Study.h"

#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <optional>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace gbt::cli
{
namespace
{
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Options of `gbt bench`.
struct BenchArgs
{
    /// Study file (YAML).
    std::string config;
    /// Output directory.
    std::string outDir{"bench-out"};
    /// Concurrent runs (0: one per logical core).
    unsigned threads{0};
    /// "i/N": run only the runs with index % N == i.
    std::string shard;
    /// Overrides of the study's runs and time limit (0: keep).
    unsigned runs{0};
    double time{0.0};
    /// Study output directories to merge (instead of running).
    std::vector<std::string> merge;
    /// No per-run progress lines.
    bool quiet{false};
    /// The override options (given or not).
    CLI::Option *runsOption{nullptr}, *timeOption{nullptr};
};

/// The current time, UTC, ISO 8601 ("2026-01-31T12:00:00").
std::string utcNow()
{
    char date[64];
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &utc);
    return date;
}

/// One run in this process: the scene with the configuration's planner settings, seeded first.
bench::RunResult runOne(const bench::Study &study, const bench::RunSpec &spec, const io::Scene &base)
{
    const std::string paramsKey = "configs[" + std::to_string(spec.config) + "].params";
    const bench::StudyConfig &cfg = study.configs[spec.config];
    io::Scene scene = base;
    scene.planner.name = cfg.planner;
    scene.planner.metric = cfg.metric;
    if (cfg.pBias)
        scene.planner.samplingBias = *cfg.pBias;
    scene.planner.seed = spec.seed;
    scene.planner.time = study.time;
    // The harness may have drawn seeds before forking this run (checking the configurations'
    // params builds a planner), so OMPL would log "random number generation already started".
    // Harmless here: setSeed() reseeds the generator anyway, and every RNG of this run is created
    // after it, which is what makes the run depend on its seed only. Silence that one message.
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(spec.seed);
    ompl::msg::setLogLevel(level);

    const auto problem = makeProblem(scene);
    applyPlannerParams(*problem->planner(), cfg.params, paramsKey);
    const planning::Plan plan = problem->solve(study.time, {}, study.maxIterations);

    bench::RunResult r;
    r.plannerParams = plannerParams(*problem->planner());
    r.solved = plan.exact;
    r.status = plan.exact ? "exact" : plan.solved ? "approximate" : "timeout";
    if (plan.exact)
    {
        r.history = plan.costHistory;
        if (r.history.empty())
            r.history.emplace_back(plan.timeToFirstSolution >= 0.0 ? plan.timeToFirstSolution : plan.planningTime,
                                   plan.cost);
        r.timeFirst = plan.timeToFirstSolution >= 0.0 ? plan.timeToFirstSolution : r.history.front().first;
        r.costFirst = r.history.front().second;
        r.costFinal = plan.cost;
    }
    else
        r.timeFirst = r.costFirst = r.costFinal = kNaN;
    for (double t : study.costTimes)
        r.costAt.push_back(t >= study.time ? r.costFinal : bench::costAtTime(r.history, t));
    r.iterations = plan.iterations;
    r.treeSize = plan.treeSize;
    r.planningTime = plan.planningTime;
    r.pBias = scene.planner.samplingBias;
    return r;
}

/// Fills the run's identity (scene, configuration, seed) into \a r.
void identify(bench::RunResult &r, const bench::Study &study, const bench::RunSpec &spec, double pBias,
              const io::Provenance &origin)
{
    r.provenance = origin;
    const bench::StudyConfig &cfg = study.configs[spec.config];
    r.index = spec.index;
    r.scene = study.scenes[spec.scene].name;
    r.group = study.scenes[spec.scene].group;
    r.config = cfg.label;
    r.planner = cfg.planner;
    r.metric = cfg.metric;
    r.pBias = cfg.pBias ? *cfg.pBias : pBias;
    r.seed = spec.seed;
}

bench::RunResult failedRun(const std::string &status)
{
    bench::RunResult r;
    r.status = status;
    r.timeFirst = r.costFirst = r.costFinal = kNaN;
    r.planningTime = kNaN;
    return r;
}

/// The child process of one run: writes its row to \a file and exits (never returns).
[[noreturn]] void childRun(const bench::Study &study, const bench::RunSpec &spec, const io::Scene &scene,
                           const io::Provenance &origin, const std::string &file)
{
    int code = 0;
    bench::RunResult r;
    try
    {
        r = runOne(study, spec, scene);
    }
    catch (const std::exception &e)
    {
        std::string msg = e.what();
        std::replace(msg.begin(), msg.end(), '\n', ' ');
        r = failedRun("error: " + msg);
        const bool badInput = dynamic_cast<const io::SceneError *>(&e) != nullptr ||
                              dynamic_cast<const std::invalid_argument *>(&e) != nullptr;
        code = badInput ? 2 : 1;
        std::cerr << "gbt: error in run " << spec.index << ": " << msg << '\n';
    }
    identify(r, study, spec, scene.planner.samplingBias, origin);
    r.costAt.resize(study.costTimes.size(), kNaN);
    {
        std::ofstream out(file);
        out << bench::csvRow(study, r) << '\n';
    }
    std::cerr.flush();
    _exit(code);
}

/// Writes every output of a study to \a dir; unless \a quiet, prints the study's speed-ups (stdout).
void writeOutputs(const std::string &dir, const bench::Study &study, std::vector<bench::RunResult> results, bool quiet)
{
    std::sort(results.begin(), results.end(),
              [](const bench::RunResult &a, const bench::RunResult &b) { return a.index < b.index; });
    fs::create_directories(dir);
    {
        std::ofstream out(fs::path(dir) / "study.yaml");
        out << bench::emitStudy(study);
    }
    bench::writeRunsCsv((fs::path(dir) / "runs.csv").string(), study, results);
    bench::writeTable((fs::path(dir) / "table.md").string(), study, results);
    std::vector<std::string> written{"study.yaml", "runs.csv", "table.md"};
    if (bench::writePbiasTable((fs::path(dir) / "pbias.md").string(), study, results))
        written.emplace_back("pbias.md");
    for (const std::string &p : bench::writeOmplLogs(dir, study, results))
        written.push_back(fs::path(p).filename().string());
    for (const std::string &p : bench::writeCostPlots(dir, study, results))
        written.push_back(fs::path(p).filename().string());
    std::cerr << "gbt: wrote " << results.size() << " runs to " << dir << ":";
    for (const std::string &w : written)
        std::cerr << ' ' << w;
    std::cerr << '\n';
    if (!quiet)
        for (const bench::SpeedUp &s : bench::speedUps(study, results))
            std::cout << bench::speedUpLine(s) << '\n';
}

std::pair<unsigned, unsigned> parseShard(const std::string &text)
{
    const auto slash = text.find('/');
    unsigned i = 0, n = 0;
    try
    {
        if (slash == std::string::npos)
            throw std::invalid_argument("no slash");
        std::size_t a = 0, b = 0;
        const unsigned long li = std::stoul(text.substr(0, slash), &a);
        const unsigned long ln = std::stoul(text.substr(slash + 1), &b);
        if (a != slash || b != text.size() - slash - 1)
            throw std::invalid_argument("trailing characters");
        i = static_cast<unsigned>(li);
        n = static_cast<unsigned>(ln);
    }
    catch (const std::exception &)
    {
        throw std::invalid_argument("--shard: expected i/N (e.g. 0/4), got '" + text + "'");
    }
    if (n == 0 || i >= n)
        throw std::invalid_argument("--shard: need 0 <= i < N, got '" + text + "'");
    return {i, n};
}

int runMerge(const BenchArgs &args)
{
    if (args.outDir.empty())
        throw std::invalid_argument("--out-dir: required with --merge");
    requireWritableDir("--out-dir", args.outDir);
    std::optional<bench::Study> study;
    std::string studyText;
    std::map<std::size_t, bench::RunResult> byIndex;
    std::size_t duplicates = 0;
    for (const std::string &dir : args.merge)
    {
        const std::string file = (fs::path(dir) / "study.yaml").string();
        const bench::Study s = bench::loadStudy(file);
        const std::string text = bench::emitStudy(s);
        if (!study)
        {
            study = s;
            studyText = text;
        }
        else if (text != studyText)
            throw std::invalid_argument(file + ": a different study than " + args.merge.front() +
                                        "/study.yaml (shards must come from the same study and overrides)");
        const std::vector<bench::RunSpec> specs = bench::enumerateRuns(s);
        for (bench::RunResult &r : bench::readRunsCsv((fs::path(dir) / "runs.csv").string(), s))
        {
            if (r.index >= specs.size() || s.scenes[specs[r.index].scene].name != r.scene ||
                s.configs[specs[r.index].config].label != r.config || specs[r.index].seed != r.seed)
                throw std::invalid_argument(dir + "/runs.csv: run " + std::to_string(r.index) +
                                            " does not match the study's run order");
            if (!byIndex.emplace(r.index, r).second)
                ++duplicates;
        }
    }
    std::vector<bench::RunResult> results;
    for (auto &kv : byIndex)
        results.push_back(kv.second);
    const std::size_t total = bench::enumerateRuns(*study).size();
    std::cerr << "gbt: merged " << results.size() << " of " << total << " runs from " << args.merge.size()
              << " directories" << (duplicates ? " (" + std::to_string(duplicates) + " duplicates ignored)" : "")
              << '\n';
    writeOutputs(args.outDir, *study, results, args.quiet);
    return results.size() == total ? kSolved : kFailure;
}

int runBench(const BenchArgs &args)
{
    if (!args.merge.empty())
        return runMerge(args);
    if (args.config.empty())
        throw std::invalid_argument("gbt bench: give a study file (CONFIG.yaml) or --merge DIR...");
    if (args.runsOption->count() > 0 && args.runs == 0)
        throw std::invalid_argument("--runs: must be at least 1");
    if (args.timeOption->count() > 0 && !(args.time > 0.0 && std::isfinite(args.time)))
        throw std::invalid_argument("--time: must be > 0 seconds (got " + std::to_string(args.time) + ")");
    requireWritableDir("--out-dir", args.outDir);
    bench::Study study = bench::loadStudy(args.config);
    if (args.runsOption->count() > 0)
        study.runs = args.runs;
    if (args.timeOption->count() > 0)
    {
        study.time = args.time;
        bench::normaliseCostTimes(study);
    }
    for (std::size_t i = 0; i < study.configs.size(); ++i)
    {
        const std::string key = "configs[" + std::to_string(i) + "]";
        try
        {
            requireKnown(key + ".planner", "planner", study.configs[i].planner, plannerNameList());
            requireKnown(key + ".metric", "metric", study.configs[i].metric, metricNameList());
        }
        catch (const std::invalid_argument &e)
        {
            const std::string what = e.what();
            const auto colon = what.find(": ");
            throw io::SceneError(args.config, what.substr(0, colon), what.substr(colon + 2));
        }
    }
    std::vector<io::Scene> scenes;
    std::vector<io::Provenance> origins;
    for (const bench::StudyScene &s : study.scenes)
    {
        scenes.push_back(io::loadScene(s.file));
        origins.push_back(provenance(scenes.back()));
    }
    // Planner parameters are checked on the planner of the first scene, before any run.
    for (std::size_t i = 0; i < study.configs.size(); ++i)
        if (!study.configs[i].params.empty())
        {
            const std::string key = "configs[" + std::to_string(i) + "].params";
            io::Scene scene = scenes.front();
            scene.planner.name = study.configs[i].planner;
            scene.planner.metric = study.configs[i].metric;
            const auto problem = makeProblem(scene);
            try
            {
                applyPlannerParams(*problem->planner(), study.configs[i].params, key);
            }
            catch (const std::invalid_argument &e)
            {
                throw io::SceneError(args.config, key, std::string(e.what()).substr(key.size() + 2));
            }
        }

    std::vector<bench::RunSpec> runs = bench::enumerateRuns(study);
    if (!args.shard.empty())
    {
        const auto [i, n] = parseShard(args.shard);
        std::vector<bench::RunSpec> mine;
        for (const bench::RunSpec &r : runs)
            if (r.index % n == i)
                mine.push_back(r);
        runs = mine;
    }
    const unsigned threads = args.threads > 0 ? args.threads : std::max(1u, std::thread::hardware_concurrency());
    fs::create_directories(args.outDir);
    std::cerr << "gbt: study '" << study.name << "': " << runs.size() << " runs"
              << (args.shard.empty() ? "" : " (shard " + args.shard + ")") << ", " << seconds(study.time) << " s each, "
              << threads << " at a time (one single-threaded planner per process)\n";

    struct Active
    {
        bench::RunSpec spec;
        std::string file;
        Clock::time_point start;
        std::string started;
    };
    std::map<pid_t, Active> active;
    std::vector<bench::RunResult> results;
    std::size_t next = 0;
    bool badInput = false, failed = false;
    while (next < runs.size() || !active.empty())
    {
        while (active.size() < threads && next < runs.size())
        {
            const bench::RunSpec spec = runs[next++];
            const std::string file = (fs::path(args.outDir) / (".run-" + std::to_string(spec.index) + ".csv")).string();
            fs::remove(file);
            std::cout.flush();
            std::cerr.flush();
            const pid_t pid = fork();
            if (pid < 0)
                throw std::runtime_error("fork failed");
            if (pid == 0)
                childRun(study, spec, scenes[spec.scene], origins[spec.scene], file);
            active[pid] = {spec, file, Clock::now(), utcNow()};
        }
        int status = 0;
        rusage usage{};
        const pid_t pid = wait4(-1, &status, 0, &usage);
        if (pid < 0)
        {
            if (errno == EINTR)
                continue;
            throw std::runtime_error("wait4 failed");
        }
        const auto it = active.find(pid);
        if (it == active.end())
            continue;
        const Active a = it->second;
        active.erase(it);
        bench::RunResult r;
        bool ok = false;
        {
            std::ifstream in(a.file);
            std::string line;
            if (in && std::getline(in, line))
            {
                try
                {
                    r = bench::parseCsvRow(study, line);
                    ok = true;
                }
                catch (const std::exception &)
                {
                    ok = false;
                }
            }
        }
        if (!ok)
        {
            r = failedRun(WIFSIGNALED(status) ? "crash (signal " + std::to_string(WTERMSIG(status)) + ")" : "crash");
            identify(r, study, a.spec, scenes[a.spec.scene].planner.samplingBias, origins[a.spec.scene]);
            r.costAt.assign(study.costTimes.size(), kNaN);
        }
        r.started = a.started;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 2)
            badInput = true;
        else if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
            failed = true;
        r.wallTime = std::chrono::duration<double>(Clock::now() - a.start).count();
        r.memoryMb = static_cast<double>(usage.ru_maxrss) / 1024.0;
        fs::remove(a.file);
        if (!args.quiet)
        {
            std::ostringstream line;
            line << "gbt: [" << results.size() + 1 << "/" << runs.size() << "] " << r.scene << " | " << r.config
                 << " | seed " << r.seed << ": "
                 << (r.status == "exact"         ? solvedText(true, true)
                     : r.status == "approximate" ? solvedText(false, true)
                     : r.status == "timeout"     ? solvedText(false, false)
                                                 : r.status);
            if (r.solved)
                line << ", first " << seconds(r.timeFirst) << " s (cost " << r.costFirst << "), final cost "
                     << r.costFinal;
            line << ", " << r.iterations << " iterations, tree " << r.treeSize;
            std::cerr << line.str() << '\n';
        }
        results.push_back(r);
    }
    writeOutputs(args.outDir, study, results, args.quiet);
    if (badInput)
        return kBadInput;
    return failed ? kFailure : kSolved;
}
} // namespace

Command addBenchCommand(CLI::App &app)
{
    auto args = std::make_shared<BenchArgs>();
    CLI::App *bench = app.add_subcommand(
        "bench", "Run a benchmark study (scenes x planner configurations x seeds) or merge sharded studies");
    bench->add_option("config", args->config, "Study file (YAML), e.g. examples/bench/quick.yaml");
    bench->add_option("--out-dir", args->outDir,
                      "Output directory (runs.csv, table.md, <scene>.log, cost_<scene>.svg)");
    bench->add_option("--threads", args->threads, "Runs at a time (default: one per logical core)");
    bench->add_option("--shard", args->shard, "Run only shard i of N (i/N, 0-based: runs with index % N == i)");
    args->runsOption =
        bench->add_option("--runs", args->runs, "Override the study's runs per scene and configuration (>= 1)");
    args->timeOption = bench->add_option("--time", args->time, "Override the study's time limit per run (s, > 0)");
    bench->add_option("--merge", args->merge, "Merge these study output directories into --out-dir instead of running")
        ->expected(1, -1);
    bench->add_flag("-q,--quiet", args->quiet, "No per-run progress lines, no speed-up lines at the end");
    return {bench, [args] { return runBench(*args); }};
}
} // namespace gbt::cli
