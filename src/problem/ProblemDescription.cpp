#include "gbt/problem/ProblemDescription.h"

#include <stdexcept>

namespace gbt::problem
{
geometry::ObstacleSetPtr ProblemDescription::obstacleSet() const
{
    return joinObstacles(obstacles, workspaceDim());
}

geometry::ObstacleSetPtr joinObstacles(const std::vector<geometry::ObstacleSetPtr> &sets, unsigned dimension)
{
    std::vector<geometry::ConvexPolytope> parts;
    std::vector<geometry::ClosedMesh> closed;
    for (std::size_t k = 0; k < sets.size(); ++k)
    {
        if (!sets[k] || sets[k]->dimension() != dimension)
            throw std::invalid_argument("obstacle " + std::to_string(k) + ": " +
                                        (sets[k] ? "not of the workspace's dimension " + std::to_string(dimension)
                                                 : std::string("no obstacle set")));
        const std::size_t offset = parts.size();
        for (const geometry::ClosedMesh &m : sets[k]->closedMeshes())
        {
            std::vector<std::size_t> covered = m.parts();
            for (auto &j : covered)
                j += offset;
            closed.emplace_back(m.surface(), m.inflation(), std::move(covered));
        }
        parts.insert(parts.end(), sets[k]->parts().begin(), sets[k]->parts().end());
    }
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), dimension, std::move(closed));
}
} // namespace gbt::problem
