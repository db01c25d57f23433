// Boost.Math's erf_inv and chi-square quantile return NaN when compiled with -frounding-math
// at -O2 -DNDEBUG (docs/dependencies.md: CGAL adds that flag). These values are checked in the
// build type the suite is built with, which is Release by default (see .ci/run).
#include "gbt/risk/Gaussian.h"

#include <cmath>
#include <gtest/gtest.h>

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
} // namespace gbt::risk
