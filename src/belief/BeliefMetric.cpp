#include "gbt/belief/BeliefMetric.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gbt::belief
{
double WassersteinMetric::traceSqrtProductGeneral(const double *P1, const double *P2, unsigned n)
{
    // eig(P1 P2) = eig(L^T P2 L) with P1 = L L^T, a symmetric PSD matrix.
    const Eigen::Map<const Eigen::MatrixXd> A(P1, n, n), B(P2, n, n);
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    const Eigen::MatrixXd L = llt.matrixL();
    const Eigen::MatrixXd M = L.transpose() * B * L;
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues();
    double s = 0.0;
    for (Eigen::Index i = 0; i < ev.size(); ++i)
        s += std::sqrt(std::max(0.0, ev[i]));
    return s;
}

double WassersteinMetric::traceSqrtProduct(const double *P1, const double *P2, unsigned n)
{
    if (n == 2)
    {
        // For 2x2 M = P1 P2 with eigenvalues a, b >= 0: (sqrt a + sqrt b)^2 = tr M + 2 sqrt(det M).
        const double tr = P1[0] * P2[0] + P1[2] * P2[1] + P1[1] * P2[2] + P1[3] * P2[3];
        const double det = (P1[0] * P1[3] - P1[1] * P1[2]) * (P2[0] * P2[3] - P2[1] * P2[2]);
        return std::sqrt(std::max(0.0, tr + 2.0 * std::sqrt(std::max(0.0, det))));
    }
    if (n == 3)
    {
        const Eigen::Map<const Eigen::Matrix3d> A(P1), B(P2);
        const Eigen::LLT<Eigen::Matrix3d> llt(A);
        const Eigen::Matrix3d L = llt.matrixL();
        const Eigen::Matrix3d M = L.transpose() * B * L;
        // The iterative solver on a fixed 3x3 (no heap): computeDirect()'s closed form loses
        // up to 1e-5 relative accuracy on ill-conditioned products.
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M, Eigen::EigenvaluesOnly);
        const Eigen::Vector3d ev = es.eigenvalues();
        return std::sqrt(std::max(0.0, ev[0])) + std::sqrt(std::max(0.0, ev[1])) + std::sqrt(std::max(0.0, ev[2]));
    }
    return traceSqrtProductGeneral(P1, P2, n);
}

double WassersteinMetric::distance(const double *mu1, const double *P1, const double *mu2, const double *P2,
                                   unsigned n) const
{
    double d2 = 0.0;
    for (unsigned i = 0; i < n; ++i)
    {
        const double e = mu1[i] - mu2[i];
        d2 += e * e;
        d2 += P1[i * (n + 1)] + P2[i * (n + 1)];
    }
    d2 -= 2.0 * traceSqrtProduct(P1, P2, n);
    return std::sqrt(std::max(0.0, d2));
}

double EuclideanMetric::distance(const double *mu1, const double *, const double *mu2, const double *, unsigned n) const
{
    double d2 = 0.0;
    for (unsigned i = 0; i < n; ++i)
        d2 += (mu1[i] - mu2[i]) * (mu1[i] - mu2[i]);
    return std::sqrt(d2);
}

BeliefMetricPtr makeMetric(const std::string &name)
{
    if (name == "wasserstein" || name == "w2")
        return std::make_shared<WassersteinMetric>();
    if (name == "euclidean" || name == "l2")
        return std::make_shared<EuclideanMetric>();
    throw std::invalid_argument("unknown metric '" + name + "' (expected wasserstein or euclidean)");
}
} // namespace gbt::belief
