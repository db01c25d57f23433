// Small synthetic meshes for the repair and decomposition tests (generated in code, no assets).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <random>
#include <string>
#include <vector>

namespace gbt::test
{
/// A double-sided open box "trap" [0, side]^3: each face a grid of n x n quads, every triangle
/// present twice (front and back, the back with its own copies of the vertices), one quad of the
/// +x face left out (the narrow exit, side / n wide). 24 n^2 - 4 triangles.
geometry::TriangleMesh doubleSidedTrap(double side, int n);

/// The closed unit cube [0, 1]^3 as users' exports break it: each face with its own vertices
/// (moved by up to \a jitter), the -y face split into four quads whose midpoints make
/// T-junctions on the neighbouring faces, and every face of the +z side stored twice.
geometry::TriangleMesh crackedCube(double jitter, unsigned seed);

/// A closed, non-convex twisted star prism: a star of \a points tips (outer radius 1, inner 0.5)
/// swept along z in [0, height] over \a rings rings with a total twist of \a twist radians;
/// 4 points (rings - 1) side triangles plus two caps of 2 points triangles each.
geometry::TriangleMesh twistedStar(int points, int rings, double height, double twist);

/// A closed convex octahedron of circumradius \a radius around \a centre, turned by a random
/// rotation (seeded by \a seed, so no face is axis-aligned), as exports break it: every triangle
/// has its own copies of its corners, and every copy of a corner but the first (in vertex order)
/// is moved by exactly \a displacement in a random direction. Repair (with a weld tolerance of at
/// least \a displacement) welds the copies onto the first ones, so the repaired mesh is the
/// octahedron again, reports \a displacement as its largest move, and the decomposition pushes the
/// hull's faces out by it. 8 triangles, 24 vertices.
geometry::TriangleMesh displacedOctahedron(const Eigen::Vector3d &centre, double radius, double displacement,
                                           unsigned seed);

/// A uniformly random point of triangle \a t of \a mesh.
Eigen::Vector3d pointOnTriangle(const geometry::TriangleMesh &mesh, std::size_t t, std::mt19937 &rng);

/// True if \a x lies in some part.
bool inSomePart(const std::vector<geometry::ConvexPolytope> &parts, const Eigen::Vector3d &x);

/// Samples \a perTriangle uniform points on every triangle of \a mesh (seeded by \a seed) and
/// returns how many lie in no part (0 for a cover of the surface).
std::size_t uncoveredSurfaceSamples(const geometry::TriangleMesh &mesh,
                                    const std::vector<geometry::ConvexPolytope> &parts, int perTriangle, unsigned seed);

/// Distance from \a x to the nearest point of any triangle of \a mesh (brute force).
double distanceToSurface(const geometry::TriangleMesh &mesh, const Eigen::Vector3d &x);

/// Writes \a mesh as an OBJ file.
void writeObj(const geometry::TriangleMesh &mesh, const std::string &path);
} // namespace gbt::test
