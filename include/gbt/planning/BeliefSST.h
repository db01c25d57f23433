/// \file BeliefSST.h
/// \brief Belief-SST: Stable Sparse RRT in Gaussian belief space, with working witness pruning.
#pragma once

#include "gbt/planning/PlannerStatistics.h"
#include "gbt/problem/PlannerSettings.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>

#include <chrono>
#include <memory>
#include <utility>
#include <vector>

namespace gbt::belief
{
template <typename T> class BeliefNeighbors;
}

namespace gbt::risk
{
class ChanceGoal;
}

namespace gbt::planning
{
class EdgePropagator;
class LinearSteering;
struct EdgeResult;

/// \brief Stable Sparse RRT (Li, Littlefield and Bekris, "Asymptotically optimal sampling-based
/// kinodynamic planning", IJRR 35(5), 2016) lifted to belief space as belief-SST (Ho, Sunberg and
/// Lahijanian, "Gaussian Belief Trees for Chance Constrained Asymptotically Optimal Motion
/// Planning", ICRA 2022).
///
/// Differs from OMPL 1.5.2's control SST, whose pruning never removes a node (it never marks the
/// replaced representative inactive before its pruning loop): here a node that loses its witness
/// is marked inactive, leaves the nearest-neighbour structure, and inactive leaves are deleted up
/// the tree. Nodes and witnesses are indexed by belief::BeliefNeighbors (a grid over the means
/// with the metric's lower-bound key), whose queries are exact; the best-near selection evaluates
/// the metric only for the selected node and the cheaper candidates (key within the radius) that
/// turn out to be farther. A witness shares the state of the node that created it (no copy) and
/// keeps it once that node is freed. The motion cost is the
/// workspace mean path length summed over every propagation step, and the chance constraint is
/// checked after every step. Progress properties: "best cost", "time to first solution",
/// "iterations", "tree size".
class BeliefSST : public ompl::base::Planner, public PlannerStatistics
{
public:
    /// \brief A planner on the control space information \a si.
    explicit BeliefSST(const ompl::control::SpaceInformationPtr &si);
    ~BeliefSST() override;

    /// \brief Grows the tree until \a ptc; returns EXACT_SOLUTION once a goal-satisfying path exists.
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    /// \brief Frees the tree and witnesses.
    void clear() override;
    /// \brief Allocates the nearest-neighbour structures (cells sized by the selection and pruning
    /// radii set so far) and the objective.
    /// \throws ompl::Exception if the state space is not a belief::BeliefStateSpace.
    void setup() override;
    /// \brief Vertices and edges of the active and inactive tree (edges carry the controls); a
    /// vertex's tag is 1 if the selection may pick it (active and not removed by branch and
    /// bound), 0 otherwise.
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /// \brief Probability of sampling inside the goal, in [0, 1]; default 0.05.
    void setGoalBias(double b) { goalBias_ = b; }
    /// \brief Probability of sampling inside the goal.
    double getGoalBias() const { return goalBias_; }
    /// \brief Selection radius delta_BN (metric units); default 5.0.
    void setSelectionRadius(double r) { selectionRadius_ = r; }
    /// \brief Selection radius delta_BN.
    double getSelectionRadius() const { return selectionRadius_; }
    /// \brief Pruning (witness) radius delta_s (metric units); default 1.0.
    void setPruningRadius(double r) { pruningRadius_ = r; }
    /// \brief Pruning radius delta_s.
    double getPruningRadius() const { return pruningRadius_; }
    /// \brief Covariance sampling bias p_bias in [0, 1], forwarded to the belief state space's
    /// covariance sampling; default: the space's current value.
    void setSamplingBias(double p);
    /// \brief Covariance sampling bias p_bias.
    double getSamplingBias() const;

    /// \brief Path-wise risk allocation: if true, a branch is extended only while the sum of the
    /// per-step collision bounds from the root (the root's own included) plus the branch's
    /// missed-measurement charge stays within the budget Delta of the space information's
    /// risk::BeliefValidityChecker, so every path in the tree
    /// bounds the probability of colliding at any step by Delta (union bound, as in CC-RRT*).
    /// Default false: the paper's per-step constraint only.
    void setPathRisk(bool on) { pathRisk_ = on; }
    /// \brief True under the path-wise risk allocation.
    bool getPathRisk() const { return pathRisk_; }

    /// \brief Witness pruning by dominance in cost and tr Sigma: a new node is dropped only if a
    /// representative of its witness is no costlier and has no larger tr Sigma (estimation-error
    /// covariance), and it prunes exactly the representatives it dominates so; each witness keeps
    /// the Pareto front of its nodes. A costlier branch that has just localized (small Sigma,
    /// large Lambda, the same Sigma + Lambda that W2 sees) then survives its cheaper uncertain
    /// neighbour. If false: SST's rule, the cheapest node of a witness prunes the others.
    /// Default false: it did not raise solve rates on the localize-then-pass scenes (compared by
    /// examples/bench/localize.yaml).
    void setSigmaDominance(bool on) { sigmaDominance_ = on; }
    /// \brief True under witness dominance in cost and tr Sigma.
    bool getSigmaDominance() const { return sigmaDominance_; }

    /// \brief Probability in [0, 1] that an iteration selects, among the active nodes within the
    /// selection radius, the one with the smallest tr(Sigma + Lambda) instead of the cheapest one
    /// (the nearest node if none is within the radius, as always). Default
    /// problem::PlannerSettings::certainSelection (0.5).
    void setCertainSelection(double p) { certainSelection_ = p; }
    /// \brief Probability of the certain (least uncertain) selection.
    double getCertainSelection() const { return certainSelection_; }

    /// \brief Point target for the certain selection: if true, that selection measures distances
    /// to the sample's mean as a point belief (Sigma = Lambda = 0), so that with P = Sigma + Lambda
    /// of a node the W2 distance is sqrt(|mu - mu_s|^2 + tr P): it picks the least uncertain node
    /// among those with |mu - mu_s|^2 + tr P <= delta_BN^2, else the node minimizing
    /// |mu - mu_s|^2 + tr P. A sampled covariance larger than the localized nodes' then no longer
    /// steers the selection to uncertain nodes. If false, the sample's own covariance is used.
    /// Default problem::PlannerSettings::certainPoint (true).
    void setCertainPoint(bool on) { certainPoint_ = on; }
    /// \brief True if the certain selection targets the sample's mean as a point belief.
    bool getCertainPoint() const { return certainPoint_; }

    /// \brief Certain selection for goal samples: if true, an iteration that samples the goal
    /// always uses the certain selection (the goal's chance constraint needs a certain belief);
    /// if false, goal samples choose between the selections like any other sample. Default
    /// problem::PlannerSettings::certainGoal.
    void setCertainGoal(bool on) { certainGoal_ = on; }
    /// \brief True if goal samples always use the certain selection.
    bool getCertainGoal() const { return certainGoal_; }

    /// \brief Branch and bound after the first solution: a new node whose cost plus an admissible
    /// bound on its cost to go (the distance of its mean to the goal, risk::ChanceGoal) is no
    /// lower than the best solution's cost is dropped, and each better solution removes such nodes
    /// from the selection (they stay in the tree and keep their witnesses). Needs the
    /// PathLengthObjective and a risk::ChanceGoal (otherwise it is inactive); it only removes
    /// nodes that cannot lie on a cheaper solution, so the best cost is never worse for it.
    /// Default problem::PlannerSettings::branchAndBound (true).
    void setBranchAndBound(bool on) { branchAndBound_ = on; }
    /// \brief True under branch and bound.
    bool getBranchAndBound() const { return branchAndBound_; }

    /// \brief Probability in [0, 1] that an iteration after the first solution samples near the
    /// best path instead of uniformly: a copy of a uniformly chosen node of the best branch whose
    /// workspace mean is moved by a Gaussian of standard deviation delta_BN / 2 per axis (the
    /// covariances stay the node's, so the W2 selection compares means). Under branch and bound
    /// the uniform samples are informed: up to 32 draws are rejected whose mean cannot
    /// lie on a cheaper path (distance from the start's mean plus the bound on the cost to go at
    /// least the best cost). Default problem::PlannerSettings::improvementBias.
    void setImprovementBias(double p) { improvementBias_ = p; }
    /// \brief Probability of sampling near the best path after the first solution.
    double getImprovementBias() const { return improvementBias_; }

    /// \brief Probability in [0, 1] that an iteration after the first solution tries to shortcut
    /// the best path instead of sampling: two nodes a and b of the best branch with at least one
    /// node between them are chosen uniformly, the nominal mean is steered from a to the mean of b
    /// (LinearSteering), and the branch after b is re-propagated with its stored controls from
    /// there. The new branch is kept only if every step passes the checks of every extension
    /// (EdgePropagator: the chance constraint at every step), its last belief satisfies the goal
    /// and it is cheaper than the best path; its nodes enter the tree through the witness rule (a
    /// node that a representative dominates stays as an inactive inner node). Needs a system that
    /// LinearSteering accepts (otherwise inactive). Default problem::PlannerSettings::shortcutBias.
    void setShortcutBias(double p) { shortcutBias_ = p; }
    /// \brief Probability of a shortcut attempt per iteration after the first solution.
    double getShortcutBias() const { return shortcutBias_; }

    /// \brief SST*'s radius schedule (Li, Littlefield, Bekris 2016, Alg. 6) with shrink factor
    /// xi in (0, 1]: after stage j (K_j iterations) both radii are multiplied by xi, with
    /// K_0 = getRadiusStageIterations() and K_j = (1 + ln j) xi^-(n + w + 1) j K_0 (n the state
    /// dimension, w the control dimension), which makes the planner asymptotically optimal.
    /// 1 keeps the radii fixed (SST, asymptotically near-optimal). Default
    /// problem::PlannerSettings::radiusDecay.
    void setRadiusDecay(double xi) { radiusDecay_ = xi; }
    /// \brief SST*'s shrink factor xi.
    double getRadiusDecay() const { return radiusDecay_; }
    /// \brief Iterations K_0 of SST*'s first stage (radiusDecay < 1 only); default 10000.
    void setRadiusStageIterations(unsigned k) { radiusStage_ = k; }
    /// \brief Iterations of SST*'s first stage.
    unsigned getRadiusStageIterations() const { return radiusStage_; }
    /// \brief The selection and pruning radii in use now (they shrink under SST*'s schedule).
    std::pair<double, double> currentRadii() const { return {deltaBN_, deltaS_}; }
    /// \brief Goal check at every step of an extension: if true, an extension stops at the first
    /// step whose belief satisfies the goal (the node is made there), so an edge that passes
    /// through the goal region with a belief that meets the goal's chance constraint counts, not
    /// only one that ends there. Every step is still propagated and checked as before. Default
    /// problem::PlannerSettings::goalStop.
    void setGoalStop(bool on) { goalStop_ = on; }
    /// \brief True if extensions stop at the first step that satisfies the goal.
    bool getGoalStop() const { return goalStop_; }

    /// \brief What reuseTree() kept of the tree.
    struct TreeReuseReport
    {
        /// \brief Nodes kept: below the new root and valid in the current world (the root included).
        std::size_t kept{0};
        /// \brief Nodes dropped: not reachable from the new root, or in a subtree that fails the
        /// current world at some step.
        std::size_t dropped{0};
        /// \brief True if the kept tree already reaches the goal.
        bool hasSolution{false};
    };
    /// \brief Prepares the tree for online re-planning, after the robot executed the first
    /// \a executedSteps propagation steps of the best path found so far and the world (the
    /// validity checker's obstacles, the propagator's measurement regions) may have changed.
    /// \a current, the belief the robot is in now, becomes the root and the problem definition's
    /// only start state; the part of the tree below that point of the best path is kept (an edge
    /// that is partly executed keeps its remaining steps), everything else is dropped. Every kept
    /// edge is re-propagated from its re-propagated parent with its stored control, so the beliefs
    /// follow the new measurement regions, and checked at every step against the current validity
    /// checker (and path-wise risk); a failing edge is dropped with its subtree. Costs restart at the
    /// new root, witnesses are rebuilt, statistics (iterations, time to first solution, cost history)
    /// restart. Without a best path only the root is kept. The next solve() continues from this tree.
    /// \throws ompl::Exception if \a current is outside the bounds or violates the chance constraint.
    TreeReuseReport reuseTree(const ompl::base::State *current, unsigned executedSteps);

    /// \brief Number of nodes in the tree (active and inactive).
    std::size_t treeSize() const override { return treeSize_; }
    /// \brief Number of active nodes.
    std::size_t activeSize() const;
    /// \brief Number of witnesses (pruning representatives' regions).
    std::size_t witnessCount() const;
    /// \brief Exact metric evaluations by the node and witness searches since setup() (diagnostics).
    unsigned long long distanceEvaluations() const;

private:
    struct Motion;
    struct Witness;
    struct ActiveRef; // an active node in nn_, with what the selection compares (no pointer chasing)
    struct WitnessStore;

    EdgeResult extend(EdgePropagator &edges, ompl::control::ControlSampler &controls, const Motion &from,
                      ompl::control::Control *control, ompl::base::State *to);
    Motion *selectNode(ompl::base::State *sample, bool certain); // may overwrite the sample's covariance
    void makePointBelief(ompl::base::State *sample) const;
    Witness *findWitness(Motion *node);
    double sigmaTrace(const ompl::base::State *state) const;
    bool dominates(const Motion *a, const Motion *b) const;
    void addActive(Motion *m);
    void deactivate(Motion *m);
    void removeInactiveLeaves(Motion *node, std::vector<Motion *> *removed = nullptr);
    Motion *newMotion(const ompl::control::Control *control) const; // a copy of control (null: the null control)
    void freeMotion(Motion *m);
    void freeWitnesses();
    ompl::control::PathControl *pathTo(const Motion *node) const;
    double costToGo(const ompl::base::State *state) const;
    bool hopeless(const Motion *m) const;
    void boundTree();
    void sampleIteration(ompl::base::State *sample);
    const std::vector<Motion *> &bestBranch();
    void sampleNearBestPath(ompl::base::State *sample);
    void informedUniform(ompl::base::State *sample);
    double lowerBound(const ompl::base::State *state) const;
    void startRadii();
    void advanceRadii();
    bool tryShortcut(EdgePropagator &edges, ompl::base::State *scratch, std::chrono::steady_clock::time_point t0);
    void admit(Motion *m);
    void pruneDominated(Witness *w, Motion *m);

    const ompl::control::SpaceInformation *siC_;
    std::unique_ptr<belief::BeliefNeighbors<ActiveRef>> nn_;        // the active nodes
    std::unique_ptr<belief::BeliefNeighbors<Witness *>> witnesses_; // the witnesses (in witnessStore_)
    std::unique_ptr<WitnessStore> witnessStore_;                    // owns the witnesses
    unsigned inlineControlDim_{0}; // the RealVectorControlSpace's dimension (controls in the Motion's block); 0: none
    std::vector<Motion *> allMotions_; // owned: the tree's nodes, active and inactive
    std::size_t activeCount_{0};       // active nodes
    ompl::control::DirectedControlSamplerPtr controlSampler_;
    ompl::base::StateSamplerPtr sampler_;
    ompl::base::OptimizationObjectivePtr opt_;
    ompl::RNG rng_;

    double goalBias_{0.05};
    double selectionRadius_{5.0};
    double pruningRadius_{1.0};
    bool pathRisk_{false};
    bool sigmaDominance_{false};
    double certainSelection_{problem::PlannerSettings{}.certainSelection};
    bool certainPoint_{problem::PlannerSettings{}.certainPoint};
    bool certainGoal_{problem::PlannerSettings{}.certainGoal};
    bool branchAndBound_{problem::PlannerSettings{}.branchAndBound};
    double improvementBias_{problem::PlannerSettings{}.improvementBias};
    double radiusDecay_{problem::PlannerSettings{}.radiusDecay};
    double shortcutBias_{problem::PlannerSettings{}.shortcutBias};
    std::unique_ptr<LinearSteering> steering_; // shortcuts (null if the system has no linear steering)
    unsigned radiusStage_{10000};
    // Radii in use (SST*'s schedule shrinks them), the schedule's stage and next stage start.
    double deltaBN_{5.0};
    double deltaS_{1.0};
    unsigned stage_{0};
    double nextStage_{0.0};
    const risk::ChanceGoal *boundGoal_{nullptr};  // set if branch and bound applies (objective and goal allow it)
    std::vector<std::vector<double>> startMeans_; // workspace means of the starts (informed sampling)
    std::vector<Motion *> branch_;                // bestBranch()'s buffer, reused across iterations
    std::vector<Motion *> reps_, pruned_;         // pruneDominated()'s buffers
    bool goalStop_{problem::PlannerSettings{}.goalStop};

    Motion *bestGoal_{nullptr};
    std::size_t treeSize_{0};
};
} // namespace gbt::planning
