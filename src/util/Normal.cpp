#include "gbt/util/Normal.h"

#include <cmath>

namespace gbt::util
{
double normalCdf(double t)
{
    return 0.5 * std::erfc(-t * M_SQRT1_2);
}
} // namespace gbt::util
