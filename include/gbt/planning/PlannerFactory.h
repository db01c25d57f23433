/// \file PlannerFactory.h
/// \brief Belief planners by name: gbt's belief-SST and OMPL's own control planners.
#pragma once

#include "gbt/problem/PlannerSettings.h"

#include <functional>
#include <ompl/base/Planner.h>
#include <ompl/control/SpaceInformation.h>
#include <string>
#include <vector>

namespace gbt::planning
{
/// \brief Settings passed to the planner (each planner uses the ones it has): the problem's
/// planner settings, with their defaults.
using PlannerConfig = problem::PlannerSettings;

/// \brief A planner of the registry (plannerRegistry(): the single list that the scene parser, the
/// CLI help, the studies and the planner tests use) with its factory.
struct PlannerInfo
{
    /// \brief Name used in scene files (planner.name) and on the command line.
    std::string name;
    /// \brief One line for help texts.
    std::string description;
    /// \brief True if it tracks the risk spent along a branch, as path-wise risk (chance.risk: path) needs.
    bool tracksPathRisk{false};
    /// \brief Builds the planner on a space information with the settings it has.
    std::function<ompl::base::PlannerPtr(const ompl::control::SpaceInformationPtr &, const PlannerConfig &)> make;
};

/// \brief Every planner; the first one ("sst") is the default of planner.name.
const std::vector<PlannerInfo> &plannerRegistry();

/// \brief Names accepted by makePlanner(), in the order of plannerRegistry(): "sst"
/// (gbt::planning::BeliefSST), "rrt" (OMPL's oc::RRT), "est", "kpiece1", "pdst" (OMPL's oc::EST,
/// oc::KPIECE1, oc::PDST), "ompl_sst" (OMPL 1.5.2's oc::SST, kept for comparison: its pruning never
/// removes nodes) and "rrbt" (gbt::planning::RRBT, the Rapidly-exploring Random Belief Tree baseline).
const std::vector<std::string> &plannerNames();

/// \brief The belief-A planner of that name on \a si, unmodified except for its settings.
/// \throws std::invalid_argument for an unknown name.
ompl::base::PlannerPtr makePlanner(const std::string &name, const ompl::control::SpaceInformationPtr &si,
                                   const PlannerConfig &config = {});

/// \brief Sets the parameter \a name of \a planner's OMPL ParamSet to \a value, checked against the
/// range the parameter declares: "0,1" takes 0, 1, true or false; "lo:step:hi" or "lo:hi" a finite
/// number in [lo, hi]; another comma list one of its items. The CLI (--param, a study's params:) and
/// the Python module set parameters through it.
/// \throws std::invalid_argument "planner P has no parameter 'n' (its parameters: ...)" or
/// "bad value 'v' for parameter 'n' of planner P (range R)".
void setPlannerParam(ompl::base::Planner &planner, const std::string &name, const std::string &value);
} // namespace gbt::planning
