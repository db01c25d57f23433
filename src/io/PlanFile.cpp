/// \file PlanFile.cpp
/// \brief Plan files (format: docs/plan-format.md) with nlohmann::json.
///
/// Keys are written in the documented order. Containers of numbers (vectors, matrices as lists
/// of rows, the cost history) are written on one line, everything else one key per line, and
/// doubles with nlohmann's shortest round-trippable form, so reading a written plan gives back
/// exactly the same numbers. Non-finite summary numbers (e.g. the cost of an unsolved run) are
/// written as null; "cost": null reads back as +infinity, "time_to_first_solution": null as -1,
/// any other null summary number as NaN. Non-finite values inside states or controls are refused
/// on writing (a plan like that is broken and JSON cannot hold them). Unknown keys are ignored
/// on reading; "cost_history" may be missing (older plans lack it). Every plan
/// starts with "format_version" (docs/plan-format.md); plans written before it existed have none
/// and read as version 1, and a plan of a newer version than kFormatVersion is refused. Version 2
/// gave "solved" the meaning it has everywhere in gbt (an exact, verified solution within the
/// chance constraint) and replaced "exact" by "status"; version 1 plans read as before.
#include "gbt/io/PlanFile.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace gbt::io
{
namespace
{
using Json = nlohmann::ordered_json;

constexpr unsigned kFormatVersion = kPlanFormatVersion;

// ---------------------------------------------------------------- writing

/// \brief Throws unless every entry of \a m is finite.
void requireFinite(const Eigen::MatrixXd &m, const std::string &key)
{
    if (!m.allFinite())
    {
        throw std::runtime_error("plan file: non-finite value in '" + key + "'");
    }
}

Json vectorToJson(const Eigen::VectorXd &v, const std::string &key)
{
    requireFinite(v, key);
    Json out = Json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i)
    {
        out.push_back(v[i]);
    }
    return out;
}

Json matrixToJson(const Eigen::MatrixXd &m, const std::string &key)
{
    requireFinite(m, key);
    Json out = Json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
    {
        Json row = Json::array();
        for (Eigen::Index c = 0; c < m.cols(); ++c)
        {
            row.push_back(m(r, c));
        }
        out.push_back(std::move(row));
    }
    return out;
}

/// \brief A summary number, or null if it is not finite.
Json scalarToJson(double x)
{
    return std::isfinite(x) ? Json(x) : Json(nullptr);
}

std::string dumpLeaf(const Json &j)
{
    return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

/// \brief True for a primitive value or an array of primitives / arrays of primitives, which
/// are written on one line.
bool isInline(const Json &j, int depth = 0)
{
    if (j.is_primitive())
    {
        return true;
    }
    if (!j.is_array() || depth >= 2)
    {
        return false;
    }
    for (const auto &e : j)
    {
        if (!isInline(e, depth + 1))
        {
            return false;
        }
    }
    return true;
}

void writeInline(const Json &j, std::ostream &out)
{
    if (!j.is_array())
    {
        out << dumpLeaf(j);
        return;
    }
    out << '[';
    bool first = true;
    for (const auto &e : j)
    {
        out << (first ? "" : ", ");
        writeInline(e, out);
        first = false;
    }
    out << ']';
}

/// \brief Pretty printer with an indent of 2 that keeps numeric containers on one line.
void writePretty(const Json &j, std::ostream &out, int indent)
{
    if (isInline(j))
    {
        writeInline(j, out);
        return;
    }
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    const std::string closePad(static_cast<std::size_t>(indent), ' ');
    const bool object = j.is_object();
    if (j.empty())
    {
        out << (object ? "{}" : "[]");
        return;
    }
    out << (object ? "{\n" : "[\n");
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it)
    {
        out << (first ? "" : ",\n") << pad;
        if (object)
        {
            out << dumpLeaf(Json(it.key())) << ": ";
        }
        writePretty(it.value(), out, indent + 2);
        first = false;
    }
    out << '\n' << closePad << (object ? '}' : ']');
}

// ---------------------------------------------------------------- reading

[[noreturn]] void missing(const std::string &key)
{
    throw std::runtime_error("plan file: missing key '" + key + "'");
}

[[noreturn]] void bad(const std::string &key, const std::string &reason)
{
    throw std::runtime_error("plan file: bad key '" + key + "': " + reason);
}

std::string join(const std::string &parent, const std::string &name)
{
    return parent.empty() ? name : parent + "." + name;
}

std::string indexed(const std::string &key, std::size_t i)
{
    return key + "[" + std::to_string(i) + "]";
}

/// \brief The member \a name of the object \a obj at \a parent, or an error naming it.
const Json &member(const Json &obj, const std::string &parent, const std::string &name)
{
    const std::string key = join(parent, name);
    const auto it = obj.find(name);
    if (it == obj.end())
    {
        missing(key);
    }
    return *it;
}

const Json &object(const Json &j, const std::string &key)
{
    if (!j.is_object())
    {
        bad(key, "expected an object");
    }
    return j;
}

const Json &array(const Json &j, const std::string &key)
{
    if (!j.is_array())
    {
        bad(key, "expected a list");
    }
    return j;
}

double number(const Json &j, const std::string &key)
{
    if (!j.is_number())
    {
        bad(key, "expected a number");
    }
    return j.get<double>();
}

/// \brief A summary number that may be null (written for non-finite values).
double nullableNumber(const Json &j, const std::string &key, double ifNull)
{
    return j.is_null() ? ifNull : number(j, key);
}

std::uint64_t nonNegativeInteger(const Json &j, const std::string &key, std::uint64_t max)
{
    if (!j.is_number_unsigned())
    {
        bad(key, "expected a non-negative integer");
    }
    const auto value = j.get<std::uint64_t>();
    if (value > max)
    {
        bad(key, "integer " + std::to_string(value) + " is too large");
    }
    return value;
}

unsigned unsignedInt(const Json &j, const std::string &key)
{
    return static_cast<unsigned>(nonNegativeInteger(j, key, std::numeric_limits<unsigned>::max()));
}

bool boolean(const Json &j, const std::string &key)
{
    if (!j.is_boolean())
    {
        bad(key, "expected true or false");
    }
    return j.get<bool>();
}

std::string string(const Json &j, const std::string &key)
{
    if (!j.is_string())
    {
        bad(key, "expected a string");
    }
    return j.get<std::string>();
}

Eigen::VectorXd vector(const Json &j, const std::string &key)
{
    array(j, key);
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i)
    {
        v[static_cast<Eigen::Index>(i)] = number(j[i], indexed(key, i));
    }
    return v;
}

/// \brief A matrix written as a list of rows of equal length.
Eigen::MatrixXd matrix(const Json &j, const std::string &key)
{
    array(j, key);
    const std::size_t rows = j.size();
    const std::size_t cols = rows == 0 ? 0 : array(j[0], indexed(key, 0)).size();
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (std::size_t r = 0; r < rows; ++r)
    {
        const std::string rowKey = indexed(key, r);
        const Json &row = array(j[r], rowKey);
        if (row.size() != cols)
        {
            bad(rowKey, "row has " + std::to_string(row.size()) + " entries, row 0 has " + std::to_string(cols));
        }
        for (std::size_t c = 0; c < cols; ++c)
        {
            m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = number(row[c], indexed(rowKey, c));
        }
    }
    return m;
}

std::string shape(const Eigen::MatrixXd &m)
{
    return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

problem::PlanState stateFromJson(const Json &j, const std::string &key)
{
    object(j, key);
    problem::PlanState s;
    s.step = unsignedInt(member(j, key, "step"), join(key, "step"));
    s.mean = vector(member(j, key, "mean"), join(key, "mean"));
    s.sigma = matrix(member(j, key, "sigma"), join(key, "sigma"));
    s.lambda = matrix(member(j, key, "lambda"), join(key, "lambda"));
    s.collisionBound = number(member(j, key, "collision_bound"), join(key, "collision_bound"));
    // Optional (plan files written before missed measurements were charged): unknown flags.
    if (j.contains("measured"))
        s.measured = boolean(j["measured"], join(key, "measured"));
    for (const auto &[name, value] : {std::pair{"miss_bound", &s.missBound}, std::pair{"miss_charge", &s.missCharge}})
        if (j.contains(name))
        {
            *value = number(j[name], join(key, name));
            if (!(*value >= 0.0 && *value <= 1.0))
                bad(join(key, name), "must be a probability bound in [0, 1]");
        }
    const Eigen::Index n = s.mean.size();
    if (s.sigma.rows() != n || s.sigma.cols() != n)
    {
        bad(join(key, "sigma"), "expected a " + std::to_string(n) + "x" + std::to_string(n) +
                                    " matrix (the size of "
                                    "the mean), got " +
                                    shape(s.sigma));
    }
    if (s.lambda.rows() != n || s.lambda.cols() != n)
    {
        bad(join(key, "lambda"), "expected a " + std::to_string(n) + "x" + std::to_string(n) +
                                     " matrix (the size of "
                                     "the mean), got " +
                                     shape(s.lambda));
    }
    return s;
}

problem::PlanControl controlFromJson(const Json &j, const std::string &key)
{
    object(j, key);
    problem::PlanControl c;
    c.u = vector(member(j, key, "u"), join(key, "u"));
    c.steps = unsignedInt(member(j, key, "steps"), join(key, "steps"));
    return c;
}

/// \brief "exact" (a solution), "approximate" (a path that is not one) or "none" (no path).
std::string planStatus(const problem::Plan &plan)
{
    return plan.exact ? "exact" : plan.solved ? "approximate" : "none";
}

Provenance provenanceFromJson(const Json &j)
{
    const std::string key = "provenance";
    object(j, key);
    Provenance p;
    p.gbtVersion = string(member(j, key, "gbt_version"), join(key, "gbt_version"));
    p.gitRevision = string(member(j, key, "git_revision"), join(key, "git_revision"));
    p.scenePath = string(member(j, key, "scene_file"), join(key, "scene_file"));
    p.sceneHash = string(member(j, key, "scene_hash"), join(key, "scene_hash"));
    p.dt = nullableNumber(member(j, key, "dt"), join(key, "dt"), std::numeric_limits<double>::quiet_NaN());
    const std::string layoutKey = join(key, "state_layout");
    const Json &layout = array(member(j, key, "state_layout"), layoutKey);
    for (std::size_t i = 0; i < layout.size(); ++i)
        p.stateLayout.push_back(string(layout[i], indexed(layoutKey, i)));
    return p;
}

std::string fileError(const std::string &what, const std::string &path)
{
    return what + " plan file '" + path + "': " + std::strerror(errno);
}
} // namespace

std::string planToJson(const problem::Plan &plan, const Provenance *provenance)
{
    Json j;
    j["format_version"] = kFormatVersion;
    j["provenance"] = nullptr; // unknown (a plan written by library code without it)
    if (provenance != nullptr)
    {
        Json p;
        p["gbt_version"] = provenance->gbtVersion;
        p["git_revision"] = provenance->gitRevision;
        p["scene_file"] = provenance->scenePath;
        p["scene_hash"] = provenance->sceneHash;
        p["dt"] = scalarToJson(provenance->dt);
        p["state_layout"] = provenance->stateLayout;
        j["provenance"] = std::move(p);
    }
    j["scene"] = plan.scene;
    j["planner"] = plan.planner;
    j["metric"] = plan.metric;
    j["seed"] = plan.seed;
    j["solved"] = plan.exact;
    j["status"] = planStatus(plan);
    j["p_safe"] = scalarToJson(plan.pSafe);
    j["checker"] = plan.checker;
    j["time_to_first_solution"] =
        plan.timeToFirstSolution >= 0.0 ? scalarToJson(plan.timeToFirstSolution) : Json(nullptr);
    j["planning_time"] = scalarToJson(plan.planningTime);
    j["cost"] = scalarToJson(plan.cost);
    j["iterations"] = plan.iterations;
    j["tree_size"] = plan.treeSize;

    Json states = Json::array();
    for (std::size_t i = 0; i < plan.states.size(); ++i)
    {
        const problem::PlanState &s = plan.states[i];
        const std::string key = indexed("states", i);
        Json js;
        js["step"] = s.step;
        js["mean"] = vectorToJson(s.mean, key + ".mean");
        js["sigma"] = matrixToJson(s.sigma, key + ".sigma");
        js["lambda"] = matrixToJson(s.lambda, key + ".lambda");
        if (!std::isfinite(s.collisionBound))
        {
            throw std::runtime_error("plan file: non-finite value in '" + key + ".collision_bound'");
        }
        js["collision_bound"] = s.collisionBound;
        js["measured"] = s.measured;
        if (!(s.missBound >= 0.0 && s.missBound <= 1.0) || !(s.missCharge >= 0.0 && s.missCharge <= 1.0))
        {
            throw std::runtime_error("plan file: miss bound outside [0, 1] in '" + key + "'");
        }
        js["miss_bound"] = s.missBound;
        js["miss_charge"] = s.missCharge;
        states.push_back(std::move(js));
    }
    j["states"] = std::move(states);

    Json controls = Json::array();
    for (std::size_t i = 0; i < plan.controls.size(); ++i)
    {
        const problem::PlanControl &c = plan.controls[i];
        Json jc;
        jc["u"] = vectorToJson(c.u, indexed("controls", i) + ".u");
        jc["steps"] = c.steps;
        controls.push_back(std::move(jc));
    }
    j["controls"] = std::move(controls);

    j["goal_miss_bound"] = scalarToJson(plan.goalMissBound);
    j["max_collision_bound"] = scalarToJson(plan.maxCollisionBound);
    j["path_collision_bound"] = scalarToJson(plan.pathCollisionBound);
    j["miss_bound"] = scalarToJson(plan.missBound);
    j["risk"] = plan.pathRisk ? "path" : "per_step";

    Json history = Json::array();
    for (const auto &[t, cost] : plan.costHistory)
    {
        history.push_back(Json::array({scalarToJson(t), scalarToJson(cost)}));
    }
    j["cost_history"] = std::move(history);

    std::ostringstream out;
    writePretty(j, out, 0);
    out << '\n';
    return out.str();
}

problem::Plan planFromJson(const std::string &json, Provenance *provenance)
{
    Json j;
    try
    {
        j = Json::parse(json);
    }
    catch (const Json::exception &e) // parse_error, and out_of_range for a number beyond a double (e.g. 1E7623)
    {
        throw std::runtime_error(std::string("plan file: not valid JSON: ") + e.what());
    }
    if (!j.is_object())
    {
        throw std::runtime_error("plan file: expected a JSON object at the top level");
    }

    const auto version = j.find("format_version");
    const unsigned formatVersion = version != j.end() ? unsignedInt(*version, "format_version") : 1;
    if (formatVersion > kFormatVersion)
    {
        bad("format_version", "version " + std::to_string(formatVersion) + " is newer than this gbt reads (" +
                                  std::to_string(kFormatVersion) + ")");
    }
    if (provenance != nullptr)
        *provenance =
            j.contains("provenance") && !j["provenance"].is_null() ? provenanceFromJson(j["provenance"]) : Provenance{};

    problem::Plan plan;
    plan.scene = string(member(j, "", "scene"), "scene");
    plan.planner = string(member(j, "", "planner"), "planner");
    plan.metric = string(member(j, "", "metric"), "metric");
    plan.seed = static_cast<std::uint32_t>(
        nonNegativeInteger(member(j, "", "seed"), "seed", std::numeric_limits<std::uint32_t>::max()));
    if (formatVersion == 1) // solved: a path; exact: a solution
    {
        plan.solved = boolean(member(j, "", "solved"), "solved");
        plan.exact = boolean(member(j, "", "exact"), "exact");
    }
    else // solved: a solution; status: exact, approximate or none
    {
        plan.exact = boolean(member(j, "", "solved"), "solved");
        const std::string status = string(member(j, "", "status"), "status");
        if (status != "exact" && status != "approximate" && status != "none")
            bad("status", "expected \"exact\", \"approximate\" or \"none\", got \"" + status + "\"");
        if (plan.exact != (status == "exact"))
            bad("solved", std::string(plan.exact ? "true" : "false") + " contradicts status \"" + status + "\"");
        plan.solved = status != "none";
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    plan.pSafe = nullableNumber(member(j, "", "p_safe"), "p_safe", nan);
    plan.checker = string(member(j, "", "checker"), "checker");
    plan.timeToFirstSolution = nullableNumber(member(j, "", "time_to_first_solution"), "time_to_first_solution", -1.0);
    plan.planningTime = nullableNumber(member(j, "", "planning_time"), "planning_time", nan);
    plan.cost = nullableNumber(member(j, "", "cost"), "cost", std::numeric_limits<double>::infinity());
    plan.iterations =
        nonNegativeInteger(member(j, "", "iterations"), "iterations", std::numeric_limits<unsigned long long>::max());
    plan.treeSize =
        nonNegativeInteger(member(j, "", "tree_size"), "tree_size", std::numeric_limits<unsigned long long>::max());

    const Json &states = array(member(j, "", "states"), "states");
    for (std::size_t i = 0; i < states.size(); ++i)
    {
        const std::string key = indexed("states", i);
        plan.states.push_back(stateFromJson(states[i], key));
        plan.measurementsKnown = plan.measurementsKnown && states[i].contains("measured");
        if (plan.states.back().mean.size() != plan.states.front().mean.size())
        {
            bad(key + ".mean", "has " + std::to_string(plan.states.back().mean.size()) +
                                   " entries, states[0].mean has " + std::to_string(plan.states.front().mean.size()));
        }
    }

    const Json &controls = array(member(j, "", "controls"), "controls");
    unsigned long long totalSteps = 0;
    for (std::size_t i = 0; i < controls.size(); ++i)
    {
        const std::string key = indexed("controls", i);
        plan.controls.push_back(controlFromJson(controls[i], key));
        if (plan.controls.back().u.size() != plan.controls.front().u.size())
        {
            bad(key + ".u", "has " + std::to_string(plan.controls.back().u.size()) + " entries, controls[0].u has " +
                                std::to_string(plan.controls.front().u.size()));
        }
        totalSteps += plan.controls.back().steps;
    }
    const unsigned long long expectedSteps = plan.states.empty() ? 0 : plan.states.size() - 1;
    if (totalSteps != expectedSteps)
    {
        bad("controls", "the controls apply " + std::to_string(totalSteps) + " steps in all, but 'states' holds " +
                            std::to_string(plan.states.size()) + " states (expected " + std::to_string(expectedSteps) +
                            " steps)");
    }

    plan.goalMissBound = nullableNumber(member(j, "", "goal_miss_bound"), "goal_miss_bound", nan);
    plan.maxCollisionBound = nullableNumber(member(j, "", "max_collision_bound"), "max_collision_bound", nan);
    // Optional (plan files written before path-wise risk existed): default per-step, bound unknown.
    const auto pathBound = j.find("path_collision_bound");
    plan.pathCollisionBound = pathBound != j.end() ? nullableNumber(*pathBound, "path_collision_bound", nan) : nan;
    const auto miss = j.find("miss_bound");
    plan.missBound = miss != j.end() ? nullableNumber(*miss, "miss_bound", nan)
                                     : (plan.states.empty() ? 0.0 : plan.states.back().missCharge);
    const auto risk = j.find("risk");
    if (risk != j.end())
    {
        if (!risk->is_string() || (*risk != "path" && *risk != "per_step"))
            throw std::runtime_error("plan file: risk: expected \"path\" or \"per_step\"");
        plan.pathRisk = *risk == "path";
    }

    const auto history = j.find("cost_history");
    if (history != j.end())
    {
        array(*history, "cost_history");
        for (std::size_t i = 0; i < history->size(); ++i)
        {
            const std::string key = indexed("cost_history", i);
            const Json &pair = array((*history)[i], key);
            if (pair.size() != 2)
            {
                bad(key, "expected a [seconds, cost] pair");
            }
            plan.costHistory.emplace_back(
                nullableNumber(pair[0], indexed(key, 0), nan),
                nullableNumber(pair[1], indexed(key, 1), std::numeric_limits<double>::infinity()));
        }
    }
    return plan;
}

void writePlan(const problem::Plan &plan, const std::string &path, const Provenance *provenance)
{
    const std::string text = planToJson(plan, provenance);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out)
    {
        throw std::runtime_error(fileError("cannot open", path));
    }
    out << text;
    out.close();
    if (!out)
    {
        throw std::runtime_error(fileError("cannot write", path));
    }
}

problem::Plan readPlan(const std::string &path, Provenance *provenance)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
        throw std::runtime_error(fileError("cannot open", path));
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
    {
        throw std::runtime_error(fileError("cannot read", path));
    }
    try
    {
        return planFromJson(text.str(), provenance);
    }
    catch (const std::runtime_error &e)
    {
        throw std::runtime_error(path + ": " + e.what());
    }
}
} // namespace gbt::io
