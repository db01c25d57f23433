/// \file Library.cpp
/// \brief The Python module's calls into the planning library.
#include "Library.h"

#include "gbt/planning/BeliefProblem.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <stdexcept>

namespace gbt::python
{
struct Planning::Impl
{
    explicit Impl(const io::Scene &scene) : problem(scene) {}
    planning::BeliefProblem problem;
};

namespace
{
/// \brief Seeds OMPL's random numbers before the problem's samplers exist. OMPL reports an error when
/// random numbers were drawn before (a second Problem in one process); reseeding still makes the
/// samplers created afterwards deterministic, so the message is silenced.
const io::Scene &seeded(const io::Scene &scene)
{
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
    ompl::base::ParamSet &params = impl_->problem.planner()->params();
    if (!params.hasParam(name))
    {
        std::string known;
        for (const auto &p : params.getParams())
            known += (known.empty() ? "" : ", ") + p.first;
        throw std::invalid_argument("planner '" + impl_->problem.scene().planner.name + "' has no parameter '" + name +
                                    "' (known: " + known + ")");
    }
    if (!params.setParam(name, value))
        throw std::invalid_argument("planner parameter '" + name + "': bad value '" + value + "'");
}

const io::Scene &Planning::scene() const
{
    return impl_->problem.scene();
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
