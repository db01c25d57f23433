/// \file Random.h
/// \brief Deterministic random matrices and beliefs shared by the tests.
#pragma once

#include <Eigen/Core>
#include <random>

namespace gbt::test
{
/// \brief A random SPD matrix with eigenvalues log-uniform in [lo, hi] and a random rotation
/// (so that off-diagonal correlations are present).
Eigen::MatrixXd randomSpd(std::mt19937 &rng, int n, double lo, double hi);
/// \brief A random SPD matrix O diag(ev) O^T with eigenvalues uniform in [lo, hi] and O the Q
/// factor of a Gaussian matrix (correlated entries).
Eigen::MatrixXd randomSpdUniform(std::mt19937 &rng, unsigned n, double lo, double hi);
/// \brief A random orthogonal matrix (QR of a Gaussian matrix with sign correction).
Eigen::MatrixXd randomOrthogonal(std::mt19937 &rng, int n);
/// \brief Uniform vector in [lo, hi]^n.
Eigen::VectorXd randomVector(std::mt19937 &rng, int n, double lo, double hi);
} // namespace gbt::test
