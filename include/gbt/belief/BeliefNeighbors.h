/// \file BeliefNeighbors.h
/// \brief Exact radius and nearest-neighbour queries among beliefs: a uniform grid over the
/// workspace means with bounding boxes of the metric's lower-bound keys, pruned by the keys before
/// any exact distance.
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
    /// \throws std::invalid_argument if cellSize is not positive or the extent hi - lo of a gridded
    /// axis of the bounds is not finite.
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
    /// \brief Cell coordinate of \a x along gridded \a axis (clamped to the grid; 0 for NaN).
    unsigned coordinate(unsigned axis, double x) const;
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
    unsigned g_{0};
    double h_{1.0};
    double low_[3]{0.0, 0.0, 0.0};
    unsigned count_[3]{1, 1, 1};
    std::size_t cells_{1};
};

/// \brief Items of type T (pointers in practice) at beliefs of a BeliefStateSpace, with exact
/// queries under the space's distance(): a query enumerates the cells that may hold a key within
/// its radius of the query's key, skips an item whose key is farther than the radius (or than the
/// best distance so far), and evaluates distance() only for the rest, so the results equal those
/// of a linear scan. Each cell stores its items' entries (handle, state, value and key)
/// contiguously after the bounding box of their keys in the axes the grid does not split (the
/// velocities and sqrt(tr P) of a W2 key), and the index keeps the bounding box of every key: a
/// cell whose box is farther than the radius is skipped unread, and the grid range of a query
/// shrinks by what the unsplit axes already account for (a sample with a large covariance is far
/// from every small-covariance node in sqrt(tr P) alone). A T that carries what the queries'
/// orders compare (a node pointer with its cost, say) needs no pointer chasing. T must be
/// trivially copyable. Insertion and removal are O(1) amortized. Not thread-safe for writes;
/// queries only count distance evaluations (diagnostics).
template <typename T> class BeliefNeighbors
{
    static_assert(std::is_trivially_copyable_v<T>, "BeliefNeighbors stores its values by bytes");

public:
    /// \brief Handle of an item, valid until remove() or clear().
    using Handle = std::uint32_t;

    /// \brief An empty index for beliefs of \a space with cells of side at least \a cellSize: the
    /// radius the queries mostly use is a good choice.
    BeliefNeighbors(const BeliefStateSpace *space, double cellSize)
      : space_(space), layout_(space, cellSize), kd_(space->keyDim()), g_(layout_.gridDim()), box_(2 * (kd_ - g_)),
        stride_(kKeyAt + kd_), cells_(layout_.cells()), occupied_((layout_.cells() + 63) / 64, 0)
    {
        resetBounds();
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
        double k[kMaxStateDim + 1];
        if (kd_ > 0)
            space_->key(state, k);
        Item &it = items_[h];
        it.cell = static_cast<std::uint32_t>(layout_.cellOf(k));
        auto &cell = cells_[it.cell];
        if (cell.empty())
        {
            occupied_[it.cell >> 6] |= std::uint64_t(1) << (it.cell & 63);
            cell.reserve(box_ + stride_);
            cell.resize(box_);
            for (unsigned i = g_; i < kd_; ++i)
                cell[i - g_] = cell[kd_ - g_ + i - g_] = k[i];
        }
        else
            for (unsigned i = g_; i < kd_; ++i)
            {
                cell[i - g_] = std::min(cell[i - g_], k[i]);
                cell[kd_ - g_ + i - g_] = std::max(cell[kd_ - g_ + i - g_], k[i]);
            }
        it.slot = static_cast<std::uint32_t>((cell.size() - box_) / stride_);
        if (cell.size() + stride_ > cell.capacity()) // grow by half, not double: less spare capacity
            cell.reserve(cell.size() + stride_ * (1 + (cell.size() - box_) / stride_ / 2));
        cell.resize(cell.size() + stride_);
        double *e = cell.data() + cell.size() - stride_;
        e[0] = static_cast<double>(h); // exact: handles are below 2^32
        std::memcpy(e + 1, &state, sizeof(state));
        std::memcpy(static_cast<void *>(e + kValueAt), &value, sizeof(T));
        std::copy(k, k + kd_, e + kKeyAt);
        for (unsigned i = 0; i < kd_; ++i)
        {
            low_[i] = std::min(low_[i], k[i]);
            high_[i] = std::max(high_[i], k[i]);
        }
        ++size_;
        return h;
    }

    /// \brief Removes the item \a h.
    void remove(Handle h)
    {
        Item &it = items_[h];
        auto &cell = cells_[it.cell];
        const std::size_t lastSlot = (cell.size() - box_) / stride_ - 1;
        double *e = cell.data() + box_ + std::size_t(it.slot) * stride_;
        // The cell's box shrinks only if the removed key lay on it.
        bool onBox = false;
        for (unsigned i = g_; i < kd_; ++i)
            onBox = onBox || e[kKeyAt + i] == cell[i - g_] || e[kKeyAt + i] == cell[kd_ - g_ + i - g_];
        if (it.slot != lastSlot)
        {
            const double *last = cell.data() + box_ + lastSlot * stride_;
            std::copy(last, last + stride_, e);
            items_[static_cast<Handle>(e[0])].slot = it.slot;
        }
        cell.resize(cell.size() - stride_);
        if (lastSlot == 0)
        {
            cell.clear();
            occupied_[it.cell >> 6] &= ~(std::uint64_t(1) << (it.cell & 63));
        }
        else if (onBox)
            refit(cell);
        it.cell = kFree;
        free_.push_back(h);
        --size_;
        // The index's box is refitted after about as many removals as it has items or cells / 8.
        if (++removals_ > std::max(size_, cells_.size() / 8))
            refitBounds();
    }

    /// \brief Removes every item.
    void clear()
    {
        for (auto &c : cells_)
            c.clear();
        std::fill(occupied_.begin(), occupied_.end(), 0);
        items_.clear();
        free_.clear();
        size_ = 0;
        resetBounds();
    }

    /// \brief Number of items.
    std::size_t size() const { return size_; }

    /// \brief Appends every item's value to \a out.
    void list(std::vector<T> &out) const
    {
        for (const auto &cell : cells_)
            for (std::size_t e = box_; e < cell.size(); e += stride_)
                out.push_back(valueOf(cell.data() + e));
    }

    /// \brief The item nearest to \a query among those within distance \a r (inclusive), into
    /// \a out and its distance into \a dist; false if there is none.
    bool nearestWithin(const ompl::base::State *query, double r, T &out, double &dist) const
    {
        Probe probe(query);
        if (!prepareKey(probe))
            return false;
        double best = r;
        const bool found = scanNearest(probe, -1.0, r, best, out);
        dist = best;
        return found;
    }

    /// \brief The item nearest to \a query; false if empty, or if no distance to \a query compares
    /// (a query with NaN entries, or a non-finite key). The radius starts at the smallest key
    /// distance that the index's box allows (plus one cell side in the gridded axes), and the
    /// gridded reach grows by sqrt(2) until some key lies within it; then the candidates are evaluated in
    /// increasing key distance, and if the nearest one found is farther than the radius, one more
    /// scan takes the keys between the radius and that distance: no item is evaluated twice.
    bool nearest(const ompl::base::State *query, T &out) const
    {
        if (size_ == 0)
            return false;
        Probe probe(query);
        if (!prepareKey(probe))
            return false;
        // Every key lies in the index's box: the key distance of any item is within [near, far].
        const double *q = probe.key;
        double near2 = 0.0, far2 = 0.0;
        for (unsigned i = 0; i < kd_; ++i)
        {
            const double gi = gap(q[i], low_[i], high_[i]), fi = std::max(q[i] - low_[i], high_[i] - q[i]);
            near2 += gi * gi;
            far2 += fi * fi;
        }
        constexpr double inf = std::numeric_limits<double>::infinity();
        double best = inf, lo = -1.0, reach = layout_.cellSize();
        double r = std::sqrt(near2 + reach * reach);
        bool found = false;
        for (;;)
        {
            if (!(r * r < far2) || reach > kWholeGrid * layout_.cellSize())
                r = inf; // every key is within r: the last round
            // Every item with a key within lo has been a candidate already.
            found = scanNearest(probe, lo, r, best, out) || found;
            if (found && best <= r)
                return true;
            if (r == inf)
                return false; // every item scanned, none at a comparable distance (a NaN distance)
            lo = r;
            if (found)
                r = best;
            else
            {
                // By sqrt(2): a round scans the whole ball of its radius, so a doubling could scan
                // up to 8 times the cells that the answer needs.
                reach *= std::sqrt(2.0);
                r = std::sqrt(near2 + reach * reach);
            }
        }
    }

    /// \brief Among the items within distance \a r of \a query (inclusive), the first one in the
    /// strict order \a better (better(a, b): a is preferred to b), into \a out; false if there is
    /// none. distance() is evaluated only for the answer and the items preferred to it whose key
    /// is within \a r.
    template <class Better> bool bestWithin(const ompl::base::State *query, double r, Better better, T &out) const
    {
        Probe probe(query);
        if (!prepareKey(probe))
            return false;
        const double *q = probe.key;
        // First the preferred item whose key is within r, in one pass; it is the answer if its
        // distance is within r.
        const double r2 = r * r;
        const double *first = nullptr;
        T firstValue{};
        forCells(q, r,
                 [&](const double *e)
                 {
                     const T v = valueOf(e);
                     if (first != nullptr && !better(v, firstValue))
                         return;
                     if (keyDistanceSquared(q, e + kKeyAt) > r2)
                         return;
                     first = e;
                     firstValue = v;
                 });
        if (first == nullptr)
            return false;
        if (evaluate(probe, first, r) <= r)
        {
            out = firstValue;
            return true;
        }
        // Otherwise the other candidates (key within r), the preferred one repeatedly until one is
        // within r: distance() only for the answer and the candidates preferred to it.
        thread_local std::vector<std::pair<T, const double *>> candidates;
        candidates.clear();
        forCells(q, r,
                 [&](const double *e)
                 {
                     if (e == first || keyDistanceSquared(q, e + kKeyAt) > r2)
                         return;
                     candidates.emplace_back(valueOf(e), e);
                 });
        while (!candidates.empty())
        {
            std::size_t pick = 0;
            for (std::size_t c = 1; c < candidates.size(); ++c)
                if (better(candidates[c].first, candidates[pick].first))
                    pick = c;
            if (evaluate(probe, candidates[pick].second, r) <= r)
            {
                out = candidates[pick].first;
                return true;
            }
            candidates[pick] = candidates.back();
            candidates.pop_back();
        }
        return false;
    }

    /// \brief Number of distance() evaluations by the queries so far (diagnostics).
    unsigned long long distanceEvaluations() const { return evaluations_; }
    /// \brief Number of candidates that the queries skipped by the space's lower bound
    /// (BeliefStateSpace::distanceLowerBoundSquared) instead of evaluating distance() (diagnostics).
    unsigned long long boundRejections() const { return rejections_; }
    /// \brief Number of item keys the queries compared with their radius (diagnostics: the work
    /// of the cell scans).
    unsigned long long keysScanned() const { return scanned_; }

    /// \brief Heap bytes held by the index (cell tables and entries, item table, free list; the
    /// allocator's own overhead not counted): diagnostics.
    std::size_t memoryBytes() const
    {
        std::size_t b = cells_.capacity() * sizeof(cells_[0]) + items_.capacity() * sizeof(Item) +
                        free_.capacity() * sizeof(Handle) + occupied_.capacity() * sizeof(std::uint64_t);
        for (const auto &c : cells_)
            b += c.capacity() * sizeof(double);
        return b;
    }

private:
    /// Radii beyond this many cell sides cover any grid of at most kMaxCells cells.
    static constexpr double kWholeGrid = 2.0 * static_cast<double>(BeliefGridLayout::kMaxCells);
    /// A cell entry: the handle (as a double), the state pointer's bytes, the value's bytes, then the key.
    static constexpr std::size_t kValueAt = 2;
    static constexpr std::size_t kKeyAt = kValueAt + (sizeof(T) + sizeof(double) - 1) / sizeof(double);
    static_assert(sizeof(const ompl::base::State *) <= sizeof(double), "a state pointer fits in one entry slot");
    /// Item::cell of a free handle.
    static constexpr std::uint32_t kFree = std::numeric_limits<std::uint32_t>::max();

    /// Where an item's entry is: its cell and its slot there.
    struct Item
    {
        std::uint32_t cell{kFree};
        std::uint32_t slot{0};
    };

    /// A candidate of a nearest search: its priority (squared key distance, or the squared lower
    /// bound if bounded) and entry.
    struct Candidate
    {
        double priority;
        const double *entry;
        bool bounded;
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

    static double gap(double x, double lo, double hi) { return x < lo ? lo - x : (x > hi ? x - hi : 0.0); }

    static T valueOf(const double *e)
    {
        T v;
        std::memcpy(static_cast<void *>(&v), e + kValueAt, sizeof(T));
        return v;
    }

    static const ompl::base::State *stateOf(const double *e)
    {
        const ompl::base::State *s;
        std::memcpy(&s, e + 1, sizeof(s));
        return s;
    }

    /// Writes the probe's key; false if it is not finite (no distance to the query compares, and
    /// the box arithmetic would not be exact).
    bool prepareKey(Probe &probe) const
    {
        if (kd_ == 0)
            return true;
        space_->key(probe.state, probe.key);
        for (unsigned i = 0; i < kd_; ++i)
            if (!std::isfinite(probe.key[i]))
                return false;
        return true;
    }

    /// Scans the cells within \a r of the query's key for an item within distance \a best (in/out,
    /// which also bounds the search) among the items whose key distance is in (lo, r]; true if one
    /// was found (the nearest of them, into \a out). For n > 2 the candidates are taken best-first
    /// from a heap: by key distance, then, once an exact distance is known, by the space's lower
    /// bound (a candidate is re-queued at its bound, and evaluated exactly when it comes up again),
    /// until the next one's priority exceeds the best distance found. Few exact distances even
    /// where keys bound loosely; for n = 2 (W2 in closed form), candidates in cell order.
    bool scanNearest(Probe &probe, double lo, double r, double &best, T &out) const
    {
        bool found = false;
        const double *q = probe.key;
        const double lo2 = lo < 0.0 ? -1.0 : lo * lo;
        // Keeps a candidate at distance d if it is no farther than the best so far.
        const auto keep = [&](const double *e, double d)
        {
            if (d <= best)
            {
                best = d;
                out = valueOf(e);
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
                             keep(e, evaluate(probe, e, best));
                     });
            return found;
        }
        thread_local std::vector<Candidate> candidates;
        candidates.clear();
        const double reach = std::min(r, best), reach2 = reach * reach;
        forCells(q, reach,
                 [&](const double *e)
                 {
                     const double k2 = keyDistanceSquared(q, e + kKeyAt);
                     if (k2 > lo2 && k2 <= reach2)
                         candidates.push_back({k2, e, false});
                 });
        // A min-heap by priority: the search pops far fewer candidates than it collects.
        const auto later = [](const Candidate &a, const Candidate &b) { return a.priority > b.priority; };
        std::make_heap(candidates.begin(), candidates.end(), later);
        while (!candidates.empty() && candidates.front().priority <= best * best)
        {
            const Candidate c = candidates.front();
            std::pop_heap(candidates.begin(), candidates.end(), later);
            candidates.pop_back();
            if (!c.bounded && probe.evaluated > 0 && best < std::numeric_limits<double>::infinity())
            {
                const double bound2 = lowerBoundSquared(probe, c.entry, best * best);
                if (bound2 > best * best)
                {
                    ++rejections_;
                    continue;
                }
                if (bound2 > c.priority)
                {
                    candidates.push_back({bound2, c.entry, true});
                    std::push_heap(candidates.begin(), candidates.end(), later);
                    continue;
                }
            }
            keep(c.entry, exact(probe, c.entry));
        }
        return found;
    }

    /// The distance from the probe's query to the item of entry \a e.
    double exact(Probe &probe, const double *e) const
    {
        ++probe.evaluated;
        ++evaluations_;
        return space_->distance(probe.state, stateOf(e));
    }

    /// The space's certain lower bound on the squared distance to the item of entry \a e, as far
    /// as needed to exceed \a bound2 (the probe's bounds prepared on first use).
    double lowerBoundSquared(Probe &probe, const double *e, double bound2) const
    {
        if (!probe.prepared)
        {
            space_->prepareDistanceQuery(probe.state, probe.bounds);
            probe.prepared = true;
        }
        return space_->distanceLowerBoundSquared(probe.bounds, stateOf(e), bound2);
    }

    /// The distance from the probe's query to the item of entry \a e if it is within \a bound;
    /// otherwise the distance or +infinity (the space's bound showed it to be farther). Bounds
    /// only from the second evaluation of a query on.
    double evaluate(Probe &probe, const double *e, double bound) const
    {
        if (probe.evaluated > 0 && bound < std::numeric_limits<double>::infinity() &&
            lowerBoundSquared(probe, e, bound * bound) > bound * bound)
        {
            ++rejections_;
            return std::numeric_limits<double>::infinity();
        }
        return exact(probe, e);
    }

    double keyDistanceSquared(const double *q, const double *k) const
    {
        ++scanned_;
        double s = 0.0;
        for (unsigned i = 0; i < kd_; ++i)
            s += (q[i] - k[i]) * (q[i] - k[i]);
        return s;
    }

    /// Calls f(entry) for the items of every cell that may hold a key within \a r of key \a q: the
    /// cells inside the index's box whose extent in the gridded axes (border cells extend to
    /// infinity outwards) and whose box in the other axes lie within r. The comparisons with the
    /// boxes keep a relative margin of 1e-12 for round-off, so no key within r is missed.
    template <class F> void forCells(const double *q, double r, F &&f) const
    {
        if (size_ == 0)
            return;
        constexpr double inf = std::numeric_limits<double>::infinity();
        const double r2 = r * r, slack2 = r2 * (1.0 + 1e-12);
        // The unsplit axes' part of any key distance, from the index's box.
        double rest2 = 0.0;
        for (unsigned i = g_; i < kd_; ++i)
        {
            const double gi = gap(q[i], low_[i], high_[i]);
            rest2 += gi * gi;
        }
        if (rest2 > slack2)
            return;
        const double reach = r2 == inf ? inf : std::sqrt(std::max(0.0, slack2 - rest2)) * (1.0 + 1e-12);
        unsigned lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (unsigned i = 0; i < g_; ++i)
        {
            const double a = std::max(q[i] - reach, low_[i]), b = std::min(q[i] + reach, high_[i]);
            if (!(a <= b))
                return;
            lo[i] = layout_.coordinate(i, a);
            hi[i] = layout_.coordinate(i, b);
        }
        // gN: the gridded part of the cell box's distance, from axis N on.
        unsigned c[3];
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        {
            const double g2 = g_ > 2 ? layout_.gapSquared(2, c[2], q[2]) : 0.0;
            if (g2 + rest2 > slack2)
                continue;
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
            {
                const double g1 = g2 + (g_ > 1 ? layout_.gapSquared(1, c[1], q[1]) : 0.0);
                if (g1 + rest2 > slack2)
                    continue;
                c[0] = 0;
                const std::size_t row = layout_.index(c); // the cells along axis 0 are consecutive
                // Only the occupied cells of the row, found from their bits: most cells of a wide
                // search are empty, and 64 of their bits share a word where their vectors do not.
                for (std::size_t at = row + lo[0], end = row + hi[0]; at <= end; ++at)
                {
                    const std::uint64_t word = occupied_[at >> 6] >> (at & 63);
                    if (word == 0)
                    {
                        at |= 63; // the rest of this word is empty
                        continue;
                    }
                    at += static_cast<std::size_t>(__builtin_ctzll(word));
                    if (at > end)
                        break;
                    c[0] = static_cast<unsigned>(at - row);
                    const double g0 = g1 + (g_ > 0 ? layout_.gapSquared(0, c[0], q[0]) : 0.0);
                    if (g0 + rest2 > slack2)
                        continue;
                    const auto &cell = cells_[at];
                    // The cell's own box in the unsplit axes (within the index's).
                    double own2 = g0;
                    for (unsigned i = g_; i < kd_; ++i)
                    {
                        const double gi = gap(q[i], cell[i - g_], cell[kd_ - g_ + i - g_]);
                        own2 += gi * gi;
                    }
                    if (own2 > slack2)
                        continue;
                    for (std::size_t e = box_; e < cell.size(); e += stride_)
                        f(cell.data() + e);
                }
            }
        }
    }

    /// Recomputes a non-empty cell's box from its entries.
    void refit(std::vector<double> &cell)
    {
        for (unsigned i = g_; i < kd_; ++i)
        {
            cell[i - g_] = std::numeric_limits<double>::infinity();
            cell[kd_ - g_ + i - g_] = -std::numeric_limits<double>::infinity();
        }
        for (std::size_t e = box_; e < cell.size(); e += stride_)
            for (unsigned i = g_; i < kd_; ++i)
            {
                cell[i - g_] = std::min(cell[i - g_], cell[e + kKeyAt + i]);
                cell[kd_ - g_ + i - g_] = std::max(cell[kd_ - g_ + i - g_], cell[e + kKeyAt + i]);
            }
    }

    /// The index's box: empty.
    void resetBounds()
    {
        std::fill(low_, low_ + kMaxStateDim + 1, std::numeric_limits<double>::infinity());
        std::fill(high_, high_ + kMaxStateDim + 1, -std::numeric_limits<double>::infinity());
        removals_ = 0;
    }

    /// Recomputes the index's box from every entry.
    void refitBounds()
    {
        resetBounds();
        for (const auto &cell : cells_)
            for (std::size_t e = box_; e < cell.size(); e += stride_)
                for (unsigned i = 0; i < kd_; ++i)
                {
                    low_[i] = std::min(low_[i], cell[e + kKeyAt + i]);
                    high_[i] = std::max(high_[i], cell[e + kKeyAt + i]);
                }
    }

    const BeliefStateSpace *space_;
    BeliefGridLayout layout_;
    unsigned kd_;        // key length
    unsigned g_;         // gridded key axes (the first ones)
    std::size_t box_;    // doubles of a cell's box: lows then highs of key axes g_ .. kd_ - 1
    std::size_t stride_; // doubles per cell entry
    // Nearest searches sort their candidates by key distance first, where distance() costs more
    // than the sort: not for n = 2 (W2 in closed form; bench/planner.cpp, BM_BeliefSST_Scene).
    bool sortCandidates_{space_->stateDim() > 2};
    std::vector<std::vector<double>> cells_; // per cell: empty, or its box then its entries
    std::vector<std::uint64_t> occupied_;    // bit i: cells_[i] is not empty
    std::vector<Item> items_;
    std::vector<Handle> free_;
    std::size_t size_{0};
    double low_[kMaxStateDim + 1]; // the index's box: every key lies in [low_, high_] (conservative)
    double high_[kMaxStateDim + 1];
    std::size_t removals_{0}; // since the index's box was last refitted
    mutable unsigned long long evaluations_{0};
    mutable unsigned long long rejections_{0};
    mutable unsigned long long scanned_{0};
};
} // namespace gbt::belief
