/// \file CollisionWorld.h
/// \brief Convex obstacle parts in an FCL dynamic AABB tree: broadphase box queries and exact
/// segment tests (docs/math.md, "Between time steps"). FCL stays behind a pimpl.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/util/Progress.h"

#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

namespace gbt::geometry
{
/// \brief The convex parts of a world (W frame, d = 2 or 3), each stored as an `fcl::Convex<double>`
/// in an `fcl::DynamicAABBTreeCollisionManager` and as its halfspaces {x : a_i^T x <= b_i}.
///
/// 2D parts live in the plane z = 0 of FCL's 3D world as prisms z in [-1, 1]; every 2D query is
/// made at z = 0, so the prism height never matters. Queries are const, allocation-free and
/// thread-safe: they scan the manager's hierarchy tree, flattened once after FCL built it into a
/// contiguous depth-first array (no query object and no FCL call per query).
class CollisionWorld
{
public:
    /// \brief Called with a part index; returns false to stop the query early.
    using Visitor = bool (*)(void *context, std::size_t part);

    /// \brief A world of \a parts (W frame, all of \a dimension 2 or 3, each bounded); progress of
    /// the build (parts done / total) goes to \a progress at most once a second.
    /// \throws std::invalid_argument for another dimension, a part of the wrong dimension or a part
    /// with fewer than d + 1 vertices.
    CollisionWorld(const std::vector<ConvexPolytope> &parts, unsigned dimension,
                   const util::ProgressSink &progress = util::omplProgressSink());
    ~CollisionWorld();
    CollisionWorld(const CollisionWorld &) = delete;
    CollisionWorld &operator=(const CollisionWorld &) = delete;

    /// \brief Number of parts N.
    std::size_t size() const;
    /// \brief Workspace dimension d.
    unsigned dimension() const;

    /// \brief Calls \a visit(context, j) for every part j whose axis-aligned bounding box meets the
    /// closed box [lo_W, hi_W] (d values each, W frame), in tree order, until \a visit returns false.
    /// \return false if a visit stopped the query.
    bool visitOverlaps(const double *lo_W, const double *hi_W, Visitor visit, void *context) const;

    /// \brief visitOverlaps() with a callable `bool f(std::size_t part)` (true: continue).
    template <class F> bool forEachOverlap(const double *lo_W, const double *hi_W, F &&f) const
    {
        using Fn = std::remove_reference_t<F>;
        return visitOverlaps(
            lo_W, hi_W, [](void *c, std::size_t j) -> bool { return (*static_cast<Fn *>(c))(j); },
            const_cast<void *>(static_cast<const void *>(&f)));
    }

    /// \brief Indices of the parts whose bounding box meets [lo_W, hi_W], ascending (allocates;
    /// for tests and tools, not for hot loops).
    std::vector<std::size_t> overlapping(const double *lo_W, const double *hi_W) const;

    /// \brief Index of a part that the closed segment from \a a_W to \a b_W meets (touching
    /// counts), or -1 if none: the candidates from the tree are clipped exactly by their
    /// halfspaces (Cyrus-Beck), so no part can be jumped however thin it is.
    long segmentHit(const double *a_W, const double *b_W) const;
    /// \brief True if the closed segment from \a a_W to \a b_W meets some part.
    bool segmentHits(const double *a_W, const double *b_W) const { return segmentHit(a_W, b_W) >= 0; }
    /// \brief True if the closed segment from \a a_W to \a b_W meets part \a j (halfspaces only).
    bool segmentMeetsPart(std::size_t j, const double *a_W, const double *b_W) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};
} // namespace gbt::geometry
