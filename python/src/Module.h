/// \file Module.h
/// \brief The Python module gbt._gbt (docs/python.md): what its binding files share.
///
/// Planning, simulation and checker comparison go through Library.h (one file to adapt when the
/// planning API changes); the scene, plan-file and trajectory I/O of io/ are bound directly.
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/planning/Plan.h"

#include <limits>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl_bind.h>
#include <vector>

// Scene lists are bound as Python sequences that edit the scene in place (scene.obstacles.append).
PYBIND11_MAKE_OPAQUE(std::vector<gbt::io::ObstacleSpec>)
PYBIND11_MAKE_OPAQUE(std::vector<gbt::model::MeasurementRegion>)

namespace gbt::python
{
namespace py = pybind11;

/// \brief A plan with what the plan file does not hold: the step duration and the workspace
/// dimension (known when the plan comes from a Problem or is read with its scene).
struct PlanHandle
{
    /// \brief The plan.
    planning::Plan plan;
    /// \brief Seconds per propagation step (NaN: unknown).
    double dt{std::numeric_limits<double>::quiet_NaN()};
    /// \brief Workspace dimension d (0: unknown).
    unsigned workspaceDim{0};
};

/// \brief Binds gbt.Scene and its parts, load_scene and parse_scene.
void bindScene(py::module_ &m);
/// \brief Binds gbt.Plan, load_plan and plan_from_json.
void bindPlan(py::module_ &m);
/// \brief Binds gbt.Problem (planning with the GIL released; Ctrl-C stops it).
void bindProblem(py::module_ &m);
/// \brief Binds gbt.simulate and gbt.check.
void bindStudies(py::module_ &m);
/// \brief A plan handle with dt and d taken from \a scene.
PlanHandle planWithScene(planning::Plan plan, const io::Scene &scene);
} // namespace gbt::python
