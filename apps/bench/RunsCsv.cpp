// runs.csv: one row per run of a study (RFC 4180 quoting).
#include "bench/RunsCsv.h"

#include "bench/Text.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gbt::cli::bench
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// RFC 4180 quoting for a CSV field.
std::string csvField(const std::string &s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
    {
        if (c == '"')
            q += '"';
        q += c;
    }
    return q + '"';
}

std::vector<std::string> splitCsv(const std::string &line)
{
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i)
    {
        const char c = line[i];
        if (quoted)
        {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
            {
                cur += '"';
                ++i;
            }
            else if (c == '"')
                quoted = false;
            else
                cur += c;
        }
        else if (c == '"')
            quoted = true;
        else if (c == ',')
        {
            out.push_back(cur);
            cur.clear();
        }
        else
            cur += c;
    }
    out.push_back(cur);
    return out;
}
} // namespace

double costAtTime(const std::vector<std::pair<double, double>> &history, double t)
{
    double best = kNaN;
    for (const auto &[time, cost] : history)
        if (time <= t + 1e-9 && (std::isnan(best) || cost < best))
            best = cost;
    return best;
}

std::string csvHeader(const Study &study)
{
    std::string h = "index,scene,group,config,planner,metric,p_bias,seed,solved,status,time_first,cost_first";
    for (double t : study.costTimes)
        h += ",cost_at_" + timeLabel(t);
    h += ",cost_final,iterations,tree_size,planning_time,wall_time,memory_mb,cost_history,started,scene_file,"
         "scene_hash,dt,state_layout,gbt_version,git_revision,planner_params";
    return h;
}

std::string csvRow(const Study &study, const RunResult &r)
{
    std::ostringstream o;
    o << r.index << ',' << csvField(r.scene) << ',' << csvField(r.group) << ',' << csvField(r.config) << ','
      << csvField(r.planner) << ',' << csvField(r.metric) << ',' << pBiasText(r.pBias) << ',' << r.seed << ','
      << (r.solved ? 1 : 0) << ',' << csvField(r.status) << ',' << formatNumber(r.timeFirst) << ','
      << formatNumber(r.costFirst);
    for (std::size_t i = 0; i < study.costTimes.size(); ++i)
        o << ',' << formatNumber(i < r.costAt.size() ? r.costAt[i] : kNaN);
    o << ',' << formatNumber(r.costFinal) << ',' << r.iterations << ',' << r.treeSize << ','
      << formatNumber(r.planningTime) << ',' << formatNumber(r.wallTime) << ',' << formatNumber(r.memoryMb, 6) << ',';
    for (std::size_t i = 0; i < r.history.size(); ++i)
        o << (i ? "|" : "") << formatNumber(r.history[i].first) << ':' << formatNumber(r.history[i].second);
    const io::Provenance &p = r.provenance;
    std::string layout, params;
    for (const std::string &name : p.stateLayout)
        layout += (layout.empty() ? "" : " ") + name;
    for (const auto &[name, value] : r.plannerParams)
        params += (params.empty() ? "" : "|") + name + "=" + value;
    o << ',' << r.started << ',' << csvField(p.scenePath) << ',' << p.sceneHash << ',' << formatNumber(p.dt) << ','
      << layout << ',' << csvField(p.gbtVersion) << ',' << csvField(p.gitRevision) << ',' << csvField(params);
    return o.str();
}

RunResult parseCsvRow(const Study &study, const std::string &line)
{
    const std::vector<std::string> f = splitCsv(line);
    const std::size_t expected = 27 + study.costTimes.size();
    if (f.size() != expected)
        throw std::invalid_argument("expected " + std::to_string(expected) + " columns, got " +
                                    std::to_string(f.size()));
    std::size_t k = 0;
    auto number = [&](const char *name)
    {
        const std::string &s = f[k++];
        if (s.empty())
            return kNaN;
        std::size_t used = 0;
        double v = kNaN;
        try
        {
            v = std::stod(s, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (used != s.size())
            throw std::invalid_argument(std::string("column ") + name + ": not a number: '" + s + "'");
        return v;
    };
    auto integer = [&](const char *name)
    {
        const double v = number(name);
        if (std::isnan(v) || v < 0.0 || v != std::floor(v))
            throw std::invalid_argument(std::string("column ") + name + ": not a non-negative integer");
        return static_cast<unsigned long long>(v);
    };
    RunResult r;
    r.index = static_cast<std::size_t>(integer("index"));
    r.scene = f[k++];
    r.group = f[k++];
    r.config = f[k++];
    r.planner = f[k++];
    r.metric = f[k++];
    r.pBias = number("p_bias");
    r.seed = static_cast<std::uint32_t>(integer("seed"));
    r.solved = integer("solved") != 0;
    r.status = f[k++];
    r.timeFirst = number("time_first");
    r.costFirst = number("cost_first");
    for (std::size_t i = 0; i < study.costTimes.size(); ++i)
        r.costAt.push_back(number("cost_at"));
    r.costFinal = number("cost_final");
    r.iterations = integer("iterations");
    r.treeSize = integer("tree_size");
    r.planningTime = number("planning_time");
    r.wallTime = number("wall_time");
    r.memoryMb = number("memory_mb");
    std::stringstream hist(f[k++]);
    std::string item;
    while (std::getline(hist, item, '|'))
    {
        const auto colon = item.find(':');
        if (colon == std::string::npos)
            throw std::invalid_argument("column cost_history: expected time:cost pairs");
        r.history.emplace_back(std::stod(item.substr(0, colon)), std::stod(item.substr(colon + 1)));
    }
    r.started = f[k++];
    r.provenance.scenePath = f[k++];
    r.provenance.sceneHash = f[k++];
    r.provenance.dt = number("dt");
    std::stringstream layout(f[k++]);
    for (std::string name; layout >> name;)
        r.provenance.stateLayout.push_back(name);
    r.provenance.gbtVersion = f[k++];
    r.provenance.gitRevision = f[k++];
    std::stringstream params(f[k++]);
    while (std::getline(params, item, '|'))
    {
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw std::invalid_argument("column planner_params: expected name=value pairs");
        r.plannerParams.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    return r;
}

void writeRunsCsv(const std::string &path, const Study &study, const std::vector<RunResult> &results)
{
    std::ostringstream o;
    o << csvHeader(study) << '\n';
    for (const RunResult &r : results)
        o << csvRow(study, r) << '\n';
    writeFile(path, o.str());
}

std::vector<RunResult> readRunsCsv(const std::string &path, const Study &study)
{
    std::ifstream in(path);
    if (!in)
        throw std::invalid_argument("cannot read '" + path + "'");
    std::string line;
    if (!std::getline(in, line) || line != csvHeader(study))
        throw std::invalid_argument(path + ": line 1: the header does not match the study");
    std::vector<RunResult> out;
    unsigned lineNo = 1;
    while (std::getline(in, line))
    {
        ++lineNo;
        if (line.empty())
            continue;
        try
        {
            out.push_back(parseCsvRow(study, line));
        }
        catch (const std::exception &e)
        {
            throw std::invalid_argument(path + ": line " + std::to_string(lineNo) + ": " + e.what());
        }
    }
    return out;
}
} // namespace gbt::cli::bench
