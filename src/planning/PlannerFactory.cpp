#include "gbt/planning/PlannerFactory.h"

#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/RRBT.h"
#include "gbt/util/Registry.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/util/Console.h>
#include <optional>
#include <stdexcept>

namespace gbt::planning
{
namespace
{
using SiPtr = ompl::control::SpaceInformationPtr;

/// An OMPL control planner with the goal bias set.
template <typename P> ompl::base::PlannerPtr withGoalBias(const SiPtr &si, const PlannerConfig &config)
{
    auto p = std::make_shared<P>(si);
    p->setGoalBias(config.goalBias);
    return p;
}

/// An SST (gbt's or OMPL's) with the goal bias and both radii set.
template <typename P> ompl::base::PlannerPtr sst(const SiPtr &si, const PlannerConfig &config)
{
    auto p = std::make_shared<P>(si);
    p->setGoalBias(config.goalBias);
    p->setSelectionRadius(config.selectionRadius);
    p->setPruningRadius(config.pruningRadius);
    return p;
}

/// The planners, one entry each; the first is the default.
const util::Registry<PlannerInfo> &registry()
{
    static const util::Registry<PlannerInfo> planners(
        {{"sst", "gbt's belief-SST (belief-A, Ho, Sunberg and Lahijanian 2022)", true, sst<BeliefSST>},
         {"rrt", "OMPL's control RRT", false, withGoalBias<ompl::control::RRT>},
         {"est", "OMPL's control EST", false, withGoalBias<ompl::control::EST>},
         {"kpiece1", "OMPL's control KPIECE1", false, withGoalBias<ompl::control::KPIECE1>},
         {"pdst", "OMPL's control PDST", false, withGoalBias<ompl::control::PDST>},
         {"ompl_sst", "OMPL 1.5.2's control SST (its pruning never removes a node; for comparison)", false,
          sst<ompl::control::SST>},
         {"rrbt", "the Rapidly-exploring Random Belief Tree baseline (Bry and Roy 2011)", false, withGoalBias<RRBT>}});
    return planners;
}
} // namespace

const std::vector<PlannerInfo> &plannerRegistry()
{
    return registry().entries();
}

const std::vector<std::string> &plannerNames()
{
    return registry().names();
}

ompl::base::PlannerPtr makePlanner(const std::string &name, const ompl::control::SpaceInformationPtr &si,
                                   const PlannerConfig &config)
{
    return registry().at(name, "planner").make(si, config);
}
namespace
{
/// The items of \a text separated by \a sep.
std::vector<std::string> split(const std::string &text, char sep)
{
    std::vector<std::string> items;
    std::size_t begin = 0;
    for (std::size_t end; (end = text.find(sep, begin)) != std::string::npos; begin = end + 1)
        items.push_back(text.substr(begin, end - begin));
    items.push_back(text.substr(begin));
    return items;
}

/// The finite number \a text is, or nothing.
std::optional<double> finiteNumber(const std::string &text)
{
    char *end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v))
        return std::nullopt;
    return v;
}

/// True if \a value lies in the declared \a range (see setPlannerParam()); \a set receives the value
/// to pass to the ParamSet.
bool inRange(const std::string &range, const std::string &value, std::string &set)
{
    set = value;
    if (range == "0,1")
    {
        if (value != "0" && value != "1" && value != "true" && value != "false")
            return false;
        set = value == "true" || value == "1" ? "1" : "0";
        return true;
    }
    if (range.find(':') != std::string::npos)
    {
        const std::vector<std::string> bounds = split(range, ':');
        const auto v = finiteNumber(value), lo = finiteNumber(bounds.front()), hi = finiteNumber(bounds.back());
        return v && (!lo || *v >= *lo) && (!hi || *v <= *hi);
    }
    if (range.find(',') != std::string::npos)
    {
        const std::vector<std::string> items = split(range, ',');
        return std::find(items.begin(), items.end(), value) != items.end();
    }
    return true;
}
} // namespace

void setPlannerParam(ompl::base::Planner &planner, const std::string &name, const std::string &value)
{
    ompl::base::ParamSet &set = planner.params();
    if (!set.hasParam(name))
    {
        std::vector<std::string> names;
        set.getParamNames(names);
        std::string known;
        for (const auto &n : names)
            known += (known.empty() ? "" : ", ") + n;
        throw std::invalid_argument("planner " + planner.getName() + " has no parameter '" + name +
                                    "' (its parameters: " + (names.empty() ? "none" : known) + ")");
    }
    const std::string range = set[name].getRangeSuggestion();
    std::string text;
    bool ok = inRange(range, value, text);
    if (ok)
    {
        const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE); // the error below says it better than OMPL's warning
        ok = set.setParam(name, text);
        ompl::msg::setLogLevel(level);
    }
    if (!ok)
        throw std::invalid_argument("bad value '" + value + "' for parameter '" + name + "' of planner " +
                                    planner.getName() + (range.empty() ? std::string() : " (range " + range + ")"));
}
} // namespace gbt::planning

namespace gbt::problem
{
// Declared with the planner settings, so that io reads the names without including planning.
const std::vector<std::string> &plannerNames()
{
    return planning::plannerNames();
}
} // namespace gbt::problem
