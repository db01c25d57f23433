#include "gbt/belief/CovarianceSampler.h"

#include <Eigen/QR>
#include <stdexcept>

namespace gbt::belief
{
CovarianceSampler::CovarianceSampler(CovarianceSamplingOptions options) : options_(std::move(options))
{
    const auto n = options_.lambdaMax.size();
    if (n == 0)
        throw std::invalid_argument("covariance sampling: lambda_max is empty");
    if (options_.lambdaLow.size() != n)
        throw std::invalid_argument("covariance sampling: lambda_low and lambda_max differ in size");
    if (!(options_.lambdaMax.array() > 0.0).all() || !options_.lambdaMax.allFinite())
        throw std::invalid_argument("covariance sampling: lambda_max must be positive and finite");
    if (!(options_.lambdaLow.array() > 0.0).all() || !options_.lambdaLow.allFinite())
        throw std::invalid_argument("covariance sampling: lambda_low must be positive and finite");
    if (!(options_.pBias >= 0.0 && options_.pBias <= 1.0))
        throw std::invalid_argument("covariance sampling: p_bias must lie in [0, 1]");
}

Eigen::MatrixXd CovarianceSampler::haarOrthogonal(ompl::RNG &rng, unsigned n)
{
    Eigen::MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = rng.gaussian01();
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    Eigen::MatrixXd O = qr.householderQ();
    const Eigen::MatrixXd R = qr.matrixQR().triangularView<Eigen::Upper>();
    // Fold the signs of diag(R) into O so that O is Haar-distributed (Mezzadri 2007).
    for (unsigned j = 0; j < n; ++j)
        if (R(j, j) < 0.0)
            O.col(j) = -O.col(j);
    return O;
}

void CovarianceSampler::sample(ompl::RNG &rng, double *P) const
{
    const auto n = static_cast<unsigned>(options_.lambdaMax.size());
    Eigen::VectorXd lambda(n);
    if (options_.pBias > 0.0 && rng.uniform01() < options_.pBias)
        lambda = options_.lambdaLow;
    else
        for (unsigned i = 0; i < n; ++i)
        {
            // U(0, lambda_max]: 1 - U[0, 1) lies in (0, 1].
            lambda[i] = options_.lambdaMax[i] * (1.0 - rng.uniform01());
        }
    const Eigen::MatrixXd O = haarOrthogonal(rng, n);
    Eigen::Map<Eigen::MatrixXd> out(P, n, n);
    out.noalias() = O * lambda.asDiagonal() * O.transpose();
    out = 0.5 * (out + out.transpose()).eval();
}
} // namespace gbt::belief
