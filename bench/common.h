/// \file common.h
/// \brief Shared fixtures of the benchmarks: random SPD matrices, the narrow-passage scene, memory.
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"

#include <Eigen/Core>
#include <cstddef>
#include <random>
#include <string>

namespace gbt::bench
{
/// \brief Number of precomputed inputs each micro-benchmark cycles through (a power of two).
constexpr std::size_t kInputs = 1024;

/// \brief A random SPD n x n matrix O diag(lambda) O^T, lambda_i ~ U[lo, hi], O Haar-uniform.
Eigen::MatrixXd randomSpd(std::mt19937_64 &rng, unsigned n, double lo, double hi);

/// \brief A uniform random vector in the box [lo, hi] (per axis).
Eigen::VectorXd randomInBox(std::mt19937_64 &rng, const Eigen::VectorXd &lo, const Eigen::VectorXd &hi);

/// \brief Absolute path of a file below the source tree.
std::string sourcePath(const std::string &relative);

/// \brief The narrow-passage scene (examples/scenes/env2_narrow_passage.yaml), loaded once.
const io::Scene &narrowPassageScene();

/// \brief A BeliefProblem of the narrow-passage scene, built once and shared (not for solve()).
planning::BeliefProblem &narrowPassageProblem();

/// \brief Resident set size of the process in bytes (/proc/self/statm).
std::size_t residentBytes();

/// \brief Heap bytes in use (glibc mallinfo2: arena + mmapped chunks).
std::size_t heapBytesInUse();

/// \brief CPU seconds used by the calling thread (CLOCK_THREAD_CPUTIME_ID); on a shared machine
/// iterations per CPU second are steadier than per wall-clock second.
double threadCpuSeconds();

/// \brief Returns free heap pages to the OS (malloc_trim), so that RSS tracks live memory.
void trimHeap();

/// \brief Side of the grid cell that holds one part of a gridWorld() (m): the density of parts
/// is the same in every such world.
constexpr double kGridCell = 10.0;

/// \brief The parts of a gridWorld().
enum class GridShape
{
    /// \brief Boxes with sides 2..6 m (2D).
    Box2D,
    /// \brief Convex 3..8-gons of radius 1..3 m (2D).
    Polygon2D,
    /// \brief Boxes with sides 2..6 m (3D).
    Box3D
};

/// \brief Workspace dimension of a grid world of that shape.
unsigned dimensionOf(GridShape shape);

/// \brief Cells per axis for \a n parts in d dimensions (the world is a cube of that many cells).
unsigned cellsPerAxis(std::size_t n, unsigned d);

/// \brief \a n disjoint parts, one in each of the first n cells of a grid of kGridCell cells, at a
/// random place inside their cell (fixed seed per n), W frame from the origin.
geometry::ObstacleSetPtr gridWorld(GridShape shape, std::size_t n);

/// \brief Path of a corpus mesh (scripts/generate_corpus.py): the small ones are committed under
/// meshes/, the full-size ones (twisted, city) generated into the build folder; "" if absent.
std::string corpusMeshPath(const std::string &name);

/// \brief The convex parts of the mesh file \a path (W frame = file frame, not inflated) with the
/// default decomposition options, through a decomposition cache in the temp folder
/// (gbt_bench_cache), so only the first run decomposes.
std::vector<geometry::ConvexPolytope> corpusParts(const std::string &path);
} // namespace gbt::bench
