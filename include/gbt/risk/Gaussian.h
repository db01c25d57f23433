/// \file Gaussian.h
/// \brief Standard normal CDF and quantiles used by the chance constraints.
#pragma once

#include "gbt/util/Normal.h"

namespace gbt::risk
{
/// \brief Phi(t) = P(N(0,1) <= t): util::normalCdf, which lives in util so that model can use it.
using util::normalCdf;
/// \brief Phi^-1(p) for p in (0, 1), via Boost.Math's erf_inv.
/// \throws std::domain_error outside (0, 1) or if the quantile is not finite.
double normalQuantile(double p);
/// \brief sqrt(2) erf^-1(x) for x in (-1, 1) (Boost.Math), as in Blackmore et al.
double sqrt2ErfInv(double x);
/// \brief An upper bound on P(Z1 <= t1 or Z2 <= t2) for standard normals Z1, Z2 of correlation
/// \a rho: Phi(t1) + Phi(t2) - Phi2(t1, t2; rho), the bivariate normal CDF Phi2 from Owen's T
/// function (Boost.Math), with a relative margin of 1e-12 for round-off and clamped to the interval
/// [max(Phi(t1), Phi(t2)), min(1, Phi(t1) + Phi(t2))] that always holds (the right end is the union
/// bound, returned where the Owen's T form does not apply: rho within 1e-12 of +-1, t1 or t2 zero or
/// not finite, or rho NaN). docs/math.md, "Between time steps".
double normalUnionBound(double t1, double t2, double rho);
/// \brief Quantile of the chi-square distribution with \a dof degrees of freedom (Boost.Math).
double chiSquareQuantile(unsigned dof, double p);
} // namespace gbt::risk
