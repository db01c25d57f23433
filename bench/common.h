/// \file common.h
/// \brief Shared fixtures of the benchmarks: random SPD matrices, the narrow-passage scene, memory.
#pragma once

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
} // namespace gbt::bench
