/// \file Svg.h
/// \brief SVG picture of a 2D scene and plan.
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/problem/Plan.h"

#include <string>
#include <vector>

namespace gbt::io
{
/// \brief Options of the SVG picture.
struct SvgOptions
{
    /// \brief Width of the picture in pixels (height follows the workspace aspect ratio).
    double widthPx{800.0};
    /// \brief Draw the planner's tree.
    bool drawTree{true};
    /// \brief Draw 2-sigma ellipses of Sigma + Lambda every this many steps (0: none).
    unsigned ellipseEvery{5};
    /// \brief Simulated executions to draw (true workspace positions per step), or nullptr.
    const std::vector<std::vector<Eigen::VectorXd>> *rollouts{nullptr};
};

/// \brief SVG of a 2D scene: workspace bounds, measurement regions, obstacles (raw and inflated
/// parts), goal, start, tree, path and 2-sigma ellipses of the position covariance along it.
/// \throws std::invalid_argument for a 3D scene.
std::string sceneToSvg(const Scene &scene, const problem::Plan *plan, const SvgOptions &options = {});
/// \brief Writes sceneToSvg() to \a path. \throws std::runtime_error if it cannot be written.
void writeSvg(const Scene &scene, const problem::Plan *plan, const std::string &path, const SvgOptions &options = {});
} // namespace gbt::io
