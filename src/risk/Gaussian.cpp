#include "gbt/risk/Gaussian.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gbt::risk
{
double normalCdf(double t)
{
    return 0.5 * std::erfc(-t * M_SQRT1_2);
}

double sqrt2ErfInv(double x)
{
    if (!(x > -1.0 && x < 1.0))
        throw std::domain_error("erf_inv argument " + std::to_string(x) + " outside (-1, 1)");
    const double v = M_SQRT2 * boost::math::erf_inv(x);
    // A NaN here means Boost.Math was compiled with -frounding-math (docs/dependencies.md).
    if (!std::isfinite(v))
        throw std::domain_error("erf_inv returned a non-finite value: is Boost.Math built with -frounding-math?");
    return v;
}

double normalQuantile(double p)
{
    if (!(p > 0.0 && p < 1.0))
        throw std::domain_error("normal quantile probability " + std::to_string(p) + " outside (0, 1)");
    return sqrt2ErfInv(2.0 * p - 1.0);
}

double chiSquareQuantile(unsigned dof, double p)
{
    if (dof == 0 || !(p > 0.0 && p < 1.0))
        throw std::domain_error("chi-square quantile needs dof > 0 and p in (0, 1)");
    const double v = boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
    if (!std::isfinite(v))
        throw std::domain_error("chi-square quantile returned a non-finite value");
    return v;
}
} // namespace gbt::risk
