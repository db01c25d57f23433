/// \file MeshWorld.h
/// \brief Seeded mesh worlds built through the real mesh pipeline (footprint partition in 2D, the
/// hull fallback of the decomposition in 3D), so that their parts carry the 1e-9 face push of
/// mesh parts; and beliefs placed in the inflation shell of their parts.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"

#include <Eigen/Core>
#include <random>
#include <vector>

namespace gbt::test
{
/// \brief The raw (not inflated) convex parts of a 2D mesh world of \a count disjoint flat random
/// convex polygons (z = 0) in [0, 10 count^(1/2)]^2, through geometry::footprintPartition.
std::vector<geometry::ConvexPolytope> meshWorld2D(std::mt19937 &rng, int count);
/// \brief The raw convex parts of a 3D mesh world of \a count disjoint open random pyramids (a
/// 4- to 8-gon base and an apex, base left open, so the apex is a vertex where more than 3 faces
/// meet), through the hull fallback of geometry::decomposeMesh.
std::vector<geometry::ConvexPolytope> meshWorld3D(std::mt19937 &rng, int count);
/// \brief A point between \a part and its inflation by \a r: the vertex extreme along a random
/// axis direction, moved along it by \a share r (0 < share < 1), so that it lies outside the
/// part's bounding box but within r of the part.
Eigen::VectorXd shellPoint(std::mt19937 &rng, const geometry::ConvexPolytope &part, double r, double share);
} // namespace gbt::test
