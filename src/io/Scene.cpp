/// \file Scene.cpp
/// \brief The scene file parser (format: docs/scene-format.md): yaml-cpp in, a validated Scene out.
#include "gbt/io/Scene.h"
#include "gbt/belief/BeliefMetric.h"
#include "gbt/model/LinearizedUnicycle.h"
#include "gbt/problem/PlannerSettings.h"
#include "gbt/risk/ChanceChecker.h"
#include "gbt/util/Names.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace gbt::io
{
namespace
{
std::string composeMessage(const std::string &file, const std::string &key, const std::string &reason)
{
    if (key.empty())
        return file + ": " + reason;
    return file + ": " + key + ": " + reason;
}
} // namespace

SceneError::SceneError(const std::string &file, const std::string &key, const std::string &reason)
  : std::runtime_error(composeMessage(file, key, reason)), key_(key), reason_(reason)
{
}

namespace
{
/// \brief "a.b" from "a" and "b"; "b" at the top level.
std::string join(const std::string &path, const std::string &key)
{
    return path.empty() ? key : path + "." + key;
}

/// \brief "a[i]".
std::string at(const std::string &path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

std::string formatNumber(double v)
{
    std::ostringstream out;
    out << v;
    return out.str();
}

using util::listOf;

/// \brief The system keys every model reads.
const std::set<std::string> kCommonSystemKeys{"model", "dt", "control_bounds", "steps"};

/// \brief Reads the scene document into a Scene, naming the offending key on every error.
class SceneParser
{
public:
    SceneParser(std::string file, std::string sourcePath) : file_(std::move(file)), sourcePath_(std::move(sourcePath))
    {
    }

    Scene parse(const YAML::Node &root)
    {
        if (root.IsNull())
            fail("", "the scene is empty (expected a map with workspace, system, start and goal)");
        if (!root.IsMap())
            fail("", "expected a map of scene keys at the top level");
        checkKeys(root, "",
                  {"name", "workspace", "robot", "system", "measurement_regions", "obstacles", "start", "goal",
                   "chance", "planner"});

        Scene scene;
        scene.sourcePath = sourcePath_;
        scene.name = parseName(root["name"]);
        parseWorkspace(require(root, "", "workspace"), scene);
        parseRobot(root["robot"], scene);
        parseSystem(require(root, "", "system"), scene);
        parseMeasurementRegions(root["measurement_regions"], scene);
        parseObstacles(root["obstacles"], scene);
        parseStart(require(root, "", "start"), scene);
        parseGoal(require(root, "", "goal"), scene);
        parseChance(root["chance"], scene);
        parsePlanner(root["planner"], scene);
        return scene;
    }

    [[noreturn]] void fail(const std::string &key, const std::string &reason) const
    {
        throw SceneError(file_, key, reason);
    }

private:
    // ---------------------------------------------------------------- structure helpers

    /// \brief Rejects unknown and duplicate keys of the map \a node at \a path.
    void checkKeys(const YAML::Node &node, const std::string &path, const std::set<std::string> &allowed) const
    {
        std::set<std::string> seen;
        for (auto it = node.begin(); it != node.end(); ++it)
        {
            if (!it->first.IsScalar())
                fail(path, "map keys must be plain names");
            const std::string key = it->first.Scalar();
            if (allowed.count(key) == 0)
                fail(join(path, key), "unknown key");
            if (!seen.insert(key).second)
                fail(join(path, key), "duplicate key");
        }
    }

    /// \brief The value of the required \a key of the map \a node.
    YAML::Node require(const YAML::Node &node, const std::string &path, const std::string &key) const
    {
        YAML::Node value = node[key];
        if (!value.IsDefined())
            fail(join(path, key), "missing (required)");
        return value;
    }

    void requireMap(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsMap())
            fail(path, "expected a map");
    }

    std::string string(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsScalar())
            fail(path, "expected a string");
        return node.Scalar();
    }

    double number(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsScalar() || node.Tag() == "!")
            fail(path, "expected a number");
        double v = 0.0;
        if (!YAML::convert<double>::decode(node, v))
            fail(path, "expected a number");
        if (!std::isfinite(v))
            fail(path, "not a finite number");
        return v;
    }

    double positive(const YAML::Node &node, const std::string &path) const
    {
        const double v = number(node, path);
        if (!(v > 0.0))
            fail(path, "must be positive (got " + formatNumber(v) + ")");
        return v;
    }

    double nonNegative(const YAML::Node &node, const std::string &path) const
    {
        const double v = number(node, path);
        if (v < 0.0)
            fail(path, "must not be negative (got " + formatNumber(v) + ")");
        return v;
    }

    double probability(const YAML::Node &node, const std::string &path) const
    {
        const double v = number(node, path);
        if (v < 0.0 || v > 1.0)
            fail(path, "must lie in [0, 1] (got " + formatNumber(v) + ")");
        return v;
    }

    long long integer(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsScalar() || node.Tag() == "!")
            fail(path, "expected an integer");
        long long v = 0;
        if (!YAML::convert<long long>::decode(node, v))
            fail(path, "expected an integer");
        return v;
    }

    /// \brief A list of \a n numbers.
    Eigen::VectorXd vector(const YAML::Node &node, const std::string &path, unsigned n) const
    {
        if (!node.IsSequence() || node.size() != n)
            fail(path, "expected a list of " + std::to_string(n) + " numbers");
        Eigen::VectorXd v(n);
        for (unsigned i = 0; i < n; ++i)
            v[i] = number(node[i], at(path, i));
        return v;
    }

    /// \brief A list of numbers of any length (at least one).
    Eigen::VectorXd anyVector(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsSequence() || node.size() == 0)
            fail(path, "expected a list of numbers");
        return vector(node, path, static_cast<unsigned>(node.size()));
    }

    static std::string shape(Eigen::Index rows, Eigen::Index cols)
    {
        return std::to_string(rows) + "x" + std::to_string(cols);
    }

    /// \brief A matrix given as a list of rows; rows/cols < 0 mean "any".
    Eigen::MatrixXd matrix(const YAML::Node &node, const std::string &path, Eigen::Index rows, Eigen::Index cols) const
    {
        const std::string expected = rows >= 0 && cols >= 0
                                         ? "expected a " + shape(rows, cols) + " matrix (a list of rows)"
                                         : "expected a matrix (a list of rows of equal length)";
        if (!node.IsSequence() || node.size() == 0 || (rows >= 0 && static_cast<Eigen::Index>(node.size()) != rows))
            fail(path, expected);
        const Eigen::Index r = static_cast<Eigen::Index>(node.size());
        if (!node[0].IsSequence() || node[0].size() == 0)
            fail(path, expected);
        const Eigen::Index c = cols >= 0 ? cols : static_cast<Eigen::Index>(node[0].size());
        Eigen::MatrixXd M(r, c);
        for (Eigen::Index i = 0; i < r; ++i)
        {
            const YAML::Node row = node[static_cast<std::size_t>(i)];
            if (!row.IsSequence() || static_cast<Eigen::Index>(row.size()) != c)
                fail(path, expected);
            for (Eigen::Index j = 0; j < c; ++j)
                M(i, j) = number(row[static_cast<std::size_t>(j)], at(at(path, i), j));
        }
        return M;
    }

    /// \brief A positive scalar c (meaning c I) or an n x n symmetric positive definite matrix.
    Eigen::MatrixXd spdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const
    {
        if (node.IsScalar())
            return positive(node, path) * Eigen::MatrixXd::Identity(n, n);
        if (!node.IsSequence())
            fail(path, "expected a positive number or a " + shape(n, n) + " matrix");
        Eigen::MatrixXd M = matrix(node, path, n, n);
        if (!model::isSymmetricPositiveDefinite(M))
            fail(path, "not symmetric positive definite");
        return M;
    }

    /// \brief A non-negative scalar c (c I) or an n x n symmetric positive semidefinite matrix.
    Eigen::MatrixXd psdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const
    {
        if (node.IsScalar())
            return nonNegative(node, path) * Eigen::MatrixXd::Identity(n, n);
        if (!node.IsSequence())
            fail(path, "expected a non-negative number or a " + shape(n, n) + " matrix");
        Eigen::MatrixXd M = matrix(node, path, n, n);
        const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
        if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
            fail(path, "not symmetric");
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
        if (eig.eigenvalues().minCoeff() < -1e-12 * scale)
            fail(path, "not positive semidefinite");
        return M;
    }

    /// \brief A pair [lo, hi] with lo < hi.
    std::pair<double, double> interval(const YAML::Node &node, const std::string &path) const
    {
        if (!node.IsSequence() || node.size() != 2)
            fail(path, "expected a list of 2 numbers [lo, hi]");
        const double lo = number(node[0], at(path, 0));
        const double hi = number(node[1], at(path, 1));
        if (!(lo < hi))
            fail(path, "empty interval: lo = " + formatNumber(lo) + " is not below hi = " + formatNumber(hi));
        return {lo, hi};
    }

    /// \brief [lo, hi] for every axis, or one [lo, hi] pair per axis (\a axes of them).
    void perAxisBounds(const YAML::Node &node, const std::string &path, unsigned axes, const std::string &what,
                       Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
    {
        if (!node.IsSequence() || node.size() == 0)
            fail(path, "expected [lo, hi] or one [lo, hi] pair per " + what + " (" + std::to_string(axes) + ")");
        lo.resize(axes);
        hi.resize(axes);
        if (!node[0].IsSequence())
        {
            const auto [l, h] = interval(node, path);
            lo.setConstant(l);
            hi.setConstant(h);
            return;
        }
        if (node.size() != axes)
            fail(path, "expected " + std::to_string(axes) + " pairs [lo, hi] (one per " + what + "), got " +
                           std::to_string(node.size()));
        for (unsigned i = 0; i < axes; ++i)
        {
            const auto [l, h] = interval(node[i], at(path, i));
            lo[i] = l;
            hi[i] = h;
        }
    }

    // ---------------------------------------------------------------- regions

    geometry::Region box(const YAML::Node &node, const std::string &path) const
    {
        requireMap(node, path);
        checkKeys(node, path, {"min", "max"});
        const Eigen::VectorXd lo = vector(require(node, path, "min"), join(path, "min"), d_);
        const Eigen::VectorXd hi = vector(require(node, path, "max"), join(path, "max"), d_);
        for (unsigned i = 0; i < d_; ++i)
            if (!(lo[i] < hi[i]))
                fail(path, "empty box: min[" + std::to_string(i) + "] = " + formatNumber(lo[i]) + " is not below max[" +
                               std::to_string(i) + "] = " + formatNumber(hi[i]));
        return geometry::Region::box(lo, hi);
    }

    geometry::Region polygon(const YAML::Node &node, const std::string &path) const
    {
        if (d_ != 2)
            fail(path, "polygons need a 2D workspace (this one is " + std::to_string(d_) + "D)");
        if (!node.IsSequence())
            fail(path, "expected a list of [x, y] vertices");
        std::vector<Eigen::Vector2d> vertices;
        for (std::size_t i = 0; i < node.size(); ++i)
            vertices.emplace_back(vector(node[i], at(path, i), 2));
        if (vertices.size() > 1 && vertices.front() == vertices.back())
            vertices.pop_back();
        if (vertices.size() < 3)
            fail(path, "a polygon needs at least 3 distinct vertices");
        if (!geometry::isSimplePolygon(vertices))
            fail(path, "not a simple polygon (edges intersect or a vertex repeats)");
        if (!(std::abs(geometry::signedArea(vertices)) > 0.0))
            fail(path, "the polygon has zero area");
        return geometry::Region::polygon(std::move(vertices));
    }

    geometry::Region ball(const YAML::Node &node, const std::string &path) const
    {
        requireMap(node, path);
        checkKeys(node, path, {"center", "radius"});
        const Eigen::VectorXd c = vector(require(node, path, "center"), join(path, "center"), d_);
        const double r = positive(require(node, path, "radius"), join(path, "radius"));
        return geometry::Region::ball(c, r);
    }

    /// \brief The one shape key (box, polygon, ball or mesh, as far as \a shapes allows) of the map
    /// \a node; \a extra lists the other keys allowed beside it.
    geometry::Region region(const YAML::Node &node, const std::string &path, const std::set<std::string> &shapes,
                            const std::set<std::string> &extra) const
    {
        requireMap(node, path);
        std::set<std::string> allowed = shapes;
        allowed.insert(extra.begin(), extra.end());
        checkKeys(node, path, allowed);
        std::vector<std::string> given;
        for (const std::string &s : shapes)
            if (node[s].IsDefined())
                given.push_back(s);
        const std::vector<std::string> names(shapes.begin(), shapes.end());
        if (given.empty())
            fail(path, "expected one shape: " + listOf(names));
        if (given.size() > 1)
            fail(path, "more than one shape given (" + listOf(given, "and") + ")");
        const std::string &s = given.front();
        const std::string shapePath = join(path, s);
        if (s == "box")
            return box(node[s], shapePath);
        if (s == "polygon")
            return polygon(node[s], shapePath);
        if (s == "ball")
            return ball(node[s], shapePath);
        fail(shapePath, "mesh obstacles are not supported yet (issue 3)");
    }

    // ---------------------------------------------------------------- sections

    std::string parseName(const YAML::Node &node) const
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

    void parseWorkspace(const YAML::Node &node, Scene &scene)
    {
        requireMap(node, "workspace");
        checkKeys(node, "workspace", {"bounds"});
        const YAML::Node bounds = require(node, "workspace", "bounds");
        if (!bounds.IsSequence() || bounds.size() == 0 || !bounds[0].IsSequence())
            fail("workspace.bounds", "expected one [lo, hi] pair per axis (2 or 3 axes)");
        if (bounds.size() != 2 && bounds.size() != 3)
            fail("workspace.bounds",
                 "expected 2 or 3 axes (a 2D or 3D workspace), got " + std::to_string(bounds.size()));
        d_ = static_cast<unsigned>(bounds.size());
        perAxisBounds(bounds, "workspace.bounds", d_, "axis", scene.workspaceLower, scene.workspaceUpper);
    }

    void parseRobot(const YAML::Node &node, Scene &scene) const
    {
        if (!node.IsDefined())
            return;
        requireMap(node, "robot");
        checkKeys(node, "robot", {"radius"});
        if (node["radius"].IsDefined())
            scene.robotRadius = nonNegative(node["radius"], "robot.radius");
    }

    void parseSystem(const YAML::Node &node, Scene &scene)
    {
        const std::string path = "system";
        requireMap(node, path);
        std::set<std::string> systemKeys = kCommonSystemKeys;
        for (const ModelEntry &m : models())
            systemKeys.insert(m.info.keys.begin(), m.info.keys.end());
        checkKeys(node, path, systemKeys);
        const std::string modelName = string(require(node, path, "model"), "system.model");
        const ModelEntry *entry = findModel(modelName);
        if (entry == nullptr)
            fail("system.model", "unknown model '" + modelName + "' (expected " + listOf(modelNames()) + ")");

        for (auto it = node.begin(); it != node.end(); ++it)
        {
            const std::string key = it->first.Scalar();
            if (kCommonSystemKeys.count(key) == 0 && entry->info.keys.count(key) == 0)
                fail(join(path, key), "not used by model " + modelName + unusedKeyHint(*entry, key));
        }

        const double dt = positive(require(node, path, "dt"), "system.dt");
        model::LinearSystem system;
        try
        {
            system = (this->*entry->build)(node, dt);
            system.validate();
        }
        catch (const std::invalid_argument &e)
        {
            fail(path, e.what());
        }
        scene.system = system;

        const unsigned m = system.controlDim();
        perAxisBounds(require(node, path, "control_bounds"), "system.control_bounds", m, "control axis",
                      scene.controlLower, scene.controlUpper);

        if (node["steps"].IsDefined())
        {
            const YAML::Node steps = node["steps"];
            if (!steps.IsSequence() || steps.size() != 2)
                fail("system.steps", "expected a list of 2 integers [min, max]");
            const long long lo = integer(steps[0], "system.steps[0]");
            const long long hi = integer(steps[1], "system.steps[1]");
            const long long limit = std::numeric_limits<unsigned>::max();
            if (lo < 1 || lo > limit)
                fail("system.steps", "min must be at least 1 (got " + std::to_string(lo) + ")");
            if (hi > limit)
                fail("system.steps", "max is too large (got " + std::to_string(hi) + ")");
            if (lo > hi)
                fail("system.steps", "min = " + std::to_string(lo) + " is larger than max = " + std::to_string(hi));
            scene.minSteps = static_cast<unsigned>(lo);
            scene.maxSteps = static_cast<unsigned>(hi);
        }

        if (entry->finish != nullptr)
            (this->*entry->finish)(node, scene);
        scene.stateLayout = entry->info.stateLayout(d_, scene.system.stateDim());
    }

    // ---------------------------------------------------------------- models

    /// \brief A model of the scene format: what the registry shows (io::modelRegistry()) and the
    /// parser's functions that read its keys.
    struct ModelEntry
    {
        ModelInfo info;
        /// \brief Reads the model's own system keys and builds the system (before validation).
        model::LinearSystem (SceneParser::*build)(const YAML::Node &system, double dt) const;
        /// \brief After the control bounds: the keys that depend on them (velocity bounds, minimum speed).
        void (SceneParser::*finish)(const YAML::Node &system, Scene &scene) const;
    };

    static const std::vector<ModelEntry> &models()
    {
        static const std::vector<ModelEntry> entries{
            {{"single_integrator",
              "x' = u with a feedback gain: the state is the position",
              {"process_noise", "feedback_gain"},
              false,
              positionLayout},
             &SceneParser::buildSingleIntegrator,
             nullptr},
            {{"double_integrator",
              "x'' = u with an LQR gain: position and velocity",
              {"process_noise", "feedback_gain", "velocity_bounds"},
              true,
              positionVelocityLayout},
             &SceneParser::buildDoubleIntegrator,
             &SceneParser::finishSecondOrder},
            {{"linearized_unicycle",
              "a unicycle, feedback-linearized (2D): position and velocity",
              {"process_noise", "feedback_gain", "velocity_bounds", "min_speed"},
              false,
              positionVelocityLayout},
             &SceneParser::buildLinearizedUnicycle,
             &SceneParser::finishUnicycle},
            {{"linear",
              "any discrete linear system given by its matrices A, B, C, Q and K",
              {"A", "B", "C", "Q", "K", "velocity_bounds"},
              false,
              linearLayout},
             &SceneParser::buildLinear,
             &SceneParser::finishLinear}};
        return entries;
    }

public:
    static const ModelEntry *findModel(const std::string &name)
    {
        for (const ModelEntry &m : models())
            if (m.info.name == name)
                return &m;
        return nullptr;
    }

    static std::vector<std::string> modelNames()
    {
        std::vector<std::string> names;
        for (const ModelEntry &m : models())
            names.push_back(m.info.name);
        return names;
    }

    static std::vector<ModelInfo> modelInfos()
    {
        std::vector<ModelInfo> infos;
        for (const ModelEntry &m : models())
            infos.push_back(m.info);
        return infos;
    }

private:
    static std::vector<std::string> positionLayout(unsigned d, unsigned)
    {
        static const char *axes[] = {"x", "y", "z"};
        return std::vector<std::string>(axes, axes + d);
    }

    static std::vector<std::string> positionVelocityLayout(unsigned d, unsigned)
    {
        static const char *axes[] = {"x", "y", "z", "vx", "vy", "vz"};
        std::vector<std::string> names(axes, axes + d);
        names.insert(names.end(), axes + 3, axes + 3 + d);
        return names;
    }

    static std::vector<std::string> linearLayout(unsigned d, unsigned n)
    {
        std::vector<std::string> names = positionLayout(d, n);
        for (unsigned i = d; i < n; ++i)
            names.push_back("s" + std::to_string(i));
        return names;
    }

    /// \brief Why \a key is not a key of the model \a entry: the models that take it.
    static std::string unusedKeyHint(const ModelEntry &entry, const std::string &key)
    {
        if (key == "velocity_bounds")
            return " (only " + listOf(modelsWith(key), "and") + " have non-position states)";
        if (key == "min_speed")
            return " (only " + listOf(modelsWith(key), "and") + " has a speed singularity)";
        if (entry.info.name == "linear")
            return " (model linear takes the matrices A, B, C, Q and K)";
        if (key.size() == 1)
            return " (matrices A, B, C, Q and K are for model linear)";
        return "";
    }

    static std::vector<std::string> modelsWith(const std::string &key)
    {
        std::vector<std::string> names;
        for (const ModelEntry &m : models())
            if (m.info.keys.count(key) > 0)
                names.push_back(m.info.name);
        return names;
    }

    model::LinearSystem buildSingleIntegrator(const YAML::Node &node, double dt) const
    {
        const unsigned d = d_;
        const Eigen::MatrixXd Q =
            spdScalarOrMatrix(require(node, "system", "process_noise"), "system.process_noise", d);
        const YAML::Node gain = require(node, "system", "feedback_gain");
        Eigen::MatrixXd K;
        if (gain.IsScalar())
            K = number(gain, "system.feedback_gain") * Eigen::MatrixXd::Identity(d, d);
        else if (gain.IsSequence())
            K = matrix(gain, "system.feedback_gain", d, d);
        else
            fail("system.feedback_gain", "expected a number (1/s) or a " + shape(d, d) + " matrix");
        return model::singleIntegrator(d, dt, Q, K);
    }

    /// \brief Q and the LQR weights of a second-order model (double integrator, linearized unicycle).
    void lqrWeights(const YAML::Node &node, const std::string &modelName, Eigen::MatrixXd &Q, Eigen::MatrixXd &Wx,
                    Eigen::MatrixXd &Wu) const
    {
        const unsigned d = d_;
        Q = spdScalarOrMatrix(require(node, "system", "process_noise"), "system.process_noise", 2 * d);
        const std::string gainPath = "system.feedback_gain";
        const YAML::Node gain = require(node, "system", "feedback_gain");
        if (!gain.IsMap())
            fail(gainPath, modelName + " takes LQR weights: {state_weight: ..., control_weight: ...}");
        checkKeys(gain, gainPath, {"state_weight", "control_weight"});
        Wx = psdScalarOrMatrix(require(gain, gainPath, "state_weight"), join(gainPath, "state_weight"), 2 * d);
        Wu = spdScalarOrMatrix(require(gain, gainPath, "control_weight"), join(gainPath, "control_weight"), d);
    }

    model::LinearSystem buildDoubleIntegrator(const YAML::Node &node, double dt) const
    {
        Eigen::MatrixXd Q, Wx, Wu;
        lqrWeights(node, "double_integrator", Q, Wx, Wu);
        try
        {
            return model::doubleIntegrator(d_, dt, Q, Wx, Wu);
        }
        catch (const std::runtime_error &e)
        {
            fail("system.feedback_gain", std::string("LQR design failed: ") + e.what());
        }
    }

    model::LinearSystem buildLinearizedUnicycle(const YAML::Node &node, double dt) const
    {
        if (d_ != 2)
            fail("system.model", "linearized_unicycle needs a 2D workspace (got " + std::to_string(d_) + " axes)");
        Eigen::MatrixXd Q, Wx, Wu;
        lqrWeights(node, "linearized_unicycle", Q, Wx, Wu);
        try
        {
            return model::linearizedUnicycle(dt, Q, Wx, Wu);
        }
        catch (const std::runtime_error &e)
        {
            fail("system.feedback_gain", std::string("LQR design failed: ") + e.what());
        }
    }

    model::LinearSystem buildLinear(const YAML::Node &node, double dt) const
    {
        const std::string path = "system";
        const unsigned d = d_;
        const Eigen::MatrixXd A = matrix(require(node, path, "A"), "system.A", -1, -1);
        if (A.rows() != A.cols())
            fail("system.A", "expected a square matrix, got " + shape(A.rows(), A.cols()));
        const Eigen::Index n = A.rows();
        if (n < static_cast<Eigen::Index>(d))
            fail("system.A", "the state must hold the " + std::to_string(d) +
                                 " workspace coordinates first, but A is " + shape(n, n));
        const YAML::Node bNode = require(node, path, "B");
        if (!bNode.IsSequence() || bNode.size() == 0 || !bNode[0].IsSequence() || bNode[0].size() == 0)
            fail("system.B", "expected a " + std::to_string(n) + "xm matrix (a list of rows)");
        const Eigen::MatrixXd B = matrix(bNode, "system.B", n, static_cast<Eigen::Index>(bNode[0].size()));
        const Eigen::Index m = B.cols();
        const YAML::Node cNode = require(node, path, "C");
        if (!cNode.IsSequence() || cNode.size() == 0)
            fail("system.C", "expected a px" + std::to_string(n) + " matrix (a list of rows)");
        const Eigen::MatrixXd C = matrix(cNode, "system.C", static_cast<Eigen::Index>(cNode.size()), n);
        const Eigen::MatrixXd Q = spdScalarOrMatrix(require(node, path, "Q"), "system.Q", static_cast<unsigned>(n));
        const Eigen::MatrixXd K = matrix(require(node, path, "K"), "system.K", m, n);
        model::LinearSystem system;
        system.model = "linear";
        system.A = A;
        system.B = B;
        system.C = C;
        system.Q = Q;
        system.K = K;
        system.dt = dt;
        system.workspaceDim = d;
        return system;
    }

    void finishSecondOrder(const YAML::Node &node, Scene &scene) const
    {
        perAxisBounds(require(node, "system", "velocity_bounds"), "system.velocity_bounds", d_, "axis",
                      scene.velocityLower, scene.velocityUpper);
    }

    void finishUnicycle(const YAML::Node &node, Scene &scene) const
    {
        finishSecondOrder(node, scene);
        parseMinSpeed(node["min_speed"], scene);
    }

    void finishLinear(const YAML::Node &node, Scene &scene) const
    {
        const unsigned extra = scene.system.stateDim() > d_ ? scene.system.stateDim() - d_ : 0;
        if (extra > 0)
            perAxisBounds(require(node, "system", "velocity_bounds"), "system.velocity_bounds", extra, "state",
                          scene.velocityLower, scene.velocityUpper);
        else if (node["velocity_bounds"].IsDefined())
            fail("system.velocity_bounds", "the state has no entries beyond the position");
    }

    /// \brief system.min_speed of the linearized unicycle (default model::defaultMinSpeed()): it
    /// must keep the speed between steps positive (model::minSpeedGuarantee()) and be reachable
    /// inside system.velocity_bounds.
    void parseMinSpeed(const YAML::Node &node, Scene &scene) const
    {
        const std::string key = "system.min_speed";
        const double dt = scene.system.dt;
        double vMin = model::defaultMinSpeed(scene.controlLower, scene.controlUpper, dt);
        if (node.IsDefined())
        {
            vMin = number(node, key);
            const double guarantee = model::minSpeedGuarantee(vMin, scene.controlLower, scene.controlUpper, dt);
            if (!(guarantee > 0.0))
                fail(key, "must exceed |u_max| dt / 2 = " + formatNumber(vMin - guarantee) +
                              " m/s, or the speed may reach the singularity v = 0 between steps (got " +
                              formatNumber(vMin) + ")");
        }
        const double reachable = scene.velocityLower.cwiseAbs().cwiseMax(scene.velocityUpper.cwiseAbs()).norm();
        if (!(vMin < reachable))
            fail(key, formatNumber(vMin) + " m/s is not below the largest speed " + formatNumber(reachable) +
                          " m/s that system.velocity_bounds allow");
        scene.minSpeed = vMin;
    }

    void parseMeasurementRegions(const YAML::Node &node, Scene &scene) const
    {
        if (!node.IsDefined() || node.IsNull())
            return;
        if (!node.IsSequence())
            fail("measurement_regions", "expected a list of regions");
        const unsigned p = scene.system.measurementDim();
        for (std::size_t i = 0; i < node.size(); ++i)
        {
            const std::string path = at("measurement_regions", i);
            model::MeasurementRegion mr;
            mr.region = region(node[i], path, {"box", "polygon", "ball"}, {"noise"});
            mr.R = spdScalarOrMatrix(require(node[i], path, "noise"), join(path, "noise"), p);
            scene.measurementRegions.push_back(std::move(mr));
        }
    }

    void parseObstacles(const YAML::Node &node, Scene &scene) const
    {
        if (!node.IsDefined() || node.IsNull())
            return;
        if (!node.IsSequence())
            fail("obstacles", "expected a list of obstacles");
        for (std::size_t i = 0; i < node.size(); ++i)
        {
            const std::string path = at("obstacles", i);
            if (node[i].IsMap() && node[i]["mesh"].IsDefined())
            {
                checkKeys(node[i], path, {"mesh"});
                scene.obstacles.push_back(meshObstacle(node[i]["mesh"], join(path, "mesh")));
            }
            else
            {
                ObstacleSpec o;
                o.region = region(node[i], path, {"box", "polygon", "mesh"}, {});
                scene.obstacles.push_back(o);
            }
        }
    }

    ObstacleSpec meshObstacle(const YAML::Node &node, const std::string &path) const
    {
        requireMap(node, path);
        // 2D scenes use the mesh's footprint (geometry::footprintPartition): no fallback there.
        if (d_ == 2 && node["fallback"].IsDefined())
            fail(join(path, "fallback"), "a 2D scene uses the mesh's footprint, which needs no fallback");
        std::set<std::string> keys{"file",           "scale",          "translation",   "rotation_rpy", "repair",
                                   "weld_tolerance", "max_hole_edges", "max_hole_size", "thickness"};
        if (d_ == 3)
            keys.insert({"fallback", "max_exact_faces", "exact_seconds", "cover_resolution"});
        checkKeys(node, path, keys);
        ObstacleSpec o;
        o.isMesh = true;
        o.footprint = d_ == 2;
        const std::string file = string(require(node, path, "file"), join(path, "file"));
        std::filesystem::path resolved(file);
        if (resolved.is_relative() && !sourcePath_.empty())
            resolved = std::filesystem::path(sourcePath_).parent_path() / resolved;
        std::error_code ec;
        if (std::filesystem::is_directory(resolved, ec))
            fail(join(path, "file"), "'" + resolved.string() + "' is a directory, not a mesh file");
        if (!std::filesystem::exists(resolved, ec))
            fail(join(path, "file"), "no such mesh file '" + resolved.string() + "'");
        if (!std::filesystem::is_regular_file(resolved, ec))
            fail(join(path, "file"), "'" + resolved.string() + "' is not a regular file (a mesh file is needed)");
        o.meshFile = resolved.string();
        if (node["scale"].IsDefined())
        {
            o.placement.scale = number(node["scale"], join(path, "scale"));
            if (!(o.placement.scale > 0.0))
                fail(join(path, "scale"), "must be positive");
        }
        if (node["translation"].IsDefined())
        {
            const YAML::Node t = node["translation"];
            if (d_ == 2 && t.IsSequence() && t.size() == 2)
                o.placement.translation << vector(t, join(path, "translation"), 2), 0.0;
            else
                o.placement.translation = vector(t, join(path, "translation"), 3);
        }
        if (node["rotation_rpy"].IsDefined())
            o.placement.rotationRpy = vector(node["rotation_rpy"], join(path, "rotation_rpy"), 3);
        if (node["fallback"].IsDefined())
        {
            const std::string f = string(node["fallback"], join(path, "fallback"));
            if (f == "hull")
                o.decomposition.fallback = geometry::MeshFallback::Hull;
            else if (f == "slabs")
                o.decomposition.fallback = geometry::MeshFallback::Slabs;
            else
                fail(join(path, "fallback"), "unknown fallback '" + f + "' (expected hull or slabs)");
        }
        meshOptions(node, path, o);
        return o;
    }

    /// \brief The repair and decomposition keys of a mesh obstacle.
    void meshOptions(const YAML::Node &node, const std::string &path, ObstacleSpec &o) const
    {
        const auto count = [&](const char *key, std::size_t &out)
        {
            if (!node[key].IsDefined())
                return;
            const long long v = integer(node[key], join(path, key));
            if (v < 1)
                fail(join(path, key), "must be a positive integer (got " + std::to_string(v) + ")");
            out = static_cast<std::size_t>(v);
        };
        if (node["repair"].IsDefined())
        {
            const std::string r = string(node["repair"], join(path, "repair"));
            if (r != "true" && r != "false")
                fail(join(path, "repair"), "expected true or false (got '" + r + "')");
            o.repair.enabled = r == "true";
        }
        if (node["weld_tolerance"].IsDefined())
            o.repair.weldTolerance = nonNegative(node["weld_tolerance"], join(path, "weld_tolerance"));
        if (node["max_hole_size"].IsDefined())
            o.repair.maxHoleSize = nonNegative(node["max_hole_size"], join(path, "max_hole_size"));
        if (node["max_hole_edges"].IsDefined())
        {
            const long long v = integer(node["max_hole_edges"], join(path, "max_hole_edges"));
            if (v < 0)
                fail(join(path, "max_hole_edges"), "must not be negative (got " + std::to_string(v) + ")");
            o.repair.maxHoleEdges = static_cast<std::size_t>(v);
        }
        if (node["thickness"].IsDefined())
            o.decomposition.minThickness = positive(node["thickness"], join(path, "thickness"));
        count("max_exact_faces", o.decomposition.maxExactFaces);
        count("cover_resolution", o.decomposition.coverResolution);
        if (node["exact_seconds"].IsDefined())
            o.decomposition.exactSeconds = nonNegative(node["exact_seconds"], join(path, "exact_seconds"));
    }

    void parseStart(const YAML::Node &node, Scene &scene) const
    {
        requireMap(node, "start");
        checkKeys(node, "start", {"mean", "covariance"});
        const unsigned n = scene.system.stateDim();
        const bool unicycle = scene.system.model == "linearized_unicycle";
        const ModelEntry *entry = findModel(scene.system.model);
        const bool secondOrder = entry != nullptr && entry->info.positionOnlyStart;
        const YAML::Node mean = require(node, "start", "mean");
        if (unicycle && !(mean.IsSequence() && mean.size() == n))
            fail("start.mean", "linearized_unicycle needs the full start state [x, y, vx, vy] (" + std::to_string(n) +
                                   " numbers) with a speed of at least system.min_speed = " +
                                   formatNumber(scene.minSpeed) + " m/s: the linearization is singular at zero speed");
        if (secondOrder && mean.IsSequence() && mean.size() == d_)
        {
            scene.startMean = Eigen::VectorXd::Zero(n);
            scene.startMean.head(d_) = vector(mean, "start.mean", d_);
        }
        else if (secondOrder && !(mean.IsSequence() && mean.size() == n))
            fail("start.mean", "expected a list of " + std::to_string(n) + " numbers (or " + std::to_string(d_) +
                                   ": the position, with zero velocity)");
        else
            scene.startMean = vector(mean, "start.mean", n);

        for (unsigned i = 0; i < d_; ++i)
            if (scene.startMean[i] < scene.workspaceLower[i] || scene.startMean[i] > scene.workspaceUpper[i])
                fail("start.mean", "the start position lies outside the workspace bounds (axis " + std::to_string(i) +
                                       ": " + formatNumber(scene.startMean[i]) + ")");
        if (scene.velocityLower.size() == static_cast<Eigen::Index>(d_))
            for (unsigned i = 0; i < d_; ++i)
            {
                const double v = scene.startMean[d_ + i];
                if (v < scene.velocityLower[i] || v > scene.velocityUpper[i])
                    fail("start.mean", "the start velocity lies outside system.velocity_bounds (axis " +
                                           std::to_string(i) + ": " + formatNumber(v) + ")");
            }
        if (unicycle && !(scene.startMean.tail(d_).norm() >= scene.minSpeed))
            fail("start.mean", "the start speed " + formatNumber(scene.startMean.tail(d_).norm()) +
                                   " m/s is below system.min_speed = " + formatNumber(scene.minSpeed) +
                                   " m/s (the linearized unicycle is singular at zero speed)");
        scene.startCovariance = spdScalarOrMatrix(require(node, "start", "covariance"), "start.covariance", n);
    }

    void parseGoal(const YAML::Node &node, Scene &scene) const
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

    void parseChance(const YAML::Node &node, Scene &scene) const
    {
        if (!node.IsDefined())
            return;
        requireMap(node, "chance");
        checkKeys(node, "chance", {"p_safe", "checker", "measurement_margin", "risk"});
        if (node["measurement_margin"].IsDefined())
        {
            const double k = number(node["measurement_margin"], "chance.measurement_margin");
            if (!(k >= 0.0))
                fail("chance.measurement_margin", "must be a non-negative number of standard deviations");
            scene.measurementMargin = k;
        }
        if (node["p_safe"].IsDefined())
        {
            const double p = number(node["p_safe"], "chance.p_safe");
            if (!(p > 0.0 && p < 1.0))
                fail("chance.p_safe", "must lie strictly between 0 and 1 (got " + formatNumber(p) + ")");
            scene.pSafe = p;
        }
        if (node["checker"].IsDefined())
        {
            const std::string c = string(node["checker"], "chance.checker");
            const std::vector<std::string> checkers = risk::checkerNames();
            if (std::find(checkers.begin(), checkers.end(), c) == checkers.end())
                fail("chance.checker", "unknown checker '" + c + "' (expected " + listOf(checkers) + ")");
            scene.checker = c;
        }
        if (node["risk"].IsDefined())
        {
            const std::string r = string(node["risk"], "chance.risk");
            if (r == "per_step")
                scene.pathRisk = false;
            else if (r == "path")
                scene.pathRisk = true;
            else
                fail("chance.risk", "unknown risk allocation '" + r + "' (expected per_step or path)");
        }
    }

    void parsePlanner(const YAML::Node &node, Scene &scene) const
    {
        if (!node.IsDefined())
            return;
        const std::string path = "planner";
        requireMap(node, path);
        checkKeys(node, path,
                  {"name", "metric", "time", "seed", "goal_bias", "sampling_bias", "lambda_low", "lambda_max",
                   "selection_radius", "pruning_radius"});
        PlannerSettings &ps = scene.planner;
        if (node["name"].IsDefined())
        {
            const std::string name = string(node["name"], "planner.name");
            const auto &planners = problem::plannerNames();
            if (std::find(planners.begin(), planners.end(), name) == planners.end())
                fail("planner.name", "unknown planner '" + name + "' (expected " + listOf(planners) + ")");
            ps.name = name;
        }
        if (node["metric"].IsDefined())
        {
            const std::string metric = string(node["metric"], "planner.metric");
            ps.metric = belief::canonicalMetricName(metric);
            if (ps.metric.empty())
                fail("planner.metric",
                     "unknown metric '" + metric + "' (expected " + listOf(belief::metricNamesAndAliases()) + ")");
        }
        if (node["time"].IsDefined())
            ps.time = positive(node["time"], "planner.time");
        if (node["seed"].IsDefined())
        {
            const long long seed = integer(node["seed"], "planner.seed");
            if (seed < 0 || seed > static_cast<long long>(std::numeric_limits<std::uint32_t>::max()))
                fail("planner.seed", "expected an integer in [0, 4294967295] (got " + std::to_string(seed) + ")");
            ps.seed = static_cast<std::uint32_t>(seed);
        }
        if (node["goal_bias"].IsDefined())
            ps.goalBias = probability(node["goal_bias"], "planner.goal_bias");
        if (node["sampling_bias"].IsDefined())
            ps.samplingBias = probability(node["sampling_bias"], "planner.sampling_bias");
        if (node["lambda_low"].IsDefined())
            ps.lambdaLow = positive(node["lambda_low"], "planner.lambda_low");
        if (node["lambda_max"].IsDefined())
        {
            const YAML::Node lm = node["lambda_max"];
            const unsigned n = scene.system.stateDim();
            if (lm.IsScalar() && lm.Scalar() == "auto")
                ps.lambdaMax.resize(0);
            else if (lm.IsScalar())
                ps.lambdaMax = Eigen::VectorXd::Constant(n, positive(lm, "planner.lambda_max"));
            else if (lm.IsSequence())
            {
                if (lm.size() != n)
                    fail("planner.lambda_max",
                         "expected auto, a positive number or a list of " + std::to_string(n) + " positive numbers");
                ps.lambdaMax.resize(n);
                for (unsigned i = 0; i < n; ++i)
                    ps.lambdaMax[i] = positive(lm[i], at("planner.lambda_max", i));
            }
            else
                fail("planner.lambda_max",
                     "expected auto, a positive number or a list of " + std::to_string(n) + " positive numbers");
        }
        if (node["selection_radius"].IsDefined())
            ps.selectionRadius = positive(node["selection_radius"], "planner.selection_radius");
        if (node["pruning_radius"].IsDefined())
            ps.pruningRadius = positive(node["pruning_radius"], "planner.pruning_radius");
    }

    std::string file_;
    std::string sourcePath_;
    unsigned d_{2};
};

Scene parseDocument(const std::string &yamlText, const std::string &file, const std::string &sourcePath)
{
    SceneParser parser(file, sourcePath);
    YAML::Node root;
    try
    {
        root = YAML::Load(yamlText);
    }
    catch (const YAML::ParserException &e)
    {
        parser.fail("", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                            std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
    catch (const YAML::Exception &e)
    {
        parser.fail("", std::string("YAML error: ") + e.what());
    }
    try
    {
        return parser.parse(root);
    }
    catch (const YAML::Exception &e)
    {
        parser.fail("", std::string("YAML error: ") + e.what());
    }
}
} // namespace

const std::vector<ModelInfo> &modelRegistry()
{
    static const std::vector<ModelInfo> infos = SceneParser::modelInfos();
    return infos;
}

std::vector<std::string> modelNames()
{
    return SceneParser::modelNames();
}

Scene loadScene(const std::string &path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw SceneError(path, "", "no such file");
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(path, "", "is a directory, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw SceneError(path, "", "cannot open the file for reading");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw SceneError(path, "", "cannot read the file");
    return parseDocument(text.str(), path, path);
}

Scene parseScene(const std::string &yamlText, const std::string &origin)
{
    const bool inMemory = origin.empty() || origin.front() == '<';
    return parseDocument(yamlText, origin, inMemory ? std::string() : origin);
}
} // namespace gbt::io
