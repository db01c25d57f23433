/// \file Library.h
/// \brief The few calls of the Python module into the planning library (one place to adapt when
/// the library's API changes).
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/planning/Plan.h"
#include "gbt/sim/CheckerComparison.h"
#include "gbt/sim/ClosedLoopSimulator.h"

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace gbt::python
{
/// \brief A planning problem built from a scene (opaque to the bindings).
class Planning
{
public:
    /// \brief Builds the problem of \a scene; seeds OMPL with scene.planner.seed first if it is
    /// positive (as `gbt plan` does), so that an iteration-limited run repeats the CLI's.
    /// \throws io::SceneError naming the key if a size of the scene (edited in code) is wrong.
    explicit Planning(const io::Scene &scene);
    ~Planning();
    /// \brief Plans (see planning::BeliefProblem::solve()).
    planning::Plan solve(double seconds, const std::function<void(const std::string &)> &progress,
                         unsigned long long maxIterations, const std::function<bool()> &stop);
    /// \brief The planner's OMPL parameters and their values.
    std::map<std::string, std::string> params() const;
    /// \brief Sets an OMPL parameter of the planner. \throws std::invalid_argument naming it if the
    /// planner has no such parameter or refuses the value.
    void setParam(const std::string &name, const std::string &value);
    /// \brief The (possibly overridden) scene planned.
    const io::Scene &scene() const;
    /// \brief The belief metric's name.
    std::string metricName() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// \brief Closed-loop Monte Carlo execution of \a plan in \a scene.
sim::SimulationReport simulatePlan(const io::Scene &scene, const planning::Plan &plan,
                                   const sim::SimulationOptions &options);
/// \brief Checker conservatism on \a scene (and the states of \a plan if not null).
sim::CheckerComparison compareCheckersOf(const io::Scene &scene, const planning::Plan *plan,
                                         const sim::CheckerComparisonOptions &options);
} // namespace gbt::python
