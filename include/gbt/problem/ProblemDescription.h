/// \file ProblemDescription.h
/// \brief A belief-space planning problem made of built objects: what planning::BeliefProblem and
/// planning::Replanner consume. The scene parser (io::problemDescription()) is one producer, code
/// another.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/ObstacleSet.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/model/MeasurementModel.h"
#include "gbt/problem/PlannerSettings.h"
#include "gbt/risk/ChanceChecker.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gbt::problem
{
/// \brief The chance constraint (scene section chance).
struct ChanceSettings
{
    /// \brief Safety probability p_safe in (0, 1); Delta = 1 - p_safe.
    double pSafe{0.95};
    /// \brief Checker name (risk::checkerNames()); default risk::defaultCheckerName().
    std::string checker{risk::defaultCheckerName()};
    /// \brief Risk allocation: false bounds the collision probability at every time step by Delta;
    /// true bounds the sum of the per-step bounds along the whole plan by Delta (needs a planner
    /// that tracks the risk along a branch, planning::PlannerInfo::tracksPathRisk).
    bool pathRisk{false};
};

/// \brief A planning problem of built objects. Frames: W (workspace) for bounds, obstacles and the
/// goal; the state frame of the system (positions first, in W, then velocities) for the start.
/// planning::BeliefProblem validates it and throws planning::SetupError naming the field (fields
/// are named as the scene keys that set them, e.g. "start", "planner.lambda_max").
struct ProblemDescription
{
    /// \brief Name (recorded in plans).
    std::string name;
    /// \brief Workspace bounds in W (d = 2 or 3 axes), metres.
    Eigen::VectorXd workspaceLower, workspaceUpper;
    /// \brief Bounds of the velocity part of the state (n - d values; empty for first-order models).
    Eigen::VectorXd velocityLower, velocityUpper;
    /// \brief The system (validated matrices A, B, C, Q, K and the step dt).
    model::LinearSystem system;
    /// \brief Control bounds per control axis.
    Eigen::VectorXd controlLower, controlUpper;
    /// \brief Min and max propagation steps per control.
    unsigned minSteps{1}, maxSteps{20};
    /// \brief Minimum nominal speed in m/s at every step (0: none; see risk::BeliefValidityChecker).
    double minSpeed{0.0};
    /// \brief The obstacles, one set per obstacle (its convex parts in W, already inflated by the
    /// robot radius, with the closed meshes they came from); obstacleSet() joins them.
    std::vector<geometry::ObstacleSetPtr> obstacles;
    /// \brief The measurement model (regions with their noise, and the margin); never null.
    model::MeasurementModelPtr measurements{std::make_shared<model::MeasurementModel>()};
    /// \brief Start mean (n, state frame).
    Eigen::VectorXd startMean;
    /// \brief Start covariance Sigma_0 (n x n, SPD); Lambda_0 = 0.
    Eigen::MatrixXd startCovariance;
    /// \brief The goal: one convex polytope in W (a ball goal as its inscribed polytope).
    geometry::ConvexPolytope goal;
    /// \brief The chance constraint.
    ChanceSettings chance;
    /// \brief Planner settings.
    PlannerSettings planner;

    /// \brief Workspace dimension d.
    unsigned workspaceDim() const { return static_cast<unsigned>(workspaceLower.size()); }
    /// \brief All obstacles as one set (parts in the order of obstacles, closed meshes re-indexed).
    geometry::ObstacleSetPtr obstacleSet() const;
};

/// \brief The obstacle sets \a sets joined into one of dimension \a dimension: their parts in order,
/// their closed meshes with part indices shifted accordingly. \throws std::invalid_argument if a
/// set is null or of another dimension.
geometry::ObstacleSetPtr joinObstacles(const std::vector<geometry::ObstacleSetPtr> &sets, unsigned dimension);
} // namespace gbt::problem
