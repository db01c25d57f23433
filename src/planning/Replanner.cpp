#include "gbt/planning/Replanner.h"

#include "gbt/planning/BeliefSST.h"

#include <chrono>
#include <stdexcept>

namespace gbt::planning
{
namespace
{
using Clock = std::chrono::steady_clock;
}

Replanner::Replanner(problem::ProblemDescription description)
  : obstacles_(description.obstacles), regions_(description.measurements->regions()),
    problem_(std::make_unique<BeliefProblem>(std::move(description)))
{
}

void Replanner::applyWorld()
{
    if (!worldChanged_)
        return;
    problem_->setObstacles(obstacles_);
    problem_->setMeasurementRegions(regions_);
    worldChanged_ = false;
}

Plan Replanner::plan(double seconds, unsigned long long maxIterations)
{
    applyWorld();
    plan_ = problem_->solve(seconds, {}, maxIterations);
    planned_ = true;
    return plan_;
}

std::size_t Replanner::addObstacle(geometry::ObstacleSetPtr obstacle)
{
    if (!obstacle || obstacle->dimension() != problem_->description().workspaceDim())
        throw std::invalid_argument("Replanner::addObstacle: no obstacle set of the workspace's dimension");
    obstacles_.push_back(std::move(obstacle));
    worldChanged_ = true;
    return obstacles_.size() - 1;
}

void Replanner::removeObstacle(std::size_t index)
{
    if (index >= obstacles_.size())
        throw std::out_of_range("Replanner::removeObstacle: no obstacle " + std::to_string(index));
    obstacles_.erase(obstacles_.begin() + static_cast<std::ptrdiff_t>(index));
    worldChanged_ = true;
}

std::size_t Replanner::addMeasurementRegion(const model::MeasurementRegion &region)
{
    regions_.push_back(region);
    worldChanged_ = true;
    return regions_.size() - 1;
}

void Replanner::removeMeasurementRegion(std::size_t index)
{
    if (index >= regions_.size())
        throw std::out_of_range("Replanner::removeMeasurementRegion: no region " + std::to_string(index));
    regions_.erase(regions_.begin() + static_cast<std::ptrdiff_t>(index));
    worldChanged_ = true;
}

void Replanner::setWorld(const std::vector<geometry::ObstacleSetPtr> &obstacles,
                         const std::vector<model::MeasurementRegion> &regions)
{
    obstacles_ = obstacles;
    regions_ = regions;
    worldChanged_ = true;
}

ompl::base::ScopedState<> Replanner::plannedBelief(unsigned step) const
{
    if (!planned_ || plan_.states.empty())
        throw std::logic_error("Replanner::plannedBelief: no plan yet");
    const PlanState &ps = plan_.states[std::min<std::size_t>(step, plan_.states.size() - 1)];
    const auto &space = problem_->beliefSpace();
    const unsigned n = space->stateDim();
    ompl::base::ScopedState<> s(space);
    auto *b = s->as<belief::BeliefStateSpace::StateType>();
    Eigen::Map<Eigen::VectorXd>(b->mean(), n) = ps.mean;
    b->setSigma(n, ps.sigma);
    b->setLambda(n, ps.lambda);
    // The misses already risked on the way here stay charged to every later step.
    b->missCharge(n) = ps.missCharge;
    b->missHere(n) = ps.missBound;
    return s;
}

ReplanResult Replanner::replan(unsigned executedSteps, double seconds, bool warm, unsigned long long maxIterations)
{
    const ompl::base::ScopedState<> current = plannedBelief(executedSteps);
    return replanFrom(current.get(), executedSteps, seconds, warm, maxIterations);
}

ReplanResult Replanner::replanFrom(const ompl::base::State *current, unsigned executedSteps, double seconds, bool warm,
                                   unsigned long long maxIterations)
{
    const auto t0 = Clock::now();
    applyWorld();
    const auto &si = problem_->spaceInformation();
    if (!si->satisfiesBounds(current) || !si->isValid(current))
        throw std::invalid_argument("Replanner: the current belief is outside the bounds or violates the chance "
                                    "constraint in the updated world");
    ReplanResult result;
    auto *sst = dynamic_cast<BeliefSST *>(problem_->planner().get());
    if (warm && sst != nullptr && planned_)
    {
        const BeliefSST::TreeReuseReport reuse = sst->reuseTree(current, executedSteps);
        result.warm = true;
        result.keptNodes = reuse.kept;
        result.droppedNodes = reuse.dropped;
        result.reuseSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    else
        problem_->setStartBelief(current);
    const double before = std::chrono::duration<double>(Clock::now() - t0).count();
    result.plan =
        result.warm ? problem_->resume(seconds, {}, maxIterations) : problem_->solve(seconds, {}, maxIterations);
    if (result.plan.timeToFirstSolution >= 0.0)
        result.timeToFirstSolution = before + result.plan.timeToFirstSolution;
    plan_ = result.plan;
    planned_ = true;
    return result;
}
} // namespace gbt::planning
