/// \file SceneProblem.h
/// \brief The scene file as a producer of problem::ProblemDescription: obstacles loaded, decomposed
/// and inflated, the measurement model and the goal built.
#pragma once

#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/ObstacleSet.h"
#include "gbt/io/Scene.h"
#include "gbt/problem/ProblemDescription.h"

#include <vector>

namespace gbt::io
{
/// \brief The convex parts of a scene obstacle (W frame, not yet inflated): a box or polygon
/// region split into convex parts, or a mesh loaded and decomposed: in a 3D scene by
/// geometry::decomposeMesh, in a 2D scene (ObstacleSpec::footprint) by geometry::footprintPartition,
/// through the decomposition cache (\a cache; default: on, in geometry::defaultCacheDirectory()).
/// \throws geometry::MeshError for a broken mesh file.
std::vector<geometry::ConvexPolytope> obstacleParts(const ObstacleSpec &obstacle,
                                                    const geometry::CacheSettings &cache = {});

/// \brief Every obstacle's convex parts grown by the robot radius (W frame).
/// \throws SceneError naming the obstacle's key for a broken mesh or polygon.
std::vector<geometry::ConvexPolytope> inflatedObstacleParts(const Scene &scene);

/// \brief One obstacle as an obstacle set of dimension \a dimension: its convex parts grown by
/// \a robotRadius and, for every closed component of a 3D mesh (decomposed exactly or not), its raw
/// surface as a geometry::ClosedMesh covering its parts, so that the ellipsoid checker and the
/// Monte Carlo truth use the exact inflated solid.
/// \throws geometry::MeshError for a broken mesh file, std::invalid_argument for a broken region.
geometry::ObstacleSetPtr obstacleSet(const ObstacleSpec &obstacle, double robotRadius, unsigned dimension);

/// \brief obstacleSet() of every obstacle of \a scene, in order.
/// \throws SceneError naming the obstacle's key for a broken mesh or polygon.
std::vector<geometry::ObstacleSetPtr> sceneObstacleSets(const Scene &scene);

/// \brief The scene's obstacles joined into one set (problem::joinObstacles() of sceneObstacleSets()).
/// \throws SceneError naming the obstacle's key for a broken mesh or polygon.
geometry::ObstacleSetPtr sceneObstacles(const Scene &scene);

/// \brief The problem description of \a scene: its fields copied, the obstacles built
/// (sceneObstacleSets()), the measurement model of its regions and margin, the goal as one convex
/// polytope. Checks that need planning (a feasible start, lambda_max sizes) are the planner's
/// (planning::SetupError).
/// \throws SceneError for a broken obstacle, a goal that is malformed or not convex, or a malformed
/// measurement region (key measurement_regions[i]) or noise (measurement_regions[i].noise).
problem::ProblemDescription problemDescription(const Scene &scene);
} // namespace gbt::io
