#include "gbt/planning/BeliefSST.h"

#include "gbt/belief/BeliefNeighbors.h"
#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/planning/EdgePropagator.h"
#include "gbt/planning/LinearSteering.h"
#include "gbt/planning/PathLengthObjective.h"
#include "gbt/risk/BeliefValidityChecker.h"
#include "gbt/risk/ChanceGoal.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <new>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/control/PlannerData.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/tools/config/SelfConfig.h>
#include <ompl/util/Exception.h>
#include <typeinfo>

namespace gbt::planning
{
struct BeliefSST::Motion
{
    ompl::base::State *state{nullptr};
    ompl::control::Control *control{nullptr}; // in the Motion's own block (see newMotion)
    Motion *parent{nullptr};
    double cost{0.0};
    double risk{0.0};             // sum of the per-step collision bounds from the root (path-wise risk only)
    double sigmaTrace{0.0};       // tr Sigma of the state (estimation error; witness dominance only)
    double totalTrace{0.0};       // tr (Sigma + Lambda) of the state (certain selection only)
    double toGo{0.0};             // admissible bound on the cost to go (branch and bound only)
    std::size_t index{0};         // position in allMotions_
    Witness *sharedWith{nullptr}; // the witness whose position is this node's state (see Witness)
    // The 4-byte fields last: no padding between the 8-byte ones.
    unsigned steps{0};
    unsigned numChildren{0};
    std::uint32_t handle{0}; // in nn_ while active
    bool inactive{false};
    bool bounded{false}; // out of nn_ by branch and bound, still a witness representative
};

struct BeliefSST::ActiveRef
{
    Motion *motion{nullptr};
    double cost{0.0};
    double totalTrace{0.0};
};

struct BeliefSST::Witness
{
    // The witness's position: the state of the node that created it, shared while that node lives
    // (stateOwner; nodes' states never change while witnesses exist), owned by the witness after.
    ompl::base::State *state{nullptr};
    Motion *stateOwner{nullptr};
    // The representatives, first `rep`, then `others`: one node (the cheapest) under cost-only
    // pruning, so `others` stays unallocated; under Sigma dominance the nodes no other
    // representative dominates in (cost, tr Sigma).
    Motion *rep{nullptr};
    std::unique_ptr<std::vector<Motion *>> others;

    template <class Predicate> bool anyRep(Predicate p) const
    {
        return (rep != nullptr && p(rep)) || (others && std::any_of(others->begin(), others->end(), p));
    }
    // Appends the representatives, in order, to out.
    void listReps(std::vector<Motion *> &out) const
    {
        if (rep != nullptr)
            out.push_back(rep);
        if (others)
            out.insert(out.end(), others->begin(), others->end());
    }
    // Makes reps (in order) the representatives.
    void setReps(const std::vector<Motion *> &reps)
    {
        rep = reps.empty() ? nullptr : reps.front();
        if (reps.size() <= 1)
            others.reset();
        else if (others)
            others->assign(reps.begin() + 1, reps.end());
        else
            others = std::make_unique<std::vector<Motion *>>(reps.begin() + 1, reps.end());
    }
    void addRep(Motion *m)
    {
        if (rep == nullptr)
            rep = m;
        else if (others)
            others->push_back(m);
        else
            others = std::make_unique<std::vector<Motion *>>(1, m);
    }
};

/// The witnesses, in blocks: a witness is never freed on its own (only all at once), so it needs
/// neither its own heap block nor the allocator's header.
struct BeliefSST::WitnessStore
{
    std::deque<Witness> witnesses;
};

namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

BeliefSST::BeliefSST(const ompl::control::SpaceInformationPtr &si)
  : ompl::base::Planner(si, "BeliefSST"), siC_(si.get()), witnessStore_(std::make_unique<WitnessStore>())
{
    specs_.approximateSolutions = true;
    specs_.optimizingPaths = true;
    specs_.directed = true;
    Planner::declareParam<double>("goal_bias", this, &BeliefSST::setGoalBias, &BeliefSST::getGoalBias, "0.:.05:1.");
    Planner::declareParam<double>("selection_radius", this, &BeliefSST::setSelectionRadius,
                                  &BeliefSST::getSelectionRadius, "0.:.1:100.");
    Planner::declareParam<double>("pruning_radius", this, &BeliefSST::setPruningRadius, &BeliefSST::getPruningRadius,
                                  "0.:.1:100.");
    Planner::declareParam<double>("sampling_bias", this, &BeliefSST::setSamplingBias, &BeliefSST::getSamplingBias,
                                  "0.:.05:1.");
    Planner::declareParam<bool>("path_risk", this, &BeliefSST::setPathRisk, &BeliefSST::getPathRisk, "0,1");
    Planner::declareParam<double>("certain_selection", this, &BeliefSST::setCertainSelection,
                                  &BeliefSST::getCertainSelection, "0.:.05:1.");
    Planner::declareParam<bool>("certain_point", this, &BeliefSST::setCertainPoint, &BeliefSST::getCertainPoint, "0,1");
    Planner::declareParam<bool>("certain_goal", this, &BeliefSST::setCertainGoal, &BeliefSST::getCertainGoal, "0,1");
    Planner::declareParam<bool>("goal_stop", this, &BeliefSST::setGoalStop, &BeliefSST::getGoalStop, "0,1");
    Planner::declareParam<bool>("sigma_dominance", this, &BeliefSST::setSigmaDominance, &BeliefSST::getSigmaDominance,
                                "0,1");
    Planner::declareParam<bool>("branch_bound", this, &BeliefSST::setBranchAndBound, &BeliefSST::getBranchAndBound,
                                "0,1");
    Planner::declareParam<double>("improvement_bias", this, &BeliefSST::setImprovementBias,
                                  &BeliefSST::getImprovementBias, "0.:.05:1.");
    Planner::declareParam<double>("shortcut_bias", this, &BeliefSST::setShortcutBias, &BeliefSST::getShortcutBias,
                                  "0.:.01:1.");
    Planner::declareParam<double>("radius_decay", this, &BeliefSST::setRadiusDecay, &BeliefSST::getRadiusDecay,
                                  "0.05:.05:1.");
    Planner::declareParam<unsigned>("radius_stage", this, &BeliefSST::setRadiusStageIterations,
                                    &BeliefSST::getRadiusStageIterations, "1:1000:10000000");
    for (const auto &[name, query] : progressProperties())
        addPlannerProgressProperty(name, query);
}

BeliefSST::~BeliefSST()
{
    clear();
}

void BeliefSST::setSamplingBias(double p)
{
    auto *space = dynamic_cast<belief::BeliefStateSpace *>(si_->getStateSpace().get());
    if (space == nullptr)
        throw ompl::Exception(getName(), "sampling_bias needs a BeliefStateSpace");
    auto options = space->getCovarianceSampling();
    options.pBias = p;
    space->setCovarianceSampling(options);
    sampler_.reset();
}

double BeliefSST::getSamplingBias() const
{
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si_->getStateSpace().get());
    return space != nullptr ? space->getCovarianceSampling().pBias : 0.0;
}

void BeliefSST::setup()
{
    Planner::setup();
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si_->getStateSpace().get());
    if (space == nullptr)
        throw ompl::Exception(getName(), "needs a BeliefStateSpace");
    if (!nn_ || nn_->size() == 0)
        nn_ = std::make_unique<belief::BeliefNeighbors<ActiveRef>>(space,
                                                                   selectionRadius_ > 0.0 ? selectionRadius_ : 1.0);
    if (!witnesses_ || witnesses_->size() == 0)
        // Cells of four pruning radii: in 6D nearly every node has its own witness, and cells of
        // one radius held about one witness each, whose table, box and block cost more memory
        // than the witness (a query of radius delta_s still reads at most 2 cells per axis).
        witnesses_ = std::make_unique<belief::BeliefNeighbors<Witness *>>(
            space, pruningRadius_ > 0.0 ? 4.0 * pruningRadius_ : 1.0);
    if (allMotions_.empty())
    {
        // Only OMPL's RealVectorControlSpace itself: a derived space may allocate other controls.
        const ompl::control::ControlSpace *cspace = siC_->getControlSpace().get();
        inlineControlDim_ = typeid(*cspace) == typeid(ompl::control::RealVectorControlSpace)
                                ? cspace->as<ompl::control::RealVectorControlSpace>()->getDimension()
                                : 0;
    }
    if (pdef_ && pdef_->hasOptimizationObjective())
        opt_ = pdef_->getOptimizationObjective();
    else
    {
        opt_ = std::make_shared<PathLengthObjective>(si_);
        if (pdef_)
            pdef_->setOptimizationObjective(opt_);
    }
    // The distance of the mean to a chance goal bounds the remaining mean path length from below.
    boundGoal_ = dynamic_cast<const PathLengthObjective *>(opt_.get()) != nullptr && pdef_
                     ? dynamic_cast<const risk::ChanceGoal *>(pdef_->getGoal().get())
                     : nullptr;
    try
    {
        steering_ = std::make_unique<LinearSteering>(*siC_, getName());
    }
    catch (const ompl::Exception &)
    {
        steering_.reset(); // no shortcuts on this system
    }
}

void BeliefSST::clear()
{
    Planner::clear();
    sampler_.reset();
    controlSampler_.reset();
    for (Motion *m : allMotions_)
        freeMotion(m);
    allMotions_.clear();
    activeCount_ = 0;
    freeWitnesses();
    if (nn_)
        nn_->clear();
    bestGoal_ = nullptr;
    resetStatistics();
    treeSize_ = 0;
    startMeans_.clear();
}

std::size_t BeliefSST::activeSize() const
{
    return activeCount_;
}

std::size_t BeliefSST::witnessCount() const
{
    return witnesses_ ? witnesses_->size() : 0;
}

unsigned long long BeliefSST::distanceEvaluations() const
{
    return (nn_ ? nn_->distanceEvaluations() : 0) + (witnesses_ ? witnesses_->distanceEvaluations() : 0);
}

BeliefSST::Motion *BeliefSST::selectNode(ompl::base::State *sample, bool certain)
{
    // Best-near selection: the cheapest active node within delta_BN, else the nearest one. nn_
    // holds the active nodes only.
    ActiveRef best;
    if (certain || (certainSelection_ > 0.0 && rng_.uniform01() < certainSelection_))
    {
        if (certainPoint_)
            makePointBelief(sample);
        if (nn_->bestWithin(
                sample, deltaBN_, [](const ActiveRef &a, const ActiveRef &b) { return a.totalTrace < b.totalTrace; },
                best))
            return best.motion;
    }
    else if (nn_->bestWithin(
                 sample, deltaBN_, [](const ActiveRef &a, const ActiveRef &b) { return a.cost < b.cost; }, best))
        return best.motion;
    return nn_->nearest(sample, best) ? best.motion : nullptr;
}

void BeliefSST::makePointBelief(ompl::base::State *sample) const
{
    // With Sigma = Lambda = 0 the metric's distance to a node of total covariance P is
    // W2^2 = |mu - mu_s|^2 + tr P: near and certain at once.
    const unsigned n = si_->getStateSpace()->as<belief::BeliefStateSpace>()->stateDim();
    auto *s = sample->as<belief::BeliefStateSpace::StateType>();
    std::fill_n(s->sigmaPacked(n), belief::packedSymmetricCount(n), 0.0);
    std::fill_n(s->lambdaPacked(n), belief::packedSymmetricCount(n), 0.0);
}

double BeliefSST::sigmaTrace(const ompl::base::State *state) const
{
    const unsigned n = si_->getStateSpace()->as<belief::BeliefStateSpace>()->stateDim();
    return belief::packedTrace(state->as<belief::BeliefStateSpace::StateType>()->sigmaPacked(n), n);
}

bool BeliefSST::dominates(const Motion *a, const Motion *b) const
{
    // Cost-only pruning (SST): the cheaper node wins, ties to the one already there.
    return a->cost <= b->cost && (!sigmaDominance_ || a->sigmaTrace <= b->sigmaTrace);
}

void BeliefSST::addActive(Motion *m)
{
    const unsigned n = si_->getStateSpace()->as<belief::BeliefStateSpace>()->stateDim();
    // tr Sigma, then Lambda's diagonal added one by one (not tr Sigma + tr Lambda: the selection
    // compares these sums, and this order is the one the planner's trees were measured with).
    const double *L = m->state->as<belief::BeliefStateSpace::StateType>()->lambdaPacked(n);
    m->totalTrace = sigmaTrace(m->state);
    for (unsigned i = 0; i < n; ++i)
        m->totalTrace += L[belief::packedSymmetricIndex(i, i)];
    m->inactive = false;
    m->bounded = false;
    m->handle = nn_->add(ActiveRef{m, m->cost, m->totalTrace}, m->state);
    ++activeCount_;
}

void BeliefSST::deactivate(Motion *m)
{
    m->inactive = true;
    if (m->bounded)
        return; // already out of nn_
    nn_->remove(m->handle);
    --activeCount_;
}

void BeliefSST::freeWitnesses()
{
    if (!witnesses_)
        return;
    for (Witness &w : witnessStore_->witnesses)
    {
        if (w.stateOwner != nullptr)
            w.stateOwner->sharedWith = nullptr;
        else
            si_->freeState(w.state);
    }
    witnessStore_->witnesses.clear();
    witnesses_->clear();
}

BeliefSST::Motion *BeliefSST::newMotion(const ompl::control::Control *control) const
{
    // One block: the Motion, then its control (a RealVectorControlSpace's ControlType and values),
    // one allocation and allocator header instead of three.
    using ControlType = ompl::control::RealVectorControlSpace::ControlType;
    static_assert(sizeof(Motion) % alignof(ControlType) == 0, "the control follows the Motion aligned");
    static_assert(sizeof(ControlType) % alignof(double) == 0, "the values follow the control aligned");
    Motion *m = nullptr;
    if (inlineControlDim_ > 0)
    {
        char *block = static_cast<char *>(
            ::operator new(sizeof(Motion) + sizeof(ControlType) + inlineControlDim_ * sizeof(double)));
        m = new (block) Motion();
        auto *c = new (block + sizeof(Motion)) ControlType();
        c->values = reinterpret_cast<double *>(block + sizeof(Motion) + sizeof(ControlType));
        m->control = c;
    }
    else
    {
        m = new Motion();
        m->control = siC_->allocControl();
    }
    if (control != nullptr)
        siC_->copyControl(m->control, control);
    else
        siC_->nullControl(m->control);
    return m;
}

void BeliefSST::freeMotion(Motion *m)
{
    if (m->sharedWith != nullptr)
        m->sharedWith->stateOwner = nullptr; // the witness keeps the state
    else
        si_->freeState(m->state);
    if (inlineControlDim_ > 0)
    {
        using ControlType = ompl::control::RealVectorControlSpace::ControlType;
        static_cast<ControlType *>(m->control)->~ControlType();
        m->~Motion();
        ::operator delete(static_cast<void *>(m));
    }
    else
    {
        siC_->freeControl(m->control);
        delete m;
    }
}

BeliefSST::Witness *BeliefSST::findWitness(Motion *node)
{
    // The nearest witness matters only if it is within delta_s; otherwise a new witness is made.
    Witness *closest = nullptr;
    double dist = 0.0;
    if (witnesses_->nearestWithin(node->state, deltaS_, closest, dist))
        return closest;
    Witness *w = &witnessStore_->witnesses.emplace_back();
    w->state = node->state;
    w->stateOwner = node;
    node->sharedWith = w;
    witnesses_->add(w, w->state);
    return w;
}

double BeliefSST::costToGo(const ompl::base::State *state) const
{
    // A satisfied chance goal needs the mean inside the goal polytope, so the remaining mean path
    // is at least the mean's distance to it (a lower bound through the faces' planes).
    return boundGoal_ != nullptr ? boundGoal_->distanceGoal(state) : 0.0;
}

bool BeliefSST::hopeless(const Motion *m) const
{
    return branchAndBound_ && boundGoal_ != nullptr && bestGoal_ != nullptr && m->cost + m->toGo >= bestCost_;
}

void BeliefSST::boundTree()
{
    // After a better solution: the active nodes that cannot lie on a cheaper one leave the
    // selection; they stay in the tree and keep representing their witnesses.
    if (!branchAndBound_ || boundGoal_ == nullptr)
        return;
    for (Motion *m : allMotions_)
        if (!m->inactive && !m->bounded && hopeless(m))
        {
            nn_->remove(m->handle);
            m->bounded = true;
            --activeCount_;
        }
}

double BeliefSST::lowerBound(const ompl::base::State *state) const
{
    // Cost of any path from a start through the mean of \a state to the goal, from below.
    const double *mean = state->as<belief::BeliefStateSpace::StateType>()->mean();
    double toCome = std::numeric_limits<double>::infinity();
    for (const auto &s : startMeans_)
        toCome = std::min(toCome, meanStepLength(mean, s.data(), static_cast<unsigned>(s.size())));
    return toCome + costToGo(state);
}

void BeliefSST::sampleIteration(ompl::base::State *sample)
{
    if (bestGoal_ != nullptr && improvementBias_ > 0.0 && rng_.uniform01() < improvementBias_)
    {
        sampleNearBestPath(sample);
        return;
    }
    if (bestGoal_ != nullptr && branchAndBound_ && boundGoal_ != nullptr)
        informedUniform(sample);
    else
        sampler_->sampleUniform(sample);
}

void BeliefSST::informedUniform(ompl::base::State *sample)
{
    // Rejection sampling of the informed set; the last draw is kept if every one was rejected.
    constexpr int kTries = 32;
    for (int i = 0; i < kTries; ++i)
    {
        sampler_->sampleUniform(sample);
        if (lowerBound(sample) < bestCost_)
            return;
    }
}

const std::vector<BeliefSST::Motion *> &BeliefSST::bestBranch()
{
    // The nodes of the best path, start first (no allocation once the buffer has grown).
    branch_.clear();
    for (Motion *m = bestGoal_; m != nullptr; m = m->parent)
        branch_.push_back(m);
    std::reverse(branch_.begin(), branch_.end());
    return branch_;
}

void BeliefSST::sampleNearBestPath(ompl::base::State *sample)
{
    const std::vector<Motion *> &chain = bestBranch();
    const Motion *at = chain[rng_.uniformInt(0, static_cast<int>(chain.size()) - 1)];
    si_->copyState(sample, at->state);
    const auto *space = si_->getStateSpace()->as<belief::BeliefStateSpace>();
    double *mean = sample->as<belief::BeliefStateSpace::StateType>()->mean();
    for (unsigned i = 0; i < space->workspaceDim(); ++i)
        mean[i] += rng_.gaussian(0.0, 0.5 * deltaBN_);
    si_->enforceBounds(sample);
}

void BeliefSST::startRadii()
{
    deltaBN_ = selectionRadius_;
    deltaS_ = pruningRadius_;
    stage_ = 0;
    nextStage_ = radiusStage_;
}

void BeliefSST::advanceRadii()
{
    // SST*: stage j lasts K_j = (1 + ln j) xi^-(n + w + 1) j K_0 iterations, and the radii shrink
    // by xi between stages.
    if (radiusDecay_ >= 1.0 || static_cast<double>(iterations_) < nextStage_)
        return;
    ++stage_;
    deltaBN_ *= radiusDecay_;
    deltaS_ *= radiusDecay_;
    const double n = si_->getStateSpace()->as<belief::BeliefStateSpace>()->stateDim();
    const double w = siC_->getControlSpace()->getDimension();
    nextStage_ +=
        (1.0 + std::log(static_cast<double>(stage_))) * std::pow(radiusDecay_, -(n + w + 1.0) * stage_) * radiusStage_;
    OMPL_DEBUG("%s: SST* stage %u after %llu iterations: delta_BN %.4g, delta_s %.4g", getName().c_str(), stage_,
               iterations_, deltaBN_, deltaS_);
}

void BeliefSST::pruneDominated(Witness *w, Motion *m)
{
    // m becomes a representative of w and replaces the ones it dominates.
    reps_.clear();
    w->listReps(reps_);
    auto kept = std::partition(reps_.begin(), reps_.end(), [&](const Motion *r) { return !dominates(m, r); });
    pruned_.assign(kept, reps_.end());
    reps_.erase(kept, reps_.end());
    reps_.push_back(m);
    w->setReps(reps_);
    for (Motion *old : pruned_)
    {
        deactivate(old);
        removeInactiveLeaves(old);
    }
}

void BeliefSST::admit(Motion *m)
{
    // A node of a shortcut joins the tree under the witness rule; a dominated one stays an
    // inactive inner node of the new branch.
    m->index = allMotions_.size();
    allMotions_.push_back(m);
    ++treeSize_;
    ++m->parent->numChildren;
    m->sigmaTrace = sigmaTrace(m->state);
    m->toGo = costToGo(m->state);
    Witness *w = findWitness(m);
    if (w->anyRep([&](const Motion *r) { return dominates(r, m); }))
    {
        m->inactive = true;
        return;
    }
    addActive(m);
    pruneDominated(w, m);
}

bool BeliefSST::tryShortcut(EdgePropagator &edges, ompl::base::State *scratch, Clock::time_point t0)
{
    if (bestGoal_ == nullptr || !steering_ || !(shortcutBias_ > 0.0) || rng_.uniform01() >= shortcutBias_)
        return false;
    const std::vector<Motion *> &chain = bestBranch();
    if (chain.size() < 3)
        return true;
    const int last = static_cast<int>(chain.size()) - 1;
    const int a = rng_.uniformInt(0, last - 2);
    const int b = rng_.uniformInt(a + 2, last);
    const auto mean = [](const Motion *m) { return m->state->as<belief::BeliefStateSpace::StateType>()->mean(); };
    constexpr unsigned kMaxSteps = 400; // as RRBT's longest edge
    std::vector<SteeredControl> steered;
    double length = 0.0;
    if (!steering_->steer(mean(chain[a]), mean(chain[b]), kMaxSteps, steered, length) ||
        chain[a]->cost + length >= chain[b]->cost)
        return true;

    // The new branch: the steered controls from a, then the old branch's controls after b, every
    // step checked; given up as soon as it can no longer beat the best path.
    std::vector<Motion *> fresh;
    Motion *parent = chain[a];
    auto extend = [&](const ompl::control::Control *c, unsigned steps)
    {
        const EdgeResult r = edges.propagate(parent->state, c, steps, parent->risk, scratch);
        if (!r.complete || parent->cost + r.cost + costToGo(scratch) >= bestCost_)
            return false;
        Motion *m = newMotion(c);
        m->state = si_->cloneState(scratch);
        m->steps = steps;
        m->parent = parent;
        m->cost = parent->cost + r.cost;
        m->risk = r.risk;
        fresh.push_back(m);
        parent = m;
        return true;
    };
    ompl::control::Control *control = siC_->allocControl();
    double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    bool ok = true;
    for (std::size_t k = 0; ok && k < steered.size(); ++k)
    {
        std::copy(steered[k].u.data(), steered[k].u.data() + steered[k].u.size(), u);
        ok = extend(control, steered[k].steps);
    }
    siC_->freeControl(control);
    for (int k = b + 1; ok && k <= last; ++k)
        ok = extend(chain[k]->control, chain[k]->steps);
    ok = ok && !fresh.empty() && pdef_->getGoal()->isSatisfied(fresh.back()->state);
    if (!ok)
    {
        for (Motion *m : fresh)
            freeMotion(m);
        return true;
    }
    for (Motion *m : fresh)
        admit(m);
    bestGoal_ = fresh.back();
    bestCost_ = bestGoal_->cost;
    const double t = secondsSince(t0);
    costHistory_.emplace_back(t, bestCost_);
    boundTree();
    OMPL_DEBUG("%s: shortcut to cost %.3f after %.3f s", getName().c_str(), bestCost_, t);
    return true;
}

void BeliefSST::removeInactiveLeaves(Motion *node, std::vector<Motion *> *removed)
{
    // The SST prune step: an inactive node without children leaves the tree, and so on up.
    // Inactive nodes are no longer in the nearest-neighbour structure, so it is freed at once
    // (or handed to \a removed, for a caller that still holds pointers to it).
    while (node != nullptr && node->inactive && node->numChildren == 0 && node != bestGoal_)
    {
        Motion *parent = node->parent;
        Motion *last = allMotions_.back();
        allMotions_[node->index] = last;
        last->index = node->index;
        allMotions_.pop_back();
        if (removed != nullptr)
            removed->push_back(node);
        else
            freeMotion(node);
        --treeSize_;
        if (parent != nullptr)
            --parent->numChildren;
        node = parent;
    }
}

EdgeResult BeliefSST::extend(EdgePropagator &edges, ompl::control::ControlSampler &controls, const Motion &from,
                             ompl::control::Control *control, ompl::base::State *to)
{
    // Monte-Carlo propagation: a random control for a random number of steps, the chance
    // constraint checked after every step (the valid prefix is returned); with goal_stop the
    // extension also ends at the first step that satisfies the goal.
    controls.sample(control);
    const unsigned steps = rng_.uniformInt(siC_->getMinControlDuration(), siC_->getMaxControlDuration());
    return goalStop_ ? edges.propagateToGoal(from.state, control, steps, from.risk, *pdef_->getGoal(), to)
                     : edges.propagate(from.state, control, steps, from.risk, to);
}

ompl::base::PlannerStatus BeliefSST::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    const auto t0 = Clock::now();
    ompl::base::Goal *goal = pdef_->getGoal().get();
    auto *goalS = dynamic_cast<ompl::base::GoalSampleableRegion *>(goal);
    const auto *riskChecker = dynamic_cast<const risk::BeliefValidityChecker *>(si_->getStateValidityChecker().get());
    if (pathRisk_ && riskChecker == nullptr)
        throw ompl::Exception(getName(), "path_risk needs a risk::BeliefValidityChecker");
    const double budget = riskChecker != nullptr ? riskChecker->checker()->delta() : 0.0;
    if (!(radiusDecay_ > 0.0 && radiusDecay_ <= 1.0))
        throw ompl::Exception(getName(), "radius_decay must lie in (0, 1]");
    if (allMotions_.empty())
        startRadii();

    while (const ompl::base::State *st = pis_.nextStart())
    {
        Motion *m = newMotion(nullptr);
        m->state = si_->cloneState(st);
        m->index = allMotions_.size();
        if (pathRisk_)
        {
            m->risk = riskChecker->collisionBound(m->state);
            if (m->risk + riskChecker->missCharge(m->state) > budget)
            {
                OMPL_ERROR("%s: the start belief alone exceeds the path-wise risk budget", getName().c_str());
                freeMotion(m);
                continue;
            }
        }
        allMotions_.push_back(m);
        ++treeSize_;
        addActive(m);
        m->sigmaTrace = sigmaTrace(m->state);
        m->toGo = costToGo(m->state);
        const double *mean = m->state->as<belief::BeliefStateSpace::StateType>()->mean();
        startMeans_.emplace_back(mean, mean + si_->getStateSpace()->as<belief::BeliefStateSpace>()->workspaceDim());
        findWitness(m)->addRep(m);
    }
    if (nn_->size() == 0)
    {
        OMPL_ERROR("%s: There are no valid initial states!", getName().c_str());
        return ompl::base::PlannerStatus::INVALID_START;
    }
    if (!sampler_)
        sampler_ = si_->allocStateSampler();
    auto csampler = siC_->allocControlSampler();
    OMPL_INFORM("%s: Starting planning with %u states already in datastructure", getName().c_str(), nn_->size());

    const unsigned minSteps = siC_->getMinControlDuration();
    EdgePropagator edges(si_, opt_, pathRisk_);

    Motion sample;
    sample.state = si_->allocState();
    ompl::control::Control *control = siC_->allocControl();
    ompl::base::State *cur = si_->allocState();
    std::unique_ptr<ompl::control::PathControl> solution;
    if (bestGoal_ != nullptr)
    {
        // A reused tree (reuseTree()) that already reaches the goal: that path is the first solution.
        solution.reset(pathTo(bestGoal_));
        if (timeToFirst_ < 0.0)
        {
            timeToFirst_ = secondsSince(t0);
            costHistory_.emplace_back(timeToFirst_, bestCost_);
        }
    }

    while (!ptc)
    {
        ++iterations_;
        advanceRadii();
        if (const Motion *best = bestGoal_; tryShortcut(edges, cur, t0))
        {
            if (bestGoal_ != best)
                solution.reset(pathTo(bestGoal_));
            continue;
        }
        const bool goalSample = goalS != nullptr && rng_.uniform01() < goalBias_ && goalS->canSample();
        if (goalSample)
            goalS->sampleGoal(sample.state);
        else
            sampleIteration(sample.state);

        Motion *selected = selectNode(sample.state, goalSample && certainGoal_);
        if (selected == nullptr)
            break;

        // The valid prefix of a random extension is kept if long enough.
        const EdgeResult edge = extend(edges, *csampler, *selected, control, cur);
        const unsigned done = edge.steps;
        const double risk = edge.risk;
        if (done < minSteps || done == 0)
            continue;

        const double cost = selected->cost + edge.cost;
        Motion *candidate = newMotion(control);
        candidate->state = si_->cloneState(cur);
        candidate->cost = cost;
        candidate->sigmaTrace = sigmaTrace(candidate->state);
        candidate->toGo = costToGo(candidate->state);
        Witness *w = hopeless(candidate) ? nullptr : findWitness(candidate);
        if (w == nullptr || w->anyRep([&](const Motion *r) { return dominates(r, candidate); }))
        {
            freeMotion(candidate);
            continue;
        }

        candidate->steps = done;
        candidate->parent = selected;
        candidate->risk = risk;
        candidate->index = allMotions_.size();
        allMotions_.push_back(candidate);
        ++treeSize_;
        ++selected->numChildren;
        addActive(candidate);

        pruneDominated(w, candidate);

        double dist = 0.0;
        if (goal->isSatisfied(candidate->state, &dist) && cost < bestCost_)
        {
            bestGoal_ = candidate;
            bestCost_ = cost;
            const double t = secondsSince(t0);
            if (timeToFirst_ < 0.0)
                timeToFirst_ = t;
            costHistory_.emplace_back(t, cost);
            solution.reset(pathTo(candidate));
            boundTree();
            OMPL_DEBUG("%s: solution of cost %.3f after %.3f s", getName().c_str(), cost, t);
        }
    }

    si_->freeState(sample.state);
    si_->freeState(cur);
    siC_->freeControl(control);

    if (solution)
    {
        ompl::base::PlannerSolution psol(ompl::base::PathPtr(solution.release()));
        psol.setPlannerName(getName());
        psol.setOptimized(opt_, ompl::base::Cost(bestCost_), false);
        pdef_->addSolutionPath(psol);
        OMPL_INFORM("%s: %zu nodes (%zu active), %llu iterations, best cost %.3f", getName().c_str(), treeSize_,
                    activeSize(), iterations_, bestCost_);
        return {true, false};
    }

    // No exact solution: the active node closest to the goal, as an approximate solution.
    Motion *closest = nullptr;
    double closestDist = std::numeric_limits<double>::infinity();
    for (Motion *m : allMotions_)
    {
        double dist = 0.0;
        goal->isSatisfied(m->state, &dist);
        if (dist < closestDist)
        {
            closestDist = dist;
            closest = m;
        }
    }
    if (closest == nullptr)
        return ompl::base::PlannerStatus::TIMEOUT;
    pdef_->addSolutionPath(ompl::base::PathPtr(pathTo(closest)), true, closestDist, getName());
    OMPL_INFORM("%s: no exact solution; %zu nodes, %llu iterations", getName().c_str(), treeSize_, iterations_);
    return {false, true};
}

ompl::control::PathControl *BeliefSST::pathTo(const Motion *node) const
{
    const double stepSize = siC_->getPropagationStepSize();
    std::vector<const Motion *> chain;
    for (const Motion *m = node; m != nullptr; m = m->parent)
        chain.push_back(m);
    auto *path = new ompl::control::PathControl(si_);
    path->append(chain.back()->state);
    for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it)
        path->append((*it)->state, (*it)->control, (*it)->steps * stepSize);
    return path;
}

BeliefSST::TreeReuseReport BeliefSST::reuseTree(const ompl::base::State *current, unsigned executedSteps)
{
    checkValidity();
    if (!si_->satisfiesBounds(current) || !si_->isValid(current))
        throw ompl::Exception(getName(), "reuseTree: the current belief is outside the bounds or unsafe");
    const auto *riskChecker = dynamic_cast<const risk::BeliefValidityChecker *>(si_->getStateValidityChecker().get());
    const std::size_t before = treeSize_;

    // Where the robot is on the best path: at node `anchor` (its children continue), or
    // `into` steps along the edge into node `split`.
    Motion *anchor = nullptr;
    Motion *split = nullptr;
    unsigned into = 0;
    if (bestGoal_ != nullptr)
    {
        std::vector<Motion *> chain;
        for (Motion *m = bestGoal_; m != nullptr; m = m->parent)
            chain.push_back(m);
        std::reverse(chain.begin(), chain.end());
        unsigned done = 0;
        anchor = chain.back();
        for (std::size_t i = 1; i < chain.size(); ++i)
        {
            if (executedSteps < done + chain[i]->steps)
            {
                if (executedSteps == done)
                    anchor = chain[i - 1];
                else
                {
                    anchor = nullptr;
                    split = chain[i];
                    into = executedSteps - done;
                }
                break;
            }
            done += chain[i]->steps;
        }
    }

    std::vector<std::vector<Motion *>> children(allMotions_.size());
    for (Motion *m : allMotions_)
        if (m->parent != nullptr)
            children[m->parent->index].push_back(m);

    Motion *root = newMotion(nullptr);
    root->state = si_->cloneState(current);
    if (pathRisk_ && riskChecker != nullptr)
        root->risk = riskChecker->collisionBound(root->state);
    std::vector<Motion *> rootChildren;
    if (split != nullptr)
    {
        split->steps -= into;
        rootChildren.push_back(split);
    }
    else if (anchor != nullptr)
        rootChildren = children[anchor->index];

    // The witnesses go first: they share the states that the re-propagation below rewrites.
    freeWitnesses();

    // Re-propagate breadth-first from the new root; a child that fails is dropped with its subtree.
    EdgePropagator edges(si_, opt_, pathRisk_);
    ompl::base::State *cur = si_->allocState();
    std::vector<Motion *> kept{root};
    std::vector<char> keep(allMotions_.size(), 0);
    std::vector<std::pair<Motion *, Motion *>> queue; // (re-propagated parent, child)
    for (Motion *c : rootChildren)
        queue.emplace_back(root, c);
    for (std::size_t q = 0; q < queue.size(); ++q)
    {
        auto [parent, child] = queue[q];
        const EdgeResult edge = edges.propagate(parent->state, child->control, child->steps, parent->risk, cur);
        if (!edge.complete)
            continue;
        si_->copyState(child->state, cur);
        child->cost = parent->cost + edge.cost;
        child->risk = edge.risk;
        keep[child->index] = 1;
        for (Motion *g : children[child->index])
            queue.emplace_back(child, g);
        child->parent = parent;
        kept.push_back(child);
    }
    si_->freeState(cur);

    for (Motion *m : allMotions_)
        if (keep[m->index] == 0)
            freeMotion(m);
    nn_->clear();

    // The kept nodes in cost order: the cheapest in each witness region is its representative.
    std::sort(kept.begin(), kept.end(), [](const Motion *a, const Motion *b) { return a->cost < b->cost; });
    allMotions_ = kept;
    bestGoal_ = nullptr;
    bestCost_ = std::numeric_limits<double>::infinity();
    ompl::base::Goal *goal = pdef_->getGoal().get();
    for (std::size_t i = 0; i < allMotions_.size(); ++i)
    {
        Motion *m = allMotions_[i];
        m->index = i;
        m->numChildren = 0;
        Witness *w = findWitness(m);
        m->sigmaTrace = sigmaTrace(m->state);
        m->toGo = costToGo(m->state);
        m->bounded = false;
        m->inactive = w->anyRep([&](const Motion *r) { return dominates(r, m); });
        if (!m->inactive)
            w->addRep(m);
        if (bestGoal_ == nullptr && goal->isSatisfied(m->state))
        {
            bestGoal_ = m;
            bestCost_ = m->cost;
        }
    }
    for (Motion *m : allMotions_)
        if (m->parent != nullptr)
            ++m->parent->numChildren;
    treeSize_ = allMotions_.size();
    const std::vector<Motion *> snapshot = allMotions_;
    std::vector<Motion *> removed; // freed after the loop, which still reads them
    for (Motion *m : snapshot)
    {
        const bool inTree = m->index < allMotions_.size() && allMotions_[m->index] == m;
        if (inTree && m->inactive && m->numChildren == 0)
            removeInactiveLeaves(m, &removed);
    }
    for (Motion *m : removed)
        freeMotion(m);
    activeCount_ = 0;
    for (Motion *m : allMotions_)
        if (!m->inactive)
            addActive(m);

    const double *mean = current->as<belief::BeliefStateSpace::StateType>()->mean();
    startMeans_.assign(
        1, std::vector<double>(mean, mean + si_->getStateSpace()->as<belief::BeliefStateSpace>()->workspaceDim()));
    boundTree();
    pdef_->clearSolutionPaths();
    pdef_->clearStartStates();
    pdef_->addStartState(current);
    pis_.restart();
    pis_.nextStart(); // the new root is already in the tree
    iterations_ = 0;
    timeToFirst_ = -1.0;
    costHistory_.clear();

    TreeReuseReport report;
    report.kept = treeSize_;
    report.dropped = before + 1 > treeSize_ ? before + 1 - treeSize_ : 0;
    report.hasSolution = bestGoal_ != nullptr;
    OMPL_INFORM("%s: reused %zu of %zu nodes after %u executed steps%s", getName().c_str(), report.kept, before,
                executedSteps, report.hasSolution ? " (still reaching the goal)" : "");
    return report;
}

void BeliefSST::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    const double stepSize = siC_->getPropagationStepSize();
    // Tag 1: a node the selection may pick (active, not removed by branch and bound); 0 otherwise.
    auto vertex = [](const Motion *m)
    { return ompl::base::PlannerDataVertex(m->state, !m->inactive && !m->bounded ? 1 : 0); };
    for (const Motion *m : allMotions_)
    {
        if (m->parent == nullptr)
            data.addStartVertex(vertex(m));
        else if (auto *cd = dynamic_cast<ompl::control::PlannerData *>(&data))
            cd->addEdge(vertex(m->parent), vertex(m),
                        ompl::control::PlannerDataEdgeControl(m->control, m->steps * stepSize));
        else
            data.addEdge(vertex(m->parent), vertex(m));
    }
}
} // namespace gbt::planning
