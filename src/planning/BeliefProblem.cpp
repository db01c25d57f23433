#include "gbt/planning/BeliefProblem.h"

#include "gbt/planning/BeliefSST.h"
#include "gbt/planning/EdgePropagator.h"
#include "gbt/planning/PathLengthObjective.h"
#include "gbt/planning/PlannerFactory.h"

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

/// The repair options of a mesh obstacle, with progress on the console.
geometry::RepairOptions repairOptions(const io::ObstacleSpec &obstacle)
{
    geometry::RepairOptions repair = obstacle.repair;
    repair.progress = util::omplProgressSink();
    return repair;
}

/// The decomposition options of a mesh obstacle, with progress on the console.
geometry::DecompositionOptions decompositionOptions(const io::ObstacleSpec &obstacle)
{
    geometry::DecompositionOptions options = obstacle.decomposition;
    options.progress = util::omplProgressSink();
    return options;
}

/// Logs what loading and repairing a mesh obstacle did.
void logRepair(const io::ObstacleSpec &obstacle, const geometry::TriangleMesh &mesh,
               const geometry::RepairReport &report, bool hit)
{
    std::size_t repaired = 0, closed = 0;
    for (std::size_t c = 0; c < report.components.size(); ++c)
    {
        const geometry::ComponentRepair &r = report.components[c];
        repaired += r.summary() != "none" ? 1 : 0;
        closed += r.closed ? 1 : 0;
        if (r.summary() != "none")
            OMPL_DEBUG("gbt: %s component %zu repaired: %s", obstacle.meshFile.c_str(), c, r.summary().c_str());
    }
    OMPL_INFORM("gbt: %s: %zu triangles, %zu components (%zu closed, %zu repaired) in %.3f s%s",
                obstacle.meshFile.c_str(), mesh.triangles.size(), report.components.size(), closed, repaired,
                report.seconds, hit ? " (cached)" : "");
}
} // namespace

std::vector<geometry::ConvexPolytope> obstacleParts(const io::ObstacleSpec &obstacle,
                                                    const geometry::CacheSettings &cache)
{
    if (!obstacle.isMesh)
        return geometry::convexParts(obstacle.region, true);
    geometry::DecompositionCache store(cache);
    bool hit = false;
    if (obstacle.footprint)
    {
        geometry::FootprintOptions footprint;
        footprint.minThickness = obstacle.decomposition.minThickness;
        const geometry::MeshFootprint f =
            store.footprintFile(obstacle.meshFile, obstacle.placement, repairOptions(obstacle), footprint, &hit);
        logRepair(obstacle, f.mesh, f.repair, hit);
        OMPL_INFORM("gbt: %s: footprint %s%s", obstacle.meshFile.c_str(), f.footprint.report.summary().c_str(),
                    hit ? " (cached)" : "");
        return f.footprint.parts;
    }
    const geometry::MeshDecomposition m = store.decomposeFile(
        obstacle.meshFile, obstacle.placement, repairOptions(obstacle), decompositionOptions(obstacle), &hit);
    logRepair(obstacle, m.mesh, m.repair, hit);
    const geometry::Decomposition &d = m.decomposition;
    for (std::size_t c = 0; c < d.components.size(); ++c)
        OMPL_DEBUG("gbt: %s component %zu: %zu triangles, %s, %zu parts", obstacle.meshFile.c_str(), c,
                   d.components[c].triangles, d.components[c].method.c_str(), d.components[c].parts);
    OMPL_INFORM("gbt: %s: %zu convex parts from %zu components in %.3f s%s", obstacle.meshFile.c_str(), d.parts.size(),
                d.components.size(), d.seconds, hit ? " (cached)" : "");
    return d.parts;
}

std::vector<geometry::ConvexPolytope> inflatedObstacleParts(const io::Scene &scene)
{
    std::vector<geometry::ConvexPolytope> parts;
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
    {
        try
        {
            for (const auto &p : obstacleParts(scene.obstacles[k]))
                parts.push_back(p.inflated(scene.robotRadius));
        }
        catch (const geometry::MeshError &e)
        {
            throw io::SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "].mesh", e.what());
        }
        catch (const std::invalid_argument &e)
        {
            throw io::SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "]", e.what());
        }
    }
    return parts;
}

geometry::ObstacleSetPtr sceneObstacles(const io::Scene &scene)
{
    std::vector<geometry::ConvexPolytope> parts;
    std::vector<geometry::ClosedMesh> closed;
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
    {
        const io::ObstacleSpec &obstacle = scene.obstacles[k];
        try
        {
            if (!obstacle.isMesh)
            {
                for (const auto &p : geometry::convexParts(obstacle.region, true))
                    parts.push_back(p.inflated(scene.robotRadius));
                continue;
            }
            if (obstacle.footprint)
            {
                // 2D: the footprint's convex parts (through the cache); no solid to test against.
                for (const auto &p : obstacleParts(obstacle))
                    parts.push_back(p.inflated(scene.robotRadius));
                continue;
            }
            bool hit = false;
            const geometry::MeshDecomposition m = geometry::DecompositionCache().decomposeFile(
                obstacle.meshFile, obstacle.placement, repairOptions(obstacle), decompositionOptions(obstacle), &hit);
            logRepair(obstacle, m.mesh, m.repair, hit);
            const geometry::Decomposition &d = m.decomposition;
            const std::vector<geometry::TriangleMesh> components = m.mesh.components();
            std::size_t next = parts.size();
            for (std::size_t c = 0; c < d.components.size() && c < components.size(); ++c)
            {
                std::vector<std::size_t> covered(d.components[c].parts);
                for (auto &j : covered)
                    j = next++;
                if (d.components[c].closed)
                    closed.emplace_back(components[c], scene.robotRadius, std::move(covered));
            }
            for (const auto &p : d.parts)
                parts.push_back(p.inflated(scene.robotRadius));
            OMPL_INFORM("gbt: %s: %zu convex parts from %zu components in %.3f s%s", obstacle.meshFile.c_str(),
                        d.parts.size(), d.components.size(), d.seconds, hit ? " (cached)" : "");
        }
        catch (const geometry::MeshError &e)
        {
            throw io::SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "].mesh", e.what());
        }
        catch (const std::invalid_argument &e)
        {
            throw io::SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "]", e.what());
        }
    }
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), scene.workspaceDim(), std::move(closed));
}

BeliefProblem::BeliefProblem(const io::Scene &scene) : scene_(scene)
{
    const auto &sys = scene_.system;
    const unsigned n = sys.stateDim(), d = scene_.workspaceDim(), m = sys.controlDim();
    const std::string &file = scene_.sourcePath;
    if (sys.workspaceDim != d)
        throw io::SceneError(file, "system", "model workspace dimension differs from the workspace");

    space_ = std::make_shared<belief::BeliefStateSpace>(n, d, belief::makeMetric(scene_.planner.metric));
    ompl::base::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < d; ++i)
    {
        bounds.setLow(i, scene_.workspaceLower[i]);
        bounds.setHigh(i, scene_.workspaceUpper[i]);
    }
    if (n > d)
    {
        if (scene_.velocityLower.size() != static_cast<Eigen::Index>(n - d))
            throw io::SceneError(file, "system.velocity_bounds",
                                 "required: one pair for each of the " + std::to_string(n - d) +
                                     " non-position states");
        for (unsigned i = d; i < n; ++i)
        {
            bounds.setLow(i, scene_.velocityLower[i - d]);
            bounds.setHigh(i, scene_.velocityUpper[i - d]);
        }
    }
    space_->setBounds(bounds);

    // Obstacles first: meshes are loaded and decomposed once, for lambda_max and the checker.
    obstacles_ = sceneObstacles(scene_);

    belief::CovarianceSamplingOptions sampling;
    sampling.lambdaMax =
        scene_.planner.lambdaMax.size() > 0 ? scene_.planner.lambdaMax : autoLambdaMax(scene_, obstacles_);
    if (sampling.lambdaMax.size() != static_cast<Eigen::Index>(n))
        throw io::SceneError(file, "planner.lambda_max", "needs one value per state dimension");
    sampling.lambdaLow = Eigen::VectorXd::Constant(n, scene_.planner.lambdaLow);
    sampling.pBias = scene_.planner.samplingBias;
    space_->setCovarianceSampling(sampling);

    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space_, m);
    ompl::base::RealVectorBounds cbounds(m);
    for (unsigned i = 0; i < m; ++i)
    {
        cbounds.setLow(i, scene_.controlLower[i]);
        cbounds.setHigh(i, scene_.controlUpper[i]);
    }
    cspace->setBounds(cbounds);

    si_ = std::make_shared<ompl::control::SpaceInformation>(space_, cspace);
    auto measurements = std::make_shared<model::MeasurementModel>(scene_.measurementRegions, scene_.measurementMargin);
    propagator_ = std::make_shared<model::BeliefPropagator>(si_, sys, measurements);
    // Thin walls: the mean segment of every step must not cross a part (docs/math.md, "Between time steps").
    if (obstacles_->size() > 0)
        propagator_->setSegmentObstacles(obstacles_->worldPtr());
    si_->setStatePropagator(propagator_);
    si_->setPropagationStepSize(sys.dt);
    si_->setMinMaxControlDuration(scene_.minSteps, scene_.maxSteps);

    checker_ = std::make_shared<risk::BeliefValidityChecker>(si_, makeChanceChecker());
    checker_->setMinSpeed(scene_.minSpeed);
    si_->setStateValidityChecker(checker_);
    si_->setup();

    const auto goalParts = geometry::convexParts(scene_.goal, false);
    if (goalParts.size() != 1)
        throw io::SceneError(file, "goal", "the goal must be convex (a box, convex polygon or ball)");
    goal_ = std::make_shared<risk::ChanceGoal>(si_, goalParts.front(), 1.0 - scene_.pSafe);

    ompl::base::ScopedState<> start(space_);
    auto *s = start->as<belief::BeliefStateSpace::StateType>();
    Eigen::Map<Eigen::VectorXd>(s->mean(), n) = scene_.startMean;
    Eigen::Map<Eigen::MatrixXd>(s->sigma(n), n, n) = scene_.startCovariance;
    Eigen::Map<Eigen::MatrixXd>(s->lambda(n), n, n).setZero();
    if (!space_->satisfiesBounds(start.get()))
        throw io::SceneError(file, "start.mean", "outside the state bounds");
    if (!checker_->isValid(start.get()))
    {
        std::ostringstream reason;
        reason << "the start belief violates the chance constraint (collision bound "
               << checker_->collisionBound(start.get()) << " > Delta " << 1.0 - scene_.pSafe << ")";
        throw io::SceneError(file, "start", reason.str());
    }

    pdef_ = std::make_shared<ompl::base::ProblemDefinition>(si_);
    pdef_->addStartState(start);
    pdef_->setGoal(goal_);
    pdef_->setOptimizationObjective(std::make_shared<PathLengthObjective>(si_));
    setPlanner(scene_.planner.name);
}

risk::ChanceCheckerPtr BeliefProblem::makeChanceChecker() const
{
    try
    {
        risk::CheckerOptions options;
        options.seed = scene_.planner.seed;
        return risk::makeChecker(scene_.checker, obstacles_, 1.0 - scene_.pSafe, options);
    }
    catch (const std::invalid_argument &e)
    {
        throw io::SceneError(scene_.sourcePath, "chance", e.what());
    }
    catch (const std::domain_error &e)
    {
        throw io::SceneError(scene_.sourcePath, "chance.p_safe",
                             std::string("too close to 1 for this checker: ") + e.what());
    }
}

void BeliefProblem::setObstacles(const std::vector<io::ObstacleSpec> &obstacles)
{
    io::Scene updated = scene_;
    updated.obstacles = obstacles;
    auto parts = sceneObstacles(updated);
    scene_.obstacles = obstacles;
    obstacles_ = std::move(parts);
    checker_->setChecker(makeChanceChecker());
    propagator_->setSegmentObstacles(obstacles_->size() > 0 ? obstacles_->worldPtr() : nullptr);
}

void BeliefProblem::setMeasurementRegions(const std::vector<model::MeasurementRegion> &regions)
{
    propagator_->setMeasurements(std::make_shared<model::MeasurementModel>(regions, scene_.measurementMargin));
    scene_.measurementRegions = regions;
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
        planner_ = makePlanner(name, si_, scene_.planner);
    }
    catch (const std::invalid_argument &e)
    {
        throw io::SceneError(scene_.sourcePath, "planner.name", e.what());
    }
    if (scene_.pathRisk)
    {
        const auto &registry = plannerRegistry();
        const bool tracks = std::any_of(registry.begin(), registry.end(),
                                        [&](const PlannerInfo &p) { return p.name == name && p.tracksPathRisk; });
        auto *sst = dynamic_cast<BeliefSST *>(planner_.get());
        if (!tracks || sst == nullptr)
            throw io::SceneError(scene_.sourcePath, "chance.risk",
                                 "path-wise risk needs a planner that tracks the risk along a branch (sst), not '" +
                                     name + "'");
        sst->setPathRisk(true);
    }
    planner_->setProblemDefinition(pdef_);
    scene_.planner.name = name;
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
    pdef_->clearSolutionPaths();
    // OMPL's PDST crashes in clear() before setup(): clear only a planner that has run.
    if (!planner_->isSetup())
        planner_->setup();
    else if (clearFirst)
        planner_->clear();
    const auto t0 = Clock::now();
    const auto end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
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
                     plan.verified && plan.goalMissBound <= 1.0 - scene_.pSafe;
    }
    plan.solved = pdef_->hasSolution();
    plan.scene = scene_.name;
    plan.planner = scene_.planner.name;
    plan.metric = space_->getMetric()->name();
    plan.seed = scene_.planner.seed;
    plan.pSafe = scene_.pSafe;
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
    for (unsigned v = 0; v < data.numVertices(); ++v)
    {
        std::vector<unsigned> out;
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
    const double dt = scene_.system.dt;
    EdgePropagator edges(si_, pdef_->getOptimizationObjective(), scene_.pathRisk);
    ompl::base::State *cur = si_->allocState();
    si_->copyState(cur, path.getState(0));

    auto record = [&](const ompl::base::State *state, unsigned step, bool measured, double collisionBound, bool valid)
    {
        const double *values = state->as<belief::BeliefStateSpace::StateType>()->values;
        PlanState ps;
        ps.step = step;
        ps.mean = Eigen::Map<const Eigen::VectorXd>(values, n);
        ps.sigma = Eigen::Map<const Eigen::MatrixXd>(values + n, n, n);
        ps.lambda = Eigen::Map<const Eigen::MatrixXd>(values + n + n * n, n, n);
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
    plan.pathRisk = scene_.pathRisk;
    if (plan.pathRisk && plan.pathCollisionBound + plan.missBound > 1.0 - scene_.pSafe)
        plan.verified = false;
    return plan;
}
} // namespace gbt::planning
