/// \file Trajectory.h
/// \brief A plan as a time-stamped trajectory for robot stacks (format: docs/trajectory-format.md):
/// CSV, or YAML shaped like nav_msgs/Path with PoseWithCovarianceStamped-style entries.
#pragma once

#include "gbt/problem/Plan.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gbt::io
{
/// \brief What a trajectory needs besides the plan (a plan file holds neither dt nor d).
struct TrajectoryOptions
{
    /// \brief Duration of one propagation step in seconds (the scene's system.dt); step k is
    /// stamped t = k dt. Must be positive.
    double dt{0.1};
    /// \brief Workspace dimension d (2 or 3): the first d state entries are the position.
    unsigned workspaceDim{2};
    /// \brief header.frame_id of the YAML path and of each of its poses (the workspace frame W).
    std::string frameId{"map"};
};

/// \brief One step of the trajectory.
struct TrajectoryPoint
{
    /// \brief Step index k from the start (0 = start).
    unsigned step{0};
    /// \brief Time from the start of the plan, k dt seconds.
    double t{0.0};
    /// \brief Nominal state (n, state frame: position in W first).
    Eigen::VectorXd state;
    /// \brief Nominal control applied from this step to the next (m); empty at the last step.
    Eigen::VectorXd control;
    /// \brief Position covariance (d x d, W frame): the top-left block of Sigma + Lambda, the
    /// covariance of the true position around the nominal one under the plan's controller.
    Eigen::MatrixXd positionCovariance;
    /// \brief The checker's bound on P(collision) at this step (from the plan).
    double collisionBound{0.0};
};

/// \brief Every propagation step of \a plan, stamped and with its control.
/// \throws std::invalid_argument if dt is not positive, d is not 2 or 3, a state is shorter than d
/// or the controls' step counts do not add up to the states.
std::vector<TrajectoryPoint> planTrajectory(const problem::Plan &plan, const TrajectoryOptions &options);
/// \brief The trajectory as CSV text (header line, one row per step).
std::string trajectoryCsv(const problem::Plan &plan, const TrajectoryOptions &options);
/// \brief The trajectory as YAML text shaped like nav_msgs/Path.
std::string trajectoryYaml(const problem::Plan &plan, const TrajectoryOptions &options);
/// \brief Writes the trajectory to \a path: CSV for ".csv", YAML for ".yaml" or ".yml".
/// \throws std::invalid_argument for another extension (before writing anything) and
/// std::runtime_error if the file cannot be written.
void writeTrajectory(const problem::Plan &plan, const TrajectoryOptions &options, const std::string &path);
/// \brief Checks that \a path has a trajectory extension (.csv, .yaml, .yml), so that a caller can
/// refuse a bad name before planning. \throws std::invalid_argument naming the path otherwise.
void requireTrajectoryPath(const std::string &path);
} // namespace gbt::io
