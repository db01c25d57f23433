/// \file PlanBindings.cpp
/// \brief gbt.Plan: the plan's arrays as numpy arrays (copies), its JSON and its trajectory.
#include "Module.h"

#include "gbt/io/PlanFile.h"
#include "gbt/io/Trajectory.h"

#include <cmath>
#include <pybind11/numpy.h>

namespace gbt::python
{
namespace
{
using Array = py::array_t<double>;

/// \brief The number of values of each state's mean (0 for an empty plan).
py::ssize_t stateDim(const planning::Plan &p)
{
    return p.states.empty() ? 0 : static_cast<py::ssize_t>(p.states.front().mean.size());
}

Array means(const PlanHandle &h)
{
    const auto &s = h.plan.states;
    const py::ssize_t n = stateDim(h.plan);
    Array out({static_cast<py::ssize_t>(s.size()), n});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t k = 0; k < s.size(); ++k)
        for (py::ssize_t i = 0; i < n; ++i)
            a(k, i) = s[k].mean[i];
    return out;
}

/// \brief T x n x n from one matrix per state.
template <typename Get> Array matrices(const PlanHandle &h, Get get)
{
    const auto &s = h.plan.states;
    const py::ssize_t n = stateDim(h.plan);
    Array out({static_cast<py::ssize_t>(s.size()), n, n});
    auto a = out.mutable_unchecked<3>();
    for (std::size_t k = 0; k < s.size(); ++k)
    {
        const Eigen::MatrixXd &matrix = get(s[k]);
        for (py::ssize_t i = 0; i < n; ++i)
            for (py::ssize_t j = 0; j < n; ++j)
                a(k, i, j) = matrix(i, j);
    }
    return out;
}

/// \brief One value per state.
template <typename T, typename Get> py::array_t<T> perState(const PlanHandle &h, Get get)
{
    const auto &s = h.plan.states;
    py::array_t<T> out(static_cast<py::ssize_t>(s.size()));
    auto a = out.template mutable_unchecked<1>();
    for (std::size_t k = 0; k < s.size(); ++k)
        a(k) = get(s[k]);
    return out;
}

Array controls(const PlanHandle &h)
{
    const auto &c = h.plan.controls;
    const py::ssize_t m = c.empty() ? 0 : static_cast<py::ssize_t>(c.front().u.size());
    Array out({static_cast<py::ssize_t>(c.size()), m});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t k = 0; k < c.size(); ++k)
        for (py::ssize_t i = 0; i < m; ++i)
            a(k, i) = c[k].u[i];
    return out;
}

Array tree(const PlanHandle &h)
{
    const auto &t = h.plan.tree;
    const py::ssize_t d = t.empty() ? 0 : static_cast<py::ssize_t>(t.front().from.size());
    Array out({static_cast<py::ssize_t>(t.size()), py::ssize_t{2}, d});
    auto a = out.mutable_unchecked<3>();
    for (std::size_t e = 0; e < t.size(); ++e)
        for (py::ssize_t i = 0; i < d; ++i)
        {
            a(e, 0, i) = t[e].from[i];
            a(e, 1, i) = t[e].to[i];
        }
    return out;
}

Array costHistory(const PlanHandle &h)
{
    const auto &c = h.plan.costHistory;
    Array out({static_cast<py::ssize_t>(c.size()), py::ssize_t{2}});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t k = 0; k < c.size(); ++k)
    {
        a(k, 0) = c[k].first;
        a(k, 1) = c[k].second;
    }
    return out;
}

io::TrajectoryOptions trajectoryOptions(const PlanHandle &h, const std::string &frameId)
{
    if (std::isnan(h.dt) || h.workspaceDim == 0)
        throw std::invalid_argument("the plan's step duration and workspace dimension are unknown: read it with "
                                    "gbt.load_plan(path, scene)");
    io::TrajectoryOptions o;
    o.dt = h.dt;
    o.workspaceDim = h.workspaceDim;
    o.frameId = frameId;
    return o;
}

py::object trajectory(const PlanHandle &h, const py::object &format, const std::string &frameId)
{
    const io::TrajectoryOptions o = trajectoryOptions(h, frameId);
    if (format.is_none())
    {
        const std::vector<io::TrajectoryPoint> points = io::planTrajectory(h.plan, o);
        const py::ssize_t T = static_cast<py::ssize_t>(points.size());
        const py::ssize_t n = stateDim(h.plan), d = o.workspaceDim;
        const py::ssize_t m = h.plan.controls.empty() ? 0 : static_cast<py::ssize_t>(h.plan.controls.front().u.size());
        Array t(T), states({T, n}), u({T, m}), cov({T, d, d});
        auto ta = t.mutable_unchecked<1>();
        auto sa = states.mutable_unchecked<2>();
        auto ua = u.mutable_unchecked<2>();
        auto ca = cov.mutable_unchecked<3>();
        for (py::ssize_t k = 0; k < T; ++k)
        {
            const io::TrajectoryPoint &p = points[k];
            ta(k) = p.t;
            for (py::ssize_t i = 0; i < n; ++i)
                sa(k, i) = p.state[i];
            for (py::ssize_t i = 0; i < m; ++i)
                ua(k, i) = p.control.size() == m ? p.control[i] : std::nan("");
            for (py::ssize_t i = 0; i < d; ++i)
                for (py::ssize_t j = 0; j < d; ++j)
                    ca(k, i, j) = p.positionCovariance(i, j);
        }
        py::dict out;
        out["t"] = t;
        out["states"] = states;
        out["controls"] = u;
        out["position_covariance"] = cov;
        out["frame_id"] = frameId;
        return py::object(std::move(out));
    }
    const std::string f = format.cast<std::string>();
    if (f == "csv")
        return py::str(io::trajectoryCsv(h.plan, o));
    if (f == "yaml")
        return py::str(io::trajectoryYaml(h.plan, o));
    throw std::invalid_argument("trajectory format '" + f + "': expected None, 'csv' or 'yaml'");
}

PlanHandle handleFor(planning::Plan plan, const py::object &scene)
{
    if (scene.is_none())
    {
        PlanHandle h;
        h.plan = std::move(plan);
        return h;
    }
    return planWithScene(std::move(plan), scene.cast<const io::Scene &>());
}
} // namespace

PlanHandle planWithScene(planning::Plan plan, const io::Scene &scene)
{
    PlanHandle h;
    h.plan = std::move(plan);
    h.dt = scene.system.dt;
    h.workspaceDim = scene.workspaceDim();
    return h;
}

void bindPlan(py::module_ &m)
{
    using P = planning::Plan;
    auto field = [](auto member) { return [member](const PlanHandle &h) { return h.plan.*member; }; };
    py::class_<PlanHandle>(m, "Plan", "A planning result (docs/plan-format.md); arrays are copies.")
        .def_property_readonly("means", &means, "Nominal means, T x n (state frame).")
        .def_property_readonly(
            "sigma",
            [](const PlanHandle &h)
            {
                return matrices(h, [](const planning::PlanState &s) -> const Eigen::MatrixXd & { return s.sigma; });
            },
            "Sigma, the estimation-error covariances, T x n x n.")
        .def_property_readonly(
            "lambda_",
            [](const PlanHandle &h)
            {
                return matrices(h, [](const planning::PlanState &s) -> const Eigen::MatrixXd & { return s.lambda; });
            },
            "Lambda, the spread of the estimate around the nominal, T x n x n.")
        .def_property_readonly(
            "collision_bounds",
            [](const PlanHandle &h)
            { return perState<double>(h, [](const planning::PlanState &s) { return s.collisionBound; }); },
            "The checker's bound on P(collision) per step, T.")
        .def_property_readonly(
            "measured",
            [](const PlanHandle &h)
            { return perState<bool>(h, [](const planning::PlanState &s) { return s.measured; }); },
            "True where the plan counts on a measurement, T.")
        .def_property_readonly("controls", &controls, "The nominal controls, K x m (each held control_steps[k] steps).")
        .def_property_readonly(
            "control_steps",
            [](const PlanHandle &h)
            {
                std::vector<unsigned> s;
                for (const auto &c : h.plan.controls)
                    s.push_back(c.steps);
                return s;
            },
            "Steps each control is held, K.")
        .def_property_readonly(
            "dt", [](const PlanHandle &h) { return std::isnan(h.dt) ? py::none() : py::object(py::float_(h.dt)); },
            "Seconds per step (None if read without its scene).")
        .def_property_readonly("workspace_dim", [](const PlanHandle &h)
                               { return h.workspaceDim == 0 ? py::none() : py::object(py::int_(h.workspaceDim)); })
        .def_property_readonly("cost", field(&P::cost), "Nominal mean path length.")
        .def_property_readonly("solved", field(&P::solved))
        .def_property_readonly("exact", field(&P::exact))
        .def_property_readonly("verified", field(&P::verified))
        .def_property_readonly("scene", field(&P::scene))
        .def_property_readonly("planner", field(&P::planner))
        .def_property_readonly("metric", field(&P::metric))
        .def_property_readonly("checker", field(&P::checker))
        .def_property_readonly("seed", field(&P::seed))
        .def_property_readonly("p_safe", field(&P::pSafe))
        .def_property_readonly("iterations", field(&P::iterations))
        .def_property_readonly("tree_size", field(&P::treeSize))
        .def_property_readonly("planning_time", field(&P::planningTime))
        .def_property_readonly("time_to_first_solution", field(&P::timeToFirstSolution))
        .def_property_readonly("goal_miss_bound", field(&P::goalMissBound))
        .def_property_readonly("max_collision_bound", field(&P::maxCollisionBound))
        .def_property_readonly("path_collision_bound", field(&P::pathCollisionBound))
        .def_property_readonly("miss_bound", field(&P::missBound))
        .def_property_readonly("cost_history", &costHistory, "(seconds, cost) per improvement, H x 2.")
        .def_property_readonly("tree", &tree, "The planner's tree edges (parent, child mean positions), E x 2 x d.")
        .def("__len__", [](const PlanHandle &h) { return h.plan.states.size(); })
        .def(
            "to_json", [](const PlanHandle &h) { return io::planToJson(h.plan); }, "The plan file's JSON text.")
        .def(
            "save", [](const PlanHandle &h, const std::string &path) { io::writePlan(h.plan, path); }, py::arg("path"),
            "Writes the plan file (JSON).")
        .def("to_trajectory", &trajectory, py::arg("format") = py::none(), py::arg("frame_id") = "map",
             "The trajectory (docs/trajectory-format.md): a dict of arrays (t, states, controls, "
             "position_covariance), or its text with format='csv' or 'yaml'.")
        .def(
            "write_trajectory",
            [](const PlanHandle &h, const std::string &path, const std::string &frameId)
            { io::writeTrajectory(h.plan, trajectoryOptions(h, frameId), path); },
            py::arg("path"), py::arg("frame_id") = "map", "Writes the trajectory: CSV (.csv) or YAML (.yaml, .yml).")
        .def("__repr__",
             [](const PlanHandle &h)
             {
                 return "<gbt.Plan '" + h.plan.scene + "' " + (h.plan.exact ? "exact" : "not exact") + ", " +
                        std::to_string(h.plan.states.size()) + " steps, cost " + std::to_string(h.plan.cost) + ">";
             });
    m.def(
        "load_plan",
        [](const std::string &path, const py::object &scene) { return handleFor(io::readPlan(path), scene); },
        py::arg("path"), py::arg("scene") = py::none(),
        "Reads a plan file; with its scene, the plan knows dt and d (for to_trajectory).");
    m.def(
        "plan_from_json",
        [](const std::string &text, const py::object &scene) { return handleFor(io::planFromJson(text), scene); },
        py::arg("text"), py::arg("scene") = py::none(), "Parses a plan from JSON text.");
}
} // namespace gbt::python
