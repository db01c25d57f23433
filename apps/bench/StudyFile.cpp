// The `gbt bench` study file: parsing (every key checked), emitting, run enumeration.
#include "bench/StudyFile.h"

#include "bench/Text.h"
#include "gbt/io/Scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <yaml-cpp/yaml.h>

namespace gbt::cli::bench
{
namespace
{
namespace fs = std::filesystem;

/// Reads a scalar of type T at \a key, or throws a SceneError naming it.
template <typename T>
T scalar(const YAML::Node &node, const std::string &origin, const std::string &key, const char *what)
{
    if (!node.IsScalar())
        throw io::SceneError(origin, key, std::string("expected ") + what);
    try
    {
        return node.as<T>();
    }
    catch (const YAML::Exception &)
    {
        throw io::SceneError(origin, key, std::string("expected ") + what + ", got '" + node.Scalar() + "'");
    }
}

double finiteNumber(const YAML::Node &node, const std::string &origin, const std::string &key)
{
    const double v = scalar<double>(node, origin, key, "a number");
    if (!std::isfinite(v))
        throw io::SceneError(origin, key, "must be finite");
    return v;
}

void checkKeys(const YAML::Node &map, const std::set<std::string> &allowed, const std::string &origin,
               const std::string &prefix)
{
    for (const auto &kv : map)
    {
        const std::string k = kv.first.as<std::string>();
        if (allowed.count(k) == 0)
            throw io::SceneError(origin, prefix.empty() ? k : prefix + "." + k, "unknown key");
    }
}

/// The names of \a items (by \a name) separated by ", ", for "known: ..." in errors.
template <typename T, typename Name> std::string nameList(const std::vector<T> &items, Name name)
{
    std::string out;
    for (const T &item : items)
        out += (out.empty() ? "" : ", ") + name(item);
    return out;
}

/// Parses the study's `ratios` (if \a node is defined) against its scenes and configurations.
void parseRatios(const YAML::Node &node, const std::string &origin, Study &study)
{
    if (!node)
        return;
    if (!node.IsSequence())
        throw io::SceneError(origin, "ratios", "expected a list of maps with scene, baseline, config");
    for (std::size_t i = 0; i < node.size(); ++i)
    {
        const std::string key = "ratios[" + std::to_string(i) + "]";
        const YAML::Node n = node[i];
        if (!n.IsMap())
            throw io::SceneError(origin, key, "expected a map with scene, baseline, config");
        checkKeys(n, {"scene", "baseline", "config"}, origin, key);
        StudyRatio ratio;
        if (n["scene"])
        {
            ratio.scene = scalar<std::string>(n["scene"], origin, key + ".scene", "a scene name");
            const bool known = std::any_of(study.scenes.begin(), study.scenes.end(),
                                           [&](const StudyScene &s) { return s.name == ratio.scene; });
            if (!known)
                throw io::SceneError(origin, key + ".scene",
                                     "unknown scene '" + ratio.scene + "' (scenes: " +
                                         nameList(study.scenes, [](const StudyScene &s) { return s.name; }) + ")");
        }
        const std::pair<const char *, std::string *> labels[] = {{"baseline", &ratio.baseline},
                                                                 {"config", &ratio.config}};
        for (const auto &entry : labels)
        {
            // Not a structured binding: C++17 lambdas (clang) cannot capture one.
            const char *field = entry.first;
            std::string *const label = entry.second;
            const std::string k = key + "." + field;
            if (!n[field])
                throw io::SceneError(origin, k, "missing (a configuration label)");
            *label = scalar<std::string>(n[field], origin, k, "a configuration label");
            const bool known = std::any_of(study.configs.begin(), study.configs.end(),
                                           [&](const StudyConfig &c) { return c.label == *label; });
            if (!known)
                throw io::SceneError(origin, k,
                                     "unknown configuration label '" + *label + "' (labels: " +
                                         nameList(study.configs, [](const StudyConfig &c) { return c.label; }) + ")");
        }
        if (ratio.baseline == ratio.config)
            throw io::SceneError(origin, key + ".config", "the same configuration as the baseline");
        study.ratios.push_back(ratio);
    }
}
} // namespace

void normaliseCostTimes(Study &study)
{
    std::vector<double> t;
    for (double x : study.costTimes)
        if (x > 0.0 && x < study.time)
            t.push_back(x);
    t.push_back(study.time);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    study.costTimes = t;
}

Study parseStudy(const std::string &yamlText, const std::string &origin, const std::string &baseDir)
{
    YAML::Node root;
    try
    {
        root = YAML::Load(yamlText);
    }
    catch (const YAML::Exception &e)
    {
        throw io::SceneError(origin, "", std::string("YAML syntax error: ") + e.what());
    }
    if (!root.IsMap())
        throw io::SceneError(origin, "", "a study file is a YAML map");
    checkKeys(root,
              {"name", "time", "runs", "first_seed", "max_iterations", "cost_times", "progress_period", "scenes",
               "configs", "ratios"},
              origin, "");
    Study study;
    if (root["name"])
        study.name = scalar<std::string>(root["name"], origin, "name", "a string");
    if (root["time"])
    {
        study.time = finiteNumber(root["time"], origin, "time");
        if (study.time <= 0.0)
            throw io::SceneError(origin, "time", "must be > 0 seconds");
    }
    if (root["runs"])
    {
        const long long runs = scalar<long long>(root["runs"], origin, "runs", "an integer");
        if (runs < 1 || runs > 1000000)
            throw io::SceneError(origin, "runs", "must be in [1, 1000000]");
        study.runs = static_cast<unsigned>(runs);
    }
    if (root["first_seed"])
    {
        const long long seed = scalar<long long>(root["first_seed"], origin, "first_seed", "an integer");
        if (seed < 1 || seed > 4000000000LL)
            throw io::SceneError(origin, "first_seed", "must be in [1, 4e9] (OMPL treats seed 0 as 'random')");
        study.firstSeed = static_cast<std::uint32_t>(seed);
    }
    if (root["max_iterations"])
    {
        const long long it = scalar<long long>(root["max_iterations"], origin, "max_iterations", "an integer");
        if (it < 0)
            throw io::SceneError(origin, "max_iterations", "must be >= 0 (0: no limit)");
        study.maxIterations = static_cast<unsigned long long>(it);
    }
    if (root["progress_period"])
    {
        study.progressPeriod = finiteNumber(root["progress_period"], origin, "progress_period");
        if (study.progressPeriod <= 0.0)
            throw io::SceneError(origin, "progress_period", "must be > 0 seconds");
    }
    if (root["cost_times"])
    {
        const YAML::Node ct = root["cost_times"];
        if (!ct.IsSequence())
            throw io::SceneError(origin, "cost_times", "expected a list of seconds");
        for (std::size_t i = 0; i < ct.size(); ++i)
        {
            const std::string key = "cost_times[" + std::to_string(i) + "]";
            const double t = finiteNumber(ct[i], origin, key);
            if (t <= 0.0 || t > study.time)
                throw io::SceneError(origin, key, "must be in (0, time]");
            study.costTimes.push_back(t);
        }
    }
    normaliseCostTimes(study);

    const YAML::Node scenes = root["scenes"];
    if (!scenes || !scenes.IsSequence() || scenes.size() == 0)
        throw io::SceneError(origin, "scenes", "expected a non-empty list of scenes");
    for (std::size_t i = 0; i < scenes.size(); ++i)
    {
        const std::string key = "scenes[" + std::to_string(i) + "]";
        StudyScene s;
        const YAML::Node n = scenes[i];
        if (n.IsScalar())
            s.file = n.Scalar();
        else if (n.IsMap())
        {
            checkKeys(n, {"file", "name", "group"}, origin, key);
            if (!n["file"])
                throw io::SceneError(origin, key + ".file", "missing (the scene file)");
            s.file = scalar<std::string>(n["file"], origin, key + ".file", "a file path");
            if (n["name"])
                s.name = scalar<std::string>(n["name"], origin, key + ".name", "a string");
            if (n["group"])
                s.group = scalar<std::string>(n["group"], origin, key + ".group", "a string");
        }
        else
            throw io::SceneError(origin, key, "expected a scene file path or a map with file, name, group");
        if (s.file.empty())
            throw io::SceneError(origin, key + ".file", "empty path");
        if (fs::path(s.file).is_relative())
            s.file = (fs::path(baseDir) / s.file).lexically_normal().string();
        if (s.name.empty())
            s.name = fs::path(s.file).stem().string();
        for (const StudyScene &other : study.scenes)
            if (other.name == s.name)
                throw io::SceneError(origin, key + ".name", "duplicate scene name '" + s.name + "'");
        study.scenes.push_back(s);
    }

    const YAML::Node configs = root["configs"];
    if (!configs || !configs.IsSequence() || configs.size() == 0)
        throw io::SceneError(origin, "configs", "expected a non-empty list of planner configurations");
    for (std::size_t i = 0; i < configs.size(); ++i)
    {
        const std::string key = "configs[" + std::to_string(i) + "]";
        const YAML::Node n = configs[i];
        if (!n.IsMap())
            throw io::SceneError(origin, key, "expected a map with planner, metric, p_bias, label");
        checkKeys(n, {"label", "planner", "metric", "p_bias", "params"}, origin, key);
        StudyConfig c;
        if (n["planner"])
            c.planner = scalar<std::string>(n["planner"], origin, key + ".planner", "a planner name");
        if (n["metric"])
            c.metric = scalar<std::string>(n["metric"], origin, key + ".metric", "a metric name");
        if (n["params"])
        {
            const YAML::Node p = n["params"];
            if (!p.IsMap())
                throw io::SceneError(origin, key + ".params", "expected a map of planner parameters (name: value)");
            for (const auto &kv : p)
            {
                const std::string name = kv.first.as<std::string>();
                c.params.emplace_back(name, scalar<std::string>(kv.second, origin, key + ".params." + name, "a value"));
            }
        }
        std::vector<std::optional<double>> biases;
        bool list = false;
        if (n["p_bias"])
        {
            const YAML::Node p = n["p_bias"];
            std::vector<std::pair<YAML::Node, std::string>> items;
            if (p.IsSequence())
            {
                list = true;
                if (p.size() == 0)
                    throw io::SceneError(origin, key + ".p_bias", "empty list");
                for (std::size_t j = 0; j < p.size(); ++j)
                    items.emplace_back(p[j], key + ".p_bias[" + std::to_string(j) + "]");
            }
            else
                items.emplace_back(p, key + ".p_bias");
            for (const auto &[node, k] : items)
            {
                const double v = finiteNumber(node, origin, k);
                if (v < 0.0 || v > 1.0)
                    throw io::SceneError(origin, k, "must be in [0, 1]");
                biases.emplace_back(v);
            }
        }
        else
            biases.emplace_back(std::nullopt);
        std::string label;
        if (n["label"])
            label = scalar<std::string>(n["label"], origin, key + ".label", "a string");
        if (label.empty())
            label = c.planner + " (" + c.metric +
                    (biases.front() && !list ? ", p_bias " + pBiasText(*biases.front()) : "") + ")";
        for (const auto &b : biases)
        {
            StudyConfig e = c;
            e.pBias = b;
            e.label = list ? label + " p_bias " + pBiasText(*b) : label;
            for (const StudyConfig &other : study.configs)
                if (other.label == e.label)
                    throw io::SceneError(origin, key + ".label", "duplicate configuration label '" + e.label + "'");
            study.configs.push_back(e);
        }
    }
    parseRatios(root["ratios"], origin, study);
    return study;
}

Study loadStudy(const std::string &path)
{
    std::ifstream in(path);
    if (!in)
        throw io::SceneError(path, "", "cannot read the study file");
    std::stringstream text;
    text << in.rdbuf();
    const fs::path base = fs::absolute(fs::path(path)).parent_path();
    return parseStudy(text.str(), path, base.string());
}

std::string emitStudy(const Study &study)
{
    YAML::Emitter out;
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << study.name;
    out << YAML::Key << "time" << YAML::Value << formatNumber(study.time, 17);
    out << YAML::Key << "runs" << YAML::Value << study.runs;
    out << YAML::Key << "first_seed" << YAML::Value << study.firstSeed;
    out << YAML::Key << "max_iterations" << YAML::Value << study.maxIterations;
    out << YAML::Key << "progress_period" << YAML::Value << formatNumber(study.progressPeriod, 17);
    out << YAML::Key << "cost_times" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double t : study.costTimes)
        out << formatNumber(t, 17);
    out << YAML::EndSeq;
    out << YAML::Key << "scenes" << YAML::Value << YAML::BeginSeq;
    for (const StudyScene &s : study.scenes)
        out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name << YAML::Key << "file" << YAML::Value
            << fs::absolute(s.file).string() << YAML::Key << "group" << YAML::Value << s.group << YAML::EndMap;
    out << YAML::EndSeq;
    out << YAML::Key << "configs" << YAML::Value << YAML::BeginSeq;
    for (const StudyConfig &c : study.configs)
    {
        out << YAML::BeginMap << YAML::Key << "label" << YAML::Value << c.label << YAML::Key << "planner" << YAML::Value
            << c.planner << YAML::Key << "metric" << YAML::Value << c.metric;
        if (c.pBias)
            out << YAML::Key << "p_bias" << YAML::Value << formatNumber(*c.pBias, 17);
        if (!c.params.empty())
        {
            out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
            for (const auto &[name, value] : c.params)
                out << YAML::Key << name << YAML::Value << value;
            out << YAML::EndMap;
        }
        out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    out << YAML::Key << "ratios" << YAML::Value << YAML::BeginSeq;
    for (const StudyRatio &r : study.ratios)
    {
        out << YAML::BeginMap;
        if (!r.scene.empty())
            out << YAML::Key << "scene" << YAML::Value << r.scene;
        out << YAML::Key << "baseline" << YAML::Value << r.baseline << YAML::Key << "config" << YAML::Value << r.config
            << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
    return std::string(out.c_str()) + "\n";
}

std::vector<RunSpec> enumerateRuns(const Study &study)
{
    std::vector<RunSpec> runs;
    for (std::size_t s = 0; s < study.scenes.size(); ++s)
        for (std::size_t c = 0; c < study.configs.size(); ++c)
            for (unsigned r = 0; r < study.runs; ++r)
                runs.push_back({runs.size(), s, c, study.firstSeed + r});
    return runs;
}
} // namespace gbt::cli::bench
