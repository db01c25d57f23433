/// \file BeliefProblem.h
/// \brief Builds the belief-space planning problem of a problem description (like oc::SimpleSetup) and solves it.
#pragma once

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/geometry/ObstacleSet.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/planning/Plan.h"
#include "gbt/planning/SetupError.h"
#include "gbt/problem/ProblemDescription.h"
#include "gbt/risk/BeliefValidityChecker.h"
#include "gbt/risk/ChanceGoal.h"
#include "gbt/util/Progress.h"

#include <functional>
#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>

namespace gbt::planning
{
/// \brief lambda_max by the paper's definition (section IV-A): for each state axis i, the smallest
/// lambda such that the belief with variance lambda on axis i and a tiny epsilon on the others
/// violates the chance constraint at every mean. Leaving the workspace counts as a collision
/// (each bound face is a halfspace obstacle), the means tried are a grid over the bounds
/// (\a gridPerAxis points per position axis) and lambda is found by bisection with the
/// sum_of_bounds checker the planner uses (risk::makeChecker: culled through the obstacle set's
/// CollisionWorld in worlds of 16 parts or more), to a relative tolerance of 1e-3. Velocity axes
/// (no collision) use the same rule against their bounds.
/// The obstacles are \a problem's (ProblemDescription::obstacleSet()).
/// \throws SetupError (key "obstacles") if no mean in the workspace satisfies the chance constraint.
Eigen::VectorXd autoLambdaMax(const problem::ProblemDescription &problem, unsigned gridPerAxis = 41);
/// \brief autoLambdaMax() with \a problem's obstacles already joined into \a obstacles; progress
/// (bisection steps done / total) goes to \a progress at most once a second.
Eigen::VectorXd autoLambdaMax(const problem::ProblemDescription &problem, const geometry::ObstacleSetPtr &obstacles,
                              unsigned gridPerAxis = 41, const util::ProgressSink &progress = util::omplProgressSink());

/// \brief The belief-A planning problem of a problem::ProblemDescription: belief state space with its
/// metric and covariance sampling, control space and bounds, propagator (step size dt, steps per
/// control from the description), validity checker with the chance checker on the inflated convex
/// obstacle parts, chance goal, path-length objective and the planner. Setup errors are
/// SetupError naming the description's field (as its scene key).
class BeliefProblem
{
public:
    /// \brief Builds everything from \a description (io::problemDescription() makes one of a scene).
    /// \throws SetupError (key "start") if the start belief violates the chance constraint or lies
    /// outside the bounds, and (at the field's key) on wrong sizes and bad settings.
    explicit BeliefProblem(problem::ProblemDescription description);

    /// \brief Replaces the planner (by name, see makePlanner()) and its metric.
    void setPlanner(const std::string &name);
    /// \brief Plans for up to \a seconds and, if \a maxIterations > 0, at most that many planner
    /// iterations (repeatable runs: with a seed set by ompl::RNG::setSeed() before the problem is
    /// built, an iteration-limited run gives the same plan every time). Progress lines go to
    /// \a progress once a second if set. \a stop (if set) is asked once per planner iteration and
    /// ends planning when it returns true (e.g. Ctrl-C in the Python module); the plan then holds
    /// the best path found so far.
    Plan solve(double seconds, const std::function<void(const std::string &)> &progress = {},
               unsigned long long maxIterations = 0, const std::function<bool()> &stop = {});
    /// \brief Like solve(), but continues from the planner's current tree instead of clearing it
    /// (after BeliefSST::reuseTree(), for online re-planning; other planners keep their own state).
    Plan resume(double seconds, const std::function<void(const std::string &)> &progress = {},
                unsigned long long maxIterations = 0);

    /// \brief World update: replaces the obstacles (one set per obstacle, as
    /// problem::ProblemDescription::obstacles) and rebuilds the chance checker on them. Call between
    /// planning calls, not while a planner runs. lambda_max and the goal are kept.
    /// \throws SetupError (the world unchanged) for a set of another dimension.
    void setObstacles(std::vector<geometry::ObstacleSetPtr> obstacles);
    /// \brief World update: replaces the measurement regions (between planning calls).
    /// \throws std::invalid_argument if a region's noise has the wrong size.
    void setMeasurementRegions(const std::vector<model::MeasurementRegion> &regions);
    /// \brief Replaces the start belief (a BeliefStateSpace state of this problem).
    /// \throws std::invalid_argument if it is outside the bounds or violates the chance constraint.
    void setStartBelief(const ompl::base::State *belief);

    /// \brief Converts an OMPL control path (from this problem) into a Plan with every step; the plan
    /// is verified only if every step's belief passes the validity checker, no step's mean segment
    /// crosses an obstacle part and the replay reproduces the path's states.
    Plan makePlan(const ompl::control::PathControl &path) const;

    /// \brief The space information.
    const ompl::control::SpaceInformationPtr &spaceInformation() const { return si_; }
    /// \brief The problem definition.
    const ompl::base::ProblemDefinitionPtr &problemDefinition() const { return pdef_; }
    /// \brief The planner.
    const ompl::base::PlannerPtr &planner() const { return planner_; }
    /// \brief The belief state space.
    const std::shared_ptr<belief::BeliefStateSpace> &beliefSpace() const { return space_; }
    /// \brief The validity checker.
    const std::shared_ptr<risk::BeliefValidityChecker> &validityChecker() const { return checker_; }
    /// \brief The goal.
    const std::shared_ptr<risk::ChanceGoal> &goal() const { return goal_; }
    /// \brief The propagator.
    const std::shared_ptr<model::BeliefPropagator> &propagator() const { return propagator_; }
    /// \brief The obstacle parts (inflated by the robot radius).
    const geometry::ObstacleSetPtr &obstacles() const { return obstacles_; }
    /// \brief The problem description (its world is the current world).
    const problem::ProblemDescription &description() const { return description_; }

private:
    risk::ChanceCheckerPtr makeChanceChecker() const;
    void joinObstacles();
    Plan run(double seconds, const std::function<void(const std::string &)> &progress, unsigned long long maxIterations,
             bool clearFirst, const std::function<bool()> &stop = {});

    problem::ProblemDescription description_;
    std::shared_ptr<belief::BeliefStateSpace> space_;
    ompl::control::SpaceInformationPtr si_;
    std::shared_ptr<model::BeliefPropagator> propagator_;
    geometry::ObstacleSetPtr obstacles_;
    std::shared_ptr<risk::BeliefValidityChecker> checker_;
    std::shared_ptr<risk::ChanceGoal> goal_;
    ompl::base::ProblemDefinitionPtr pdef_;
    ompl::base::PlannerPtr planner_;
};
} // namespace gbt::planning
