/// \file RRBT.h
/// \brief Rapidly-exploring Random Belief Trees (Bry and Roy, ICRA 2011) as an OMPL planner on a
/// gbt belief problem: the baseline of the paper's Table I.
#pragma once

#include "gbt/planning/LinearSteering.h"
#include "gbt/planning/PlannerStatistics.h"

#include <Eigen/Core>
#include <ompl/base/Planner.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace gbt::model
{
class BeliefPropagator;
}

namespace gbt::planning
{
class EdgePropagator;

/// \brief Rapidly-exploring Random Belief Trees (A. Bry and N. Roy, "Rapidly-exploring Random
/// Belief Trees for Motion Planning Under Uncertainty", ICRA 2011) on the control space
/// information of a planning::BeliefProblem.
///
/// An RRG is grown over nominal mean states (the first n entries of a belief; sampled uniformly in
/// the mean bounds, or inside the goal with probability goal_bias). Edges are nominal trajectories
/// of the steering function steer(); every edge stores its controls with their step counts. Each
/// vertex holds a set of belief nodes (Sigma, Lambda, cost, parent node, incoming edge), where
/// Sigma and Lambda are the n x n state-frame covariances of BeliefStateSpace. Beliefs are
/// propagated along an edge from a parent node with the problem's BeliefPropagator (Kalman filter
/// and the model's feedback gain K, exactly as belief-A), one BeliefPropagator::propagate() call per
/// step of dt followed by the problem's validity check (chance constraint, mean bounds), exactly as
/// OMPL's propagateWhileValid: so a step whose mean segment meets an obstacle part (a thin wall
/// between two steps) fails like in every other planner. A new node is kept at a
/// vertex only if no node there epsilon-dominates it; it removes the nodes it epsilon-dominates
/// (see dominates()). A FIFO queue re-propagates every new node along all edges leaving its vertex.
/// The cost is the workspace mean path length over every propagation step; the best solution is
/// the cheapest node that satisfies the chance goal.
///
/// Implementation choices (documented, none changes the best cost found for epsilon = 0 under
/// monotone propagation):
/// - A removed node's descendants stay in their vertices' sets (they are valid beliefs); they
///   leave only when something at their own vertex dominates them.
/// - Each node remembers how many edges of its vertex it has been propagated along; re-queued
///   nodes are only propagated along edges added since (propagating a node along the same edge
///   again gives the same belief, which was already accepted or dominated).
/// - Branch and bound (option, default on): a node whose cost plus the mean's distance to the
///   goal (an admissible bound on the remaining path length: a satisfied chance goal needs the
///   mean inside the goal) is not below the best solution cost is neither kept nor expanded.
/// - The termination condition is evaluated once per iteration (so BeliefProblem's iteration
///   limit counts RRBT iterations); an iteration's queue is always processed completely.
///
/// Progress properties like BeliefSST: "best cost", "time to first solution", "iterations",
/// "tree size" (number of belief nodes in the vertices' sets).
class RRBT : public ompl::base::Planner, public PlannerStatistics
{
public:
    /// \brief One control of an edge: nominal control u (m) applied for a number of steps.
    using EdgeControl = SteeredControl;

    /// \brief A directed RRG edge: the nominal trajectory from vertex \a from to vertex \a to.
    struct Edge
    {
        /// \brief Source vertex index.
        std::uint32_t from{0};
        /// \brief Target vertex index.
        std::uint32_t to{0};
        /// \brief The controls in order.
        std::vector<EdgeControl> controls;
        /// \brief Workspace length of the nominal mean trajectory (sum over its steps).
        double length{0.0};
    };

    /// \brief A belief node as seen from outside (for inspection and tests).
    struct BeliefInfo
    {
        /// \brief Index of the node.
        std::uint32_t id{0};
        /// \brief Vertex it belongs to.
        std::uint32_t vertex{0};
        /// \brief Parent node (kNone for the start node).
        std::uint32_t parent{0};
        /// \brief Edge it was propagated along (kNone for the start node).
        std::uint32_t edge{0};
        /// \brief Cost from the start (workspace mean path length).
        double cost{0.0};
        /// \brief The full belief: mean (n), Sigma (n x n), Lambda (n x n), as BeliefStateSpace.
        std::vector<double> state;
    };

    /// \brief Reported for every belief offered to a vertex that passed branch and bound.
    struct InsertionEvent
    {
        /// \brief The vertex.
        std::uint32_t vertex{0};
        /// \brief Cost of the offered belief.
        double cost{0.0};
        /// \brief Whether it was kept.
        bool accepted{false};
        /// \brief Number of nodes it removed from the vertex.
        std::size_t removed{0};
        /// \brief Smallest cost among the vertex's nodes after the insertion.
        double minCostAfter{0.0};
    };

    /// \brief "No index".
    static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

    /// \brief A planner on the control space information \a si of a BeliefProblem (a
    /// BeliefStateSpace, a RealVectorControlSpace and a model::BeliefPropagator).
    explicit RRBT(const ompl::control::SpaceInformationPtr &si);
    /// \brief Frees the graph and the planner-data states.
    ~RRBT() override;

    /// \brief Grows the graph until \a ptc; returns EXACT_SOLUTION once a goal belief exists.
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    /// \brief Frees the graph and the belief nodes.
    void clear() override;
    /// \brief Checks the spaces and the propagator; sets the default range.
    void setup() override;
    /// \brief The belief tree: the nodes held by the vertices and their ancestors, edges from parent
    /// to child (the RRG itself is available through edges()).
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /// \brief Probability of sampling the vertex mean inside the goal, in [0, 1]; default 0.05.
    void setGoalBias(double b) { goalBias_ = b; }
    /// \brief Probability of sampling inside the goal.
    double getGoalBias() const { return goalBias_; }
    /// \brief Longest extension towards a sample (Euclidean, mean space); 0 = 0.2 times the
    /// diagonal of the mean bounds (set in setup()). Default 0.
    void setRange(double r) { range_ = r; }
    /// \brief The extension range.
    double getRange() const { return range_; }
    /// \brief Factor on the RRG connection radius gamma (log n / n)^(1/dim), where gamma =
    /// 2 (1 + 1/dim)^(1/dim) (volume / unit-ball volume)^(1/dim) (Karaman and Frazzoli) and dim the
    /// mean dimension n; the radius is also capped by the range. Default 1.0 (Karaman and
    /// Frazzoli's bound for asymptotic optimality). A smaller factor can find a first solution
    /// sooner but end costlier (compare with gbt bench, params: {radius_factor: f};
    /// docs/bench-format.md).
    void setRadiusFactor(double f) { radiusFactor_ = f; }
    /// \brief The connection radius factor.
    double getRadiusFactor() const { return radiusFactor_; }
    /// \brief Dominance tolerance epsilon (units of Sigma and Lambda); default 0.01.
    void setEpsilon(double e) { epsilon_ = e; }
    /// \brief The dominance tolerance.
    double getEpsilon() const { return epsilon_; }
    /// \brief Branch-and-bound pruning against the best solution (see the class notes); default on.
    void setBranchAndBound(bool on) { branchAndBound_ = on; }
    /// \brief Whether branch and bound is on.
    bool getBranchAndBound() const { return branchAndBound_; }
    /// \brief Largest number of propagation steps of one edge; default 400.
    void setMaxEdgeSteps(unsigned s) { maxEdgeSteps_ = s; }
    /// \brief Largest number of propagation steps of one edge.
    unsigned getMaxEdgeSteps() const { return maxEdgeSteps_; }
    /// \brief Called for every belief offered to a vertex (for instrumentation); empty by default.
    void setInsertionObserver(std::function<void(const InsertionEvent &)> f) { observer_ = std::move(f); }

    /// \brief Steering: controls that take the nominal mean x_nominal+ = A x_nominal + B u from
    /// \a from to \a to (n values each). The horizon N is the smallest one found (from a lower bound
    /// given by the speed limits; doubling, then bisection) for which the fixed-horizon
    /// minimum-energy solution of the discrete system with K = max(ceil(N / steps_max), ceil(n / m))
    /// piecewise-constant controls (segment lengths as equal as possible, energy sum_k s_k |u_k|^2)
    /// reaches \a to within the control bounds with every step's mean in the bounds. For the
    /// single integrator this is the straight line at the largest speed the
    /// per-axis bounds allow. Edges whose nominal mean path (the segment of some step) meets a segment
    /// obstacle part of the propagator (BeliefPropagator::segmentObstacles(), read on every call)
    /// are rejected: no belief can follow them. Returns false if no horizon up to the maximum edge
    /// steps works.
    bool steer(const double *from, const double *to, Edge &edge) const;

    /// \brief Epsilon-dominance: a dominates b iff cost_a <= cost_b, Sigma_a <= Sigma_b + eps I and
    /// Lambda_a <= Lambda_b + eps I in the Loewner order (symmetric n x n, state frame, each packed as
    /// in belief::BeliefStateSpace: belief::packSymmetric()).
    static bool dominates(const double *sigmaA, const double *lambdaA, double costA, const double *sigmaB,
                          const double *lambdaB, double costB, unsigned n, double eps);

    /// \brief Number of RRG vertices.
    std::size_t numVertices() const { return vertices_.size(); }
    /// \brief Mean of vertex \a v (n values).
    Eigen::VectorXd vertexMean(std::uint32_t v) const;
    /// \brief All RRG edges.
    const std::vector<Edge> &edges() const { return edges_; }
    /// \brief The belief nodes currently held by vertex \a v.
    std::vector<BeliefInfo> beliefsAt(std::uint32_t v) const;
    /// \brief Propagates the belief \a state (n + 2 n^2 values) along edge \a e with the planner's
    /// propagator (planning::EdgePropagator: one step of dt at a time, with the segment test and the validity
    /// check of every step); writes the result and the added length. False if a step fails.
    bool propagateAlong(const double *state, std::uint32_t e, std::vector<double> &result, double &length) const;

    /// \brief Number of belief nodes held by the vertices.
    std::size_t treeSize() const override { return liveNodes_; }

private:
    struct Node
    {
        std::uint32_t vertex{0};
        std::uint32_t parent{kNone};
        std::uint32_t edge{kNone};
        std::uint32_t nextEdge{0}; // edges of the vertex's out list already propagated along
        std::size_t offset{0};     // belief values in pool_
        double cost{0.0};
        bool live{true};
    };
    struct Vertex
    {
        std::vector<double> mean;
        std::vector<std::uint32_t> nodes; // live belief nodes
        std::vector<std::uint32_t> out;   // outgoing edges
        double goalDistance{0.0};         // distance of the mean to the goal (0 inside)
    };

    std::uint32_t addVertex(const double *mean);
    std::uint32_t addEdge(Edge &&edge);
    /// Offers a belief at vertex v; returns the new node or kNone.
    std::uint32_t append(std::uint32_t v, const double *state, double cost, std::uint32_t parent, std::uint32_t edge);
    bool boundPrunes(std::uint32_t v, double cost) const;
    void processQueue();
    void recordSolution(std::uint32_t node);
    double connectionRadius() const;
    const double *nodeState(std::uint32_t i) const { return pool_.data() + nodes_[i].offset; }

    const ompl::control::SpaceInformation *siC_;
    const model::BeliefPropagator *propagator_{nullptr};
    unsigned n_{0}, m_{0}, d_{0}, stateSize_{0};
    std::unique_ptr<LinearSteering> steering_; // the edges' nominal controls (steer())
    double dt_{0.1};
    unsigned minSteps_{1}, maxSteps_{1};

    std::vector<Vertex> vertices_;
    std::vector<Edge> edges_;
    std::vector<Node> nodes_;
    std::vector<double> pool_;
    std::deque<std::uint32_t> queue_;
    std::shared_ptr<ompl::NearestNeighbors<std::uint32_t>> nn_;
    std::size_t liveNodes_{0};
    ompl::RNG rng_;
    std::chrono::steady_clock::time_point t0_;
    std::unique_ptr<EdgePropagator> edgePropagator_; // propagation along edges (scratch states inside)
    std::vector<double> query_;                      // mean of the nearest-neighbour query (index kNone)
    mutable std::vector<ompl::base::State *> dataStates_;

    double goalBias_{0.05};
    double range_{0.0};
    double radiusFactor_{1.0};
    double epsilon_{0.01};
    bool branchAndBound_{true};
    unsigned maxEdgeSteps_{400};
    double gamma_{0.0};
    std::function<void(const InsertionEvent &)> observer_;

    std::uint32_t bestNode_{kNone};
    mutable unsigned long long propagations_{0};     // edge propagations started
    mutable unsigned long long propagationSteps_{0}; // belief propagation steps
};
} // namespace gbt::planning
