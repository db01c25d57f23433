/// \file SceneBindings.cpp
/// \brief gbt.Scene and its parts: every field of io::Scene, editable in place (nested settings
/// and the obstacle and measurement-region lists) or by assignment (arrays: numpy arrays are
/// copies, so assign a whole array: scene.start_mean = [1, 2]).
#include "Module.h"

#include "gbt/model/LinearSystem.h"

namespace gbt::python
{
namespace
{
using geometry::Region;
using io::ObstacleSpec;

ObstacleSpec regionObstacle(Region region)
{
    ObstacleSpec o;
    o.region = std::move(region);
    return o;
}

void bindRegion(py::module_ &m)
{
    py::class_<Region> region(m, "Region", "A workspace region (W frame): box, polygon (2D) or ball.");
    py::enum_<Region::Kind>(region, "Kind")
        .value("BOX", Region::Kind::Box)
        .value("POLYGON", Region::Kind::Polygon)
        .value("BALL", Region::Kind::Ball);
    region.def(py::init<>())
        .def_static("box", &Region::box, py::arg("lower"), py::arg("upper"), "An axis-aligned box [lower, upper].")
        .def_static("polygon", &Region::polygon, py::arg("vertices"), "A simple polygon (2D, any orientation).")
        .def_static("ball", &Region::ball, py::arg("center"), py::arg("radius"), "A ball.")
        .def_readwrite("kind", &Region::kind)
        .def_readwrite("min", &Region::min, "Box lower corner.")
        .def_readwrite("max", &Region::max, "Box upper corner.")
        .def_readwrite("vertices", &Region::vertices, "Polygon vertices (list of 2-vectors).")
        .def_readwrite("center", &Region::center, "Ball centre.")
        .def_readwrite("radius", &Region::radius, "Ball radius.")
        .def_property_readonly("dimension", &Region::dimension)
        .def(
            "contains",
            [](const Region &r, const Eigen::VectorXd &x)
            {
                if (x.size() != r.dimension())
                    throw std::invalid_argument("Region.contains: expected a point of " +
                                                std::to_string(r.dimension()) + " values");
                return r.contains(x.data());
            },
            py::arg("point"))
        .def("describe", &Region::describe)
        .def("__repr__", [](const Region &r) { return "<gbt.Region " + r.describe() + ">"; });
}

void bindSystem(py::module_ &m)
{
    py::class_<model::LinearSystem>(m, "LinearSystem",
                                    "x_k = A x_{k-1} + B u_{k-1} + w, w ~ N(0, Q); z = C x + v; u = u_nominal - K "
                                    "(x_hat - x_nominal). The state holds the position first.")
        .def(py::init<>())
        .def_readwrite("model", &model::LinearSystem::model)
        .def_readwrite("A", &model::LinearSystem::A)
        .def_readwrite("B", &model::LinearSystem::B)
        .def_readwrite("C", &model::LinearSystem::C)
        .def_readwrite("Q", &model::LinearSystem::Q)
        .def_readwrite("K", &model::LinearSystem::K)
        .def_readwrite("dt", &model::LinearSystem::dt)
        .def_readwrite("workspace_dim", &model::LinearSystem::workspaceDim)
        .def_property_readonly("state_dim", &model::LinearSystem::stateDim)
        .def_property_readonly("control_dim", &model::LinearSystem::controlDim)
        .def("validate", &model::LinearSystem::validate, "Raises ValueError naming a bad matrix.");
    m.def("single_integrator", &model::singleIntegrator, py::arg("d"), py::arg("dt"), py::arg("Q"), py::arg("K"),
          "x+ = x + dt u in d dimensions.");
    m.def("double_integrator", &model::doubleIntegrator, py::arg("d"), py::arg("dt"), py::arg("Q"),
          py::arg("state_weight"), py::arg("control_weight"), "Double integrator with its LQR gain.");

    py::class_<model::MeasurementRegion>(m, "MeasurementRegion", "A region where the robot is measured, with noise R.")
        .def(py::init(
                 [](const Region &region, const Eigen::MatrixXd &R)
                 {
                     region.validate();
                     model::validateNoise(R);
                     return model::MeasurementRegion{region, R};
                 }),
             py::arg("region"), py::arg("R"),
             "Raises ValueError unless the region is well formed and R is finite, symmetric and positive definite.")
        .def_readwrite("region", &model::MeasurementRegion::region)
        .def_property(
            "R", [](const model::MeasurementRegion &r) { return r.R; },
            [](model::MeasurementRegion &r, const Eigen::MatrixXd &R)
            {
                model::validateNoise(R);
                r.R = R;
            },
            "Noise covariance (p x p); raises ValueError unless finite, symmetric and positive definite.");
    py::bind_vector<std::vector<model::MeasurementRegion>>(m, "MeasurementRegionList");
}

void bindObstacle(py::module_ &m)
{
    py::class_<geometry::MeshPlacement>(m, "MeshPlacement", "x_W = T(translation) R(roll, pitch, yaw) (scale x_file).")
        .def(py::init<>())
        .def_readwrite("scale", &geometry::MeshPlacement::scale)
        .def_readwrite("translation", &geometry::MeshPlacement::translation)
        .def_readwrite("rotation_rpy", &geometry::MeshPlacement::rotationRpy);

    py::class_<ObstacleSpec>(m, "Obstacle", "A scene obstacle: a box, polygon or ball region, or a mesh file.")
        .def(py::init<>())
        .def_static(
            "region", [](const Region &r) { return regionObstacle(r); }, py::arg("region"))
        .def_static(
            "box",
            [](const Eigen::VectorXd &lo, const Eigen::VectorXd &hi) { return regionObstacle(Region::box(lo, hi)); },
            py::arg("lower"), py::arg("upper"))
        .def_static(
            "polygon", [](const std::vector<Eigen::Vector2d> &v) { return regionObstacle(Region::polygon(v)); },
            py::arg("vertices"))
        .def_static(
            "ball", [](const Eigen::VectorXd &c, double r) { return regionObstacle(Region::ball(c, r)); },
            py::arg("center"), py::arg("radius"))
        .def_static(
            "mesh",
            [](const std::string &file, double scale, const Eigen::Vector3d &translation, const Eigen::Vector3d &rpy,
               bool footprint)
            {
                ObstacleSpec o;
                o.isMesh = true;
                o.meshFile = file;
                o.placement.scale = scale;
                o.placement.translation = translation;
                o.placement.rotationRpy = rpy;
                o.footprint = footprint;
                return o;
            },
            py::arg("file"), py::arg("scale") = 1.0, py::arg("translation") = Eigen::Vector3d::Zero(),
            py::arg("rotation_rpy") = Eigen::Vector3d::Zero(), py::arg("footprint") = false,
            "A mesh file obstacle (footprint=True in a 2D scene: its footprint on z = 0).")
        .def_readwrite("region", &ObstacleSpec::region)
        .def_readwrite("is_mesh", &ObstacleSpec::isMesh)
        .def_readwrite("mesh_file", &ObstacleSpec::meshFile)
        .def_readwrite("placement", &ObstacleSpec::placement)
        .def_readwrite("footprint", &ObstacleSpec::footprint)
        .def("__repr__", [](const ObstacleSpec &o)
             { return "<gbt.Obstacle " + (o.isMesh ? "mesh " + o.meshFile : o.region.describe()) + ">"; });
    py::bind_vector<std::vector<ObstacleSpec>>(m, "ObstacleList");
}

void bindPlannerSettings(py::module_ &m)
{
    using io::PlannerSettings;
    py::class_<PlannerSettings>(m, "PlannerSettings", "The scene's planner settings (scene key planner).")
        .def(py::init<>())
        .def_readwrite("name", &PlannerSettings::name, "sst, rrt, est, kpiece1, pdst, ompl_sst or rrbt.")
        .def_readwrite("metric", &PlannerSettings::metric, "wasserstein or euclidean.")
        .def_readwrite("time", &PlannerSettings::time, "Planning time limit (s).")
        .def_readwrite("seed", &PlannerSettings::seed, "Random seed (0: OMPL picks one).")
        .def_readwrite("goal_bias", &PlannerSettings::goalBias)
        .def_readwrite("sampling_bias", &PlannerSettings::samplingBias)
        .def_readwrite("lambda_low", &PlannerSettings::lambdaLow)
        .def_readwrite("lambda_max", &PlannerSettings::lambdaMax, "Per state dimension; empty: auto.")
        .def_readwrite("selection_radius", &PlannerSettings::selectionRadius)
        .def_readwrite("pruning_radius", &PlannerSettings::pruningRadius);
}

void bindSceneClass(py::module_ &m)
{
    using io::Scene;
    py::class_<Scene>(m, "Scene", "A scene (docs/scene-format.md); editable in code.")
        .def(py::init<>())
        .def_readwrite("name", &Scene::name)
        .def_readwrite("source_path", &Scene::sourcePath)
        .def_readwrite("workspace_lower", &Scene::workspaceLower, "Workspace bounds (d values, W frame).")
        .def_readwrite("workspace_upper", &Scene::workspaceUpper)
        .def_readwrite("robot_radius", &Scene::robotRadius)
        .def_readwrite("system", &Scene::system)
        .def_readwrite("control_lower", &Scene::controlLower)
        .def_readwrite("control_upper", &Scene::controlUpper)
        .def_readwrite("min_steps", &Scene::minSteps)
        .def_readwrite("max_steps", &Scene::maxSteps)
        .def_readwrite("velocity_lower", &Scene::velocityLower)
        .def_readwrite("velocity_upper", &Scene::velocityUpper)
        .def_readwrite("min_speed", &Scene::minSpeed)
        .def_readwrite("measurement_regions", &Scene::measurementRegions)
        .def_readwrite("obstacles", &Scene::obstacles)
        .def_readwrite("start_mean", &Scene::startMean)
        .def_readwrite("start_covariance", &Scene::startCovariance)
        .def_readwrite("goal", &Scene::goal)
        .def_readwrite("p_safe", &Scene::pSafe, "Safety probability; Delta = 1 - p_safe.")
        .def_readwrite("checker", &Scene::checker, "sum_of_bounds, blackmore, ellipsoid or monte_carlo.")
        .def_readwrite("measurement_margin", &Scene::measurementMargin)
        .def_property(
            "risk", [](const Scene &s) { return s.pathRisk ? "path" : "per_step"; },
            [](Scene &s, const std::string &r)
            {
                if (r != "path" && r != "per_step")
                    throw std::invalid_argument("unknown risk allocation '" + r + "' (expected per_step or path)");
                s.pathRisk = r == "path";
            },
            "Risk allocation: per_step or path.")
        .def_readwrite("planner", &Scene::planner)
        .def_property_readonly("workspace_dim", &Scene::workspaceDim)
        .def("copy", [](const Scene &s) { return Scene(s); })
        .def("__copy__", [](const Scene &s) { return Scene(s); })
        .def("__deepcopy__", [](const Scene &s, py::dict) { return Scene(s); })
        .def("__repr__",
             [](const Scene &s)
             {
                 return "<gbt.Scene '" + s.name + "' " + std::to_string(s.workspaceDim()) + "D, " +
                        std::to_string(s.obstacles.size()) + " obstacles>";
             });
    m.def("load_scene", &io::loadScene, py::arg("path"),
          "Loads and validates a scene file; raises gbt.SceneError naming the key.");
    m.def("parse_scene", &io::parseScene, py::arg("text"), py::arg("origin") = "<string>",
          "Parses a scene from YAML text (origin names it in errors and resolves relative paths).");
}
} // namespace

void bindScene(py::module_ &m)
{
    bindRegion(m);
    bindSystem(m);
    bindObstacle(m);
    bindPlannerSettings(m);
    bindSceneClass(m);
}
} // namespace gbt::python
