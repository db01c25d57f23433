/// \file ProblemBindings.cpp
/// \brief gbt.Problem: planning with the GIL released. Ctrl-C: the planner's termination condition
/// re-acquires the GIL every kSignalPeriod and runs Python's signal handlers
/// (PyErr_CheckSignals); when one raises (KeyboardInterrupt from SIGINT), planning stops, the
/// plan found so far is kept as Problem.last_plan and the exception propagates. An exception of
/// the progress callback stops planning the same way.
#include "Library.h"
#include "Module.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

namespace gbt::python
{
namespace
{
/// \brief How often a running planner looks for a pending Python signal.
constexpr std::chrono::milliseconds kSignalPeriod{20};

/// \brief A Python planning problem: the library's problem and the last plan it made.
struct Problem
{
    std::unique_ptr<Planning> planning;
    std::optional<PlanHandle> lastPlan;
};

std::string paramText(const py::handle &value)
{
    if (py::isinstance<py::bool_>(value))
        return value.cast<bool>() ? "1" : "0";
    return py::str(value).cast<std::string>();
}

std::unique_ptr<Problem> makeProblem(io::Scene scene, const std::optional<std::string> &planner,
                                     const std::optional<std::string> &metric, const std::optional<std::uint32_t> &seed,
                                     const std::optional<double> &samplingBias, const py::dict &params)
{
    if (planner)
        scene.planner.name = *planner;
    if (metric)
        scene.planner.metric = *metric;
    if (seed)
        scene.planner.seed = *seed;
    if (samplingBias)
        scene.planner.samplingBias = *samplingBias;
    auto problem = std::make_unique<Problem>();
    {
        py::gil_scoped_release release;
        problem->planning = std::make_unique<Planning>(scene);
    }
    for (const auto &[key, value] : params)
        problem->planning->setParam(py::str(key).cast<std::string>(), paramText(value));
    return problem;
}

PlanHandle solve(Problem &problem, const std::optional<double> &seconds, const py::object &progress,
                 unsigned long long maxIterations)
{
    const double time = seconds ? *seconds : problem.planning->scene().planner.time;
    if (!(time > 0.0))
        throw std::invalid_argument("solve: seconds must be positive");
    if (std::isinf(time) && maxIterations == 0)
        throw std::invalid_argument("solve: seconds = inf (no time limit) needs max_iterations > 0");
    std::optional<py::error_already_set> pending; // a Python exception raised while planning
    bool stopped = false;
    auto next = std::chrono::steady_clock::now();
    const std::function<bool()> stop = [&]()
    {
        if (stopped)
            return true;
        const auto now = std::chrono::steady_clock::now();
        if (now < next)
            return false;
        next = now + kSignalPeriod;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0)
        {
            pending.emplace();
            stopped = true;
        }
        return stopped;
    };
    std::function<void(const std::string &)> report;
    if (!progress.is_none())
        report = [&](const std::string &line)
        {
            if (stopped)
                return;
            py::gil_scoped_acquire gil;
            try
            {
                progress(line);
            }
            catch (py::error_already_set &e)
            {
                pending.emplace(std::move(e));
                stopped = true;
            }
        };
    planning::Plan plan;
    {
        py::gil_scoped_release release;
        plan = problem.planning->solve(time, report, maxIterations, stop);
    }
    problem.lastPlan = planWithScene(std::move(plan), problem.planning->scene());
    if (pending)
        throw std::move(*pending);
    return *problem.lastPlan;
}
} // namespace

void bindProblem(py::module_ &m)
{
    py::class_<Problem>(m, "Problem",
                        "The belief-space planning problem of a scene. Built like `gbt plan`: the planner, "
                        "metric, seed and sampling bias may override the scene's; OMPL is seeded with the "
                        "seed when it is positive.")
        .def(py::init(&makeProblem), py::arg("scene"), py::kw_only(), py::arg("planner") = py::none(),
             py::arg("metric") = py::none(), py::arg("seed") = py::none(), py::arg("sampling_bias") = py::none(),
             py::arg("params") = py::dict())
        .def("solve", &solve, py::arg("seconds") = py::none(), py::arg("progress") = py::none(),
             py::arg("max_iterations") = 0,
             "Plans for up to `seconds` (default: the scene's planner.time; float('inf'): no time limit, which "
             "needs max_iterations > 0) and, if max_iterations > 0, at most that many iterations; progress(line) "
             "is called once a second. Releases the GIL; Ctrl-C raises "
             "KeyboardInterrupt within about 20 ms, with the plan so far in last_plan.")
        .def_property_readonly(
            "params", [](const Problem &p) { return p.planning->params(); }, "The planner's OMPL parameters.")
        .def(
            "set_params",
            [](Problem &p, const py::dict &params)
            {
                for (const auto &[key, value] : params)
                    p.planning->setParam(py::str(key).cast<std::string>(), paramText(value));
            },
            py::arg("params"))
        .def_property_readonly(
            "scene", [](const Problem &p) { return p.planning->scene(); }, "A copy of the scene planned.")
        .def_property_readonly(
            "metric", [](const Problem &p) { return p.planning->metricName(); }, "The belief metric's name.")
        .def_property_readonly(
            "last_plan", [](const Problem &p) { return p.lastPlan; },
            "The plan of the last solve (also when it was interrupted), or None.");
}
} // namespace gbt::python
