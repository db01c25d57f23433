/// \file Replanner.h
/// \brief Online re-planning: world updates between planning calls, re-planning from the current
/// belief with the still-valid part of the previous tree (warm start) or from scratch (cold start).
#pragma once

#include "gbt/planning/BeliefProblem.h"

#include <ompl/base/ScopedState.h>

#include <memory>

namespace gbt::planning
{
/// \brief The outcome of one Replanner::replan() call.
struct ReplanResult
{
    /// \brief The new plan (from the current belief), with every step re-checked in the new world.
    Plan plan;
    /// \brief True if the previous tree was reused (BeliefSST), false for a cold start.
    bool warm{false};
    /// \brief Tree nodes kept from the previous tree (warm start; 0 otherwise).
    std::size_t keptNodes{0};
    /// \brief Tree nodes dropped: unreachable from the current belief or invalid in the new world.
    std::size_t droppedNodes{0};
    /// \brief Seconds spent re-rooting and re-checking the old tree (warm start).
    double reuseSeconds{0.0};
    /// \brief Seconds from the start of the replan() call to the first solution (reuse included;
    /// negative if none was found).
    double timeToFirstSolution{-1.0};
};

/// \brief Online re-planning in the manner of the paper's Fig. 5 (Ho, Sunberg and Lahijanian,
/// ICRA 2022, section V-C): plan, execute part of the plan, learn of new obstacles or measurement
/// regions, re-plan from the current belief within a time budget.
///
/// World updates change the problem's chance checker and measurement model; they take effect at
/// the next plan() or replan() call. A warm re-plan (planner "sst") keeps the subtree of the
/// previous tree below the current point of the executed plan, re-propagates every kept edge in
/// the new world, drops the edges that fail, and keeps growing that tree
/// (BeliefSST::reuseTree()). Other planners re-plan cold. Not thread-safe: one caller at a time.
class Replanner
{
public:
    /// \brief A re-planner for \a description (its start belief, world and planner settings);
    /// obstacle k of the world is description.obstacles[k].
    /// \throws SetupError as BeliefProblem does.
    explicit Replanner(problem::ProblemDescription description);

    /// \brief Plans from the current start belief for up to \a seconds (and at most
    /// \a maxIterations iterations if > 0), from scratch. The result becomes the current plan.
    Plan plan(double seconds, unsigned long long maxIterations = 0);

    /// \brief Adds an obstacle (its inflated parts, e.g. io::obstacleSet() of a scene obstacle) to
    /// the world; returns its index. \throws std::invalid_argument for a null set or one of another
    /// dimension.
    std::size_t addObstacle(geometry::ObstacleSetPtr obstacle);
    /// \brief Removes the obstacle at \a index. \throws std::out_of_range.
    void removeObstacle(std::size_t index);
    /// \brief Adds a measurement region; returns its index.
    std::size_t addMeasurementRegion(const model::MeasurementRegion &region);
    /// \brief Removes the measurement region at \a index. \throws std::out_of_range.
    void removeMeasurementRegion(std::size_t index);
    /// \brief Replaces the whole world (obstacles and measurement regions).
    void setWorld(const std::vector<geometry::ObstacleSetPtr> &obstacles,
                  const std::vector<model::MeasurementRegion> &regions);

    /// \brief The planned belief (mean, Sigma, Lambda and the miss charge) at propagation step \a step of the current
    /// plan (the last step if \a step is beyond it). \throws std::logic_error without a plan.
    ompl::base::ScopedState<> plannedBelief(unsigned step) const;

    /// \brief Re-plans after the robot executed the first \a executedSteps steps of the current plan,
    /// from the planned belief at that step, for up to \a seconds (and \a maxIterations if > 0).
    /// \a warm reuses the previous tree where the planner supports it.
    /// \throws std::invalid_argument if that belief is unsafe in the updated world.
    ReplanResult replan(unsigned executedSteps, double seconds, bool warm = true, unsigned long long maxIterations = 0);
    /// \brief Re-plans from \a current (e.g. the robot's own estimate: mean x_hat, Sigma, Lambda = 0),
    /// reached after \a executedSteps steps of the current plan (used to find the reusable subtree).
    ReplanResult replanFrom(const ompl::base::State *current, unsigned executedSteps, double seconds, bool warm = true,
                            unsigned long long maxIterations = 0);

    /// \brief The current plan (empty before plan()).
    const Plan &currentPlan() const { return plan_; }
    /// \brief The planning problem (its world is the current world).
    BeliefProblem &problem() { return *problem_; }
    /// \brief The planning problem.
    const BeliefProblem &problem() const { return *problem_; }

private:
    void applyWorld();

    std::vector<geometry::ObstacleSetPtr> obstacles_;
    std::vector<model::MeasurementRegion> regions_;
    std::unique_ptr<BeliefProblem> problem_;
    bool worldChanged_{false};
    bool planned_{false};
    Plan plan_;
};
} // namespace gbt::planning
