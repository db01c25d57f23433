/// \file Library.cpp
/// \brief The Python module's calls into the planning library.
#include "Library.h"

#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/PlannerFactory.h"

#include <cmath>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <stdexcept>

namespace gbt::python
{
struct Planning::Impl
{
    explicit Impl(const io::Scene &s) : scene(s), problem(build(scene)) {}
    /// The problem of \a s; a planning::SetupError becomes io::SceneError at its key (gbt.SceneError).
    static planning::BeliefProblem build(const io::Scene &s)
    {
        problem::ProblemDescription description = io::problemDescription(s);
        try
        {
            return planning::BeliefProblem(std::move(description));
        }
        catch (const planning::SetupError &e)
        {
            throw io::SceneError(s.sourcePath, e.key(), e.reason());
        }
    }
    io::Scene scene;
    planning::BeliefProblem problem;
};

namespace
{
/// \brief Throws io::SceneError at \a key unless \a size is \a n.
void requireSize(const std::string &origin, const std::string &key, Eigen::Index size, Eigen::Index n)
{
    if (size != n)
        throw io::SceneError(origin, key,
                             "expected " + std::to_string(n) + " values (got " + std::to_string(size) + ")");
}

/// \brief True if \a r is a region of \a d axes (every corner or centre of that size).
bool regionFits(const geometry::Region &r, Eigen::Index d)
{
    switch (r.kind)
    {
    case geometry::Region::Kind::Box:
        return r.min.size() == d && r.max.size() == d;
    case geometry::Region::Kind::Polygon:
        return d == 2;
    case geometry::Region::Kind::Ball:
        return r.center.size() == d;
    }
    return false;
}

/// \brief The shape checks that the scene parser makes and a scene edited in code may break: the
/// planning library takes the sizes of a parsed scene for granted.
void validateShapes(const io::Scene &scene)
{
    const std::string origin = scene.sourcePath.empty() ? "<scene>" : scene.sourcePath;
    const Eigen::Index d = scene.workspaceLower.size();
    if (d != 2 && d != 3)
        throw io::SceneError(origin, "workspace.bounds", "expected 2 or 3 axes (got " + std::to_string(d) + ")");
    requireSize(origin, "workspace.bounds", scene.workspaceUpper.size(), d);
    if (!(scene.system.dt > 0.0) || !std::isfinite(scene.system.dt))
        throw io::SceneError(origin, "system.dt", "must be a positive finite number of seconds");
    try
    {
        scene.system.validate();
    }
    catch (const std::invalid_argument &e)
    {
        throw io::SceneError(origin, "system", e.what());
    }
    if (static_cast<Eigen::Index>(scene.system.workspaceDim) != d)
        throw io::SceneError(origin, "system",
                             "the system's workspace dimension " + std::to_string(scene.system.workspaceDim) +
                                 " differs from the workspace's " + std::to_string(d));
    const Eigen::Index n = scene.system.stateDim(), m = scene.system.controlDim();
    requireSize(origin, "system.control_bounds", scene.controlLower.size(), m);
    requireSize(origin, "system.control_bounds", scene.controlUpper.size(), m);
    requireSize(origin, "start.mean", scene.startMean.size(), n);
    if (scene.startCovariance.rows() != n || scene.startCovariance.cols() != n)
        throw io::SceneError(origin, "start.covariance",
                             "expected a " + std::to_string(n) + " x " + std::to_string(n) + " matrix");
    if (!regionFits(scene.goal, d))
        throw io::SceneError(origin, "goal", "expected a region of the workspace's dimension " + std::to_string(d));
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
        if (!scene.obstacles[i].isMesh && !regionFits(scene.obstacles[i].region, d))
            throw io::SceneError(origin, "obstacles[" + std::to_string(i) + "]",
                                 "expected a region of the workspace's dimension " + std::to_string(d));
    for (std::size_t i = 0; i < scene.measurementRegions.size(); ++i)
    {
        const auto &r = scene.measurementRegions[i];
        const std::string key = "measurement_regions[" + std::to_string(i) + "]";
        if (!regionFits(r.region, d))
            throw io::SceneError(origin, key, "expected a region of the workspace's dimension " + std::to_string(d));
        const Eigen::Index p = scene.system.measurementDim();
        if (r.R.rows() != p || r.R.cols() != p)
            throw io::SceneError(origin, key + ".noise",
                                 "expected a " + std::to_string(p) + " x " + std::to_string(p) + " matrix");
    }
}

/// \brief Seeds OMPL's random numbers before the problem's samplers exist. OMPL reports an error when
/// random numbers were drawn before (a second Problem in one process); reseeding still makes the
/// samplers created afterwards deterministic, so the message is silenced.
const io::Scene &seeded(const io::Scene &scene)
{
    validateShapes(scene);
    if (scene.planner.seed > 0)
    {
        const auto level = ompl::msg::getLogLevel();
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        ompl::RNG::setSeed(scene.planner.seed);
        ompl::msg::setLogLevel(level);
    }
    return scene;
}
} // namespace

Planning::Planning(const io::Scene &scene) : impl_(std::make_unique<Impl>(seeded(scene))) {}

Planning::~Planning() = default;

planning::Plan Planning::solve(double seconds, const std::function<void(const std::string &)> &progress,
                               unsigned long long maxIterations, const std::function<bool()> &stop)
{
    return impl_->problem.solve(seconds, progress, maxIterations, stop);
}

std::map<std::string, std::string> Planning::params() const
{
    std::map<std::string, std::string> out;
    impl_->problem.planner()->params().getParams(out);
    return out;
}

void Planning::setParam(const std::string &name, const std::string &value)
{
    planning::setPlannerParam(*impl_->problem.planner(), name, value);
}

const io::Scene &Planning::scene() const
{
    return impl_->scene;
}

std::string Planning::metricName() const
{
    return impl_->problem.beliefSpace()->getMetric()->name();
}

sim::SimulationReport simulatePlan(const io::Scene &scene, const planning::Plan &plan,
                                   const sim::SimulationOptions &options)
{
    return sim::ClosedLoopSimulator(scene, plan).run(options);
}

sim::CheckerComparison compareCheckersOf(const io::Scene &scene, const planning::Plan *plan,
                                         const sim::CheckerComparisonOptions &options)
{
    return sim::compareCheckers(scene, plan, options);
}
} // namespace gbt::python
