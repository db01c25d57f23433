#include "support/Random.h"

#include <Eigen/QR>
#include <cmath>

namespace gbt::test
{
Eigen::MatrixXd randomOrthogonal(std::mt19937 &rng, int n)
{
    std::normal_distribution<double> g;
    Eigen::MatrixXd M(n, n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            M(i, j) = g(rng);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    Eigen::MatrixXd O = qr.householderQ();
    for (int j = 0; j < n; ++j)
        if (qr.matrixQR()(j, j) < 0.0)
            O.col(j) *= -1.0;
    return O;
}

Eigen::MatrixXd randomSpd(std::mt19937 &rng, int n, double lo, double hi)
{
    std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
    Eigen::VectorXd ev(n);
    for (int i = 0; i < n; ++i)
        ev[i] = std::exp(u(rng));
    const Eigen::MatrixXd O = randomOrthogonal(rng, n);
    Eigen::MatrixXd P = O * ev.asDiagonal() * O.transpose();
    return 0.5 * (P + P.transpose());
}

Eigen::MatrixXd randomSpdUniform(std::mt19937 &gen, unsigned n, double lo, double hi)
{
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> u(lo, hi);
    Eigen::MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = normal(gen);
    const Eigen::MatrixXd O = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
    Eigen::VectorXd ev(n);
    for (unsigned i = 0; i < n; ++i)
        ev[i] = u(gen);
    const Eigen::MatrixXd P = O * ev.asDiagonal() * O.transpose();
    return 0.5 * (P + P.transpose());
}

Eigen::VectorXd randomVector(std::mt19937 &rng, int n, double lo, double hi)
{
    std::uniform_real_distribution<double> u(lo, hi);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
        v[i] = u(rng);
    return v;
}
} // namespace gbt::test
