#include "gbt/belief/BeliefMetric.h"

#include "gbt/util/Registry.h"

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

/// Matrices up to kMaxStateDim x kMaxStateDim without heap allocation.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStateDim, kMaxStateDim>;

/// sum_i sqrt(f_i^T P f_i) over the columns f_i of the N x N factor F.
template <int N> double diagonalRootSumFixed(const double *F, const double *P)
{
    using Matrix = Eigen::Matrix<double, N, N>;
    const Eigen::Map<const Matrix> f(F), p(P);
    const Matrix g = p * f;
    double s = 0.0;
    for (int i = 0; i < N; ++i)
        s += std::sqrt(std::max(0.0, f.col(i).dot(g.col(i))));
    return s;
}

double diagonalRootSum(const double *F, const double *P, unsigned n)
{
    if (n == 3)
        return diagonalRootSumFixed<3>(F, P);
    if (n == 4)
        return diagonalRootSumFixed<4>(F, P);
    if (n == 6)
        return diagonalRootSumFixed<6>(F, P);
    double s = 0.0;
    for (unsigned i = 0; i < n; ++i)
    {
        const double *f = F + i * n;
        double q = 0.0;
        for (unsigned c = 0; c < n; ++c)
        {
            double pc = 0.0;
            for (unsigned r = 0; r < n; ++r)
                pc += P[c * n + r] * f[r];
            q += f[c] * pc;
        }
        s += std::sqrt(std::max(0.0, q));
    }
    return s;
}

/// The factors of WassersteinQuery::prepare() for n x n P: the Cholesky factor (or the spectral
/// one if P is not positive definite) and V D^1/2. Matrix is a fixed-size type for the dimensions
/// the planners use (no per-query dynamic-size loops), SmallMatrix otherwise.
template <class Matrix> void prepareFactors(const double *P, unsigned n, double *cholesky, double *spectral)
{
    const Matrix A = Eigen::Map<const Matrix>(P, n, n);
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(A);
    Eigen::Map<Matrix> S(spectral, n, n), C(cholesky, n, n);
    S = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    const Eigen::LLT<Matrix> llt(A);
    if (llt.info() == Eigen::Success)
        C = llt.matrixL();
    else
        C = S; // P not positive definite: the spectral factor twice
}
} // namespace

void WassersteinQuery::prepare(const double *mu, const double *P, unsigned n)
{
    if (n == 0 || n > kMaxStateDim)
        throw std::invalid_argument("WassersteinQuery: dimension must be in [1, " + std::to_string(kMaxStateDim) + "]");
    n_ = n;
    trace_ = 0.0;
    for (unsigned i = 0; i < n; ++i)
    {
        mu_[i] = mu[i];
        trace_ += P[i * (n + 1)];
    }
    if (n == 3)
        return prepareFactors<Eigen::Matrix3d>(P, n, factor_[0], factor_[1]);
    if (n == 4)
        return prepareFactors<Eigen::Matrix4d>(P, n, factor_[0], factor_[1]);
    if (n == 6)
        return prepareFactors<Eigen::Matrix<double, 6, 6>>(P, n, factor_[0], factor_[1]);
    prepareFactors<SmallMatrix>(P, n, factor_[0], factor_[1]);
}

double WassersteinQuery::lowerBoundSquared(const double *mu2, const double *P2) const
{
    double d2 = 0.0, trace2 = 0.0;
    meanAndTrace(mu2, P2, d2, trace2);
    return lowerBoundSquared(P2, d2, trace2);
}

void WassersteinQuery::meanAndTrace(const double *mu2, const double *P2, double &d2, double &trace2) const
{
    for (unsigned i = 0; i < n_; ++i)
    {
        d2 += (mu_[i] - mu2[i]) * (mu_[i] - mu2[i]);
        trace2 += P2[i * (n_ + 1)];
    }
}

double WassersteinQuery::lowerBoundSquared(const double *P2, double d2, double trace2) const
{
    // The cross term tr((P1^1/2 P2 P1^1/2)^1/2) is at most each of: sqrt(tr P1 tr P2) (the key's
    // bound, BeliefMetric::key) and the diagonal sums of both factors.
    double cross = std::sqrt(std::max(0.0, trace_ * trace2));
    cross = std::min(cross, diagonalRootSum(factor_[0], P2, n_));
    cross = std::min(cross, diagonalRootSum(factor_[1], P2, n_));
    return d2 + trace_ + trace2 - 2.0 * cross;
}

bool WassersteinQuery::exceeds(const double *mu2, const double *P2, double bound) const
{
    return certainLowerBoundSquared(mu2, P2, bound * bound) > bound * bound;
}

double WassersteinQuery::certainLowerBoundSquared(const double *mu2, const double *P2, double bound2) const
{
    double d2 = 0.0, trace2 = 0.0;
    meanAndTrace(mu2, P2, d2, trace2);
    // Round-off of the exact path (square roots of near-zero eigenvalues, about sqrt(eps |P1| |P2|)
    // each) and of the factors (F F^T = P1 up to eps |P1|): a generous margin costs no pruning.
    const double margin = 1e-6 * std::sqrt(std::max(0.0, trace_ * trace2)) + 1e-9 * (d2 + trace_ + trace2);
    const double base = d2 + trace_ + trace2 - margin;
    // Upper bounds on the cross term, the cheapest first: the trace bound, the spectral factor
    // (exact for an isotropic P2), the Cholesky factor.
    double cross = std::sqrt(std::max(0.0, trace_ * trace2));
    if (base - 2.0 * cross > bound2)
        return base - 2.0 * cross;
    cross = std::min(cross, diagonalRootSum(factor_[1], P2, n_));
    if (base - 2.0 * cross > bound2)
        return base - 2.0 * cross;
    return base - 2.0 * std::min(cross, diagonalRootSum(factor_[0], P2, n_));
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
    // n = 3: the iterative solver, not computeDirect()'s closed form, which loses up to 1e-5
    // relative accuracy on ill-conditioned products (and a closed form from the invariants of
    // P1 P2 with a Newton root, tried, up to 2e-9 on kappa = 1e6 correlated pairs).
    if (n == 3)
        return traceSqrtProductFixed<3>(P1, P2);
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

namespace
{
/// The metrics, one entry each; the first is the default.
const util::Registry<MetricInfo> &registry()
{
    static const util::Registry<MetricInfo> metrics({{WassersteinMetric::kName,
                                                      {"w2"},
                                                      "the 2-Wasserstein distance of the beliefs",
                                                      [] { return std::make_shared<WassersteinMetric>(); }},
                                                     {EuclideanMetric::kName, {"l2"}, "the distance of the means", [] {
                                                          return std::make_shared<EuclideanMetric>();
                                                      }}});
    return metrics;
}
} // namespace

const std::vector<MetricInfo> &metricRegistry()
{
    return registry().entries();
}

std::vector<std::string> metricNames()
{
    return registry().names();
}

std::vector<std::string> metricNamesAndAliases()
{
    std::vector<std::string> names;
    for (const MetricInfo &m : registry())
    {
        names.push_back(m.name);
        names.insert(names.end(), m.aliases.begin(), m.aliases.end());
    }
    return names;
}

std::string canonicalMetricName(const std::string &name)
{
    const MetricInfo *m = registry().find(name);
    return m ? m->name : "";
}

BeliefMetricPtr makeMetric(const std::string &name)
{
    return registry().at(name, "metric").make();
}
} // namespace gbt::belief
