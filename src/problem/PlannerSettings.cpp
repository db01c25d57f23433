#include "gbt/problem/PlannerSettings.h"

namespace gbt::problem
{
const std::vector<PlannerName> &plannerCatalog()
{
    static const std::vector<PlannerName> catalog{
        {"sst", "gbt's belief-SST (belief-A, Ho, Sunberg and Lahijanian 2022)", true},
        {"rrt", "OMPL's control RRT", false},
        {"est", "OMPL's control EST", false},
        {"kpiece1", "OMPL's control KPIECE1", false},
        {"pdst", "OMPL's control PDST", false},
        {"ompl_sst", "OMPL 1.5.2's control SST (its pruning never removes a node; for comparison)", false},
        {"rrbt", "the Rapidly-exploring Random Belief Tree baseline (Bry and Roy 2011)", false}};
    return catalog;
}

const std::vector<std::string> &plannerNames()
{
    static const std::vector<std::string> names = []
    {
        std::vector<std::string> out;
        for (const PlannerName &p : plannerCatalog())
            out.push_back(p.name);
        return out;
    }();
    return names;
}
} // namespace gbt::problem
