#include "gbt/belief/BeliefMetric.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gbt::belief
{
namespace
{
/// tr((P1^1/2 P2 P1^1/2)^1/2) for a fixed n: Cholesky P1 = L L^T and the eigenvalues of the
/// symmetric L^T P2 L (the same spectrum as P1 P2) by Eigen's fixed-size iterative solver (no heap).
template <int N> double traceSqrtProductFixed(const double *P1, const double *P2)
{
    using Matrix = Eigen::Matrix<double, N, N>;
    const Eigen::Map<const Matrix> A(P1), B(P2);
    const Eigen::LLT<Matrix> llt(A);
    const Matrix L = llt.matrixL();
    const Matrix M = L.transpose() * B * L;
    const auto ev = Eigen::SelfAdjointEigenSolver<Matrix>(M, Eigen::EigenvaluesOnly).eigenvalues();
    double s = 0.0;
    for (int i = 0; i < N; ++i)
        s += std::sqrt(std::max(0.0, ev[i]));
    return s;
}

/// Adjugate of a symmetric 3x3 matrix as its 6 distinct entries (00, 11, 22, 01, 02, 12).
void adjugate3(const double *P, double *A)
{
    const double a = P[0], b = P[3], c = P[6], d = P[4], e = P[7], f = P[8];
    A[0] = d * f - e * e;
    A[1] = a * f - c * c;
    A[2] = a * d - b * b;
    A[3] = c * e - b * f;
    A[4] = b * e - c * d;
    A[5] = b * c - a * e;
}
} // namespace

double WassersteinMetric::traceSqrtProduct3(const double *P1, const double *P2)
{
    // The eigenvalues l_i >= 0 of M = P1 P2 enter only through its invariants t = tr M = <P1, P2>,
    // q = e2(M) = <adj P1, adj P2> (Cauchy-Binet) and r = sqrt(det M). With s = sum sqrt(l_i) and
    // u = sum_{i<j} sqrt(l_i l_j): s^2 = t + 2u and u^2 = q + 2 r s, so s is the largest root of
    // f(s) = ((s^2 - t) / 2)^2 - q - 2 r s. f is convex on [sqrt t, inf), f(sqrt t) <= 0, and
    // s0 = sqrt(t + 2 sqrt(q + 2 r sqrt(3t))) >= s (as s <= sqrt(3t)): Newton's iteration from s0
    // decreases monotonically to s. No eigen solver, no square root of a matrix.
    double A1[6], A2[6];
    adjugate3(P1, A1);
    adjugate3(P2, A2);
    const double t = P1[0] * P2[0] + P1[4] * P2[4] + P1[8] * P2[8] +
                     2.0 * (P1[3] * P2[3] + P1[6] * P2[6] + P1[7] * P2[7]);
    const double q = A1[0] * A2[0] + A1[1] * A2[1] + A1[2] * A2[2] + 2.0 * (A1[3] * A2[3] + A1[4] * A2[4] + A1[5] * A2[5]);
    const double det1 = P1[0] * A1[0] + P1[3] * A1[3] + P1[6] * A1[4];
    const double det2 = P2[0] * A2[0] + P2[3] * A2[3] + P2[6] * A2[4];
    if (!(t > 0.0))
        return 0.0;
    const double r = std::sqrt(std::max(0.0, det1 * det2));
    const double qp = std::max(0.0, q);
    double s = std::sqrt(t + 2.0 * std::sqrt(qp + 2.0 * r * std::sqrt(3.0 * t)));
    for (int it = 0; it < 32; ++it)
    {
        const double h = 0.5 * (s * s - t);
        const double f = h * h - qp - 2.0 * r * s;
        const double df = 2.0 * h * s - 2.0 * r;
        if (!(f > 0.0) || !(df > 0.0))
            break;
        const double step = f / df;
        s -= step;
        if (step <= 1e-15 * s)
            break;
    }
    return std::max(s, std::sqrt(t));
}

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
        return traceSqrtProduct3(P1, P2);
    if (n == 4)
        return traceSqrtProductFixed<4>(P1, P2);
    if (n == 6)
        return traceSqrtProductFixed<6>(P1, P2);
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

void WassersteinMetric::key(const double *mu, const double *P, unsigned n, double *k) const
{
    double tr = 0.0;
    for (unsigned i = 0; i < n; ++i)
    {
        k[i] = mu[i];
        tr += P[i * (n + 1)];
    }
    k[n] = std::sqrt(std::max(0.0, tr));
}

void EuclideanMetric::key(const double *mu, const double *, unsigned n, double *k) const
{
    std::copy(mu, mu + n, k);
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
