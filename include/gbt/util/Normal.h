/// \file Normal.h
/// \brief The standard normal CDF, below every module that evaluates Gaussian tails (model, risk,
/// planning); the quantiles and the bivariate bounds stay in risk/Gaussian.h.
#pragma once

namespace gbt::util
{
/// \brief Phi(t) = P(N(0,1) <= t), accurate in both tails (erfc).
double normalCdf(double t);
} // namespace gbt::util
