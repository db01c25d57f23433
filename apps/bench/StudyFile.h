/// \file StudyFile.h
/// \brief The `gbt bench` study file (YAML, docs/bench-format.md) and the runs it expands to.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gbt::cli::bench
{
/// \brief A scene of the study.
struct StudyScene
{
    /// \brief Name used in tables and file names (default: the scene file's stem).
    std::string name;
    /// \brief Scene file (absolute after parsing; relative paths are resolved against the study file).
    std::string file;
    /// \brief Table group (e.g. "2D system"); scenes of one group share a table. Default "".
    std::string group;
};

/// \brief A planner configuration of the study.
struct StudyConfig
{
    /// \brief Label in tables and plots (unique in the study).
    std::string label;
    /// \brief Planner name (planning::plannerNames()).
    std::string planner{"sst"};
    /// \brief Belief metric ("wasserstein" or "euclidean").
    std::string metric{"wasserstein"};
    /// \brief Covariance sampling bias p_bias; unset: the scene's own value.
    std::optional<double> pBias;
    /// \brief Parameters of the planner's OMPL ParamSet (key params: a map name: value), in file order.
    std::vector<std::pair<std::string, std::string>> params;
};

/// \brief A speed-up to report: the median time to the first solution of a baseline configuration
/// over that of another configuration, on one scene or on every scene.
struct StudyRatio
{
    /// \brief Scene name (StudyScene::name); empty: every scene of the study.
    std::string scene;
    /// \brief Label of the baseline configuration (the numerator).
    std::string baseline;
    /// \brief Label of the configuration compared with it (the denominator).
    std::string config;
};

/// \brief A study: every scene x configuration x seed is one independent run.
struct Study
{
    /// \brief Study name (the OMPL log's experiment name prefix).
    std::string name{"study"};
    /// \brief Planning time limit per run (s). Default 10.
    double time{10.0};
    /// \brief Runs per scene and configuration. Default 10.
    unsigned runs{10};
    /// \brief Seed of the first run; run r uses firstSeed + r (the same seeds for every scene and
    /// configuration). Default 1; must be >= 1.
    std::uint32_t firstSeed{1};
    /// \brief If > 0, each run also stops after this many planner iterations (repeatable runs).
    unsigned long long maxIterations{0};
    /// \brief Times (s) at which the best cost is reported (cost_at_T columns); the time limit
    /// is always included. Sorted, unique.
    std::vector<double> costTimes;
    /// \brief Sampling period (s) of the OMPL log's progress properties. Default 0.1.
    double progressPeriod{0.1};
    /// \brief The scenes.
    std::vector<StudyScene> scenes;
    /// \brief The planner configurations (a list of p_bias values in the file expands to one
    /// configuration per value).
    std::vector<StudyConfig> configs;
    /// \brief The speed-ups reported in table.md and at the end of the study, in file order.
    std::vector<StudyRatio> ratios;
};

/// \brief Parses a study from YAML text; \a origin names it in errors, \a baseDir resolves
/// relative scene paths. \throws io::SceneError naming the key on any problem.
Study parseStudy(const std::string &yamlText, const std::string &origin, const std::string &baseDir);
/// \brief Loads a study file. \throws io::SceneError (unreadable file, bad key).
Study loadStudy(const std::string &path);
/// \brief The study as YAML with every default filled in and absolute scene paths (parseStudy()
/// reads it back to the same study); written as study.yaml next to the results.
std::string emitStudy(const Study &study);
/// \brief Applies the time limit and makes costTimes sorted, unique, within (0, time] and
/// containing the time limit.
void normaliseCostTimes(Study &study);

/// \brief One run of the study.
struct RunSpec
{
    /// \brief Position in the study's run order (scene-major, then configuration, then seed).
    std::size_t index{0};
    /// \brief Index into Study::scenes.
    std::size_t scene{0};
    /// \brief Index into Study::configs.
    std::size_t config{0};
    /// \brief OMPL seed of the run.
    std::uint32_t seed{1};
};

/// \brief Every run of the study in run order.
std::vector<RunSpec> enumerateRuns(const Study &study);
} // namespace gbt::cli::bench
