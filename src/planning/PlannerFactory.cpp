#include "gbt/planning/PlannerFactory.h"

#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/RRBT.h"
#include "gbt/util/Names.h"

#include <map>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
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
} // namespace

const std::vector<PlannerInfo> &plannerRegistry()
{
    using Factory = ompl::base::PlannerPtr (*)(const SiPtr &, const PlannerConfig &);
    static const std::map<std::string, Factory> factories{{"sst", sst<BeliefSST>},
                                                          {"rrt", withGoalBias<ompl::control::RRT>},
                                                          {"est", withGoalBias<ompl::control::EST>},
                                                          {"kpiece1", withGoalBias<ompl::control::KPIECE1>},
                                                          {"pdst", withGoalBias<ompl::control::PDST>},
                                                          {"ompl_sst", sst<ompl::control::SST>},
                                                          {"rrbt", withGoalBias<RRBT>}};
    static const std::vector<PlannerInfo> registry = []
    {
        std::vector<PlannerInfo> out;
        for (const problem::PlannerName &p : problem::plannerCatalog())
        {
            const auto f = factories.find(p.name);
            if (f == factories.end())
                throw std::logic_error("planner '" + p.name + "' of the catalogue has no factory");
            out.push_back({p.name, p.description, p.tracksPathRisk, f->second});
        }
        return out;
    }();
    return registry;
}

const std::vector<std::string> &plannerNames()
{
    return problem::plannerNames();
}

ompl::base::PlannerPtr makePlanner(const std::string &name, const ompl::control::SpaceInformationPtr &si,
                                   const PlannerConfig &config)
{
    for (const PlannerInfo &p : plannerRegistry())
        if (p.name == name)
            return p.make(si, config);
    throw std::invalid_argument("unknown planner '" + name + "' (expected " + util::listOf(plannerNames()) + ")");
}
} // namespace gbt::planning
