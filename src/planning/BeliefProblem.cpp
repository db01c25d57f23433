#include "gbt/planning/BeliefProblem.h"

#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/EdgePropagator.h"
#include "gbt/planning/PathLengthObjective.h"
#include "gbt/planning/PlannerFactory.h"
#include "gbt/planning/SetupError.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ompl/base/PlannerData.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sstream>

namespace gbt::planning
{
namespace
{
using Clock = std::chrono::steady_clock;

/// The largest magnitude of a bound (workspace, velocity and control bounds): the planner squares
/// numbers of the bounds' size (distances, the variances of lambda_max auto) and multiplies those
/// (the W2 metric's covariance products), so bounds near 1e308 overflow to infinity (hi - lo
/// itself does at +-1e308). 1e12 keeps every such product finite and a position's rounding below
/// a millimetre.
constexpr double kMaxBound = 1e12;

std::string numberText(double v)
{
    std::ostringstream out;
    out << v;
    return out.str();
}

/// Throws SetupError at \a key unless \a v has \a size entries.
void expectSize(const Eigen::VectorXd &v, unsigned size, const std::string &key)
{
    if (v.size() != static_cast<Eigen::Index>(size))
        throw SetupError(key, "expected " + std::to_string(size) + " values (got " + std::to_string(v.size()) + ")");
}

/// Throws SetupError at \a key unless every pair [lo[i], hi[i]] is finite, within +-kMaxBound and
/// ordered (lo < hi, or lo <= hi if \a allowEqual); \a what names an entry ("axis", "control axis").
void expectBounds(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi, const std::string &key, const std::string &what,
                  bool allowEqual)
{
    for (Eigen::Index i = 0; i < lo.size(); ++i)
    {
        const std::string pair =
            what + " " + std::to_string(i) + ": [" + numberText(lo[i]) + ", " + numberText(hi[i]) + "]";
        if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]))
            throw SetupError(key, pair + " is not finite");
        if (std::abs(lo[i]) > kMaxBound || std::abs(hi[i]) > kMaxBound)
            throw SetupError(key, pair + " exceeds +-" + numberText(kMaxBound) +
                                      " (the planner squares and multiplies numbers of the bounds' size, which "
                                      "overflow to infinity)");
        if (allowEqual ? !(lo[i] <= hi[i]) : !(lo[i] < hi[i]))
            throw SetupError(key, pair + (allowEqual ? ": lo is above hi" : ": lo is not below hi"));
    }
}

/// The checks of the numbers that the problem's objects (OMPL's bounds, the samplers, the
/// neighbour grid) take for granted: sizes, finite and ordered bounds, the system, the start
/// belief, the step range and p_safe. A description built in code (the Python module, the fuzz
/// targets) reaches them without the scene parser's checks.
void validateNumbers(const problem::ProblemDescription &p)
{
    const unsigned d = p.workspaceDim();
    if (d != 2 && d != 3)
        throw SetupError("workspace.bounds", "expected 2 or 3 axes (got " + std::to_string(d) + ")");
    expectSize(p.workspaceUpper, d, "workspace.bounds");
    expectBounds(p.workspaceLower, p.workspaceUpper, "workspace.bounds", "axis", false);
    if (!(p.system.dt > 0.0) || !std::isfinite(p.system.dt))
        throw SetupError("system.dt",
                         "must be a positive finite number of seconds (got " + numberText(p.system.dt) + ")");
    try
    {
        p.system.validate();
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("system", e.what());
    }
    const unsigned n = p.system.stateDim(), m = p.system.controlDim();
    if (p.system.workspaceDim != d)
        throw SetupError("system", "model workspace dimension differs from the workspace");
    expectSize(p.controlLower, m, "system.control_bounds");
    expectSize(p.controlUpper, m, "system.control_bounds");
    expectBounds(p.controlLower, p.controlUpper, "system.control_bounds", "control axis", true);
    if (n > d)
    {
        if (p.velocityLower.size() != static_cast<Eigen::Index>(n - d) ||
            p.velocityUpper.size() != static_cast<Eigen::Index>(n - d))
            throw SetupError("system.velocity_bounds",
                             "required: one pair for each of the " + std::to_string(n - d) + " non-position states");
        expectBounds(p.velocityLower, p.velocityUpper, "system.velocity_bounds", "state", false);
    }
    if (p.minSteps < 1)
        throw SetupError("system.steps", "min must be at least 1 (got " + std::to_string(p.minSteps) + ")");
    if (p.minSteps > p.maxSteps)
        throw SetupError("system.steps",
                         "min = " + std::to_string(p.minSteps) + " is larger than max = " + std::to_string(p.maxSteps));
    expectSize(p.startMean, n, "start.mean");
    if (!p.startMean.allFinite())
        throw SetupError("start.mean", "not finite");
    if (p.startCovariance.rows() != n || p.startCovariance.cols() != n)
        throw SetupError("start.covariance", "expected " + std::to_string(n) + " x " + std::to_string(n));
    if (!model::isSymmetricPositiveDefinite(p.startCovariance))
        throw SetupError("start.covariance", "not symmetric positive definite");
    if (!(p.chance.pSafe > 0.0 && p.chance.pSafe < 1.0))
        throw SetupError("chance.p_safe", "must lie strictly between 0 and 1 (got " + numberText(p.chance.pSafe) + ")");
    if (!p.measurements)
        throw SetupError("measurement_regions", "no measurement model");
    const auto &regions = p.measurements->regions();
    for (std::size_t i = 0; i < regions.size(); ++i)
        if (!model::isSymmetricPositiveDefinite(regions[i].R))
            throw SetupError("measurement_regions[" + std::to_string(i) + "].noise", "not symmetric positive definite");
    const problem::PlannerSettings &ps = p.planner;
    const auto positive = [](double v, const std::string &key)
    {
        if (!(v > 0.0) || !std::isfinite(v))
            throw SetupError(key, "must be a positive finite number (got " + numberText(v) + ")");
    };
    const auto probability = [](double v, const std::string &key)
    {
        if (!(v >= 0.0 && v <= 1.0))
            throw SetupError(key, "must lie in [0, 1] (got " + numberText(v) + ")");
    };
    probability(ps.goalBias, "planner.goal_bias");
    probability(ps.samplingBias, "planner.sampling_bias");
    positive(ps.lambdaLow, "planner.lambda_low");
    for (Eigen::Index i = 0; i < ps.lambdaMax.size(); ++i)
        positive(ps.lambdaMax[i], "planner.lambda_max");
    positive(ps.selectionRadius, "planner.selection_radius");
    positive(ps.pruningRadius, "planner.pruning_radius");
}

/// The time point \a seconds after \a t0, or the clock's last one if that is beyond it (the clock
/// counts int64 nanoseconds, about 292 years: a conversion of 9.3e9 s and more would overflow).
Clock::time_point deadline(Clock::time_point t0, double seconds)
{
    if (!(seconds > 0.0))
        return t0;
    // Half the room left, so that rounding in the conversion cannot overflow either.
    if (!(seconds < 0.5 * std::chrono::duration<double>(Clock::time_point::max() - t0).count()))
        return Clock::time_point::max();
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}
} // namespace

BeliefProblem::BeliefProblem(problem::ProblemDescription description) : description_(std::move(description))
{
    validateNumbers(description_);
    const auto &sys = description_.system;
    const unsigned n = sys.stateDim(), d = description_.workspaceDim(), m = sys.controlDim();
    if (description_.goal.dimension() != d)
        throw SetupError("goal", "expected a region of the workspace's dimension " + std::to_string(d));

    space_ = std::make_shared<belief::BeliefStateSpace>(n, d, belief::makeMetric(description_.planner.metric));
    ompl::base::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < d; ++i)
    {
        bounds.setLow(i, description_.workspaceLower[i]);
        bounds.setHigh(i, description_.workspaceUpper[i]);
    }
    for (unsigned i = d; i < n; ++i)
    {
        bounds.setLow(i, description_.velocityLower[i - d]);
        bounds.setHigh(i, description_.velocityUpper[i - d]);
    }
    space_->setBounds(bounds);

    joinObstacles();

    belief::CovarianceSamplingOptions sampling;
    sampling.lambdaMax = description_.planner.lambdaMax.size() > 0 ? description_.planner.lambdaMax
                                                                   : autoLambdaMax(description_, obstacles_);
    if (sampling.lambdaMax.size() != static_cast<Eigen::Index>(n))
        throw SetupError("planner.lambda_max", "needs one value per state dimension");
    sampling.lambdaLow = Eigen::VectorXd::Constant(n, description_.planner.lambdaLow);
    sampling.pBias = description_.planner.samplingBias;
    space_->setCovarianceSampling(sampling);

    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space_, m);
    ompl::base::RealVectorBounds cbounds(m);
    for (unsigned i = 0; i < m; ++i)
    {
        cbounds.setLow(i, description_.controlLower[i]);
        cbounds.setHigh(i, description_.controlUpper[i]);
    }
    cspace->setBounds(cbounds);

    si_ = std::make_shared<ompl::control::SpaceInformation>(space_, cspace);
    try
    {
        propagator_ = std::make_shared<model::BeliefPropagator>(si_, sys, description_.measurements);
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("measurement_regions", e.what());
    }
    // Thin walls: the mean segment of every step must not cross a part (docs/math.md, "Between time steps").
    if (obstacles_->size() > 0)
        propagator_->setSegmentObstacles(obstacles_->worldPtr());
    si_->setStatePropagator(propagator_);
    si_->setPropagationStepSize(sys.dt);
    si_->setMinMaxControlDuration(description_.minSteps, description_.maxSteps);

    checker_ = std::make_shared<risk::BeliefValidityChecker>(si_, makeChanceChecker());
    try
    {
        checker_->setMinSpeed(description_.minSpeed);
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("system.min_speed", e.what());
    }
    si_->setStateValidityChecker(checker_);
    // Between the steps, for OMPL's planners (which propagate one step at a time and check the
    // states only): the segment bound of every step (docs/math.md, "Between time steps"). Raw
    // pointers: si_ owns both, and the propagator does not outlive si_'s use of it.
    propagator_->setSegmentTest(
        [checker = checker_.get(), propagator = propagator_.get()](const double *from, const double *to)
        {
            double cross[9];
            propagator->positionCrossCovariance(from, cross);
            return checker->isSegmentValid(from, to, cross);
        });
    si_->setup();

    goal_ = std::make_shared<risk::ChanceGoal>(si_, description_.goal, 1.0 - description_.chance.pSafe);

    ompl::base::ScopedState<> start(space_);
    auto *s = start->as<belief::BeliefStateSpace::StateType>();
    Eigen::Map<Eigen::VectorXd>(s->mean(), n) = description_.startMean;
    // The scene accepts a start covariance symmetric to 1e-9: the state keeps its symmetric part.
    s->setSigma(n, description_.startCovariance);
    s->setLambda(n, Eigen::MatrixXd::Zero(n, n));
    if (!space_->satisfiesBounds(start.get()))
        throw SetupError("start.mean", "outside the state bounds");
    if (!checker_->isValid(start.get()))
    {
        std::ostringstream reason;
        reason << "the start belief violates the chance constraint (collision bound "
               << checker_->collisionBound(start.get()) << " > Delta " << 1.0 - description_.chance.pSafe << ")";
        throw SetupError("start", reason.str());
    }

    pdef_ = std::make_shared<ompl::base::ProblemDefinition>(si_);
    pdef_->addStartState(start);
    pdef_->setGoal(goal_);
    pdef_->setOptimizationObjective(std::make_shared<PathLengthObjective>(si_));
    setPlanner(description_.planner.name);
}

void BeliefProblem::joinObstacles()
{
    try
    {
        obstacles_ = problem::joinObstacles(description_.obstacles, description_.workspaceDim());
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("obstacles", e.what());
    }
}

risk::ChanceCheckerPtr BeliefProblem::makeChanceChecker() const
{
    try
    {
        risk::CheckerOptions options;
        options.seed = description_.planner.seed;
        return risk::makeChecker(description_.chance.checker, obstacles_, 1.0 - description_.chance.pSafe, options);
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("chance", e.what());
    }
    catch (const std::domain_error &e)
    {
        throw SetupError("chance.p_safe", std::string("too close to 1 for this checker: ") + e.what());
    }
}

void BeliefProblem::setObstacles(std::vector<geometry::ObstacleSetPtr> obstacles)
{
    const geometry::ObstacleSetPtr previous = obstacles_;
    std::vector<geometry::ObstacleSetPtr> kept = std::move(description_.obstacles);
    description_.obstacles = std::move(obstacles);
    try
    {
        joinObstacles();
        checker_->setChecker(makeChanceChecker());
    }
    catch (...)
    {
        description_.obstacles = std::move(kept);
        obstacles_ = previous;
        throw;
    }
    propagator_->setSegmentObstacles(obstacles_->size() > 0 ? obstacles_->worldPtr() : nullptr);
}

void BeliefProblem::setMeasurementRegions(const std::vector<model::MeasurementRegion> &regions)
{
    auto measurements = std::make_shared<model::MeasurementModel>(regions, description_.measurements->marginSigmas());
    propagator_->setMeasurements(measurements);
    description_.measurements = std::move(measurements);
}

void BeliefProblem::setStartBelief(const ompl::base::State *belief)
{
    if (!space_->satisfiesBounds(belief))
        throw std::invalid_argument("start belief: the mean is outside the state bounds");
    if (!checker_->isValid(belief))
        throw std::invalid_argument("start belief: violates the chance constraint (collision bound " +
                                    std::to_string(checker_->collisionBound(belief)) + ")");
    pdef_->clearSolutionPaths();
    pdef_->clearStartStates();
    pdef_->addStartState(belief);
    if (planner_->isSetup())
        planner_->clear();
}

void BeliefProblem::setPlanner(const std::string &name)
{
    try
    {
        planner_ = makePlanner(name, si_, description_.planner);
    }
    catch (const std::invalid_argument &e)
    {
        throw SetupError("planner.name", e.what());
    }
    if (description_.chance.pathRisk)
    {
        const auto &registry = plannerRegistry();
        const bool tracks = std::any_of(registry.begin(), registry.end(),
                                        [&](const PlannerInfo &p) { return p.name == name && p.tracksPathRisk; });
        auto *sst = dynamic_cast<BeliefSST *>(planner_.get());
        if (!tracks || sst == nullptr)
            throw SetupError("chance.risk",
                             "path-wise risk needs a planner that tracks the risk along a branch (sst), not '" + name +
                                 "'");
        sst->setPathRisk(true);
    }
    planner_->setProblemDefinition(pdef_);
    description_.planner.name = name;
}

Plan BeliefProblem::solve(double seconds, const std::function<void(const std::string &)> &progress,
                          unsigned long long maxIterations, const std::function<bool()> &stop)
{
    return run(seconds, progress, maxIterations, true, stop);
}

Plan BeliefProblem::resume(double seconds, const std::function<void(const std::string &)> &progress,
                           unsigned long long maxIterations)
{
    return run(seconds, progress, maxIterations, false);
}

Plan BeliefProblem::run(double seconds, const std::function<void(const std::string &)> &progress,
                        unsigned long long maxIterations, bool clearFirst, const std::function<bool()> &stop)
{
    if (std::isnan(seconds))
        throw std::invalid_argument("planning time: not a number");
    if (std::isinf(seconds) && seconds > 0.0 && maxIterations == 0)
        throw std::invalid_argument(
            "planning time: an infinite time limit needs an iteration limit (maxIterations > 0)");
    pdef_->clearSolutionPaths();
    // OMPL's PDST crashes in clear() before setup(): clear only a planner that has run.
    if (!planner_->isSetup())
        planner_->setup();
    else if (clearFirst)
        planner_->clear();
    const auto t0 = Clock::now();
    const Clock::time_point end = deadline(t0, seconds);
    auto nextReport = t0 + std::chrono::seconds(1);
    unsigned long long calls = 0;
    const auto *stats = dynamic_cast<const PlannerStatistics *>(planner_.get());
    // OMPL's control planners evaluate the termination condition once per iteration, so counting
    // its calls counts iterations for planners that do not report them.
    ompl::base::PlannerTerminationCondition ptc(
        [&]()
        {
            if ((maxIterations > 0 && calls >= maxIterations) || (stop && stop()))
                return true;
            ++calls;
            const auto now = Clock::now();
            if (now >= end)
                return true;
            if (progress && now >= nextReport)
            {
                nextReport += std::chrono::seconds(1);
                std::ostringstream line;
                line << std::chrono::duration<double>(now - t0).count() << " s: " << calls << " iterations";
                if (stats != nullptr)
                    line << ", tree " << stats->treeSize() << ", best cost " << stats->bestCost();
                progress(line.str());
            }
            return false;
        });
    const ompl::base::PlannerStatus status = planner_->solve(ptc);
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();

    Plan plan;
    if (pdef_->hasSolution())
    {
        const auto path = pdef_->getSolutionPath()->as<ompl::control::PathControl>();
        plan = makePlan(*path);
        // Exact only if the re-propagated steps reproduce the planner's path and every one of
        // them, and the goal, passes the checks (an OMPL planner's path is not taken on trust).
        plan.exact = status == ompl::base::PlannerStatus::EXACT_SOLUTION && !pdef_->hasApproximateSolution() &&
                     plan.verified && plan.goalMissBound <= 1.0 - description_.chance.pSafe;
    }
    plan.solved = pdef_->hasSolution();
    plan.scene = description_.name;
    plan.planner = description_.planner.name;
    plan.metric = space_->getMetric()->name();
    plan.seed = description_.planner.seed;
    plan.pSafe = description_.chance.pSafe;
    plan.checker = checker_->checker()->name();
    plan.planningTime = elapsed;
    if (stats != nullptr)
    {
        plan.timeToFirstSolution = stats->timeToFirstSolution();
        plan.iterations = stats->iterations();
        plan.costHistory = stats->costHistory();
    }
    else
    {
        plan.timeToFirstSolution = plan.exact ? elapsed : -1.0;
        plan.iterations = calls;
        if (plan.exact)
            plan.costHistory.emplace_back(elapsed, plan.cost);
    }

    ompl::base::PlannerData data(si_);
    planner_->getPlannerData(data);
    // gbt's planners count their own structure (RRBT: the belief nodes its vertices hold, not
    // their removed ancestors that the planner data also shows).
    plan.treeSize = stats != nullptr ? stats->treeSize() : data.numVertices();
    const unsigned d = space_->workspaceDim();
    plan.tree.reserve(data.numEdges());
    std::vector<unsigned> out;
    for (unsigned v = 0; v < data.numVertices(); ++v)
    {
        out.clear();
        data.getEdges(v, out);
        const double *a = data.getVertex(v).getState()->as<belief::BeliefStateSpace::StateType>()->mean();
        for (unsigned w : out)
        {
            const double *b = data.getVertex(w).getState()->as<belief::BeliefStateSpace::StateType>()->mean();
            plan.tree.push_back({Eigen::Map<const Eigen::VectorXd>(a, d), Eigen::Map<const Eigen::VectorXd>(b, d)});
        }
    }
    return plan;
}

Plan BeliefProblem::makePlan(const ompl::control::PathControl &path) const
{
    Plan plan;
    const unsigned n = space_->stateDim(), m = si_->getControlSpace()->getDimension();
    const double dt = description_.system.dt;
    EdgePropagator edges(si_, pdef_->getOptimizationObjective(), description_.chance.pathRisk);
    ompl::base::State *cur = si_->allocState();
    si_->copyState(cur, path.getState(0));

    auto record = [&](const ompl::base::State *state, unsigned step, bool measured, double collisionBound, bool valid)
    {
        const auto *b = state->as<belief::BeliefStateSpace::StateType>();
        PlanState ps;
        ps.step = step;
        ps.mean = Eigen::Map<const Eigen::VectorXd>(b->mean(), n);
        ps.sigma = b->sigma(n);
        ps.lambda = b->lambda(n);
        ps.collisionBound = collisionBound;
        ps.missCharge = state->as<belief::BeliefStateSpace::StateType>()->missCharge(n);
        ps.missBound = state->as<belief::BeliefStateSpace::StateType>()->missHere(n);
        ps.measured = measured;
        if (!valid)
            plan.verified = false;
        plan.maxCollisionBound = std::max(plan.maxCollisionBound, ps.collisionBound);
        plan.pathCollisionBound += ps.collisionBound;
        plan.states.push_back(std::move(ps));
    };
    plan.verified = true;
    record(cur, 0, false, checker_->collisionBound(cur), checker_->isValid(cur));
    unsigned step = 0;
    double risk = plan.pathCollisionBound;
    for (std::size_t k = 0; k < path.getControlCount(); ++k)
    {
        const ompl::control::Control *control = path.getControl(k);
        const double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
        const auto steps = static_cast<unsigned>(std::max(1L, std::lround(path.getControlDuration(k) / dt)));
        plan.controls.push_back({Eigen::Map<const Eigen::VectorXd>(u, m), steps});
        const EdgeResult edge =
            edges.replay(cur, control, steps, risk, cur,
                         [&](const EdgeStep &s)
                         {
                             // Summed step by step, the plan's cost is the same
                             // number however its steps group into controls.
                             plan.cost += s.cost;
                             record(s.state, ++step, s.report.region >= 0, s.collisionBound, s.valid);
                         });
        risk = edge.risk;
        // The replayed end of this control must be the path's next state.
        const double *reached = cur->as<belief::BeliefStateSpace::StateType>()->values;
        const double *expected = path.getState(k + 1)->as<belief::BeliefStateSpace::StateType>()->values;
        for (std::size_t i = 0; i < belief::BeliefStateSpace::valueCount(n); ++i)
            if (std::abs(reached[i] - expected[i]) > 1e-9 * (1.0 + std::abs(expected[i])))
                plan.verified = false;
    }
    plan.goalMissBound = goal_->missBound(cur);
    si_->freeState(cur);
    plan.missBound = plan.states.back().missCharge;
    // The charges must add up: each step's charge is the previous charge plus its miss bound.
    for (std::size_t k = 1; k < plan.states.size(); ++k)
    {
        const PlanState &a = plan.states[k - 1], &b = plan.states[k];
        if (!(std::abs(b.missCharge - std::min(1.0, a.missCharge + a.missBound)) <= 1e-12) ||
            (!b.measured && b.missBound != 0.0))
            plan.verified = false;
    }
    plan.pathRisk = description_.chance.pathRisk;
    if (plan.pathRisk && plan.pathCollisionBound + plan.missBound > 1.0 - description_.chance.pSafe)
        plan.verified = false;
    return plan;
}
} // namespace gbt::planning
