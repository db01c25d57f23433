/// \file Scene.h
/// \brief The scene file (format: docs/scene-format.md): workspace, robot, system, regions, start, goal, planner.
#pragma once

#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/Region.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/model/MeasurementModel.h"
#include "gbt/problem/PlannerSettings.h"
#include "gbt/risk/ChanceChecker.h"

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace gbt::io
{
/// \brief A scene file error: names the offending key (a YAML path such as
/// "obstacles[2].box.min") and the reason.
class SceneError : public std::runtime_error
{
public:
    /// \brief An error at \a key of \a file.
    SceneError(const std::string &file, const std::string &key, const std::string &reason);
    /// \brief The YAML path of the offending key ("" for the whole file).
    const std::string &key() const { return key_; }
    /// \brief The reason, without file and key.
    const std::string &reason() const { return reason_; }

private:
    std::string key_;
    std::string reason_;
};

/// \brief Planner settings of a scene (problem::PlannerSettings, where the defaults live).
using PlannerSettings = problem::PlannerSettings;

/// \brief An obstacle of the scene file: a box or polygon region, or a mesh file (3D scenes: its convex
/// decomposition; 2D scenes: the convex partition of its footprint on the plane).
struct ObstacleSpec
{
    /// \brief The region (W frame), before robot-radius inflation (not used for meshes).
    geometry::Region region;
    /// \brief True if the obstacle is the mesh file below.
    bool isMesh{false};
    /// \brief Mesh file path, resolved against the scene file's folder.
    std::string meshFile;
    /// \brief Where the mesh goes in W.
    geometry::MeshPlacement placement;
    /// \brief True in a 2D scene: the mesh stands for its footprint on the plane z = 0.
    bool footprint{false};
    /// \brief Repair of the mesh on loading (scene keys repair, weld_tolerance, max_hole_edges,
    /// max_hole_size).
    geometry::RepairOptions repair;
    /// \brief Decomposition of the repaired mesh (3D: fallback, thickness, max_exact_faces,
    /// exact_seconds, cover_resolution; 2D: thickness, the width of edge-on triangles).
    geometry::DecompositionOptions decomposition;
};

/// \brief A parsed and validated scene.
struct Scene
{
    /// \brief Scene name.
    std::string name;
    /// \brief Path of the scene file ("" if built in memory).
    std::string sourcePath;
    /// \brief Workspace bounds in W (d = 2 or 3 axes).
    Eigen::VectorXd workspaceLower, workspaceUpper;
    /// \brief Robot radius (m); obstacles are inflated by it.
    double robotRadius{0.0};
    /// \brief The system (model preset resolved to matrices; validated).
    model::LinearSystem system;
    /// \brief Control bounds per control axis.
    Eigen::VectorXd controlLower, controlUpper;
    /// \brief Min and max propagation steps per control.
    unsigned minSteps{1}, maxSteps{20};
    /// \brief Bounds of the velocity part of the state for second-order models (empty otherwise).
    Eigen::VectorXd velocityLower, velocityUpper;
    /// \brief Minimum nominal speed |(ẋ, ẏ)| in m/s at every step (model linearized_unicycle,
    /// key system.min_speed; 0 = no constraint for the other models). Keeps plans away from the
    /// singularity v = 0 of the feedback linearization (see model/LinearizedUnicycle.h).
    double minSpeed{0.0};
    /// \brief Measurement regions with their noise.
    std::vector<model::MeasurementRegion> measurementRegions;
    /// \brief Obstacles.
    std::vector<ObstacleSpec> obstacles;
    /// \brief Start mean (n, state frame).
    Eigen::VectorXd startMean;
    /// \brief Start covariance Sigma_0 (n x n, SPD); Lambda_0 = 0.
    Eigen::MatrixXd startCovariance;
    /// \brief Goal region (box, polygon or ball) in W.
    geometry::Region goal;
    /// \brief Safety probability p_safe in (0, 1); Delta = 1 - p_safe.
    double pSafe{0.95};
    /// \brief Checker name (risk::checkerNames()); default risk::defaultCheckerName().
    std::string checker{risk::defaultCheckerName()};
    /// \brief Planning counts on a measurement only where the k-sigma box of the predicted
    /// position belief lies inside the region (k = this value; 0: at the nominal mean only, as in
    /// the paper). See model::MeasurementModel.
    double measurementMargin{3.0};
    /// \brief Risk allocation (key chance.risk): false ("per_step", the paper's constraint) bounds
    /// the collision probability at every time step by Delta; true ("path") bounds the sum of the
    /// per-step bounds along the whole plan by Delta, which bounds the probability of colliding at
    /// any step (union bound; the risk allocation of CC-RRT*, Luders, Kothari and How 2010). Path-wise
    /// is stricter: it needs a planner that tracks the risk spent along a branch (sst).
    bool pathRisk{false};
    /// \brief Planner settings.
    PlannerSettings planner;
    /// \brief The name of every state entry, in state order, as the model declares it (ModelInfo::
    /// stateLayout): "x", "y" (, "z"), then "vx", "vy" (, "vz") for the second-order models.
    std::vector<std::string> stateLayout;

    /// \brief Workspace dimension d.
    unsigned workspaceDim() const { return static_cast<unsigned>(workspaceLower.size()); }
};

/// \brief A dynamics model of the scene format (system.model): the registry (modelRegistry()) that
/// the parser, the CLI help and the tests use. Each model reads its own system keys.
struct ModelInfo
{
    /// \brief Name (system.model).
    std::string name;
    /// \brief One line for help texts.
    std::string description;
    /// \brief The system keys it reads beside model, dt, control_bounds and steps (any other is an error).
    std::set<std::string> keys;
    /// \brief True if start.mean may give the position alone (zero velocity).
    bool positionOnlyStart{false};
    /// \brief The state layout: the name of every state entry for a workspace of dimension d and
    /// a state of dimension n.
    std::vector<std::string> (*stateLayout)(unsigned d, unsigned n){nullptr};
};

/// \brief Every model of the scene format, in the order of help texts.
const std::vector<ModelInfo> &modelRegistry();
/// \brief The names of modelRegistry(), in its order.
std::vector<std::string> modelNames();

/// \brief Loads and validates a scene file. Paths inside are relative to the file.
/// \throws SceneError naming the key and reason on any problem (unknown keys, wrong shapes,
/// non-SPD matrices, NaN, empty bounds, goal outside the workspace, start outside the bounds).
/// Whether the start satisfies the chance constraint is checked by the planning setup.
Scene loadScene(const std::string &path);
/// \brief Parses a scene from YAML text; \a origin names it in errors and resolves relative paths.
Scene parseScene(const std::string &yamlText, const std::string &origin = "<string>");
} // namespace gbt::io
