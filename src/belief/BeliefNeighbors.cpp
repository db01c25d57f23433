#include "gbt/belief/BeliefNeighbors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gbt::belief
{
BeliefGridLayout::BeliefGridLayout(const BeliefStateSpace *space, double cellSize)
{
    if (!(cellSize > 0.0))
        throw std::invalid_argument("BeliefGridLayout: the cell size must be positive");
    // Grid the workspace position only if the key starts with the mean (BeliefMetric::key).
    g_ = space->keyDim() >= space->stateDim() ? std::min(3u, space->workspaceDim()) : 0u;
    const auto &b = space->getBounds();
    for (unsigned i = 0; i < g_; ++i)
        if (!std::isfinite(b.high[i] - b.low[i]))
            throw std::invalid_argument("BeliefGridLayout: the extent of bounds axis " + std::to_string(i) +
                                        " is not finite (hi - lo overflows)");
    h_ = cellSize;
    for (;;)
    {
        std::size_t total = 1;
        for (unsigned i = 0; i < g_; ++i)
        {
            low_[i] = b.low[i];
            const double cells = std::ceil((b.high[i] - b.low[i]) / h_);
            count_[i] = static_cast<unsigned>(std::clamp(cells, 1.0, static_cast<double>(kMaxCells)));
            total *= count_[i];
        }
        if (total <= kMaxCells)
        {
            cells_ = total;
            return;
        }
        h_ *= 1.25;
    }
}

unsigned BeliefGridLayout::coordinate(unsigned axis, double x) const
{
    const double c = std::floor((x - low_[axis]) / h_);
    if (!(c > 0.0)) // also NaN
        return 0;
    return c >= count_[axis] - 1 ? count_[axis] - 1 : static_cast<unsigned>(c);
}

std::size_t BeliefGridLayout::cellOf(const double *k) const
{
    unsigned c[3] = {0, 0, 0};
    for (unsigned i = 0; i < g_; ++i)
        c[i] = coordinate(i, k[i]);
    return index(c);
}

void BeliefGridLayout::range(const double *k, double r, unsigned *lo, unsigned *hi) const
{
    for (unsigned i = 0; i < g_; ++i)
    {
        lo[i] = coordinate(i, k[i] - r);
        hi[i] = coordinate(i, k[i] + r);
    }
    for (unsigned i = g_; i < 3; ++i)
        lo[i] = hi[i] = 0;
}

std::size_t BeliefGridLayout::index(const unsigned *c) const
{
    return c[0] + std::size_t(count_[0]) * (c[1] + std::size_t(count_[1]) * c[2]);
}
} // namespace gbt::belief
