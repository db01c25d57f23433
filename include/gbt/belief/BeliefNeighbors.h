/// \file BeliefNeighbors.h
/// \brief Exact radius and nearest-neighbour queries among beliefs: a uniform grid over the
/// workspace means, pruned by the metric's lower-bound key before any exact distance.
#pragma once

#include "gbt/belief/BeliefStateSpace.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace gbt::belief
{
/// \brief The cell layout of a BeliefNeighbors index: a uniform grid over the first g <= 3 mean
/// entries (the workspace position) inside the space's bounds. Means outside the bounds fall into
/// the border cells, which keeps every query exact.
class BeliefGridLayout
{
public:
    /// \brief Largest number of cells; the cell size grows until the grid fits.
    static constexpr std::size_t kMaxCells = std::size_t(1) << 16;

    /// \brief A grid over \a space's bounds with cells of side at least \a cellSize (metric units);
    /// no grid (one cell) if the space's metric has no key.
    /// \throws std::invalid_argument if cellSize is not positive.
    BeliefGridLayout(const BeliefStateSpace *space, double cellSize);

    /// \brief Number of cells.
    std::size_t cells() const { return cells_; }
    /// \brief Side of a cell.
    double cellSize() const { return h_; }
    /// \brief Number of gridded mean axes g.
    unsigned gridDim() const { return g_; }
    /// \brief The cell of key \a k.
    std::size_t cellOf(const double *k) const;
    /// \brief Cell coordinate range [lo, hi] of the box [k - r, k + r] along each gridded axis.
    void range(const double *k, double r, unsigned *lo, unsigned *hi) const;
    /// \brief Cell index of the coordinates c (gridDim() values).
    std::size_t index(const unsigned *c) const;
    /// \brief Squared distance from x to cell \a c's extent along gridded \a axis (0 inside; the
    /// border cells extend to infinity outwards).
    double gapSquared(unsigned axis, unsigned c, double x) const
    {
        const double a = low_[axis] + h_ * c, b = a + h_;
        const double below = c > 0 ? a - x : 0.0, above = c + 1 < count_[axis] ? x - b : 0.0;
        const double gap = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
        return gap * gap;
    }

private:
    unsigned coordinate(unsigned axis, double x) const;

    unsigned g_{0};
    double h_{1.0};
    double low_[3]{0.0, 0.0, 0.0};
    unsigned count_[3]{1, 1, 1};
    std::size_t cells_{1};
};

/// \brief Items of type T (pointers in practice) at beliefs of a BeliefStateSpace, with exact
/// queries under the space's distance(): a query enumerates the cells whose box lies within its
/// radius of the query's key, skips an item whose key is farther than the radius (or than the best
/// distance so far), and evaluates distance() only for the rest, so the results equal those of a
/// linear scan. Each cell stores its items' values and keys contiguously, so a query reads one
/// block of memory per cell: a T that carries what the queries' orders compare (a node pointer
/// with its cost, say) needs no pointer chasing. T must be trivially copyable. Insertion and
/// removal are O(1). Not thread-safe for writes; queries only count distance evaluations
/// (diagnostics).
template <typename T> class BeliefNeighbors
{
    static_assert(std::is_trivially_copyable_v<T>, "BeliefNeighbors stores its values by bytes");

public:
    /// \brief Handle of an item, valid until remove() or clear().
    using Handle = std::uint32_t;

    /// \brief An empty index for beliefs of \a space with cells of side at least \a cellSize: the
    /// radius the queries mostly use is a good choice.
    BeliefNeighbors(const BeliefStateSpace *space, double cellSize)
      : space_(space), layout_(space, cellSize), kd_(space->keyDim()), stride_(kKeyAt + kd_), cells_(layout_.cells())
    {
    }

    /// \brief Adds \a value at \a state (which must outlive the item); returns its handle.
    Handle add(T value, const ompl::base::State *state)
    {
        Handle h;
        if (free_.empty())
        {
            h = static_cast<Handle>(items_.size());
            items_.emplace_back();
        }
        else
        {
            h = free_.back();
            free_.pop_back();
        }
        Item &it = items_[h];
        it.value = value;
        it.state = state;
        double k[kMaxStateDim + 1];
        if (kd_ > 0)
            space_->key(state, k);
        it.cell = static_cast<std::uint32_t>(layout_.cellOf(k));
        auto &cell = cells_[it.cell];
        it.slot = static_cast<std::uint32_t>(cell.size() / stride_);
        cell.resize(cell.size() + stride_);
        double *e = cell.data() + cell.size() - stride_;
        e[0] = static_cast<double>(h); // exact: handles are below 2^32
        std::memcpy(e + 1, &value, sizeof(T));
        std::copy(k, k + kd_, e + kKeyAt);
        it.used = true;
        ++size_;
        return h;
    }

    /// \brief Removes the item \a h.
    void remove(Handle h)
    {
        Item &it = items_[h];
        auto &cell = cells_[it.cell];
        const std::size_t lastSlot = cell.size() / stride_ - 1;
        if (it.slot != lastSlot)
        {
            std::copy(cell.begin() + lastSlot * stride_, cell.end(), cell.begin() + std::size_t(it.slot) * stride_);
            items_[static_cast<Handle>(cell[std::size_t(it.slot) * stride_])].slot = it.slot;
        }
        cell.resize(lastSlot * stride_);
        it.used = false;
        free_.push_back(h);
        --size_;
    }

    /// \brief Removes every item.
    void clear()
    {
        for (auto &c : cells_)
            c.clear();
        items_.clear();
        free_.clear();
        size_ = 0;
    }

    /// \brief Number of items.
    std::size_t size() const { return size_; }

    /// \brief Appends every item's value to \a out.
    void list(std::vector<T> &out) const
    {
        for (const Item &it : items_)
            if (it.used)
                out.push_back(it.value);
    }

    /// \brief The item nearest to \a query among those within distance \a r (inclusive), into
    /// \a out and its distance into \a dist; false if there is none.
    bool nearestWithin(const ompl::base::State *query, double r, T &out, double &dist) const
    {
        Probe probe(query);
        if (kd_ > 0)
            space_->key(query, probe.key);
        double best = r;
        const bool found = scanNearest(probe, -1.0, r, best, out);
        dist = best;
        return found;
    }

    /// \brief The item nearest to \a query; false if empty, or if no distance to \a query compares
    /// (a query with NaN entries). The radius doubles (from one cell
    /// side) until some key lies within it; then the candidates are evaluated in increasing key
    /// distance, and if the nearest one found is farther than the radius, one more scan takes the
    /// keys between the radius and that distance: no item is evaluated twice.
    bool nearest(const ompl::base::State *query, T &out) const
    {
        if (size_ == 0)
            return false;
        Probe probe(query);
        if (kd_ > 0)
            space_->key(query, probe.key);
        double best = std::numeric_limits<double>::infinity(), lo = -1.0;
        bool found = false;
        for (double r = layout_.cellSize();;)
        {
            // Every item with a key within lo has been a candidate already.
            found = scanNearest(probe, lo, r, best, out) || found;
            if (found && best <= r)
                return true;
            if (r == std::numeric_limits<double>::infinity())
                return false; // every item scanned, none at a comparable distance (a NaN query or distance)
            lo = r;
            if (found)
                r = best;
            else
                r = r < kWholeGrid * layout_.cellSize() ? 2.0 * r : std::numeric_limits<double>::infinity();
        }
    }

    /// \brief Among the items within distance \a r of \a query (inclusive), the first one in the
    /// strict order \a better (better(a, b): a is preferred to b), into \a out; false if there is
    /// none. distance() is evaluated only for the answer and the items preferred to it whose key
    /// is within \a r.
    template <class Better> bool bestWithin(const ompl::base::State *query, double r, Better better, T &out) const
    {
        Probe probe(query);
        const double *q = probe.key;
        if (kd_ > 0)
            space_->key(query, probe.key);
        // First the preferred item whose key is within r, in one pass; it is the answer if its
        // distance is within r.
        const double r2 = r * r;
        bool have = false;
        T first{};
        Handle firstHandle = 0;
        forCells(q, r,
                 [&](const double *e)
                 {
                     T v;
                     std::memcpy(static_cast<void *>(&v), e + 1, sizeof(T));
                     if (have && !better(v, first))
                         return;
                     if (keyDistanceSquared(q, e + kKeyAt) > r2)
                         return;
                     first = v;
                     firstHandle = static_cast<Handle>(e[0]);
                     have = true;
                 });
        if (!have)
            return false;
        if (evaluate(probe, firstHandle, r) <= r)
        {
            out = first;
            return true;
        }
        // Otherwise the other candidates (key within r), the preferred one repeatedly until one is
        // within r: distance() only for the answer and the candidates preferred to it.
        thread_local std::vector<std::pair<T, Handle>> candidates;
        candidates.clear();
        forCells(q, r,
                 [&](const double *e)
                 {
                     const auto h = static_cast<Handle>(e[0]);
                     if (h == firstHandle || keyDistanceSquared(q, e + kKeyAt) > r2)
                         return;
                     T v;
                     std::memcpy(static_cast<void *>(&v), e + 1, sizeof(T));
                     candidates.emplace_back(v, h);
                 });
        while (!candidates.empty())
        {
            std::size_t first = 0;
            for (std::size_t c = 1; c < candidates.size(); ++c)
                if (better(candidates[c].first, candidates[first].first))
                    first = c;
            if (evaluate(probe, candidates[first].second, r) <= r)
            {
                out = candidates[first].first;
                return true;
            }
            candidates[first] = candidates.back();
            candidates.pop_back();
        }
        return false;
    }

    /// \brief Number of distance() evaluations by the queries so far (diagnostics).
    unsigned long long distanceEvaluations() const { return evaluations_; }
    /// \brief Number of candidates that the queries skipped by BeliefStateSpace::distanceExceeds()
    /// instead of evaluating distance() (diagnostics).
    unsigned long long boundRejections() const { return rejections_; }

private:
    /// Radii beyond this many cell sides cover any grid of at most kMaxCells cells.
    static constexpr double kWholeGrid = 2.0 * static_cast<double>(BeliefGridLayout::kMaxCells);
    /// A cell entry: the handle (as a double), the value's bytes, then the key.
    static constexpr std::size_t kKeyAt = 1 + (sizeof(T) + sizeof(double) - 1) / sizeof(double);

    struct Item
    {
        T value{};
        const ompl::base::State *state{nullptr};
        std::uint32_t cell{0};
        std::uint32_t slot{0};
        bool used{false};
    };

    /// One query: the query's state and key, and the distance bounds of the space, prepared on
    /// the second evaluation (a query that evaluates once does not pay for them).
    struct Probe
    {
        explicit Probe(const ompl::base::State *s) : state(s) {}
        const ompl::base::State *state;
        double key[kMaxStateDim + 1]{};
        BeliefStateSpace::DistanceQuery bounds;
        bool prepared{false};
        unsigned evaluated{0};
    };

    /// Scans the cells within \a r of the query's key for an item within distance \a best (in/out,
    /// which also bounds the search) among the items whose key distance is in (lo, r]; true if one
    /// was found (the nearest of them, into \a out). The candidates are evaluated in increasing key
    /// distance (popped from a heap), up to the first whose key distance exceeds the best distance found: few exact
    /// distances even where keys bound loosely (for n > 2; for n = 2, in cell order).
    bool scanNearest(Probe &probe, double lo, double r, double &best, T &out) const
    {
        bool found = false;
        const double *q = probe.key;
        const double lo2 = lo < 0.0 ? -1.0 : lo * lo;
        // Evaluates one candidate and keeps it if it is no farther than the best so far.
        const auto consider = [&](Handle h)
        {
            const double d = evaluate(probe, h, best);
            if (d <= best)
            {
                best = d;
                out = items_[h].value;
                found = true;
            }
        };
        if (!sortCandidates_)
        {
            forCells(q, std::min(r, best),
                     [&](const double *e)
                     {
                         const double k2 = keyDistanceSquared(q, e + kKeyAt);
                         if (k2 > lo2 && k2 <= best * best)
                             consider(static_cast<Handle>(e[0]));
                     });
            return found;
        }
        thread_local std::vector<std::pair<double, Handle>> candidates;
        candidates.clear();
        const double reach = std::min(r, best), reach2 = reach * reach;
        forCells(q, reach,
                 [&](const double *e)
                 {
                     const double k2 = keyDistanceSquared(q, e + kKeyAt);
                     if (k2 > lo2 && k2 <= reach2)
                         candidates.emplace_back(k2, static_cast<Handle>(e[0]));
                 });
        // A min-heap by key distance: the search pops far fewer candidates than it collects.
        const auto farther = [](const std::pair<double, Handle> &a, const std::pair<double, Handle> &b)
        { return a.first > b.first; };
        std::make_heap(candidates.begin(), candidates.end(), farther);
        while (!candidates.empty() && candidates.front().first <= best * best)
        {
            const Handle h = candidates.front().second;
            std::pop_heap(candidates.begin(), candidates.end(), farther);
            candidates.pop_back();
            consider(h);
        }
        return found;
    }

    /// The distance from the probe's query to item \a h if it is within \a bound; otherwise the
    /// distance or +infinity (the space's bound showed it to be farther).
    double evaluate(Probe &probe, Handle h, double bound) const
    {
        const ompl::base::State *state = items_[h].state;
        if (probe.evaluated > 0 && bound < std::numeric_limits<double>::infinity())
        {
            if (!probe.prepared)
            {
                space_->prepareDistanceQuery(probe.state, probe.bounds);
                probe.prepared = true;
            }
            if (space_->distanceExceeds(probe.bounds, state, bound))
            {
                ++rejections_;
                return std::numeric_limits<double>::infinity();
            }
        }
        ++probe.evaluated;
        ++evaluations_;
        return space_->distance(probe.state, state);
    }

    double keyDistanceSquared(const double *q, const double *k) const
    {
        double s = 0.0;
        for (unsigned i = 0; i < kd_; ++i)
            s += (q[i] - k[i]) * (q[i] - k[i]);
        return s;
    }

    /// Calls f(entry) for the items of every cell that lies within \a r of key \a q in the
    /// gridded axes (border cells extend to infinity outwards).
    template <class F> void forCells(const double *q, double r, F &&f) const
    {
        unsigned lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        layout_.range(q, r, lo, hi);
        const unsigned g = layout_.gridDim();
        const double r2 = r * r;
        unsigned c[3];
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        {
            const double d2 = g > 2 ? layout_.gapSquared(2, c[2], q[2]) : 0.0;
            if (d2 > r2)
                continue;
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
            {
                const double d1 = d2 + (g > 1 ? layout_.gapSquared(1, c[1], q[1]) : 0.0);
                if (d1 > r2)
                    continue;
                for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
                {
                    if (d1 + (g > 0 ? layout_.gapSquared(0, c[0], q[0]) : 0.0) > r2)
                        continue;
                    const auto &cell = cells_[layout_.index(c)];
                    for (std::size_t e = 0; e < cell.size(); e += stride_)
                        f(cell.data() + e);
                }
            }
        }
    }

    const BeliefStateSpace *space_;
    BeliefGridLayout layout_;
    unsigned kd_;
    std::size_t stride_; // doubles per cell entry
    // Nearest searches sort their candidates by key distance first, where distance() costs more
    // than the sort: not for n = 2 (W2 in closed form, measured in BM_BeliefSST_Scene).
    bool sortCandidates_{space_->stateDim() > 2};
    std::vector<std::vector<double>> cells_;
    std::vector<Item> items_;
    std::vector<Handle> free_;
    std::size_t size_{0};
    mutable unsigned long long evaluations_{0};
    mutable unsigned long long rejections_{0};
};
} // namespace gbt::belief
