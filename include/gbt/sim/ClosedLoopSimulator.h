/// \file ClosedLoopSimulator.h
/// \brief Monte Carlo execution of a plan with the paper's controller, to check its chance constraints.
#pragma once

#include "gbt/geometry/ObstacleSet.h"
#include "gbt/io/Scene.h"
#include "gbt/planning/Plan.h"
#include "gbt/risk/Checkers.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace gbt::sim
{
/// \brief Options of a simulation run.
struct SimulationOptions
{
    /// \brief Number of independent rollouts.
    std::size_t rollouts{10000};
    /// \brief Seed; rollout i uses a stream derived from (seed, i), so results do not depend on
    /// the number of threads.
    std::uint64_t seed{1};
    /// \brief Worker threads (0: one per hardware thread).
    unsigned threads{0};
    /// \brief Two-sided confidence of the reported Clopper-Pearson intervals.
    double confidence{0.99};
    /// \brief Number of rollouts whose true positions are kept (for pictures).
    std::size_t keepTrajectories{0};
};

/// \brief Collision statistics of one time step over all rollouts.
struct StepStatistics
{
    /// \brief Step index (0 = start).
    unsigned step{0};
    /// \brief Empirical collision frequency with its confidence interval (the true position at the
    /// step, or for step k >= 1 the segment to it from step k - 1's, touches an obstacle).
    risk::MonteCarloEstimate collision;
    /// \brief The planner's bound at this step (from the plan).
    double plannedBound{0.0};
};

/// \brief What the rollouts showed.
struct SimulationReport
{
    /// \brief Per-step collision frequencies.
    std::vector<StepStatistics> steps;
    /// \brief Index into steps of the largest per-step frequency.
    std::size_t worstStep{0};
    /// \brief Fraction of rollouts that collide at some step or between two steps.
    risk::MonteCarloEstimate pathwise;
    /// \brief Fraction of rollouts whose final true position is outside the goal.
    risk::MonteCarloEstimate goalMiss;
    /// \brief Empirical mean of the final true state (state frame).
    Eigen::VectorXd finalMean;
    /// \brief Empirical covariance of the final true state around the final nominal mean
    /// (state frame); to be compared with the plan's Sigma + Lambda.
    Eigen::MatrixXd finalCovariance;
    /// \brief True workspace positions of the first keepTrajectories rollouts, per step.
    std::vector<std::vector<Eigen::VectorXd>> trajectories;
    /// \brief Seconds the rollouts took.
    double seconds{0.0};
};

/// \brief Executes a plan the way the paper's controller would: the true initial state drawn
/// from the start belief, true process noise w ~ N(0, Q), a measurement z = C x + v with
/// v ~ N(0, R(x)) at the steps the plan counts on a measurement (PlanState::measured) when the
/// true state lies in a measurement region (a measurement the plan did not count on is not used:
/// it can raise later variances, see model::MeasurementModel), a Kalman filter estimate
/// x_hat, and the feedback law u = u_nominal - K (x_hat - x_nominal). Collisions are counted
/// against the scene's obstacles themselves (boxes, balls and polygons, with the robot radius), not
/// against their convex parts (mesh obstacles: closed ones as their solids grown by the robot
/// radius, open ones as their decomposed parts grown by it); the goal miss against the user's goal
/// region, not the under-approximating polytope the planner used. Step k (k >= 1) collides if its
/// true position does or the segment from step k - 1's true position does (robotSweepTouches(),
/// exact): the planner tests the segment between consecutive means too, so a thin obstacle
/// crossed between two steps counts, per step and path-wise.
class ClosedLoopSimulator
{
public:
    /// \brief A simulator of \a plan in \a scene. \throws std::invalid_argument if the plan does
    /// not fit the scene (dimensions, step counts) or has no states.
    ClosedLoopSimulator(io::Scene scene, planning::Plan plan);
    /// \brief Runs the rollouts (in parallel). Thread-safe.
    SimulationReport run(const SimulationOptions &options = {}) const;

private:
    io::Scene scene_;
    planning::Plan plan_;
    geometry::ObstacleSetPtr meshObstacles_; // the mesh obstacles: closed ones as solids grown by the radius
    std::vector<char> measured_;             // per step: the plan counts on a measurement there
};

/// \brief True if the robot (a disc/sphere of radius r around x_W) touches the region.
bool robotTouches(const geometry::Region &region, const double *x_W, double r);
/// \brief True if the robot (a disc/sphere of radius r) moving along the closed segment from a_W to
/// b_W touches the region: the segment's distance to the region is at most r (exact up to rounding;
/// the region's dimension of values each).
bool robotSweepTouches(const geometry::Region &region, const double *a_W, const double *b_W, double r);
} // namespace gbt::sim
