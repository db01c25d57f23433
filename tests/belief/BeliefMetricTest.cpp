/// \file BeliefMetricTest.cpp
/// \brief Tests of the belief metrics: the 2-Wasserstein metric (axioms, agreement with a
/// matrix-square-root reference, closed forms against the general path, known values, exact
/// geodesics) and the Euclidean pseudometric, and the metric factory.
#include "gbt/belief/BeliefMetric.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using Eigen::MatrixXd;
using Eigen::VectorXd;
using gbt::belief::canonicalMetricName;
using gbt::belief::EuclideanMetric;
using gbt::belief::makeMetric;
using gbt::belief::MetricInfo;
using gbt::belief::metricNamesAndAliases;
using gbt::belief::metricRegistry;
using gbt::belief::WassersteinMetric;
using gbt::belief::WassersteinQuery;

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// \brief Kinds of random covariance matrices.
enum class SpdKind
{
    WellConditioned, ///< eigenvalues in [0.01 s, s], random rotation
    IllConditioned,  ///< eigenvalue ratio exactly 1e6, random rotation
    Correlated       ///< equicorrelation 0.99 with random per-axis scales
};

/// \brief A Haar-random orthogonal matrix (QR of a Gaussian matrix, signs of diag(R) folded in).
MatrixXd randomOrthogonal(std::mt19937 &gen, unsigned n)
{
    std::normal_distribution<double> normal(0.0, 1.0);
    MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = normal(gen);
    const Eigen::HouseholderQR<MatrixXd> qr(M);
    MatrixXd O = qr.householderQ();
    for (unsigned j = 0; j < n; ++j)
        if (qr.matrixQR()(j, j) < 0.0)
            O.col(j) = -O.col(j);
    return O;
}

/// \brief A random SPD matrix of the given kind; the overall scale s is log-uniform in [0.1, 10].
MatrixXd randomSpd(std::mt19937 &gen, unsigned n, SpdKind kind)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double s = std::pow(10.0, -1.0 + 2.0 * unit(gen));
    if (kind == SpdKind::Correlated)
    {
        MatrixXd C = MatrixXd::Constant(n, n, 0.99);
        C.diagonal().setOnes();
        VectorXd scale(n);
        for (unsigned i = 0; i < n; ++i)
            scale[i] = std::sqrt(s * (0.1 + unit(gen)));
        const MatrixXd P = scale.asDiagonal() * C * scale.asDiagonal();
        // A random rotation mixes the correlation into every entry.
        const MatrixXd O = randomOrthogonal(gen, n);
        const MatrixXd R = O * P * O.transpose();
        return 0.5 * (R + R.transpose());
    }
    VectorXd ev(n);
    for (unsigned i = 0; i < n; ++i)
    {
        if (kind == SpdKind::WellConditioned)
            ev[i] = s * (0.01 + 0.99 * unit(gen));
        else
            ev[i] = s * std::pow(10.0, -6.0 * (i == 0 ? 0.0 : (i + 1 == n ? 1.0 : unit(gen))));
    }
    const MatrixXd O = randomOrthogonal(gen, n);
    const MatrixXd P = O * ev.asDiagonal() * O.transpose();
    return 0.5 * (P + P.transpose());
}

VectorXd randomMean(std::mt19937 &gen, unsigned n, double spread = 3.0)
{
    std::uniform_real_distribution<double> u(-spread, spread);
    VectorXd m(n);
    for (unsigned i = 0; i < n; ++i)
        m[i] = u(gen);
    return m;
}

/// \brief Reference tr((P1^1/2 P2 P1^1/2)^1/2) with explicit matrix square roots.
double referenceTraceSqrt(const MatrixXd &P1, const MatrixXd &P2)
{
    const MatrixXd S = Eigen::SelfAdjointEigenSolver<MatrixXd>(P1).operatorSqrt();
    MatrixXd M = S * P2 * S;
    M = 0.5 * (M + M.transpose()).eval();
    return Eigen::SelfAdjointEigenSolver<MatrixXd>(M).operatorSqrt().trace();
}

/// \brief Reference squared W2 from the matrix-square-root trace.
double referenceW2Squared(const VectorXd &m1, const MatrixXd &P1, const VectorXd &m2, const MatrixXd &P2)
{
    return (m1 - m2).squaredNorm() + P1.trace() + P2.trace() - 2.0 * referenceTraceSqrt(P1, P2);
}

/// \brief The scale of the terms that cancel in W2^2: |dmu|^2 + tr P1 + tr P2.
double w2Scale(const VectorXd &m1, const MatrixXd &P1, const VectorXd &m2, const MatrixXd &P2)
{
    return (m1 - m2).squaredNorm() + P1.trace() + P2.trace();
}

struct Belief
{
    VectorXd mean;
    MatrixXd P;
};

double w2(const Belief &a, const Belief &b)
{
    return WassersteinMetric().distance(a.mean.data(), a.P.data(), b.mean.data(), b.P.data(),
                                        static_cast<unsigned>(a.mean.size()));
}

Belief randomBelief(std::mt19937 &gen, unsigned n, SpdKind kind)
{
    return Belief{randomMean(gen, n), randomSpd(gen, n, kind)};
}

/// \brief Tracks the worst error / tolerance ratio over many trials, so that a failing case is
/// reported once (with its trial) instead of once per trial.
class WorstCase
{
public:
    /// \brief Records one comparison; \a where describes the case.
    void add(double error, double tolerance, const std::string &where)
    {
        const double ratio = std::isfinite(error) ? error / tolerance : std::numeric_limits<double>::infinity();
        ++count_;
        if (ratio > ratio_ || count_ == 1)
        {
            ratio_ = ratio;
            error_ = error;
            tolerance_ = tolerance;
            where_ = where;
        }
    }
    /// \brief The worst error / tolerance (<= 1 means every case passed).
    double ratio() const { return ratio_; }
    /// \brief A description of the worst case.
    std::string report() const
    {
        std::ostringstream s;
        s.precision(3);
        s << "worst of " << count_ << " cases: error " << error_ << " vs tolerance " << tolerance_ << " (x" << ratio_
          << ") at " << where_;
        return s.str();
    }

private:
    double ratio_{0.0}, error_{0.0}, tolerance_{0.0};
    long count_{0};
    std::string where_;
};

std::string caseName(unsigned n, int trial, int kind1 = -1, int kind2 = -1)
{
    std::ostringstream s;
    s << "n=" << n << " trial " << trial;
    if (kind1 >= 0)
        s << " kinds " << kind1 << "," << kind2;
    return s.str();
}

/// \brief Condition number of an SPD matrix.
double conditionNumber(const MatrixXd &P)
{
    const VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues();
    return ev.maxCoeff() / ev.minCoeff();
}

/// \brief Spectral norm (largest eigenvalue) of an SPD matrix.
double spectralNorm(const MatrixXd &P)
{
    return Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

const std::vector<unsigned> kDims{2, 3, 4, 6};
const std::vector<SpdKind> kKinds{SpdKind::WellConditioned, SpdKind::IllConditioned, SpdKind::Correlated};

// ------------------------------------------------------------------------------------------------
// Round-off model. The eigen-solver paths compute mu_i = eig_i(L^T P2 L) = eig_i(P1 P2) with an
// absolute error of at most c n eps |P1| |P2| (backward stability of Cholesky and the symmetric
// eigen solver, Weyl's inequality). sqrt(mu_i) then errs by that over 2 sqrt(mu_i), and
// mu_i >= lambda_min(P1) lambda_min(P2), so the trace sqrt(eig) sum errs by at most
//     n * c n eps |P1| |P2| / (2 sqrt(lambda_min(P1) lambda_min(P2)))
//   = (c / 2) n^2 eps sqrt(kappa1 kappa2 |P1| |P2|).
// We take c = 8 (the usual small multiple of the backward error constants); the bound is then
// traceRoundOff() below. It grows with the condition numbers: for P1 = P2 with kappa = 1e6 the
// distance of a belief to itself is ~1e-5, not 1e-7 -- inherent to every eig(P1 P2) method.

/// \brief Bound on the round-off of one evaluation of tr((P1^1/2 P2 P1^1/2)^1/2) (see above).
double traceRoundOff(const MatrixXd &P1, const MatrixXd &P2)
{
    const double n = static_cast<double>(P1.rows());
    return 4.0 * n * n * kEps *
           std::sqrt(conditionNumber(P1) * conditionNumber(P2) * spectralNorm(P1) * spectralNorm(P2));
}

// ------------------------------------------------------------------------------------------------
// Metric axioms.

TEST(WassersteinMetricTest, DistanceToItselfIsZero)
{
    std::mt19937 gen(11);
    for (unsigned n : kDims)
        for (SpdKind kind : kKinds)
        {
            WorstCase worst, nearIsotropic;
            for (int trial = 0; trial < 200; ++trial)
            {
                const Belief a = randomBelief(gen, n, kind);
                // W2^2(a, a) = 2 tr P - 2 tr(...) is pure round-off: at most 2 traceRoundOff(P, P)
                // plus the rounding of the n-term sums (4 n eps tr P).
                const double d = w2(a, a);
                worst.add(d, std::sqrt(2.0 * traceRoundOff(a.P, a.P) + 4.0 * n * kEps * a.P.trace()),
                          caseName(n, trial, int(kind), int(kind)));
            }
            EXPECT_LE(worst.ratio(), 1.0) << worst.report();
            // Near-isotropic covariances (kappa <= 2) give the ~1e-7 sqrt(tr P) level.
            for (int trial = 0; trial < 50; ++trial)
            {
                MatrixXd P = randomSpd(gen, n, kind);
                const Eigen::SelfAdjointEigenSolver<MatrixXd> es(P);
                VectorXd ev = es.eigenvalues();
                for (Eigen::Index i = 0; i < ev.size(); ++i)
                    ev[i] = 1.0 + ev[i] / ev.maxCoeff();
                P = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
                P = 0.5 * (P + P.transpose()).eval();
                const Belief b{randomMean(gen, n), P};
                nearIsotropic.add(w2(b, b), 1e-7 * std::sqrt(P.trace()), caseName(n, trial, int(kind), int(kind)));
            }
            EXPECT_LE(nearIsotropic.ratio(), 1.0) << nearIsotropic.report();
        }
}

TEST(WassersteinMetricTest, SymmetricOnRandomPairs)
{
    std::mt19937 gen(12);
    for (unsigned n : kDims)
        for (SpdKind kind : kKinds)
        {
            WorstCase worst;
            for (int trial = 0; trial < 200; ++trial)
            {
                const Belief a = randomBelief(gen, n, kind), b = randomBelief(gen, n, kind);
                const double dab = w2(a, b), dba = w2(b, a);
                // W2(a,b) and W2(b,a) use different Cholesky factors: their squares differ by at most
                // the round-off of both traces (2 x 2 traceRoundOff) and of the sums.
                const double tol = 4.0 * traceRoundOff(a.P, b.P) + 8.0 * n * kEps * w2Scale(a.mean, a.P, b.mean, b.P);
                worst.add(std::abs(dab * dab - dba * dba), tol, caseName(n, trial, int(kind), int(kind)));
            }
            EXPECT_LE(worst.ratio(), 1.0) << worst.report();
        }
}

TEST(WassersteinMetricTest, TriangleInequalityOnRandomTriples)
{
    std::mt19937 gen(13);
    for (unsigned n : kDims)
        for (SpdKind kind : kKinds)
        {
            WorstCase worst;
            for (int trial = 0; trial < 300; ++trial)
            {
                // Mix kinds within a triple, and use small mean offsets so that the covariance part
                // of the metric dominates (otherwise the triangle inequality holds trivially).
                const Belief a{randomMean(gen, n, 0.1), randomSpd(gen, n, kind)};
                const Belief b{randomMean(gen, n, 0.1), randomSpd(gen, n, kKinds[trial % 3])};
                const Belief c{randomMean(gen, n, 0.1), randomSpd(gen, n, kKinds[(trial + 1) % 3])};
                const double ab = w2(a, b), bc = w2(b, c), ac = w2(a, c);
                const std::string where = caseName(n, trial, int(kind), trial % 3);
                // Violation relative to the right-hand side; tolerance 1e-9 relative.
                worst.add(std::max(0.0, ac - (ab + bc)), 1e-9 * (ab + bc), where);
                worst.add(std::max(0.0, ab - (ac + bc)), 1e-9 * (ac + bc), where);
                worst.add(std::max(0.0, bc - (ab + ac)), 1e-9 * (ab + ac), where);
            }
            EXPECT_LE(worst.ratio(), 1.0) << worst.report();
        }
}

/// The W2 geodesic (McCann interpolant) between N(m_a, P_a) and N(m_c, P_c) is
/// m_t = (1-t) m_a + t m_c, P_t = ((1-t) I + t T) P_a ((1-t) I + t T) with the optimal map
/// T = P_a^-1/2 (P_a^1/2 P_c P_a^1/2)^1/2 P_a^-1/2, and W2(a, b_t) = t W2(a, c),
/// W2(b_t, c) = (1 - t) W2(a, c): the triangle inequality is tight. This checks that the square
/// root is taken (the squared form the paper prints violates the triangle inequality there).
TEST(WassersteinMetricTest, TriangleInequalityIsTightOnGeodesics)
{
    std::mt19937 gen(14);
    std::uniform_real_distribution<double> unit(0.05, 0.95);
    for (unsigned n : kDims)
    {
        WorstCase worst;
        for (int trial = 0; trial < 100; ++trial)
        {
            const Belief a = randomBelief(gen, n, SpdKind::WellConditioned);
            const Belief c = randomBelief(gen, n, kKinds[trial % 2 == 0 ? 0 : 2]);
            const double t = unit(gen);
            const Eigen::SelfAdjointEigenSolver<MatrixXd> es(a.P);
            const MatrixXd S = es.operatorSqrt(), Sinv = es.operatorInverseSqrt();
            MatrixXd M = S * c.P * S;
            M = 0.5 * (M + M.transpose()).eval();
            MatrixXd T = Sinv * Eigen::SelfAdjointEigenSolver<MatrixXd>(M).operatorSqrt() * Sinv;
            T = 0.5 * (T + T.transpose()).eval();
            ASSERT_LT((T * a.P * T - c.P).norm(), 1e-10 * c.P.norm());
            const MatrixXd G = (1.0 - t) * MatrixXd::Identity(n, n) + t * T;
            Belief b{(1.0 - t) * a.mean + t * c.mean, G * a.P * G};
            b.P = 0.5 * (b.P + b.P.transpose()).eval();
            const double ab = w2(a, b), bc = w2(b, c), ac = w2(a, c);
            const std::string where = caseName(n, trial);
            worst.add(std::abs(ab - t * ac), 1e-9 * ac, where + " (a,b)");
            worst.add(std::abs(bc - (1.0 - t) * ac), 1e-9 * ac, where + " (b,c)");
            // Negative control: the squared distance is not a metric, d^2(a,c) exceeds
            // d^2(a,b) + d^2(b,c) by 2 t (1 - t) W2(a,c)^2 on a geodesic.
            EXPECT_GT(ac * ac, ab * ab + bc * bc + t * (1.0 - t) * ac * ac) << where;
        }
        EXPECT_LE(worst.ratio(), 1.0) << worst.report();
    }
}

TEST(WassersteinMetricTest, PositiveForDistinctBeliefs)
{
    std::mt19937 gen(15);
    for (unsigned n : kDims)
        for (SpdKind kind : kKinds)
        {
            WorstCase floorCase, boundCase, shiftCase;
            int zeroShift = 0;
            for (int trial = 0; trial < 100; ++trial)
            {
                const Belief a = randomBelief(gen, n, kind);
                // Same mean, different covariance; same covariance, different mean.
                const Belief b{a.mean, randomSpd(gen, n, kind)};
                Belief c = a;
                c.mean[trial % n] += 1e-3;
                const std::string where = caseName(n, trial, int(kind), int(kind));
                // Strictly above the round-off floor sqrt(2 traceRoundOff) that W2(a, a) may show:
                // the ratio floor / distance must stay below 1.
                const double dab = w2(a, b);
                floorCase.add(std::sqrt(2.0 * traceRoundOff(a.P, b.P)), dab, where);
                // Bures lower bound: tr((P1^1/2 P2 P1^1/2)^1/2) <= sqrt(tr P1 tr P2), so
                // W2^2 >= |dmu|^2 + (sqrt(tr P1) - sqrt(tr P2))^2.
                const double lower = std::pow(std::sqrt(a.P.trace()) - std::sqrt(b.P.trace()), 2);
                boundCase.add(std::max(0.0, lower - dab * dab), 2.0 * traceRoundOff(a.P, b.P) + 1e-15, where);
                // Mean shift 1e-3 with equal covariances: W2^2 = 1e-6 + round-off (DistanceToItself).
                const double d2 = w2(a, c) * w2(a, c);
                shiftCase.add(std::abs(d2 - 1e-6), 2.0 * traceRoundOff(a.P, a.P) + 4.0 * n * kEps * a.P.trace(), where);
                if (!(w2(a, c) > 0.0))
                    ++zeroShift;
            }
            EXPECT_EQ(zeroShift, 0) << "W2 = 0 for beliefs whose means differ by 1e-3, n=" << n << " kind "
                                    << int(kind);
            EXPECT_LE(floorCase.ratio(), 1.0) << floorCase.report();
            EXPECT_LE(boundCase.ratio(), 1.0) << boundCase.report();
            EXPECT_LE(shiftCase.ratio(), 1.0) << shiftCase.report();
        }
}

// ------------------------------------------------------------------------------------------------
// Agreement with the matrix-square-root reference (1e-9 relative, also for kappa = 1e6).

TEST(WassersteinMetricTest, TraceSqrtProductMatchesMatrixSquareRootReference)
{
    std::mt19937 gen(21);
    for (unsigned n : kDims)
        for (SpdKind k1 : kKinds)
            for (SpdKind k2 : kKinds)
            {
                WorstCase fastCase, generalCase;
                for (int trial = 0; trial < 100; ++trial)
                {
                    const MatrixXd P1 = randomSpd(gen, n, k1), P2 = randomSpd(gen, n, k2);
                    const double ref = referenceTraceSqrt(P1, P2);
                    ASSERT_TRUE(std::isfinite(ref));
                    const std::string where = caseName(n, trial, int(k1), int(k2));
                    fastCase.add(std::abs(WassersteinMetric::traceSqrtProduct(P1.data(), P2.data(), n) - ref),
                                 1e-9 * ref, where);
                    generalCase.add(std::abs(WassersteinMetric::traceSqrtProductGeneral(P1.data(), P2.data(), n) - ref),
                                    1e-9 * ref, where);
                }
                EXPECT_LE(fastCase.ratio(), 1.0) << "traceSqrtProduct: " << fastCase.report();
                EXPECT_LE(generalCase.ratio(), 1.0) << "traceSqrtProductGeneral: " << generalCase.report();
            }
}

TEST(WassersteinMetricTest, DistanceMatchesMatrixSquareRootReference)
{
    std::mt19937 gen(22);
    for (unsigned n : kDims)
        for (SpdKind k1 : kKinds)
            for (SpdKind k2 : kKinds)
            {
                WorstCase squared, plain;
                for (int trial = 0; trial < 100; ++trial)
                {
                    const Belief a = randomBelief(gen, n, k1), b = randomBelief(gen, n, k2);
                    const double ref2 = referenceW2Squared(a.mean, a.P, b.mean, b.P);
                    const double d = w2(a, b);
                    const std::string where = caseName(n, trial, int(k1), int(k2));
                    // W2^2 is a difference of terms of size S = |dmu|^2 + tr P1 + tr P2; a 1e-9
                    // relative error of the trace term (<= S / 2) is an error of at most 1e-9 S.
                    const double scale = w2Scale(a.mean, a.P, b.mean, b.P);
                    squared.add(std::abs(d * d - ref2), 1e-9 * scale, where);
                    // The distance itself to 1e-9 relative where cancellation does not dominate
                    // (W2^2 >= 1e-3 S holds for almost all random pairs).
                    if (ref2 > 1e-3 * scale)
                        plain.add(std::abs(d - std::sqrt(ref2)), 1e-9 * std::sqrt(ref2), where);
                }
                EXPECT_LE(squared.ratio(), 1.0) << "W2^2: " << squared.report();
                EXPECT_LE(plain.ratio(), 1.0) << "W2: " << plain.report();
            }
}

TEST(WassersteinMetricTest, ClosedFormsMatchGeneralPath)
{
    std::mt19937 gen(23);
    for (unsigned n : {2u, 3u})
        for (SpdKind k1 : kKinds)
            for (SpdKind k2 : kKinds)
            {
                WorstCase worst;
                for (int trial = 0; trial < 300; ++trial)
                {
                    const MatrixXd P1 = randomSpd(gen, n, k1), P2 = randomSpd(gen, n, k2);
                    const double general = WassersteinMetric::traceSqrtProductGeneral(P1.data(), P2.data(), n);
                    const double fast = WassersteinMetric::traceSqrtProduct(P1.data(), P2.data(), n);
                    worst.add(std::abs(fast - general), 1e-9 * general, caseName(n, trial, int(k1), int(k2)));
                }
                EXPECT_LE(worst.ratio(), 1.0) << worst.report();
            }
}

/// A minimal failing input for the n = 3 path: P1 = P2 = diag(1, 1e-3, 1e-6) (kappa = 1e6, the
/// ill-conditioned case of the brief), equal means. Exactly tr(...) = tr P = 1.001001, W2 = 0.
TEST(WassersteinMetricTest, ThreeByThreeIllConditionedSelfDistance)
{
    const MatrixXd P = Eigen::Vector3d(1.0, 1e-3, 1e-6).asDiagonal();
    const double mu[3] = {0.0, 0.0, 0.0};
    const double exact = 1.0 + 1e-3 + 1e-6;
    EXPECT_NEAR(WassersteinMetric::traceSqrtProductGeneral(P.data(), P.data(), 3), exact, 1e-9 * exact);
    EXPECT_NEAR(WassersteinMetric::traceSqrtProduct(P.data(), P.data(), 3), exact, 1e-9 * exact);
    // Round-off floor (see traceRoundOff): sqrt(2 * 4 * 9 eps * 1e6) ~ 1.3e-4 would be the
    // worst-case bound; the general path gives ~1e-8.
    EXPECT_LE(WassersteinMetric().distance(mu, P.data(), mu, P.data(), 3), std::sqrt(2.0 * traceRoundOff(P, P)));
}

TEST(WassersteinMetricTest, TwoByTwoClosedFormHandValue)
{
    // P1 = diag(1, 4), P2 = [[2, 1], [1, 2]]: P1 P2 = [[2, 1], [4, 8]], tr = 10, det = 12,
    // tr((P1^1/2 P2 P1^1/2)^1/2) = sqrt(10 + 2 sqrt(12)).
    const MatrixXd P1 = (Eigen::Matrix2d() << 1, 0, 0, 4).finished();
    const MatrixXd P2 = (Eigen::Matrix2d() << 2, 1, 1, 2).finished();
    const double expected = std::sqrt(10.0 + 2.0 * std::sqrt(12.0));
    EXPECT_NEAR(WassersteinMetric::traceSqrtProduct(P1.data(), P2.data(), 2), expected, 1e-14 * expected);
    EXPECT_NEAR(WassersteinMetric::traceSqrtProduct(P2.data(), P1.data(), 2), expected, 1e-14 * expected);
    EXPECT_NEAR(WassersteinMetric::traceSqrtProductGeneral(P1.data(), P2.data(), 2), expected, 1e-13 * expected);
}

// ------------------------------------------------------------------------------------------------
// Known values.

TEST(WassersteinMetricTest, CommutingDiagonalCovariancesKnownValue)
{
    std::mt19937 gen(31);
    std::uniform_real_distribution<double> var(0.01, 5.0);
    for (unsigned n : {1u, 2u, 3u, 4u, 5u, 6u})
        for (int trial = 0; trial < 100; ++trial)
        {
            const VectorXd m1 = randomMean(gen, n), m2 = randomMean(gen, n);
            VectorXd a(n), b(n);
            for (unsigned i = 0; i < n; ++i)
            {
                a[i] = var(gen);
                b[i] = var(gen);
            }
            // W2^2 = |dmu|^2 + sum_i (sqrt a_i - sqrt b_i)^2 for commuting covariances.
            const double expected2 = (m1 - m2).squaredNorm() + (a.cwiseSqrt() - b.cwiseSqrt()).squaredNorm();
            const MatrixXd A = a.asDiagonal(), B = b.asDiagonal();
            const double d = WassersteinMetric().distance(m1.data(), A.data(), m2.data(), B.data(), n);
            const double scale = w2Scale(m1, A, m2, B);
            EXPECT_NEAR(d * d, expected2, 1e-12 * scale) << "n=" << n << " trial " << trial;
            // The same in a common rotated eigenbasis (still commuting, no longer diagonal).
            const MatrixXd O = randomOrthogonal(gen, n);
            const MatrixXd Ar = O * A * O.transpose(), Br = O * B * O.transpose();
            const MatrixXd As = 0.5 * (Ar + Ar.transpose()), Bs = 0.5 * (Br + Br.transpose());
            const double dr = WassersteinMetric().distance(m1.data(), As.data(), m2.data(), Bs.data(), n);
            EXPECT_NEAR(dr * dr, expected2, 1e-12 * scale) << "n=" << n << " trial " << trial;
        }
}

TEST(WassersteinMetricTest, HandComputedValue)
{
    // mu1 = (0, 0), mu2 = (3, 4): |dmu|^2 = 25; P1 = diag(1, 4), P2 = diag(9, 16):
    // covariance part (1 - 3)^2 + (2 - 4)^2 = 8, W2 = sqrt(33).
    const double m1[2] = {0.0, 0.0}, m2[2] = {3.0, 4.0};
    const double P1[4] = {1.0, 0.0, 0.0, 4.0}, P2[4] = {9.0, 0.0, 0.0, 16.0};
    EXPECT_NEAR(WassersteinMetric().distance(m1, P1, m2, P2, 2), std::sqrt(33.0), 1e-14);
    EXPECT_NEAR(EuclideanMetric().distance(m1, P1, m2, P2, 2), 5.0, 1e-15);
}

// ------------------------------------------------------------------------------------------------
// Euclidean metric and the factory.

// ------------------------------------------------------------------------------------------------
// WassersteinQuery: the lower bounds that let nearest-neighbour searches skip exact W2.

TEST(WassersteinQueryTest, LowerBoundNeverExceedsW2)
{
    std::mt19937 gen(31);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (unsigned n : {2u, 3u, 4u, 5u, 6u})
        for (SpdKind k1 : kKinds)
            for (SpdKind k2 : kKinds)
            {
                WorstCase worst;
                for (int trial = 0; trial < 100; ++trial)
                {
                    const Belief a = randomBelief(gen, n, k1);
                    Belief b = randomBelief(gen, n, k2);
                    if (trial % 4 == 1) // near pairs, where the bound is tightest
                    {
                        b = a;
                        b.mean[0] += 1e-3;
                        b.P *= 1.0 + 1e-3 * unit(gen);
                    }
                    else if (trial % 4 == 2) // the same belief
                        b = a;
                    WassersteinQuery query;
                    query.prepare(a.mean.data(), a.P.data(), n);
                    const double ref = referenceW2Squared(a.mean, a.P, b.mean, b.P);
                    const double d = w2(a, b);
                    const std::string where = caseName(n, trial, int(k1), int(k2));
                    worst.add(std::max(0.0, query.lowerBoundSquared(b.mean.data(), b.P.data()) - ref),
                              1e-9 * w2Scale(a.mean, a.P, b.mean, b.P), where);
                    // Never claims that the computed distance exceeds itself.
                    EXPECT_FALSE(query.exceeds(b.mean.data(), b.P.data(), d)) << where;
                }
                EXPECT_LE(worst.ratio(), 1.0) << worst.report();
            }
}

TEST(WassersteinQueryTest, ExactForCommutingCovariancesAndPrunesFarBeliefs)
{
    // Diagonal P1, P2: the Cholesky factor diagonalizes F^T P2 F, so the bound is W2^2 itself.
    std::mt19937 gen(32);
    std::uniform_real_distribution<double> unit(0.1, 4.0);
    for (unsigned n : {3u, 6u})
        for (int trial = 0; trial < 50; ++trial)
        {
            VectorXd m1 = randomMean(gen, n), m2 = randomMean(gen, n);
            MatrixXd P1 = MatrixXd::Zero(n, n), P2 = MatrixXd::Zero(n, n);
            for (unsigned i = 0; i < n; ++i)
            {
                P1(i, i) = unit(gen);
                P2(i, i) = unit(gen);
            }
            WassersteinQuery query;
            query.prepare(m1.data(), P1.data(), n);
            const double ref = referenceW2Squared(m1, P1, m2, P2);
            EXPECT_NEAR(query.lowerBoundSquared(m2.data(), P2.data()), ref, 1e-12 * w2Scale(m1, P1, m2, P2));
            // So a bound slightly below the distance is certainly exceeded.
            EXPECT_TRUE(query.exceeds(m2.data(), P2.data(), 0.99 * std::sqrt(ref))) << n << " trial " << trial;
        }
}

TEST(WassersteinQueryTest, SingularQueryCovariance)
{
    // A zero query covariance (no Cholesky factor): W2^2 = |dmu|^2 + tr P2, bounded exactly.
    const unsigned n = 3;
    const VectorXd m1 = VectorXd::Zero(n), m2 = VectorXd::Ones(n);
    const MatrixXd P1 = MatrixXd::Zero(n, n);
    const MatrixXd P2 = 2.0 * MatrixXd::Identity(n, n);
    WassersteinQuery query;
    query.prepare(m1.data(), P1.data(), n);
    EXPECT_NEAR(query.lowerBoundSquared(m2.data(), P2.data()), 3.0 + 6.0, 1e-12);
    EXPECT_FALSE(query.exceeds(m2.data(), P2.data(), 3.0));
    EXPECT_TRUE(query.exceeds(m2.data(), P2.data(), 2.9));
    EXPECT_THROW(query.prepare(m1.data(), P1.data(), 0), std::invalid_argument);
}

TEST(BeliefMetricTest, EuclideanIgnoresCovariance)
{
    std::mt19937 gen(41);
    const EuclideanMetric metric;
    for (unsigned n : kDims)
        for (int trial = 0; trial < 50; ++trial)
        {
            const Belief a = randomBelief(gen, n, SpdKind::WellConditioned);
            const Belief b = randomBelief(gen, n, SpdKind::IllConditioned);
            const Belief c = randomBelief(gen, n, SpdKind::Correlated);
            const double expected = (a.mean - b.mean).norm();
            EXPECT_NEAR(metric.distance(a.mean.data(), a.P.data(), b.mean.data(), b.P.data(), n), expected,
                        1e-14 * expected);
            // Swapping in other covariances changes nothing.
            EXPECT_EQ(metric.distance(a.mean.data(), c.P.data(), b.mean.data(), a.P.data(), n),
                      metric.distance(a.mean.data(), a.P.data(), b.mean.data(), b.P.data(), n));
            // Same mean, different covariance: distance 0 (a pseudometric).
            EXPECT_EQ(metric.distance(a.mean.data(), a.P.data(), a.mean.data(), c.P.data(), n), 0.0);
        }
}

TEST(BeliefMetricTest, MakeMetricNames)
{
    const auto w = makeMetric("wasserstein");
    const auto w2 = makeMetric("w2");
    const auto e = makeMetric("euclidean");
    const auto l2 = makeMetric("l2");
    ASSERT_TRUE(w && w2 && e && l2);
    EXPECT_EQ(w->name(), "wasserstein");
    EXPECT_EQ(w2->name(), "wasserstein");
    EXPECT_EQ(e->name(), "euclidean");
    EXPECT_EQ(l2->name(), "euclidean");
    EXPECT_NE(dynamic_cast<const WassersteinMetric *>(w.get()), nullptr);
    EXPECT_NE(dynamic_cast<const WassersteinMetric *>(w2.get()), nullptr);
    EXPECT_NE(dynamic_cast<const EuclideanMetric *>(e.get()), nullptr);
    EXPECT_NE(dynamic_cast<const EuclideanMetric *>(l2.get()), nullptr);
}

TEST(BeliefMetricTest, MakeMetricUnknownNameThrows)
{
    EXPECT_THROW(makeMetric("manhattan"), std::invalid_argument);
    EXPECT_THROW(makeMetric(""), std::invalid_argument);
    EXPECT_THROW(makeMetric("wasserstein2"), std::invalid_argument);
    try
    {
        makeMetric("hellinger");
        FAIL() << "no exception";
    }
    catch (const std::invalid_argument &e)
    {
        // The message names the bad value.
        EXPECT_NE(std::string(e.what()).find("hellinger"), std::string::npos) << e.what();
    }
}
TEST(BeliefMetricTest, RegistryNamesAndAliasesBuildTheirMetric)
{
    EXPECT_EQ(metricRegistry().front().name, "wasserstein") << "the default of planner.metric";
    for (const MetricInfo &info : metricRegistry())
    {
        EXPECT_FALSE(info.description.empty()) << info.name;
        EXPECT_EQ(makeMetric(info.name)->name(), info.name);
        EXPECT_EQ(canonicalMetricName(info.name), info.name);
        for (const std::string &alias : info.aliases)
        {
            EXPECT_EQ(makeMetric(alias)->name(), info.name) << alias;
            EXPECT_EQ(canonicalMetricName(alias), info.name) << alias;
        }
    }
    EXPECT_EQ(canonicalMetricName("hellinger"), "");
    EXPECT_EQ(metricNamesAndAliases(), (std::vector<std::string>{"wasserstein", "w2", "euclidean", "l2"}));
}
} // namespace
