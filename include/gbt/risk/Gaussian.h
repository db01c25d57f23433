/// \file Gaussian.h
/// \brief Standard normal CDF and quantiles used by the chance constraints.
#pragma once

namespace gbt::risk
{
/// \brief Phi(t) = P(N(0,1) <= t), accurate in both tails (erfc).
double normalCdf(double t);
/// \brief Phi^-1(p) for p in (0, 1), via Boost.Math's erf_inv.
/// \throws std::domain_error outside (0, 1) or if the quantile is not finite.
double normalQuantile(double p);
/// \brief sqrt(2) erf^-1(x) for x in (-1, 1) (Boost.Math), as in Blackmore et al.
double sqrt2ErfInv(double x);
/// \brief Quantile of the chi-square distribution with \a dof degrees of freedom (Boost.Math).
double chiSquareQuantile(unsigned dof, double p);
} // namespace gbt::risk
