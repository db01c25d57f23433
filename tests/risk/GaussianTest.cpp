// Boost.Math's erf_inv and chi-square quantile return NaN when compiled with -frounding-math
// at -O2 -DNDEBUG (docs/dependencies.md: CGAL adds that flag). These values are checked in the
// build type the suite is built with, which is Release by default (see .ci/run).
#include "gbt/risk/Gaussian.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>

namespace gbt::risk
{
TEST(GaussianTest, ErfInvHasReferenceValues)
{
    // erf^-1(0.5) = 0.4769362762044699 (Abramowitz and Stegun tables).
    EXPECT_NEAR(sqrt2ErfInv(0.5) / std::sqrt(2.0), 0.4769362762044699, 1e-14);
    EXPECT_NEAR(sqrt2ErfInv(0.0), 0.0, 1e-15);
    EXPECT_NEAR(sqrt2ErfInv(-0.5), -sqrt2ErfInv(0.5), 1e-15);
    // Blackmore's threshold for Delta = 0.05, N = 2: sqrt(2) erfinv(0.95) = Phi^-1(0.975).
    EXPECT_NEAR(sqrt2ErfInv(1.0 - 2.0 * 0.05 / 2.0), 1.959963984540054, 1e-12);
}

TEST(GaussianTest, NormalQuantileInvertsCdf)
{
    EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-12);
    EXPECT_NEAR(normalQuantile(1e-6), -4.753424308822899, 1e-9);
    for (double p : {1e-12, 1e-6, 0.01, 0.3, 0.5, 0.9, 0.999999})
        EXPECT_NEAR(normalCdf(normalQuantile(p)), p, 1e-12 * std::max(1.0, p / 1e-3)) << p;
}

TEST(GaussianTest, CdfIsAccurateInTails)
{
    EXPECT_NEAR(normalCdf(0.0), 0.5, 1e-16);
    // Phi(-10) = 7.619853024160527e-24: erfc keeps relative accuracy far in the tail.
    EXPECT_NEAR(normalCdf(-10.0) / 7.619853024160527e-24, 1.0, 1e-12);
    EXPECT_NEAR(normalCdf(1.959963984540054), 0.975, 1e-15);
}

TEST(GaussianTest, ChiSquareQuantileHasReferenceValues)
{
    EXPECT_NEAR(chiSquareQuantile(2, 0.95), 5.991464547107979, 1e-10);
    EXPECT_NEAR(chiSquareQuantile(3, 0.99), 11.34486673014437, 1e-9);
    EXPECT_TRUE(std::isfinite(chiSquareQuantile(6, 0.999)));
}

TEST(GaussianTest, RejectsOutOfDomain)
{
    EXPECT_THROW(normalQuantile(0.0), std::domain_error);
    EXPECT_THROW(normalQuantile(1.0), std::domain_error);
    EXPECT_THROW(sqrt2ErfInv(1.0), std::domain_error);
    EXPECT_THROW(chiSquareQuantile(0, 0.5), std::domain_error);
}

namespace
{
/// P(Z1 <= h or Z2 <= k) by quadrature: Phi(h) + integral over s > h of phi(s) Phi((k - rho s) / sqrt(1 - rho^2)),
/// composite Simpson on [h, h + 20] with 200 000 intervals of 1e-4 (the integrand is smooth, its
/// steepest part, of width sqrt(1 - rho^2) >= 0.014 here, spans over 100 intervals; the tail beyond
/// h + 20 is below 1e-30 Phi(h) for the h used).
double unionByQuadrature(double h, double k, double rho)
{
    const double s = std::sqrt(1.0 - rho * rho);
    const auto f = [&](double x)
    { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI) * normalCdf((k - rho * x) / s); };
    const int n = 200000;
    const double a = h, b = h + 20.0, step = (b - a) / n;
    double sum = f(a) + f(b);
    for (int i = 1; i < n; ++i)
        sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * step);
    return normalCdf(h) + sum * step / 3.0;
}
} // namespace

TEST(GaussianTest, NormalUnionBoundMatchesQuadratureAndNeverFallsBelowIt)
{
    // Margins of both signs and the correlations of consecutive steps (near 1), of independent
    // ends (0) and of anti-correlated ends.
    for (double h : {-6.0, -3.5, -2.0, -0.7, 0.3, 1.5})
        for (double k : {-5.0, -3.0, -1.2, -0.1, 0.8})
            for (double rho : {-0.9, -0.3, 0.0, 0.5, 0.9, 0.99, 0.9999})
            {
                const double exact = unionByQuadrature(h, k, rho);
                const double bound = normalUnionBound(h, k, rho);
                // Sound: never below the quadrature (to its own accuracy, far below 1e-12 relative).
                EXPECT_GE(bound, exact * (1.0 - 1e-10)) << h << " " << k << " " << rho;
                // Tight: within 1e-9 relative of it, wherever the union bound is below 1 (beyond, the
                // union bound itself is returned: such a step is unsafe under any budget below 1/2).
                if (normalCdf(h) + normalCdf(k) < 1.0)
                    EXPECT_NEAR(bound, exact, 1e-9 * exact + 1e-15) << h << " " << k << " " << rho;
                EXPECT_GE(bound, std::max(normalCdf(h), normalCdf(k)));
                EXPECT_LE(bound, std::min(1.0, normalCdf(h) + normalCdf(k)));
            }
}

TEST(GaussianTest, NormalUnionBoundLimits)
{
    // Perfectly correlated equal ends: the union is one event, but rho = 1 returns the union bound.
    EXPECT_DOUBLE_EQ(normalUnionBound(-2.0, -2.0, 1.0), 2.0 * normalCdf(-2.0));
    // Independent ends: Phi(h) + Phi(k) - Phi(h) Phi(k).
    const double p = normalCdf(-2.0), q = normalCdf(-3.0);
    EXPECT_NEAR(normalUnionBound(-2.0, -3.0, 0.0), p + q - p * q, 2e-12 * (p + q));
    // Highly correlated consecutive ends: close to the larger end's probability, not the sum.
    EXPECT_LT(normalUnionBound(-3.0, -3.0, 0.999), 1.2 * normalCdf(-3.0));
    // Infinite and NaN arguments fall back to the interval's ends.
    EXPECT_DOUBLE_EQ(normalUnionBound(-std::numeric_limits<double>::infinity(), -2.0, 0.5), normalCdf(-2.0));
    EXPECT_DOUBLE_EQ(normalUnionBound(-2.0, -2.0, std::nan("")), 2.0 * normalCdf(-2.0));
    EXPECT_DOUBLE_EQ(normalUnionBound(0.0, -2.0, 0.5), 0.5 + normalCdf(-2.0));
}
} // namespace gbt::risk
