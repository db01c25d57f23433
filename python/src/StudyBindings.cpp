/// \file StudyBindings.cpp
/// \brief gbt.simulate (closed-loop Monte Carlo execution) and gbt.check (checker conservatism),
/// their results as dicts of numpy arrays (columns, ready for pandas.DataFrame).
#include "Library.h"
#include "Module.h"

#include "gbt/util/Progress.h"

#include <pybind11/numpy.h>

namespace gbt::python
{
namespace
{
template <typename T> py::array_t<T> column(const std::vector<T> &v)
{
    return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::object strings(const std::vector<std::string> &v)
{
    return py::module_::import("numpy").attr("array")(py::cast(v));
}

py::dict interval(const risk::MonteCarloEstimate &e)
{
    py::dict d;
    d["estimate"] = e.estimate;
    d["lower"] = e.lower;
    d["upper"] = e.upper;
    d["hits"] = e.hits;
    d["samples"] = e.samples;
    return d;
}

py::dict simulate(const io::Scene &scene, const PlanHandle &plan, std::size_t rollouts, std::uint64_t seed,
                  unsigned threads, double confidence, std::size_t keepTrajectories)
{
    sim::SimulationOptions options;
    options.rollouts = rollouts;
    options.seed = seed;
    options.threads = threads;
    options.confidence = confidence;
    options.keepTrajectories = keepTrajectories;
    sim::SimulationReport r;
    {
        py::gil_scoped_release release;
        r = simulatePlan(scene, plan.plan, options);
    }
    std::vector<unsigned> step;
    std::vector<double> estimate, lower, upper, planned;
    for (const auto &s : r.steps)
    {
        step.push_back(s.step);
        estimate.push_back(s.collision.estimate);
        lower.push_back(s.collision.lower);
        upper.push_back(s.collision.upper);
        planned.push_back(s.plannedBound);
    }
    py::dict steps;
    steps["step"] = column(step);
    steps["frequency"] = column(estimate);
    steps["lower"] = column(lower);
    steps["upper"] = column(upper);
    steps["planned_bound"] = column(planned);
    py::dict out;
    out["steps"] = steps;
    out["worst_step"] = r.steps.empty() ? 0U : r.steps[r.worstStep].step;
    out["max_frequency"] = r.steps.empty() ? py::none() : py::object(interval(r.steps[r.worstStep].collision));
    out["pathwise"] = interval(r.pathwise);
    out["goal_miss"] = interval(r.goalMiss);
    out["final_mean"] = r.finalMean;
    out["final_covariance"] = r.finalCovariance;
    out["confidence"] = confidence;
    out["rollouts"] = rollouts;
    out["seconds"] = r.seconds;
    py::list trajectories;
    for (const auto &t : r.trajectories)
    {
        const py::ssize_t T = static_cast<py::ssize_t>(t.size());
        const py::ssize_t d = t.empty() ? 0 : static_cast<py::ssize_t>(t.front().size());
        py::array_t<double> a({T, d});
        auto v = a.mutable_unchecked<2>();
        for (py::ssize_t k = 0; k < T; ++k)
            for (py::ssize_t i = 0; i < d; ++i)
                v(k, i) = t[k][i];
        trajectories.append(a);
    }
    out["trajectories"] = trajectories;
    return out;
}

py::dict summary(const sim::CheckerComparison &c)
{
    std::vector<std::string> name;
    std::vector<double> meanBound, meanMc, meanRatio, medianRatio, us;
    std::vector<std::size_t> beliefs, ratioBeliefs, unsound;
    for (const auto &r : c.rows)
    {
        name.push_back(r.checker);
        beliefs.push_back(c.beliefs.size());
        meanBound.push_back(r.meanBound);
        meanMc.push_back(r.meanTruth);
        meanRatio.push_back(r.meanRatio);
        medianRatio.push_back(r.medianRatio);
        ratioBeliefs.push_back(r.ratioCount);
        unsound.push_back(r.unsound);
        us.push_back(1e6 * r.secondsPerCheck);
    }
    py::dict out; // the columns of `gbt check --csv`
    out["checker"] = strings(name);
    out["beliefs"] = column(beliefs);
    out["mean_bound"] = column(meanBound);
    out["mean_mc"] = column(meanMc);
    out["mean_ratio"] = column(meanRatio);
    out["median_ratio"] = column(medianRatio);
    out["ratio_beliefs"] = column(ratioBeliefs);
    out["unsound"] = column(unsound);
    out["us_per_check"] = column(us);
    return out;
}

py::dict perBelief(const sim::CheckerComparison &c)
{
    std::vector<std::size_t> belief;
    std::vector<std::string> source, checker;
    std::vector<double> bound, estimate, lower, upper;
    std::vector<bool> unsound;
    const py::ssize_t d = c.beliefs.empty() ? 0 : static_cast<py::ssize_t>(c.beliefs.front().belief.mean.size());
    const py::ssize_t rows = static_cast<py::ssize_t>(c.rows.size() * c.beliefs.size());
    py::array_t<double> mean({rows, d}), cov({rows, d, d});
    auto ma = mean.mutable_unchecked<2>();
    auto ca = cov.mutable_unchecked<3>();
    py::ssize_t row = 0;
    for (const auto &r : c.rows)
        for (std::size_t i = 0; i < c.beliefs.size(); ++i, ++row)
        {
            const auto &b = c.beliefs[i];
            belief.push_back(i);
            source.push_back(b.source);
            checker.push_back(r.checker);
            for (py::ssize_t k = 0; k < d; ++k)
            {
                ma(row, k) = b.belief.mean[k];
                for (py::ssize_t l = 0; l < d; ++l)
                    ca(row, k, l) = b.belief.P(k, l);
            }
            bound.push_back(r.bounds[i]);
            estimate.push_back(b.truth.estimate);
            lower.push_back(b.truth.lower);
            upper.push_back(b.truth.upper);
            unsound.push_back(r.bounds[i] < b.truth.lower);
        }
    py::dict out; // the columns of `gbt check --csv-all`, the mean as an array and the covariance added
    out["belief"] = column(belief);
    out["source"] = strings(source);
    out["checker"] = strings(checker);
    out["mean"] = mean;
    out["covariance"] = cov;
    out["bound"] = column(bound);
    out["mc_estimate"] = column(estimate);
    out["mc_lower"] = column(lower);
    out["mc_upper"] = column(upper);
    out["unsound"] = py::module_::import("numpy").attr("array")(py::cast(unsound), "bool");
    return out;
}

py::dict check(const io::Scene &scene, const std::optional<PlanHandle> &plan, std::size_t samples,
               std::size_t mcSamples, std::uint32_t seed, const std::optional<std::vector<std::string>> &checkers,
               bool perBeliefRows)
{
    sim::CheckerComparisonOptions options;
    options.samples = samples;
    options.mcSamples = mcSamples;
    options.seed = seed;
    if (checkers)
        options.checkers = *checkers;
    options.progress = util::omplProgressSink();
    sim::CheckerComparison c;
    {
        py::gil_scoped_release release;
        c = compareCheckersOf(scene, plan ? &plan->plan : nullptr, options);
    }
    return perBeliefRows ? perBelief(c) : summary(c);
}
} // namespace

void bindStudies(py::module_ &m)
{
    m.def("simulate", &simulate, py::arg("scene"), py::arg("plan"), py::arg("rollouts") = 10000, py::arg("seed") = 0,
          py::arg("threads") = 0, py::arg("confidence") = 0.99, py::arg("keep_trajectories") = 0,
          "Closed-loop Monte Carlo execution of the plan (as `gbt simulate`): per-step collision frequencies "
          "with Clopper-Pearson intervals, path-wise and goal-miss frequencies.");
    m.def("check", &check, py::arg("scene"), py::arg("plan") = py::none(), py::kw_only(), py::arg("samples") = 200,
          py::arg("mc_samples") = 100000, py::arg("seed") = 1, py::arg("checkers") = py::none(),
          py::arg("per_belief") = false,
          "Checker conservatism (as `gbt check`): one row per checker (the --csv columns), or with per_belief=True "
          "one row per checker and belief (the --csv-all columns).");
}
} // namespace gbt::python
