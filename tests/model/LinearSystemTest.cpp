/// \file LinearSystemTest.cpp
/// \brief Tests of the linear system presets, the discrete LQR (checked against an independently
/// solved Lyapunov equation and the Riccati residual) and LinearSystem::validate().
#include "gbt/model/LinearSystem.h"

#include <gtest/gtest.h>

#include "support/Random.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using Eigen::MatrixXd;
using Eigen::VectorXd;
using gbt::model::dlqr;
using gbt::model::isSymmetricPositiveDefinite;
using gbt::model::LinearSystem;

/// \brief The cost-to-go X of the gain K: the solution of the discrete Lyapunov equation
/// X = F^T X F + Qw + K^T Rw K with F = A - B K, solved through the Kronecker form
/// (I - F^T (x) F^T) vec(X) = vec(Qw + K^T Rw K) (vec(F^T X F) = (F^T (x) F^T) vec(X)).
MatrixXd lyapunovCost(const MatrixXd &A, const MatrixXd &B, const MatrixXd &K, const MatrixXd &Qw, const MatrixXd &Rw)
{
    const Eigen::Index n = A.rows();
    const MatrixXd F = A - B * K;
    const MatrixXd Ft = F.transpose();
    MatrixXd kron(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
            kron.block(i * n, j * n, n, n) = Ft(i, j) * Ft;
    const MatrixXd rhs = Qw + K.transpose() * Rw * K;
    const VectorXd x =
        (MatrixXd::Identity(n * n, n * n) - kron).partialPivLu().solve(Eigen::Map<const VectorXd>(rhs.data(), n * n));
    MatrixXd X = Eigen::Map<const MatrixXd>(x.data(), n, n);
    return 0.5 * (X + X.transpose());
}

/// \brief Relative residuals of the DARE X = A^T X A - A^T X B (Rw + B^T X B)^-1 B^T X A + Qw and
/// of the gain equation K = (Rw + B^T X B)^-1 B^T X A, with X the cost-to-go of K.
std::pair<double, double> riccatiResiduals(const MatrixXd &A, const MatrixXd &B, const MatrixXd &K, const MatrixXd &Qw,
                                           const MatrixXd &Rw)
{
    const MatrixXd X = lyapunovCost(A, B, K, Qw, Rw);
    const MatrixXd S = Rw + B.transpose() * X * B;
    const MatrixXd G = S.ldlt().solve(B.transpose() * X * A);
    const MatrixXd dare = A.transpose() * X * A - A.transpose() * X * B * G + Qw - X;
    return {dare.cwiseAbs().maxCoeff() / X.cwiseAbs().maxCoeff(),
            (K - G).cwiseAbs().maxCoeff() / G.cwiseAbs().maxCoeff()};
}

MatrixXd randomSpd(std::mt19937 &gen, unsigned n, double lo, double hi)
{
    return gbt::test::randomSpdUniform(gen, n, lo, hi);
}

LinearSystem validSingleIntegrator()
{
    return gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), 7.0 * MatrixXd::Identity(2, 2));
}

/// \brief Expects validate() to throw std::invalid_argument whose message contains \a word.
void expectInvalid(const LinearSystem &s, const std::string &word, const std::string &what)
{
    try
    {
        s.validate();
        ADD_FAILURE() << what << ": validate() accepted it";
    }
    catch (const std::invalid_argument &e)
    {
        EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
            << what << ": message '" << e.what() << "' does not name " << word;
    }
    catch (const std::exception &e)
    {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}

// ------------------------------------------------------------------------------------------------
// Presets.

TEST(LinearSystemTest, SingleIntegratorPreset)
{
    for (unsigned d : {2u, 3u})
    {
        const double dt = 0.05, k = 12.0;
        const MatrixXd Q = 0.01 * MatrixXd::Identity(d, d);
        const LinearSystem s = gbt::model::singleIntegrator(d, dt, Q, k * MatrixXd::Identity(d, d));
        EXPECT_EQ(s.model, "single_integrator");
        EXPECT_EQ(s.workspaceDim, d);
        EXPECT_EQ(s.stateDim(), d);
        EXPECT_EQ(s.controlDim(), d);
        EXPECT_EQ(s.measurementDim(), d);
        EXPECT_EQ(s.A, MatrixXd::Identity(d, d));
        EXPECT_EQ(s.B, dt * MatrixXd::Identity(d, d));
        EXPECT_EQ(s.C, MatrixXd::Identity(d, d));
        EXPECT_EQ(s.Q, Q);
        EXPECT_DOUBLE_EQ(s.dt, dt);
        // A - B K = (1 - k dt) I.
        EXPECT_LT(((s.A - s.B * s.K) - (1.0 - k * dt) * MatrixXd::Identity(d, d)).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_NEAR(s.closedLoopSpectralRadius(), std::abs(1.0 - k * dt), 1e-14);
        EXPECT_NO_THROW(s.validate());
    }
}

TEST(LinearSystemTest, DoubleIntegratorPresetShapes)
{
    std::mt19937 gen(701);
    for (unsigned d : {2u, 3u})
    {
        const double dt = 0.2;
        const unsigned n = 2 * d;
        const MatrixXd Q = randomSpd(gen, n, 0.001, 0.01);
        const MatrixXd W = MatrixXd::Identity(n, n), Rw = 0.5 * MatrixXd::Identity(d, d);
        const LinearSystem s = gbt::model::doubleIntegrator(d, dt, Q, W, Rw);
        EXPECT_EQ(s.model, "double_integrator");
        EXPECT_EQ(s.workspaceDim, d);
        ASSERT_EQ(s.stateDim(), n);
        ASSERT_EQ(s.controlDim(), d);
        ASSERT_EQ(s.measurementDim(), d);
        const MatrixXd I = MatrixXd::Identity(d, d), Z = MatrixXd::Zero(d, d);
        MatrixXd A(n, n), B(n, d), C(d, n);
        A << I, dt * I, Z, I;
        B << 0.5 * dt * dt * I, dt * I;
        C << I, Z;
        EXPECT_EQ(s.A, A) << "A = [I dt I; 0 I]";
        EXPECT_EQ(s.B, B) << "B = [dt^2/2 I; dt I]";
        EXPECT_EQ(s.C, C) << "C = [I 0]";
        EXPECT_EQ(s.Q, Q);
        ASSERT_EQ(s.K.rows(), d);
        ASSERT_EQ(s.K.cols(), n);
        EXPECT_LT(s.closedLoopSpectralRadius(), 1.0);
        EXPECT_NO_THROW(s.validate());
        // Isotropic weights: the gain acts on each axis alike, K = [k_p I, k_v I].
        EXPECT_LT((s.K.leftCols(d) - s.K(0, 0) * I).cwiseAbs().maxCoeff(), 1e-9 * std::abs(s.K(0, 0)));
        EXPECT_LT((s.K.rightCols(d) - s.K(0, d) * I).cwiseAbs().maxCoeff(), 1e-9 * std::abs(s.K(0, d)));
        EXPECT_GT(s.K(0, 0), 0.0);
        EXPECT_GT(s.K(0, d), 0.0);
        // Wrong weight shapes.
        EXPECT_THROW(gbt::model::doubleIntegrator(d, dt, Q, MatrixXd::Identity(d, d), Rw), std::invalid_argument);
        EXPECT_THROW(gbt::model::doubleIntegrator(d, dt, Q, W, MatrixXd::Identity(n, n)), std::invalid_argument);
    }
}

// ------------------------------------------------------------------------------------------------
// Discrete LQR.

TEST(LinearSystemTest, DlqrScalarClosedForm)
{
    // A = B = Qw = Rw = 1: X = X - X^2 / (1 + X) + 1, i.e. X^2 - X - 1 = 0, X = golden ratio phi,
    // K = X / (1 + X) = 1 / phi = (sqrt 5 - 1) / 2.
    const MatrixXd one = MatrixXd::Ones(1, 1);
    const MatrixXd K = dlqr(one, one, one, one);
    ASSERT_EQ(K.rows(), 1);
    ASSERT_EQ(K.cols(), 1);
    EXPECT_NEAR(K(0, 0), (std::sqrt(5.0) - 1.0) / 2.0, 1e-10);
}

TEST(LinearSystemTest, DlqrStabilisesAndSolvesRiccati)
{
    std::mt19937 gen(702);
    struct Case
    {
        std::string name;
        MatrixXd A, B, Qw, Rw;
    };
    std::vector<Case> cases;
    for (unsigned d : {2u, 3u})
        for (double dt : {0.05, 0.1, 0.5})
        {
            const unsigned n = 2 * d;
            const LinearSystem s = gbt::model::doubleIntegrator(d, dt, 0.01 * MatrixXd::Identity(n, n),
                                                                MatrixXd::Identity(n, n), MatrixXd::Identity(d, d));
            cases.push_back({"double_integrator d=" + std::to_string(d) + " dt=" + std::to_string(dt), s.A, s.B,
                             randomSpd(gen, n, 0.1, 10.0), randomSpd(gen, d, 0.01, 1.0)});
        }
    // Random open-loop unstable systems (eigenvalues of A up to ~1.5) with full-rank B.
    std::normal_distribution<double> normal(0.0, 1.0);
    for (unsigned n : {2u, 3u, 4u, 6u})
    {
        MatrixXd A(n, n), B(n, 2);
        for (unsigned i = 0; i < n; ++i)
        {
            for (unsigned j = 0; j < n; ++j)
                A(i, j) = (i == j ? 1.0 : 0.0) + 0.3 * normal(gen);
            for (unsigned j = 0; j < 2; ++j)
                B(i, j) = normal(gen);
        }
        cases.push_back(
            {"random n=" + std::to_string(n), A, B, randomSpd(gen, n, 0.1, 2.0), randomSpd(gen, 2, 0.1, 2.0)});
    }
    for (const Case &c : cases)
    {
        const MatrixXd K = dlqr(c.A, c.B, c.Qw, c.Rw);
        ASSERT_EQ(K.rows(), c.B.cols()) << c.name;
        ASSERT_EQ(K.cols(), c.A.rows()) << c.name;
        const MatrixXd F = c.A - c.B * K;
        EXPECT_LT(F.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << c.name;
        const auto [dare, gain] = riccatiResiduals(c.A, c.B, K, c.Qw, c.Rw);
        EXPECT_LT(dare, 1e-8) << c.name;
        EXPECT_LT(gain, 1e-8) << c.name;
        // The cost-to-go is SPD (Qw > 0).
        EXPECT_TRUE(isSymmetricPositiveDefinite(lyapunovCost(c.A, c.B, K, c.Qw, c.Rw))) << c.name;
    }
}

TEST(LinearSystemTest, DlqrRejectsBadInput)
{
    const MatrixXd A = MatrixXd::Identity(2, 2), B = MatrixXd::Identity(2, 2);
    const MatrixXd I = MatrixXd::Identity(2, 2);
    MatrixXd indefinite(2, 2);
    indefinite << 1.0, 0.0, 0.0, -1.0;
    EXPECT_THROW(dlqr(A, B, I, indefinite), std::invalid_argument) << "Rw not SPD";
    EXPECT_THROW(dlqr(A, B, I, MatrixXd::Zero(2, 2)), std::invalid_argument) << "Rw singular";
    EXPECT_THROW(dlqr(A, B, indefinite, I), std::invalid_argument) << "Qw indefinite";
    // Qw = 0 is allowed (PSD).
    EXPECT_NO_THROW(dlqr(A, B, MatrixXd::Zero(2, 2), I));
    // Not stabilisable: an unstable mode that B cannot reach.
    MatrixXd Au(2, 2);
    Au << 2.0, 0.0, 0.0, 0.5;
    MatrixXd Bu(2, 1);
    Bu << 0.0, 1.0;
    EXPECT_THROW(dlqr(Au, Bu, I, MatrixXd::Identity(1, 1)), std::runtime_error);
}

// ------------------------------------------------------------------------------------------------
// validate().

TEST(LinearSystemTest, ValidateAcceptsValidSystems)
{
    EXPECT_NO_THROW(validSingleIntegrator().validate());
    // k dt just inside (0, 2).
    EXPECT_NO_THROW(
        gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), 19.9 * MatrixXd::Identity(2, 2))
            .validate());
    EXPECT_NO_THROW(
        gbt::model::singleIntegrator(3, 0.1, 0.04 * MatrixXd::Identity(3, 3), 0.1 * MatrixXd::Identity(3, 3))
            .validate());
}

TEST(LinearSystemTest, ValidateRejectsNonSpdQ)
{
    LinearSystem s = validSingleIntegrator();
    s.Q << 0.04, 0.0, 0.0, -0.01;
    expectInvalid(s, "Q", "negative eigenvalue");
    s.Q << 0.04, 0.05, 0.05, 0.04;
    expectInvalid(s, "Q", "indefinite with positive diagonal");
    s.Q << 0.04, 0.01, 0.0, 0.04;
    expectInvalid(s, "Q", "asymmetric");
    s.Q.setZero();
    expectInvalid(s, "Q", "zero");
    s.Q << 1.0, 1.0, 1.0, 1.0;
    expectInvalid(s, "Q", "singular PSD");
}

TEST(LinearSystemTest, ValidateRejectsWrongShapes)
{
    {
        LinearSystem s = validSingleIntegrator();
        s.A = MatrixXd::Identity(2, 3);
        expectInvalid(s, "A", "non-square A");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.A.resize(0, 0);
        expectInvalid(s, "A", "empty A");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.B = 0.1 * MatrixXd::Identity(3, 2);
        expectInvalid(s, "B", "B with 3 rows for n = 2");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.B.resize(2, 0);
        expectInvalid(s, "B", "B without columns");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.C = MatrixXd::Identity(2, 3);
        expectInvalid(s, "C", "C with 3 columns for n = 2");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.C.resize(0, 2);
        expectInvalid(s, "C", "C without rows");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.Q = 0.04 * MatrixXd::Identity(3, 3);
        expectInvalid(s, "Q", "3x3 Q for n = 2");
    }
    {
        LinearSystem s = validSingleIntegrator();
        s.K = MatrixXd::Identity(2, 3);
        expectInvalid(s, "K", "2x3 K for m = n = 2");
    }
    {
        // K must be m x n: a 1-input system given an n x m gain.
        LinearSystem s = validSingleIntegrator();
        s.B = MatrixXd::Zero(2, 1);
        s.B << 0.0, 0.1;
        s.K = MatrixXd::Ones(2, 1);
        expectInvalid(s, "K", "K of shape n x m");
    }
}

TEST(LinearSystemTest, ValidateRejectsNonFiniteValues)
{
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (double bad : {nan, inf})
    {
        for (const char *which : {"A", "B", "C", "Q", "K"})
        {
            LinearSystem s = validSingleIntegrator();
            MatrixXd &M = std::string(which) == "A"   ? s.A
                          : std::string(which) == "B" ? s.B
                          : std::string(which) == "C" ? s.C
                          : std::string(which) == "Q" ? s.Q
                                                      : s.K;
            M(1, 0) = bad;
            if (std::string(which) == "Q")
                M(0, 1) = bad; // keep it "symmetric"
            expectInvalid(s, which, std::string(which) + " with a non-finite entry");
        }
        LinearSystem s = validSingleIntegrator();
        s.dt = bad;
        expectInvalid(s, "dt", "non-finite dt");
    }
}

TEST(LinearSystemTest, ValidateRejectsUnstableGainAndBadScalars)
{
    // k dt = 2.5: A - B K = -1.5 I.
    const LinearSystem unstable =
        gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), 25.0 * MatrixXd::Identity(2, 2));
    EXPECT_NEAR(unstable.closedLoopSpectralRadius(), 1.5, 1e-12);
    expectInvalid(unstable, "stable", "k dt = 2.5");
    // k dt = 2 exactly (spectral radius 1) and k = 0 (open loop, radius 1) are not stable.
    expectInvalid(
        gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), 20.0 * MatrixXd::Identity(2, 2)),
        "stable", "k dt = 2");
    expectInvalid(gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2)), "stable",
                  "k = 0");
    // Negative gain.
    expectInvalid(
        gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), -1.0 * MatrixXd::Identity(2, 2)),
        "stable", "k < 0");
    // A gain unstable on one axis only.
    MatrixXd K(2, 2);
    K << 7.0, 0.0, 0.0, 25.0;
    expectInvalid(gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), K), "stable", "one axis");
    // Complex closed-loop eigenvalues of modulus > 1: F = [[0.9, 0.6], [-0.6, 0.9]] has |lambda| = 1.08.
    LinearSystem rot = validSingleIntegrator();
    rot.A = (MatrixXd(2, 2) << 0.9, 0.6, -0.6, 0.9).finished();
    rot.K.setZero();
    EXPECT_NEAR(rot.closedLoopSpectralRadius(), std::sqrt(0.81 + 0.36), 1e-12);
    expectInvalid(rot, "stable", "complex eigenvalues outside the unit circle");

    for (double dt : {0.0, -0.1})
    {
        LinearSystem s = validSingleIntegrator();
        s.dt = dt;
        expectInvalid(s, "dt", "dt <= 0");
    }
    for (unsigned d : {0u, 1u, 4u})
    {
        LinearSystem s = validSingleIntegrator();
        s.workspaceDim = d;
        expectInvalid(s, "workspace", "workspace dimension " + std::to_string(d));
    }
    {
        // d = 3 > n = 2.
        LinearSystem s = validSingleIntegrator();
        s.workspaceDim = 3;
        expectInvalid(s, "workspace", "workspace dimension above n");
    }
}

TEST(LinearSystemTest, IsSymmetricPositiveDefinite)
{
    EXPECT_TRUE(isSymmetricPositiveDefinite(MatrixXd::Identity(3, 3)));
    EXPECT_TRUE(isSymmetricPositiveDefinite((MatrixXd(2, 2) << 2.0, 1.0, 1.0, 2.0).finished()));
    EXPECT_FALSE(isSymmetricPositiveDefinite((MatrixXd(2, 2) << 1.0, 2.0, 2.0, 1.0).finished()));
    EXPECT_FALSE(isSymmetricPositiveDefinite((MatrixXd(2, 2) << 2.0, 1.0, 0.0, 2.0).finished()));
    EXPECT_FALSE(isSymmetricPositiveDefinite(MatrixXd::Zero(2, 2)));
    EXPECT_FALSE(isSymmetricPositiveDefinite(MatrixXd::Identity(2, 3)));
    EXPECT_FALSE(isSymmetricPositiveDefinite(MatrixXd(0, 0)));
    MatrixXd nan = MatrixXd::Identity(2, 2);
    nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(isSymmetricPositiveDefinite(nan));
    // Symmetric to a relative 1e-9 is accepted (round-off from upstream arithmetic).
    MatrixXd almost(2, 2);
    almost << 2.0, 1.0, 1.0 + 1e-12, 2.0;
    EXPECT_TRUE(isSymmetricPositiveDefinite(almost));
}
} // namespace
