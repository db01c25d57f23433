#include "gbt/planning/PlannerFactory.h"

#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/RRBT.h"
#include "gbt/util/Names.h"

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
    static const std::vector<PlannerInfo> registry{
        {"sst", "gbt's belief-SST (belief-A, Ho, Sunberg and Lahijanian 2022)", true, sst<BeliefSST>},
        {"rrt", "OMPL's control RRT", false, withGoalBias<ompl::control::RRT>},
        {"est", "OMPL's control EST", false, withGoalBias<ompl::control::EST>},
        {"kpiece1", "OMPL's control KPIECE1", false, withGoalBias<ompl::control::KPIECE1>},
        {"pdst", "OMPL's control PDST", false, withGoalBias<ompl::control::PDST>},
        {"ompl_sst", "OMPL 1.5.2's control SST (its pruning never removes a node; for comparison)", false,
         sst<ompl::control::SST>},
        {"rrbt", "the Rapidly-exploring Random Belief Tree baseline (Bry and Roy 2011)", false, withGoalBias<RRBT>}};
    return registry;
}

const std::vector<std::string> &plannerNames()
{
    static const std::vector<std::string> names = []
    {
        std::vector<std::string> out;
        for (const PlannerInfo &p : plannerRegistry())
            out.push_back(p.name);
        return out;
    }();
    return names;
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
