/// \file SceneSections.cpp
/// \brief The scene sections name, workspace, robot, start, goal, chance and planner.
#include "SceneParser.h"

#include "gbt/belief/BeliefMetric.h"
#include "gbt/problem/PlannerSettings.h"
#include "gbt/risk/ChanceChecker.h"
#include "gbt/util/Names.h"

#include <cstdint>
#include <filesystem>
#include <limits>

namespace gbt::io::detail
{
using yaml::at;
using yaml::formatNumber;

std::string SceneParser::parseName(const YAML::Node &node) const
{
    if (node.IsDefined())
    {
        const std::string name = string(node, "name");
        if (name.empty())
            fail("name", "must not be empty");
        return name;
    }
    const std::string stem = std::filesystem::path(sourcePath_).stem().string();
    return stem.empty() ? "scene" : stem;
}

void SceneParser::parseWorkspace(const YAML::Node &node, Scene &scene)
{
    requireMap(node, "workspace");
    readKeys(node, "workspace",
             {{"bounds",
               [&](const YAML::Node &bounds, const std::string &path)
               {
                   if (!bounds.IsSequence() || bounds.size() == 0 || !bounds[0].IsSequence())
                       fail(path, "expected one [lo, hi] pair per axis (2 or 3 axes)");
                   if (bounds.size() != 2 && bounds.size() != 3)
                       fail(path, "expected 2 or 3 axes (a 2D or 3D workspace), got " + std::to_string(bounds.size()));
                   d_ = static_cast<unsigned>(bounds.size());
                   perAxisBounds(bounds, path, d_, "axis", scene.workspaceLower, scene.workspaceUpper);
               },
               true}});
}

void SceneParser::parseRobot(const YAML::Node &node, Scene &scene) const
{
    if (!node.IsDefined())
        return;
    requireMap(node, "robot");
    readKeys(node, "robot", {{"radius", store(scene.robotRadius, &YamlReader::nonNegative)}});
}

void SceneParser::parseStart(const YAML::Node &node, Scene &scene) const
{
    requireMap(node, "start");
    const unsigned n = scene.system.stateDim();
    readKeys(
        node, "start",
        {{"mean", [&](const YAML::Node &mean, const std::string &path) { parseStartMean(mean, path, scene); }, true},
         {"covariance",
          [&](const YAML::Node &v, const std::string &path) { scene.startCovariance = spdScalarOrMatrix(v, path, n); },
          true}});
}

void SceneParser::parseStartMean(const YAML::Node &mean, const std::string &path, Scene &scene) const
{
    const unsigned n = scene.system.stateDim();
    const bool unicycle = scene.system.model == "linearized_unicycle";
    const ModelEntry *entry = findModel(scene.system.model);
    const bool secondOrder = entry != nullptr && entry->info.positionOnlyStart;
    if (unicycle && !(mean.IsSequence() && mean.size() == n))
        fail(path, "linearized_unicycle needs the full start state [x, y, vx, vy] (" + std::to_string(n) +
                       " numbers) with a speed of at least system.min_speed = " + formatNumber(scene.minSpeed) +
                       " m/s: the linearization is singular at zero speed");
    if (secondOrder && mean.IsSequence() && mean.size() == d_)
    {
        scene.startMean = Eigen::VectorXd::Zero(n);
        scene.startMean.head(d_) = vector(mean, path, d_);
    }
    else if (secondOrder && !(mean.IsSequence() && mean.size() == n))
        fail(path, "expected a list of " + std::to_string(n) + " numbers (or " + std::to_string(d_) +
                       ": the position, with zero velocity)");
    else
        scene.startMean = vector(mean, path, n);

    for (unsigned i = 0; i < d_; ++i)
        if (scene.startMean[i] < scene.workspaceLower[i] || scene.startMean[i] > scene.workspaceUpper[i])
            fail(path, "the start position lies outside the workspace bounds (axis " + std::to_string(i) + ": " +
                           formatNumber(scene.startMean[i]) + ")");
    if (scene.velocityLower.size() == static_cast<Eigen::Index>(d_))
        for (unsigned i = 0; i < d_; ++i)
        {
            const double v = scene.startMean[d_ + i];
            if (v < scene.velocityLower[i] || v > scene.velocityUpper[i])
                fail(path, "the start velocity lies outside system.velocity_bounds (axis " + std::to_string(i) + ": " +
                               formatNumber(v) + ")");
        }
    if (unicycle && !(scene.startMean.tail(d_).norm() >= scene.minSpeed))
        fail(path, "the start speed " + formatNumber(scene.startMean.tail(d_).norm()) +
                       " m/s is below system.min_speed = " + formatNumber(scene.minSpeed) +
                       " m/s (the linearized unicycle is singular at zero speed)");
}

void SceneParser::parseGoal(const YAML::Node &node, Scene &scene) const
{
    scene.goal = region(node, "goal", {"box", "polygon", "ball"}, {});
    Eigen::VectorXd lo, hi;
    scene.goal.bounds(lo, hi);
    for (unsigned i = 0; i < d_; ++i)
        if (lo[i] < scene.workspaceLower[i] || hi[i] > scene.workspaceUpper[i])
            fail("goal", "the goal region is not inside the workspace (axis " + std::to_string(i) + ": [" +
                             formatNumber(lo[i]) + ", " + formatNumber(hi[i]) + "] is not inside [" +
                             formatNumber(scene.workspaceLower[i]) + ", " + formatNumber(scene.workspaceUpper[i]) +
                             "])");
}

void SceneParser::parseChance(const YAML::Node &node, Scene &scene) const
{
    if (!node.IsDefined())
        return;
    requireMap(node, "chance");
    using P = const std::string &;
    using V = const YAML::Node &;
    readKeys(node, "chance",
             {{"measurement_margin",
               [&](V v, P p)
               {
                   const double k = number(v, p);
                   if (!(k >= 0.0))
                       fail(p, "must be a non-negative number of standard deviations");
                   scene.measurementMargin = k;
               }},
              {"p_safe",
               [&](V v, P p)
               {
                   const double ps = number(v, p);
                   if (!(ps > 0.0 && ps < 1.0))
                       fail(p, "must lie strictly between 0 and 1 (got " + formatNumber(ps) + ")");
                   scene.pSafe = ps;
               }},
              {"checker", [&](V v, P p) { scene.checker = oneOf(v, p, risk::checkerNames(), "checker"); }},
              {"risk", [&](V v, P p) {
                   scene.pathRisk = oneOf(v, p, {"per_step", "path"}, "risk allocation") == "path";
               }}});
}

void SceneParser::parsePlanner(const YAML::Node &node, Scene &scene) const
{
    if (!node.IsDefined())
        return;
    requireMap(node, "planner");
    PlannerSettings &ps = scene.planner;
    using P = const std::string &;
    using V = const YAML::Node &;
    readKeys(node, "planner",
             {{"name", [&](V v, P p) { ps.name = oneOf(v, p, problem::plannerNames(), "planner"); }},
              {"metric",
               [&](V v, P p)
               {
                   const std::string metric = string(v, p);
                   ps.metric = belief::canonicalMetricName(metric);
                   if (ps.metric.empty())
                       fail(p, "unknown metric '" + metric + "' (expected " +
                                   util::listOf(belief::metricNamesAndAliases()) + ")");
               }},
              {"time", store(ps.time, &YamlReader::positive)},
              {"seed",
               [&](V v, P p)
               {
                   const long long seed = integer(v, p);
                   if (seed < 0 || seed > static_cast<long long>(std::numeric_limits<std::uint32_t>::max()))
                       fail(p, "expected an integer in [0, 4294967295] (got " + std::to_string(seed) + ")");
                   ps.seed = static_cast<std::uint32_t>(seed);
               }},
              {"goal_bias", store(ps.goalBias, &YamlReader::probability)},
              {"sampling_bias", store(ps.samplingBias, &YamlReader::probability)},
              {"lambda_low", store(ps.lambdaLow, &YamlReader::positive)},
              {"lambda_max",
               [&](V lm, P p)
               {
                   const unsigned n = scene.system.stateDim();
                   const std::string expected =
                       "expected auto, a positive number or a list of " + std::to_string(n) + " positive numbers";
                   if (lm.IsScalar() && lm.Scalar() == "auto")
                       ps.lambdaMax.resize(0);
                   else if (lm.IsScalar())
                       ps.lambdaMax = Eigen::VectorXd::Constant(n, positive(lm, p));
                   else if (!lm.IsSequence() || lm.size() != n)
                       fail(p, expected);
                   else
                   {
                       ps.lambdaMax.resize(n);
                       for (unsigned i = 0; i < n; ++i)
                           ps.lambdaMax[i] = positive(lm[i], at(p, i));
                   }
               }},
              {"selection_radius", store(ps.selectionRadius, &YamlReader::positive)},
              {"pruning_radius", store(ps.pruningRadius, &YamlReader::positive)}});
}
} // namespace gbt::io::detail
