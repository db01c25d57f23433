#include "gbt/risk/Gaussian.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/owens_t.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gbt::risk
{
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

double normalUnionBound(double t1, double t2, double rho)
{
    const double p1 = normalCdf(t1), p2 = normalCdf(t2);
    const double lower = std::max(p1, p2), upper = std::min(1.0, p1 + p2);
    // Owen (1956): for h, k != 0 and |rho| < 1, with s = sqrt(1 - rho^2),
    // Phi2(h, k; rho) = Phi(h) / 2 + Phi(k) / 2 - T(h, (k - rho h) / (h s)) - T(k, (h - rho k) / (k s)) - beta,
    // beta = 1/2 if h k < 0 and 0 if h k > 0. Where the union is not small (an end beyond its face
    // with probability >= 1/2) the union bound is as good as any answer a chance constraint needs.
    if (!(std::abs(rho) < 1.0 - 1e-12) || t1 == 0.0 || t2 == 0.0 || !std::isfinite(t1) || !std::isfinite(t2) ||
        !(upper < 1.0))
        return upper;
    const double s = std::sqrt((1.0 - rho) * (1.0 + rho));
    const double beta = (t1 > 0.0) == (t2 > 0.0) ? 0.0 : 0.5;
    // Double precision throughout (Boost.Math promotes double to long double by default, several
    // times slower); its error is far below the relative margin added below.
    using Fast = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
    const double phi2 = 0.5 * p1 + 0.5 * p2 - boost::math::owens_t(t1, (t2 - rho * t1) / (t1 * s), Fast()) -
                        boost::math::owens_t(t2, (t1 - rho * t2) / (t2 * s), Fast()) - beta;
    const double value = (p1 + p2 - phi2) * (1.0 + 1e-12);
    if (!std::isfinite(value))
        return upper;
    return std::clamp(value, lower, upper);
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
