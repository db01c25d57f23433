/// \file CovarianceSampler.h
/// \brief Uniform sampling of covariance matrices (eigenvalues x Haar-uniform rotations).
#pragma once

#include <Eigen/Core>
#include <ompl/util/RandomNumbers.h>

namespace gbt::belief
{
/// \brief Options of covariance sampling (paper, section IV-A).
struct CovarianceSamplingOptions
{
    /// \brief Largest eigenvalue per state dimension, lambda_max_i (state units squared).
    Eigen::VectorXd lambdaMax;
    /// \brief The low eigenvalue lambda_low_i used with probability pBias.
    Eigen::VectorXd lambdaLow;
    /// \brief Probability of drawing the low-uncertainty eigenvalues (sampling bias), in [0, 1].
    double pBias{0.0};
};

/// \brief Draws P = O D O^T with D = diag(lambda_i), lambda_i ~ U(0, lambda_max_i] (or all
/// lambda_low with probability pBias), and O Haar-uniform on O(n): the Q factor of the QR
/// decomposition of a standard normal matrix with the signs of diag(R) folded into Q.
class CovarianceSampler
{
public:
    /// \brief \throws std::invalid_argument on empty, non-positive or mismatched options.
    explicit CovarianceSampler(CovarianceSamplingOptions options);
    /// \brief Writes a sample (n x n, column-major) into P. Not thread-safe (uses rng).
    void sample(ompl::RNG &rng, double *P) const;
    /// \brief A Haar-uniform orthogonal n x n matrix.
    static Eigen::MatrixXd haarOrthogonal(ompl::RNG &rng, unsigned n);
    /// \brief The options.
    const CovarianceSamplingOptions &options() const { return options_; }

private:
    CovarianceSamplingOptions options_;
};
} // namespace gbt::belief
