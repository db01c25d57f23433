/// \file PlannerSettings.h
/// \brief The planner settings of a problem with their defaults (the one place they are defined),
/// and the planner names that the scene parser reads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace gbt::problem
{
/// \brief Planner settings (scene section planner; all overridable on the command line). Each
/// planner uses the ones it has.
struct PlannerSettings
{
    /// \brief Planner name (plannerNames()); default "sst", gbt's belief-SST.
    std::string name{"sst"};
    /// \brief Belief metric (belief::metricNames()): "wasserstein" or "euclidean".
    std::string metric{"wasserstein"};
    /// \brief Planning time limit in seconds.
    double time{10.0};
    /// \brief Random seed.
    std::uint32_t seed{1};
    /// \brief Probability of sampling inside the goal.
    double goalBias{0.05};
    /// \brief Probability p_bias of sampling the low-uncertainty covariance.
    double samplingBias{0.0};
    /// \brief lambda_low: the eigenvalue sampled with probability p_bias.
    double lambdaLow{0.5};
    /// \brief lambda_max per state dimension; empty means "auto" (derived from the problem).
    Eigen::VectorXd lambdaMax;
    /// \brief SST selection radius (belief metric units).
    double selectionRadius{5.0};
    /// \brief SST pruning radius (belief metric units).
    double pruningRadius{1.0};
    /// \brief Belief-SST's certain selection probability in [0, 1] (OMPL parameter
    /// certain_selection, no scene key; planning::BeliefSST::setCertainSelection()).
    double certainSelection{0.5};
    /// \brief Belief-SST's certain selection targets the sample's mean as a point belief (OMPL
    /// parameter certain_point, no scene key; planning::BeliefSST::setCertainPoint()).
    bool certainPoint{true};
    /// \brief Belief-SST's goal samples always use the certain selection (OMPL parameter
    /// certain_goal, no scene key; planning::BeliefSST::setCertainGoal()).
    bool certainGoal{true};
    /// \brief Belief-SST's extensions stop at the first step that satisfies the goal (OMPL
    /// parameter goal_stop, no scene key; planning::BeliefSST::setGoalStop()).
    bool goalStop{true};
    /// \brief Belief-SST's branch and bound after the first solution (OMPL parameter
    /// branch_bound, no scene key; planning::BeliefSST::setBranchAndBound()).
    bool branchAndBound{true};
    /// \brief Belief-SST's probability of sampling near the best path after the first solution
    /// (OMPL parameter improvement_bias, no scene key; planning::BeliefSST::setImprovementBias()).
    double improvementBias{0.3};
    /// \brief Belief-SST's probability of a shortcut attempt on the best path per iteration after
    /// the first solution (OMPL parameter shortcut_bias, no scene key;
    /// planning::BeliefSST::setShortcutBias()).
    double shortcutBias{0.02};
    /// \brief Belief-SST's SST* radius shrink factor, 1 for fixed radii (OMPL parameter
    /// radius_decay, no scene key; planning::BeliefSST::setRadiusDecay()).
    double radiusDecay{1.0};
};

/// \brief The planner names, in the order of the planner registry (planning::plannerRegistry(), the
/// one table of planners); the first one is the default of planner.name (PlannerSettings::name).
/// Declared here so that the scene parser reads them without depending on planning.
const std::vector<std::string> &plannerNames();
} // namespace gbt::problem
