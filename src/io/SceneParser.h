/// \file SceneParser.h
/// \brief The scene file parser (internal): one class whose sections live in their own files
/// (Scene.cpp: the top level; SceneSections.cpp: workspace, robot, start, goal, chance, planner;
/// SceneModels.cpp: the system and the model table; SceneRegions.cpp: regions and measurement
/// regions; SceneMeshes.cpp: obstacles and mesh obstacles).
#pragma once

#include "YamlReader.h"

#include "gbt/io/Scene.h"

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace gbt::io::detail
{
/// \brief Reads the scene document into a Scene, naming the offending key on every error.
class SceneParser : public yaml::YamlReader
{
public:
    /// \brief A parser whose errors name \a file; mesh paths are relative to \a sourcePath ("" in memory).
    SceneParser(std::string file, std::string sourcePath)
      : yaml::YamlReader(std::move(file)), sourcePath_(std::move(sourcePath))
    {
    }

    /// \brief The scene of the document \a root.
    Scene parse(const YAML::Node &root);

    /// \brief A model of the scene format: what the registry shows (io::modelRegistry()) and the
    /// parser's functions that read its keys.
    struct ModelEntry
    {
        /// \brief What the registry shows.
        ModelInfo info;
        /// \brief Reads the model's own system keys and builds the system (before validation).
        model::LinearSystem (SceneParser::*build)(const YAML::Node &system, double dt) const;
        /// \brief After the control bounds: the keys that depend on them (velocity bounds, minimum speed).
        void (SceneParser::*finish)(const YAML::Node &system, Scene &scene) const;
    };

    /// \brief The model named \a name, or nullptr.
    static const ModelEntry *findModel(const std::string &name);
    /// \brief The names of the models, in registry order.
    static std::vector<std::string> modelNames();
    /// \brief What the registry shows of every model, in registry order.
    static std::vector<ModelInfo> modelInfos();

private:
    // Sections (SceneSections.cpp).

    /// \brief The scene name (default: the file's stem, or "scene").
    std::string parseName(const YAML::Node &node) const;
    /// \brief workspace: the bounds, which fix the workspace dimension.
    void parseWorkspace(const YAML::Node &node, Scene &scene);
    /// \brief robot: the radius.
    void parseRobot(const YAML::Node &node, Scene &scene) const;
    /// \brief start: mean and covariance, checked against the workspace and velocity bounds.
    void parseStart(const YAML::Node &node, Scene &scene) const;
    /// \brief start.mean: the full state, or the position alone where the model allows it (zero
    /// velocity), inside the workspace and velocity bounds and, for the unicycle, fast enough.
    void parseStartMean(const YAML::Node &mean, const std::string &path, Scene &scene) const;
    /// \brief goal: a region inside the workspace.
    void parseGoal(const YAML::Node &node, Scene &scene) const;
    /// \brief chance: p_safe, checker, measurement margin and risk allocation.
    void parseChance(const YAML::Node &node, Scene &scene) const;
    /// \brief planner: the planner settings.
    void parsePlanner(const YAML::Node &node, Scene &scene) const;

    // The system and its models (SceneModels.cpp).

    /// \brief system: the model, its keys, control bounds and steps.
    void parseSystem(const YAML::Node &node, Scene &scene);
    /// \brief system.steps: [min, max] propagation steps per control.
    void parseSteps(const YAML::Node &steps, Scene &scene) const;
    /// \brief Every model of the scene format, in registry order.
    static const std::vector<ModelEntry> &models();
    /// \brief Why \a key is not a key of the model \a entry: the models that take it.
    static std::string unusedKeyHint(const ModelEntry &entry, const std::string &key);
    /// \brief The models that read \a key.
    static std::vector<std::string> modelsWith(const std::string &key);
    /// \brief The state layout x, y (, z).
    static std::vector<std::string> positionLayout(unsigned d, unsigned n);
    /// \brief The state layout x, y (, z), vx, vy (, vz).
    static std::vector<std::string> positionVelocityLayout(unsigned d, unsigned n);
    /// \brief The state layout x, y (, z), then s<i> for the other entries.
    static std::vector<std::string> linearLayout(unsigned d, unsigned n);
    /// \brief Model single_integrator.
    model::LinearSystem buildSingleIntegrator(const YAML::Node &node, double dt) const;
    /// \brief Q and the LQR weights of a second-order model (double integrator, linearized unicycle).
    void lqrWeights(const YAML::Node &node, const std::string &modelName, Eigen::MatrixXd &Q, Eigen::MatrixXd &Wx,
                    Eigen::MatrixXd &Wu) const;
    /// \brief Model double_integrator.
    model::LinearSystem buildDoubleIntegrator(const YAML::Node &node, double dt) const;
    /// \brief Model linearized_unicycle.
    model::LinearSystem buildLinearizedUnicycle(const YAML::Node &node, double dt) const;
    /// \brief Model linear.
    model::LinearSystem buildLinear(const YAML::Node &node, double dt) const;
    /// \brief The velocity bounds of a second-order model.
    void finishSecondOrder(const YAML::Node &node, Scene &scene) const;
    /// \brief The velocity bounds and minimum speed of the linearized unicycle.
    void finishUnicycle(const YAML::Node &node, Scene &scene) const;
    /// \brief The bounds of the non-position states of model linear.
    void finishLinear(const YAML::Node &node, Scene &scene) const;
    /// \brief system.min_speed of the linearized unicycle (default model::defaultMinSpeed()): it
    /// must keep the speed between steps positive (model::minSpeedGuarantee()) and be reachable
    /// inside system.velocity_bounds.
    void parseMinSpeed(const YAML::Node &node, Scene &scene) const;

    // Regions (SceneRegions.cpp).

    /// \brief A box {min, max}.
    geometry::Region box(const YAML::Node &node, const std::string &path) const;
    /// \brief A simple polygon (2D).
    geometry::Region polygon(const YAML::Node &node, const std::string &path) const;
    /// \brief A ball {center, radius}.
    geometry::Region ball(const YAML::Node &node, const std::string &path) const;
    /// \brief The one shape key (box, polygon, ball or mesh, as far as \a shapes allows) of the map
    /// \a node; \a extra lists the other keys allowed beside it.
    geometry::Region region(const YAML::Node &node, const std::string &path, const std::set<std::string> &shapes,
                            const std::set<std::string> &extra) const;
    /// \brief measurement_regions: regions with their measurement noise.
    void parseMeasurementRegions(const YAML::Node &node, Scene &scene) const;

    // Obstacles (SceneMeshes.cpp).

    /// \brief obstacles: regions and mesh obstacles.
    void parseObstacles(const YAML::Node &node, Scene &scene) const;
    /// \brief A mesh obstacle: the file, its placement, repair and decomposition.
    ObstacleSpec meshObstacle(const YAML::Node &node, const std::string &path) const;
    /// \brief The mesh file of \a node, resolved against the scene file's folder; it must exist.
    std::string meshFile(const YAML::Node &node, const std::string &path) const;

    std::string sourcePath_;
    unsigned d_{2};
};
} // namespace gbt::io::detail
