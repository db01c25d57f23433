/// \file BeliefProblem.h
/// \brief Builds the belief-space planning problem of a scene (like oc::SimpleSetup) and solves it.
#pragma once

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/ObstacleSet.h"
#include "gbt/io/Scene.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/planning/Plan.h"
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
/// \brief The convex parts of a scene obstacle (W frame, not yet inflated): a box or polygon
/// region split into convex parts, or a mesh loaded and decomposed: in a 3D scene by
/// geometry::decomposeMesh, in a 2D scene (ObstacleSpec::footprint) by geometry::footprintPartition,
/// through the decomposition cache (\a cache; default: on, in geometry::defaultCacheDirectory()).
/// \throws geometry::MeshError for a broken mesh file.
std::vector<geometry::ConvexPolytope> obstacleParts(const io::ObstacleSpec &obstacle,
                                                    const geometry::CacheSettings &cache = {});

/// \brief Every obstacle's convex parts grown by the robot radius (W frame).
/// \throws io::SceneError naming the obstacle's key for a broken mesh or polygon.
std::vector<geometry::ConvexPolytope> inflatedObstacleParts(const io::Scene &scene);

/// \brief The scene's obstacle set: inflatedObstacleParts() plus, for every closed mesh component
/// (decomposed exactly or not), its raw surface as a geometry::ClosedMesh covering its parts, so that
/// the ellipsoid checker and the Monte Carlo truth use the exact inflated solid.
/// \throws io::SceneError naming the obstacle's key for a broken mesh or polygon.
geometry::ObstacleSetPtr sceneObstacles(const io::Scene &scene);

/// \brief lambda_max by the paper's definition (section IV-A): for each state axis i, the smallest
/// lambda such that the belief with variance lambda on axis i and a tiny epsilon on the others
/// violates the chance constraint at every mean. Leaving the workspace counts as a collision
/// (each bound face is a halfspace obstacle), the means tried are a grid over the bounds
/// (\a gridPerAxis points per position axis) and lambda is found by bisection with the
/// sum_of_bounds checker the planner uses (risk::makeChecker: culled through the obstacle set's
/// CollisionWorld in worlds of 16 parts or more), to a relative tolerance of 1e-3. Velocity axes
/// (no collision) use the same rule against their bounds.
Eigen::VectorXd autoLambdaMax(const io::Scene &scene, unsigned gridPerAxis = 41);
/// \brief autoLambdaMax() with the scene's obstacle parts already built (inflatedObstacleParts());
/// progress (bisection steps done / total) goes to \a progress at most once a second.
Eigen::VectorXd autoLambdaMax(const io::Scene &scene, const geometry::ObstacleSetPtr &obstacles,
                              unsigned gridPerAxis = 41, const util::ProgressSink &progress = util::omplProgressSink());

/// \brief The belief-A planning problem of a scene: belief state space with its metric and
/// covariance sampling, control space and bounds, propagator (step size dt, steps per control
/// from the scene), validity checker with the scene's chance checker on the inflated convex
/// obstacle parts, chance goal, path-length objective and the planner.
class BeliefProblem
{
public:
    /// \brief Builds everything from \a scene. \throws io::SceneError (key "start") if the start
    /// belief violates the chance constraint or lies outside the bounds, and on bad settings.
    explicit BeliefProblem(const io::Scene &scene);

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

    /// \brief World update: replaces the obstacles (scene keys as in io::Scene::obstacles) and
    /// rebuilds the chance checker on their inflated parts. Call between planning calls, not while
    /// a planner runs. lambda_max and the goal are kept. \throws io::SceneError for a broken obstacle.
    void setObstacles(const std::vector<io::ObstacleSpec> &obstacles);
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
    /// \brief The scene.
    const io::Scene &scene() const { return scene_; }

private:
    risk::ChanceCheckerPtr makeChanceChecker() const;
    Plan run(double seconds, const std::function<void(const std::string &)> &progress, unsigned long long maxIterations,
             bool clearFirst, const std::function<bool()> &stop = {});

    io::Scene scene_;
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
