/// \file CliSupport.h
/// \brief What the subcommands share: the provenance of this build, the lists of known names,
/// validation of option values before any work, planner parameters (--param) and time formatting.
#pragma once

#include "gbt/io/Provenance.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"

#include <memory>
#include <ompl/base/Planner.h>
#include <string>
#include <utility>
#include <vector>

namespace gbt::cli
{
/// \brief gbt's version ("0.1.0").
std::string gbtVersion();
/// \brief The git revision this gbt was built from ("unknown" outside a git checkout).
std::string gitRevision();
/// \brief The provenance of a result of this gbt on \a scene (io::sceneProvenance()).
io::Provenance provenance(const io::Scene &scene);

/// \brief The planner names (planning::plannerNames()).
const std::vector<std::string> &plannerNameList();
/// \brief The metric names belief::makeMetric() accepts (aliases w2 and l2 included).
const std::vector<std::string> &metricNameList();
/// \brief The checker names of the scene key chance.checker.
const std::vector<std::string> &checkerNameList();
/// \brief "a, b, c".
std::string joinNames(const std::vector<std::string> &names);

/// \brief Throws std::invalid_argument "OPTION: unknown KIND 'v' (known: ...)" unless \a value is in \a names.
void requireKnown(const std::string &option, const std::string &kind, const std::string &value,
                  const std::vector<std::string> &names);
/// \brief Throws std::invalid_argument naming \a option and \a path unless \a path can be opened
/// for writing: an existing file is opened without truncating it, a new one is created and
/// removed again (so a folder that refuses new files, such as /proc, is found before any work).
void requireWritable(const std::string &option, const std::string &path);
/// \brief Like requireWritable() for an output folder: the folder (and its missing ancestors) is
/// created and a file written in it, then whatever the test created is removed again.
void requireWritableDir(const std::string &option, const std::string &path);

/// \brief Compares the scene hash a plan records with the hash of \a scene's file. If they differ,
/// throws std::invalid_argument naming both hashes and both paths, unless \a force, which prints
/// a warning instead. A plan that records no hash (written before plans had provenance, or by
/// library code without one) gets a warning and passes.
void checkPlanScene(const io::Provenance &plan, const std::string &planPath, const io::Scene &scene, bool force);

/// \brief The planning problem of \a scene (io::problemDescription()). A planning::SetupError is
/// reported as io::SceneError at its key of the scene file (exit 2, as every scene error).
std::unique_ptr<planning::BeliefProblem> makeProblem(const io::Scene &scene);

/// \brief A planner parameter: a name of the planner's OMPL ParamSet and its value.
using PlannerParam = std::pair<std::string, std::string>;
/// \brief Parses "name=value" items (--param). \throws std::invalid_argument naming the item.
std::vector<PlannerParam> parsePlannerParams(const std::vector<std::string> &items);
/// \brief Sets each parameter on \a planner (planning::setPlannerParam(): checked against its declared
/// range). \throws std::invalid_argument naming \a origin and the parameter for an unknown name
/// (listing the planner's parameters) or a value outside the parameter's range.
void applyPlannerParams(ompl::base::Planner &planner, const std::vector<PlannerParam> &params,
                        const std::string &origin);
/// \brief The planner's parameters and those of its space information (as OMPL's Benchmark
/// records them), by name.
std::vector<PlannerParam> plannerParams(const ompl::base::Planner &planner);

/// \brief Seconds at fixed precision ("%.3f"), as every time the CLI prints.
std::string seconds(double s);
/// \brief The one meaning of "solved" in gbt's output: an exact solution, verified, within the
/// chance constraint; "solved", "not solved (approximate path only)" or "not solved (no path)".
std::string solvedText(bool exact, bool anyPath);
} // namespace gbt::cli
