#include "gbt/planning/RRBT.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/planning/EdgePropagator.h"
#include "gbt/planning/LinearSteering.h"
#include "gbt/planning/PathLengthObjective.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/Exception.h>

namespace gbt::planning
{
namespace
{
using Clock = std::chrono::steady_clock;
using BeliefState = belief::BeliefStateSpace::StateType;

/// A belief state that views an external array (no copy).
struct StateView
{
    BeliefState state;
    explicit StateView(const double *values) { state.values = const_cast<double *>(values); }
    const ompl::base::State *get() const { return &state; }
};

/// X <= Y + eps I in the Loewner order (symmetric n x n, packed as in the belief state): Y - X + eps I is PSD.
bool loewnerLeq(const double *packedX, const double *packedY, unsigned n, double eps)
{
    double X[belief::kMaxStateDim * belief::kMaxStateDim], Y[belief::kMaxStateDim * belief::kMaxStateDim];
    belief::unpackSymmetric(packedX, Eigen::Map<Eigen::MatrixXd>(X, n, n));
    belief::unpackSymmetric(packedY, Eigen::Map<Eigen::MatrixXd>(Y, n, n));
    double scale = 1.0;
    for (unsigned i = 0; i < n; ++i)
    {
        const double dii = Y[i + i * n] - X[i + i * n] + eps;
        scale += std::abs(Y[i + i * n]) + std::abs(X[i + i * n]);
        if (dii < -1e-12 * (1.0 + std::abs(Y[i + i * n])))
            return false;
    }
    const double tol = 1e-12 * scale;
    if (n == 1)
        return true;
    if (n == 2)
    {
        const double a = Y[0] - X[0] + eps + tol, c = Y[3] - X[3] + eps + tol;
        const double b = 0.5 * ((Y[1] - X[1]) + (Y[2] - X[2]));
        return a * c - b * b >= -tol * (a + c);
    }
    constexpr int kMax = static_cast<int>(belief::kMaxStateDim);
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
    const Eigen::Map<const Eigen::MatrixXd> x(X, n, n), y(Y, n, n);
    Mat M = 0.5 * ((y - x) + (y - x).transpose());
    M.diagonal().array() += eps + tol;
    return Eigen::LLT<Mat>(M).info() == Eigen::Success;
}

double unitBallVolume(unsigned dim)
{
    return std::pow(M_PI, 0.5 * dim) / std::tgamma(0.5 * dim + 1.0);
}
} // namespace

RRBT::RRBT(const ompl::control::SpaceInformationPtr &si) : ompl::base::Planner(si, "RRBT"), siC_(si.get())
{
    specs_.approximateSolutions = false;
    specs_.optimizingPaths = true;
    specs_.directed = true;
    Planner::declareParam<double>("goal_bias", this, &RRBT::setGoalBias, &RRBT::getGoalBias, "0.:.05:1.");
    Planner::declareParam<double>("range", this, &RRBT::setRange, &RRBT::getRange, "0.:1.:10000.");
    Planner::declareParam<double>("radius_factor", this, &RRBT::setRadiusFactor, &RRBT::getRadiusFactor, "0.:.1:10.");
    Planner::declareParam<double>("epsilon", this, &RRBT::setEpsilon, &RRBT::getEpsilon, "0.:.001:10.");
    Planner::declareParam<bool>("branch_and_bound", this, &RRBT::setBranchAndBound, &RRBT::getBranchAndBound, "0,1");
    Planner::declareParam<unsigned>("max_edge_steps", this, &RRBT::setMaxEdgeSteps, &RRBT::getMaxEdgeSteps,
                                    "1:1:100000");
    for (const auto &[name, query] : progressProperties())
        addPlannerProgressProperty(name, query);
}

RRBT::~RRBT()
{
    clear();
}

void RRBT::setup()
{
    Planner::setup();
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si_->getStateSpace().get());
    if (space == nullptr)
        throw ompl::Exception(getName(), "needs a BeliefStateSpace");
    const auto *cspace = dynamic_cast<const ompl::control::RealVectorControlSpace *>(siC_->getControlSpace().get());
    if (cspace == nullptr)
        throw ompl::Exception(getName(), "needs a RealVectorControlSpace");
    propagator_ = dynamic_cast<const model::BeliefPropagator *>(siC_->getStatePropagator().get());
    if (propagator_ == nullptr)
        throw ompl::Exception(getName(), "needs a gbt::model::BeliefPropagator as the state propagator");
    const model::LinearSystem &sys = propagator_->system();
    n_ = space->stateDim();
    d_ = space->workspaceDim();
    m_ = sys.controlDim();
    stateSize_ = belief::BeliefStateSpace::valueCount(n_); // the belief and its miss accounting
    steering_ = std::make_unique<LinearSteering>(*siC_, getName());
    dt_ = siC_->getPropagationStepSize();
    minSteps_ = std::max(1u, siC_->getMinControlDuration());
    maxSteps_ = std::max(minSteps_, siC_->getMaxControlDuration());

    const auto &bounds = space->getBounds();
    double volume = 1.0, diag2 = 0.0;
    for (unsigned i = 0; i < n_; ++i)
    {
        const double w = bounds.high[i] - bounds.low[i];
        volume *= w;
        diag2 += w * w;
    }
    if (range_ <= 0.0)
        range_ = 0.2 * std::sqrt(diag2);
    const double dim = n_;
    gamma_ = 2.0 * std::pow(1.0 + 1.0 / dim, 1.0 / dim) * std::pow(volume / unitBallVolume(n_), 1.0 / dim);

    if (!nn_)
        nn_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<std::uint32_t>>();
    nn_->setDistanceFunction(
        [this](const std::uint32_t &a, const std::uint32_t &b)
        {
            const double *x = a == kNone ? query_.data() : vertices_[a].mean.data();
            const double *y = b == kNone ? query_.data() : vertices_[b].mean.data();
            double s = 0.0;
            for (unsigned i = 0; i < n_; ++i)
                s += (x[i] - y[i]) * (x[i] - y[i]);
            return std::sqrt(s);
        });
    edgePropagator_ = std::make_unique<EdgePropagator>(
        si_, pdef_ && pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : nullptr);
    query_.assign(n_, 0.0);
}

void RRBT::clear()
{
    Planner::clear();
    vertices_.clear();
    edges_.clear();
    nodes_.clear();
    pool_.clear();
    queue_.clear();
    if (nn_)
        nn_->clear();
    liveNodes_ = 0;
    propagations_ = 0;
    propagationSteps_ = 0;
    for (ompl::base::State *s : dataStates_)
        si_->freeState(s);
    dataStates_.clear();
    bestNode_ = kNone;
    resetStatistics();
}

bool RRBT::dominates(const double *sigmaA, const double *lambdaA, double costA, const double *sigmaB,
                     const double *lambdaB, double costB, unsigned n, double eps)
{
    return costA <= costB && loewnerLeq(sigmaA, sigmaB, n, eps) && loewnerLeq(lambdaA, lambdaB, n, eps);
}

bool RRBT::steer(const double *from, const double *to, Edge &edge) const
{
    return steering_->steer(from, to, maxEdgeSteps_, edge.controls, edge.length);
}

bool RRBT::propagateAlong(const double *state, std::uint32_t e, std::vector<double> &result, double &length) const
{
    result.resize(stateSize_);
    length = 0.0;
    ++propagations_;
    // One step of dt at a time with every check (planning::EdgePropagator): the validity check and the
    // test of the step's mean segment against the obstacle parts.
    const StateView from(state);
    BeliefState to;
    to.values = result.data();
    ompl::control::RealVectorControlSpace::ControlType control;
    bool first = true;
    for (const EdgeControl &c : edges_[e].controls)
    {
        control.values = const_cast<double *>(c.u.data());
        const EdgeResult r = edgePropagator_->propagate(first ? from.get() : &to, &control, c.steps, 0.0, &to);
        first = false;
        propagationSteps_ += r.steps + (r.complete ? 0 : 1);
        if (!r.complete)
            return false;
        length += r.cost;
    }
    if (first)
        std::copy(state, state + stateSize_, result.begin());
    return true;
}

std::uint32_t RRBT::addVertex(const double *mean)
{
    Vertex v;
    v.mean.assign(mean, mean + n_);
    // The goal test needs a whole belief; only its mean matters for the distance.
    std::vector<double> probe(stateSize_, 0.0);
    std::copy(mean, mean + n_, probe.begin());
    const auto *goal = dynamic_cast<const ompl::base::GoalRegion *>(pdef_->getGoal().get());
    v.goalDistance = goal != nullptr ? goal->distanceGoal(StateView(probe.data()).get()) : 0.0;
    vertices_.push_back(std::move(v));
    return static_cast<std::uint32_t>(vertices_.size() - 1);
}

std::uint32_t RRBT::addEdge(Edge &&edge)
{
    edges_.push_back(std::move(edge));
    const auto id = static_cast<std::uint32_t>(edges_.size() - 1);
    vertices_[edges_.back().from].out.push_back(id);
    return id;
}

bool RRBT::boundPrunes(std::uint32_t v, double cost) const
{
    // Admissible: the remaining path is at least the distance from the mean to the goal (a
    // satisfied chance goal needs the mean inside it); 1e-9 absorbs the vertex/node mean gap.
    return branchAndBound_ && cost + vertices_[v].goalDistance - 1e-9 >= bestCost_;
}

std::uint32_t RRBT::append(std::uint32_t v, const double *state, double cost, std::uint32_t parent, std::uint32_t edge)
{
    Vertex &V = vertices_[v];
    using Space = belief::BeliefStateSpace;
    const double *sigma = state + Space::sigmaOffset(n_), *lambda = state + Space::lambdaOffset(n_);
    // A node dominates only if it also carries no more missed-measurement charge (pending included).
    const unsigned k = belief::BeliefStateSpace::beliefValueCount(n_);
    auto missLeq = [k](const double *a, const double *b) { return a[k] + a[k + 1] <= b[k] + b[k + 1]; };
    InsertionEvent event;
    event.vertex = v;
    event.cost = cost;
    bool rejected = false;
    for (std::uint32_t id : V.nodes)
    {
        const double *s = nodeState(id);
        if (dominates(s + Space::sigmaOffset(n_), s + Space::lambdaOffset(n_), nodes_[id].cost, sigma, lambda, cost, n_,
                      epsilon_) &&
            missLeq(s, state))
        {
            rejected = true;
            break;
        }
    }
    std::uint32_t created = kNone;
    if (!rejected)
    {
        auto keep = V.nodes.begin();
        for (auto it = V.nodes.begin(); it != V.nodes.end(); ++it)
        {
            const double *s = nodeState(*it);
            if (dominates(sigma, lambda, cost, s + Space::sigmaOffset(n_), s + Space::lambdaOffset(n_),
                          nodes_[*it].cost, n_, epsilon_) &&
                missLeq(state, s))
            {
                nodes_[*it].live = false;
                --liveNodes_;
                ++event.removed;
            }
            else
                *keep++ = *it;
        }
        V.nodes.erase(keep, V.nodes.end());

        Node node;
        node.vertex = v;
        node.parent = parent;
        node.edge = edge;
        node.cost = cost;
        node.offset = pool_.size();
        pool_.insert(pool_.end(), state, state + stateSize_);
        nodes_.push_back(node);
        created = static_cast<std::uint32_t>(nodes_.size() - 1);
        V.nodes.push_back(created);
        ++liveNodes_;
        queue_.push_back(created);
        if (V.goalDistance <= 1e-9 && cost < bestCost_ &&
            pdef_->getGoal()->isSatisfied(StateView(nodeState(created)).get()))
            recordSolution(created);
    }
    if (observer_)
    {
        event.accepted = created != kNone;
        event.minCostAfter = std::numeric_limits<double>::infinity();
        for (std::uint32_t id : V.nodes)
            event.minCostAfter = std::min(event.minCostAfter, nodes_[id].cost);
        observer_(event);
    }
    return created;
}

void RRBT::recordSolution(std::uint32_t node)
{
    bestNode_ = node;
    bestCost_ = nodes_[node].cost;
    const double t = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (timeToFirst_ < 0.0)
        timeToFirst_ = t;
    costHistory_.emplace_back(t, bestCost_);
    OMPL_DEBUG("%s: solution of cost %.3f after %.3f s", getName().c_str(), bestCost_, t);
}

void RRBT::processQueue()
{
    std::vector<double> result(stateSize_);
    while (!queue_.empty())
    {
        const std::uint32_t id = queue_.front();
        queue_.pop_front();
        if (!nodes_[id].live || boundPrunes(nodes_[id].vertex, nodes_[id].cost))
            continue;
        const Vertex &V = vertices_[nodes_[id].vertex];
        const auto end = static_cast<std::uint32_t>(V.out.size());
        for (std::uint32_t k = nodes_[id].nextEdge; k < end; ++k)
        {
            const std::uint32_t e = V.out[k];
            const Edge &edge = edges_[e];
            const double cost = nodes_[id].cost;
            if (boundPrunes(edge.to, cost + edge.length - 1e-9))
                continue;
            double length = 0.0;
            if (propagateAlong(nodeState(id), e, result, length) && !boundPrunes(edge.to, cost + length))
                append(edge.to, result.data(), cost + length, id, e);
            // append() may kill this node only through a dominating node at its own vertex, which
            // no edge leaving the vertex leads to; keep going either way.
        }
        nodes_[id].nextEdge = end;
    }
}

double RRBT::connectionRadius() const
{
    const double card = static_cast<double>(vertices_.size() + 1);
    const double r = radiusFactor_ * gamma_ * std::pow(std::log(card) / card, 1.0 / n_);
    return std::min(r, range_);
}

Eigen::VectorXd RRBT::vertexMean(std::uint32_t v) const
{
    return Eigen::Map<const Eigen::VectorXd>(vertices_.at(v).mean.data(), n_);
}

std::vector<RRBT::BeliefInfo> RRBT::beliefsAt(std::uint32_t v) const
{
    std::vector<BeliefInfo> out;
    for (std::uint32_t id : vertices_.at(v).nodes)
    {
        BeliefInfo b;
        b.id = id;
        b.vertex = v;
        b.parent = nodes_[id].parent;
        b.edge = nodes_[id].edge;
        b.cost = nodes_[id].cost;
        b.state.assign(nodeState(id), nodeState(id) + stateSize_);
        out.push_back(std::move(b));
    }
    return out;
}

ompl::base::PlannerStatus RRBT::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    t0_ = Clock::now();
    auto *goalS = dynamic_cast<ompl::base::GoalSampleableRegion *>(pdef_->getGoal().get());

    while (const ompl::base::State *st = pis_.nextStart())
    {
        if (!vertices_.empty())
        {
            OMPL_WARN("%s: only the first start state is used", getName().c_str());
            break;
        }
        const double *values = st->as<BeliefState>()->values;
        const std::uint32_t v = addVertex(values);
        nn_->add(v);
        append(v, values, 0.0, kNone, kNone);
        queue_.clear();
    }
    if (vertices_.empty())
    {
        OMPL_ERROR("%s: There are no valid initial states!", getName().c_str());
        return ompl::base::PlannerStatus::INVALID_START;
    }
    OMPL_INFORM("%s: range %.3f, gamma %.3f, epsilon %g, %zu vertices already in the graph", getName().c_str(), range_,
                gamma_, epsilon_, vertices_.size());

    const auto &bounds = si_->getStateSpace()->as<belief::BeliefStateSpace>()->getBounds();
    ompl::base::State *goalSample = si_->allocState();
    std::vector<double> xr(n_), xnew(n_);
    struct Probe
    {
        std::uint32_t node;
        double length;
        std::vector<double> state;
    };
    std::vector<Probe> probes;
    std::vector<double> result(stateSize_);
    std::vector<std::uint32_t> near;

    while (!ptc)
    {
        ++iterations_;
        if (goalS != nullptr && rng_.uniform01() < goalBias_ && goalS->canSample())
        {
            goalS->sampleGoal(goalSample);
            const double *m = goalSample->as<BeliefState>()->mean();
            std::copy(m, m + n_, xr.begin());
        }
        else
            for (unsigned i = 0; i < n_; ++i)
                xr[i] = rng_.uniformReal(bounds.low[i], bounds.high[i]);

        std::copy(xr.begin(), xr.end(), query_.begin());
        const std::uint32_t vNear = nn_->nearest(kNone);
        const double *xn = vertices_[vNear].mean.data();
        double dist = 0.0;
        for (unsigned i = 0; i < n_; ++i)
            dist += (xr[i] - xn[i]) * (xr[i] - xn[i]);
        dist = std::sqrt(dist);
        if (dist < 1e-9)
            continue;
        const double t = std::min(1.0, range_ / dist);
        for (unsigned i = 0; i < n_; ++i)
            xnew[i] = xn[i] + t * (xr[i] - xn[i]);

        Edge e;
        if (!steer(xn, xnew.data(), e))
            continue;
        // The new vertex is kept only if some belief at the nearest vertex reaches it safely.
        const std::uint32_t probeEdge = static_cast<std::uint32_t>(edges_.size());
        e.from = vNear;
        e.to = static_cast<std::uint32_t>(vertices_.size());
        edges_.push_back(std::move(e));
        probes.clear();
        for (std::uint32_t id : vertices_[vNear].nodes)
        {
            double length = 0.0;
            if (propagateAlong(nodeState(id), probeEdge, result, length))
                probes.push_back({id, length, result});
        }
        Edge probe = std::move(edges_.back());
        edges_.pop_back();
        if (probes.empty())
            continue;

        const std::uint32_t vNew = addVertex(xnew.data());
        const std::uint32_t eNear = addEdge(std::move(probe));
        const auto eNearSlot = static_cast<std::uint32_t>(vertices_[vNear].out.size() - 1);
        Edge back;
        if (steer(xnew.data(), vertices_[vNear].mean.data(), back))
        {
            back.from = vNew;
            back.to = vNear;
            addEdge(std::move(back));
        }
        std::copy(xnew.begin(), xnew.end(), query_.begin());
        nn_->nearestR(kNone, connectionRadius(), near);
        near.erase(std::remove(near.begin(), near.end(), vNear), near.end());
        for (std::uint32_t w : near)
        {
            Edge in, out;
            if (steer(vertices_[w].mean.data(), xnew.data(), in))
            {
                in.from = w;
                in.to = vNew;
                addEdge(std::move(in));
            }
            if (steer(xnew.data(), vertices_[w].mean.data(), out))
            {
                out.from = vNew;
                out.to = w;
                addEdge(std::move(out));
            }
        }
        nn_->add(vNew);

        for (const Probe &p : probes)
        {
            if (!nodes_[p.node].live || nodes_[p.node].nextEdge != eNearSlot)
                continue;
            nodes_[p.node].nextEdge = eNearSlot + 1;
            if (!boundPrunes(vNew, nodes_[p.node].cost + p.length))
                append(vNew, p.state.data(), nodes_[p.node].cost + p.length, p.node, eNear);
        }
        for (std::uint32_t id : vertices_[vNear].nodes)
            queue_.push_back(id);
        for (std::uint32_t w : near)
            for (std::uint32_t id : vertices_[w].nodes)
                queue_.push_back(id);
        processQueue();
    }
    si_->freeState(goalSample);

    OMPL_INFORM("%s: %zu vertices, %zu edges, %zu belief nodes (%zu created), %llu edge propagations (%llu steps), "
                "%llu iterations, best cost %.3f",
                getName().c_str(), vertices_.size(), edges_.size(), liveNodes_, nodes_.size(), propagations_,
                propagationSteps_, iterations_, bestCost_);
    if (bestNode_ == kNone)
        return ompl::base::PlannerStatus::TIMEOUT;

    // The path: the chain of edges replayed from the start belief with the same propagator
    // steps that produced the nodes (so it reproduces them exactly).
    std::vector<std::uint32_t> chain;
    for (std::uint32_t id = bestNode_; nodes_[id].parent != kNone; id = nodes_[id].parent)
        chain.push_back(nodes_[id].edge);
    std::uint32_t root = bestNode_;
    while (nodes_[root].parent != kNone)
        root = nodes_[root].parent;
    auto path = std::make_shared<ompl::control::PathControl>(si_);
    std::vector<double> cur(nodeState(root), nodeState(root) + stateSize_), next(stateSize_);
    path->append(StateView(cur.data()).get());
    ompl::control::Control *control = siC_->allocControl();
    double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it)
        for (const EdgeControl &c : edges_[*it].controls)
        {
            std::copy(c.u.data(), c.u.data() + m_, u);
            for (unsigned s = 0; s < c.steps; ++s)
            {
                propagator_->advance(cur.data(), u, next.data());
                cur.swap(next);
            }
            path->append(StateView(cur.data()).get(), control, c.steps * dt_);
        }
    siC_->freeControl(control);
    ompl::base::PlannerSolution psol(path);
    psol.setPlannerName(getName());
    if (pdef_->hasOptimizationObjective())
        psol.setOptimized(pdef_->getOptimizationObjective(), ompl::base::Cost(bestCost_), false);
    pdef_->addSolutionPath(psol);
    return {true, false};
}

void RRBT::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    for (ompl::base::State *s : dataStates_)
        si_->freeState(s);
    dataStates_.clear();
    // The belief tree: every node held by a vertex, with its ancestors (a removed ancestor stays
    // the parent of its descendants).
    std::vector<unsigned> index(nodes_.size(), std::numeric_limits<unsigned>::max());
    auto vertexOf = [&](std::uint32_t id)
    {
        if (index[id] == std::numeric_limits<unsigned>::max())
        {
            ompl::base::State *s = si_->allocState();
            std::copy(nodeState(id), nodeState(id) + stateSize_, s->as<BeliefState>()->values);
            dataStates_.push_back(s);
            const ompl::base::PlannerDataVertex pv(s);
            index[id] = nodes_[id].parent == kNone ? data.addStartVertex(pv)
                                                   : (id == bestNode_ ? data.addGoalVertex(pv) : data.addVertex(pv));
        }
        return index[id];
    };
    std::vector<bool> linked(nodes_.size(), false); // the edge from the node's parent is added
    auto addChain = [&](std::uint32_t id)
    {
        vertexOf(id);
        for (std::uint32_t c = id; nodes_[c].parent != kNone && !linked[c]; c = nodes_[c].parent)
        {
            data.addEdge(vertexOf(nodes_[c].parent), vertexOf(c));
            linked[c] = true;
        }
    };
    if (bestNode_ != kNone)
        addChain(bestNode_);
    for (const Vertex &v : vertices_)
        for (std::uint32_t id : v.nodes)
            addChain(id);
}
} // namespace gbt::planning
