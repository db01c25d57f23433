/// \file Plan.h
/// \brief A planning result with every propagation step (format: docs/plan-format.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gbt::problem
{
/// \brief One propagation step of the plan.
struct PlanState
{
    /// \brief Step index from the start (0 = start).
    unsigned step{0};
    /// \brief Nominal mean (n, state frame).
    Eigen::VectorXd mean;
    /// \brief Sigma, the estimation-error covariance (n x n, state frame).
    Eigen::MatrixXd sigma;
    /// \brief Lambda, the spread of the estimate around the nominal (n x n, state frame).
    Eigen::MatrixXd lambda;
    /// \brief The checker's bound on P(collision) at this step.
    double collisionBound{0.0};
    /// \brief True if the plan counts on a measurement at this step (execution uses exactly these).
    bool measured{false};
    /// \brief Bound on P(the measurement counted on at this step is missed); 0 if none is.
    double missBound{0.0};
    /// \brief Missed-measurement charge: the sum of missBound over the steps before this one (and
    /// the start belief's own charge), a bound on P(some counted measurement before this step was
    /// missed). The step's chance constraint is collisionBound + missCharge <= Delta.
    double missCharge{0.0};
};

/// \brief One nominal control applied for a number of steps.
struct PlanControl
{
    /// \brief Nominal control u (m).
    Eigen::VectorXd u;
    /// \brief Number of propagation steps it is applied for.
    unsigned steps{0};
};

/// \brief A workspace position (d = 2 or 3 entries), stored inline: a plan holds one pair per
/// tree edge, and a heap block per position would cost more than the position.
using WorkspacePoint = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

/// \brief An edge of the planner's tree (for drawing): workspace means of parent and child.
struct TreeEdge
{
    /// \brief Parent mean position (d).
    WorkspacePoint from;
    /// \brief Child mean position (d).
    WorkspacePoint to;
};

/// \brief The result of a planning run.
struct Plan
{
    /// \brief Scene name.
    std::string scene;
    /// \brief Planner name.
    std::string planner;
    /// \brief Metric name.
    std::string metric;
    /// \brief Seed used.
    std::uint32_t seed{0};
    /// \brief A path was found (exact or approximate).
    bool solved{false};
    /// \brief The path reaches the goal with its chance constraint (and is verified).
    bool exact{false};
    /// \brief Re-propagating the controls from the start reproduced every state of the planner's
    /// path and every step passed the validity check (set by BeliefProblem::makePlan; not in the
    /// plan file).
    bool verified{false};
    /// \brief Safety probability.
    double pSafe{0.95};
    /// \brief Checker used.
    std::string checker;
    /// \brief Seconds until the first exact solution (negative if none).
    double timeToFirstSolution{-1.0};
    /// \brief Seconds spent planning.
    double planningTime{0.0};
    /// \brief Nominal mean path length in the workspace over every step.
    double cost{0.0};
    /// \brief Planner iterations.
    unsigned long long iterations{0};
    /// \brief Tree vertices at the end.
    unsigned long long treeSize{0};
    /// \brief Every propagation step from the start to the end of the path.
    std::vector<PlanState> states;
    /// \brief The controls with their step counts (sum of steps = states.size() - 1).
    std::vector<PlanControl> controls;
    /// \brief Bound on P(x_T not in goal) at the last state (the missed-measurement charge included).
    double goalMissBound{1.0};
    /// \brief Largest collision bound over the steps.
    double maxCollisionBound{0.0};
    /// \brief Sum of the per-step collision bounds over every step: an upper bound on the
    /// probability of a collision at any step of the plan (union bound).
    double pathCollisionBound{0.0};
    /// \brief The last step's missCharge: a bound on P(some measurement the plan counts on is
    /// missed before the end), to be added to pathCollisionBound (path-wise) and included in
    /// goalMissBound.
    double missBound{0.0};
    /// \brief True if every state's measured flag is known (false for plan files written before
    /// the flags existed: sim::ClosedLoopSimulator then re-derives them from the scene).
    bool measurementsKnown{true};
    /// \brief True if the plan was made under the path-wise risk allocation (Scene::pathRisk).
    bool pathRisk{false};
    /// \brief Best cost over time: (seconds, cost) pairs, one per improvement.
    std::vector<std::pair<double, double>> costHistory;
    /// \brief The tree's edges (for pictures; not written to the plan file).
    std::vector<TreeEdge> tree;
};
} // namespace gbt::problem
