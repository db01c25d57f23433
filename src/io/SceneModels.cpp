/// \file SceneModels.cpp
/// \brief The system section of a scene and the model table behind io::modelRegistry().
#include "SceneParser.h"

#include "gbt/model/LinearizedUnicycle.h"
#include "gbt/util/Names.h"

#include <limits>
#include <stdexcept>

namespace gbt::io
{
namespace detail
{
using yaml::formatNumber;
using yaml::join;
using yaml::shape;

namespace
{
/// \brief The system keys every model reads.
const std::set<std::string> kCommonSystemKeys{"model", "dt", "control_bounds", "steps"};
} // namespace

void SceneParser::parseSystem(const YAML::Node &node, Scene &scene)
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
        fail("system.model", "unknown model '" + modelName + "' (expected " + util::listOf(modelNames()) + ")");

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
    perAxisBounds(require(node, path, "control_bounds"), "system.control_bounds", m, "control axis", scene.controlLower,
                  scene.controlUpper);
    if (node["steps"].IsDefined())
        parseSteps(node["steps"], scene);
    if (entry->finish != nullptr)
        (this->*entry->finish)(node, scene);
    scene.stateLayout = entry->info.stateLayout(d_, scene.system.stateDim());
}

void SceneParser::parseSteps(const YAML::Node &steps, Scene &scene) const
{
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

const std::vector<SceneParser::ModelEntry> &SceneParser::models()
{
    static const std::vector<ModelEntry> entries{{{"single_integrator",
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

const SceneParser::ModelEntry *SceneParser::findModel(const std::string &name)
{
    for (const ModelEntry &m : models())
        if (m.info.name == name)
            return &m;
    return nullptr;
}

std::vector<std::string> SceneParser::modelNames()
{
    std::vector<std::string> names;
    for (const ModelEntry &m : models())
        names.push_back(m.info.name);
    return names;
}

std::vector<ModelInfo> SceneParser::modelInfos()
{
    std::vector<ModelInfo> infos;
    for (const ModelEntry &m : models())
        infos.push_back(m.info);
    return infos;
}

std::vector<std::string> SceneParser::positionLayout(unsigned d, unsigned)
{
    static const char *axes[] = {"x", "y", "z"};
    return std::vector<std::string>(axes, axes + d);
}

std::vector<std::string> SceneParser::positionVelocityLayout(unsigned d, unsigned)
{
    static const char *axes[] = {"x", "y", "z", "vx", "vy", "vz"};
    std::vector<std::string> names(axes, axes + d);
    names.insert(names.end(), axes + 3, axes + 3 + d);
    return names;
}

std::vector<std::string> SceneParser::linearLayout(unsigned d, unsigned n)
{
    std::vector<std::string> names = positionLayout(d, n);
    for (unsigned i = d; i < n; ++i)
        names.push_back("s" + std::to_string(i));
    return names;
}

std::string SceneParser::unusedKeyHint(const ModelEntry &entry, const std::string &key)
{
    if (key == "velocity_bounds")
        return " (only " + util::listOf(modelsWith(key), "and") + " have non-position states)";
    if (key == "min_speed")
        return " (only " + util::listOf(modelsWith(key), "and") + " has a speed singularity)";
    if (entry.info.name == "linear")
        return " (model linear takes the matrices A, B, C, Q and K)";
    if (key.size() == 1)
        return " (matrices A, B, C, Q and K are for model linear)";
    return "";
}

std::vector<std::string> SceneParser::modelsWith(const std::string &key)
{
    std::vector<std::string> names;
    for (const ModelEntry &m : models())
        if (m.info.keys.count(key) > 0)
            names.push_back(m.info.name);
    return names;
}

model::LinearSystem SceneParser::buildSingleIntegrator(const YAML::Node &node, double dt) const
{
    const unsigned d = d_;
    const Eigen::MatrixXd Q = spdScalarOrMatrix(require(node, "system", "process_noise"), "system.process_noise", d);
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

void SceneParser::lqrWeights(const YAML::Node &node, const std::string &modelName, Eigen::MatrixXd &Q,
                             Eigen::MatrixXd &Wx, Eigen::MatrixXd &Wu) const
{
    const unsigned d = d_;
    Q = spdScalarOrMatrix(require(node, "system", "process_noise"), "system.process_noise", 2 * d);
    const std::string gainPath = "system.feedback_gain";
    const YAML::Node gain = require(node, "system", "feedback_gain");
    if (!gain.IsMap())
        fail(gainPath, modelName + " takes LQR weights: {state_weight: ..., control_weight: ...}");
    readKeys(gain, gainPath,
             {{"state_weight", [&](const YAML::Node &v, const std::string &p) { Wx = psdScalarOrMatrix(v, p, 2 * d); },
               true},
              {"control_weight", [&](const YAML::Node &v, const std::string &p) { Wu = spdScalarOrMatrix(v, p, d); },
               true}});
}

model::LinearSystem SceneParser::buildDoubleIntegrator(const YAML::Node &node, double dt) const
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

model::LinearSystem SceneParser::buildLinearizedUnicycle(const YAML::Node &node, double dt) const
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

model::LinearSystem SceneParser::buildLinear(const YAML::Node &node, double dt) const
{
    const std::string path = "system";
    const unsigned d = d_;
    const Eigen::MatrixXd A = matrix(require(node, path, "A"), "system.A", -1, -1);
    if (A.rows() != A.cols())
        fail("system.A", "expected a square matrix, got " + shape(A.rows(), A.cols()));
    const Eigen::Index n = A.rows();
    if (n < static_cast<Eigen::Index>(d))
        fail("system.A",
             "the state must hold the " + std::to_string(d) + " workspace coordinates first, but A is " + shape(n, n));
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

void SceneParser::finishSecondOrder(const YAML::Node &node, Scene &scene) const
{
    perAxisBounds(require(node, "system", "velocity_bounds"), "system.velocity_bounds", d_, "axis", scene.velocityLower,
                  scene.velocityUpper);
}

void SceneParser::finishUnicycle(const YAML::Node &node, Scene &scene) const
{
    finishSecondOrder(node, scene);
    parseMinSpeed(node["min_speed"], scene);
}

void SceneParser::finishLinear(const YAML::Node &node, Scene &scene) const
{
    const unsigned extra = scene.system.stateDim() > d_ ? scene.system.stateDim() - d_ : 0;
    if (extra > 0)
        perAxisBounds(require(node, "system", "velocity_bounds"), "system.velocity_bounds", extra, "state",
                      scene.velocityLower, scene.velocityUpper);
    else if (node["velocity_bounds"].IsDefined())
        fail("system.velocity_bounds", "the state has no entries beyond the position");
}

void SceneParser::parseMinSpeed(const YAML::Node &node, Scene &scene) const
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
} // namespace detail

const std::vector<ModelInfo> &modelRegistry()
{
    static const std::vector<ModelInfo> infos = detail::SceneParser::modelInfos();
    return infos;
}

std::vector<std::string> modelNames()
{
    return detail::SceneParser::modelNames();
}
} // namespace gbt::io
