#include "gbt/geometry/CollisionWorld.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision_object.h>
#include <limits>
#include <stdexcept>
#include <string>

namespace gbt::geometry
{
namespace
{
using Node = fcl::detail::NodeBase<fcl::AABB<double>>;

/// Half height of the prisms that stand for 2D parts (FCL is 3D); queries are made at z = 0.
constexpr double kPrismHalfHeight = 1.0;

/// Orders the vertices \a idx of a planar polygon counter-clockwise about the unit normal \a n
/// (seen from the side n points to), by angle around their centroid.
void orderCounterClockwise(std::vector<int> &idx, const std::vector<fcl::Vector3d> &v, const fcl::Vector3d &n)
{
    fcl::Vector3d c = fcl::Vector3d::Zero();
    for (int i : idx)
        c += v[i];
    c /= static_cast<double>(idx.size());
    fcl::Vector3d u = n.unitOrthogonal();
    const fcl::Vector3d w = n.cross(u); // (u, w, n) is right-handed: increasing angle is CCW about n
    std::vector<std::pair<double, int>> keyed;
    keyed.reserve(idx.size());
    for (int i : idx)
    {
        const fcl::Vector3d r = v[i] - c;
        keyed.emplace_back(std::atan2(r.dot(w), r.dot(u)), i);
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t k = 0; k < idx.size(); ++k)
        idx[k] = keyed[k].second;
}

/// Newell's normal of the polygon \a idx (not normalised).
fcl::Vector3d newellNormal(const std::vector<int> &idx, const std::vector<fcl::Vector3d> &v)
{
    fcl::Vector3d n = fcl::Vector3d::Zero();
    for (std::size_t k = 0; k < idx.size(); ++k)
    {
        const fcl::Vector3d &p = v[idx[k]], &q = v[idx[(k + 1) % idx.size()]];
        n += fcl::Vector3d((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                           (p.x() - q.x()) * (p.y() + q.y()));
    }
    return n;
}

/// The part as an fcl::Convex: 3D parts from their vertices with one polygon per face (vertices on
/// the face plane), 2D parts as prisms z in [-h, h]. Faces are wound counter-clockwise seen from
/// outside (FCL does not check this), verified with Newell's normal against the outward normal.
std::shared_ptr<fcl::Convex<double>> makeConvex(const ConvexPolytope &part, unsigned d)
{
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
    std::vector<std::vector<int>> faces;
    std::vector<fcl::Vector3d> outward;
    if (d == 2)
    {
        const auto &pv = part.vertices();
        const int k = static_cast<int>(pv.size());
        std::vector<int> ring(k);
        for (int i = 0; i < k; ++i)
        {
            vertices->emplace_back(pv[i][0], pv[i][1], -kPrismHalfHeight);
            ring[i] = i;
        }
        orderCounterClockwise(ring, *vertices, fcl::Vector3d::UnitZ());
        for (int i = 0; i < k; ++i)
            vertices->emplace_back(pv[i][0], pv[i][1], kPrismHalfHeight);
        std::vector<int> top(k), bottom(k);
        for (int i = 0; i < k; ++i)
        {
            top[i] = ring[i] + k;
            bottom[i] = ring[k - 1 - i];
        }
        faces.push_back(top);
        outward.push_back(fcl::Vector3d::UnitZ());
        faces.push_back(bottom);
        outward.push_back(-fcl::Vector3d::UnitZ());
        for (int i = 0; i < k; ++i)
        {
            const int a = ring[i], b = ring[(i + 1) % k];
            faces.push_back({a, b, b + k, a + k});
            const fcl::Vector3d e = (*vertices)[b] - (*vertices)[a];
            outward.push_back(fcl::Vector3d(e.y(), -e.x(), 0.0)); // right of a CCW edge
        }
    }
    else
    {
        double scale = 1.0;
        for (const auto &p : part.vertices())
        {
            vertices->emplace_back(p[0], p[1], p[2]);
            scale = std::max(scale, p.cwiseAbs().maxCoeff());
        }
        const double tol = 1e-7 * scale;
        for (unsigned f = 0; f < part.numFaces(); ++f)
        {
            const fcl::Vector3d n(part.normals()(f, 0), part.normals()(f, 1), part.normals()(f, 2));
            std::vector<int> idx;
            for (int i = 0; i < static_cast<int>(vertices->size()); ++i)
                if (std::abs(n.dot((*vertices)[i]) - part.offsets()[f]) <= tol)
                    idx.push_back(i);
            if (idx.size() < 3)
                continue; // a redundant halfspace touching the part in an edge or vertex only
            orderCounterClockwise(idx, *vertices, n);
            faces.push_back(std::move(idx));
            outward.push_back(n);
        }
    }
    auto flat = std::make_shared<std::vector<int>>();
    for (std::size_t f = 0; f < faces.size(); ++f)
    {
        if (newellNormal(faces[f], *vertices).dot(outward[f]) < 0.0)
            std::reverse(faces[f].begin(), faces[f].end());
        flat->push_back(static_cast<int>(faces[f].size()));
        flat->insert(flat->end(), faces[f].begin(), faces[f].end());
    }
    return std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(faces.size()), flat);
}
} // namespace

struct CollisionWorld::Impl
{
    unsigned d{0};
    std::size_t n{0};
    // Halfspaces of part j: faces faceBegin[j] .. faceBegin[j + 1] - 1, normals d values each.
    std::vector<std::size_t> faceBegin;
    std::vector<double> normals, offsets;
    std::vector<double> lower, upper; // part AABBs, d values each
    std::vector<std::unique_ptr<fcl::CollisionObject<double>>> objects;
    fcl::DynamicAABBTreeCollisionManager<double> manager;

    // The manager's hierarchy tree, flattened after setup() into a 4-ary tree in one array: every
    // node holds the boxes of up to four children (the grandchildren of a binary node), laid out
    // per axis so that the four overlap tests are one vectorisable loop; this halves the depth of
    // FCL's binary tree and keeps a query allocation-free over contiguous memory. Boxes are the
    // exact union of the parts' boxes below, rounded outwards to float (and the query box too);
    // a leaf that passes is tested again against its part's double box, so queries are exact.
    template <unsigned D> struct Node4
    {
        float lo[D][4], hi[D][4];
        std::int32_t child[4]; // >= 0: node index; < 0 and != kEmpty: leaf of part ~child
    };
    static constexpr std::int32_t kEmpty = std::numeric_limits<std::int32_t>::min();
    std::vector<Node4<2>> nodes2;
    std::vector<Node4<3>> nodes3;
    std::int32_t root{kEmpty};

    static float down(double x)
    {
        const auto f = static_cast<float>(x);
        return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
    }
    static float up(double x)
    {
        const auto f = static_cast<float>(x);
        return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
    }

    /// The float box of an FCL subtree: the union of its parts' boxes.
    template <unsigned D> void subtreeBox(const Node *node, float *lo, float *hi) const
    {
        if (node->isLeaf())
        {
            const auto j = reinterpret_cast<std::size_t>(
                static_cast<const fcl::CollisionObject<double> *>(node->data)->getUserData());
            for (unsigned k = 0; k < D; ++k)
            {
                lo[k] = down(lower[j * D + k]);
                hi[k] = up(upper[j * D + k]);
            }
            return;
        }
        float l2[D], h2[D];
        subtreeBox<D>(node->children[0], lo, hi);
        subtreeBox<D>(node->children[1], l2, h2);
        for (unsigned k = 0; k < D; ++k)
        {
            lo[k] = std::min(lo[k], l2[k]);
            hi[k] = std::max(hi[k], h2[k]);
        }
    }

    /// Appends the 4-ary node for the binary inner node \a node (and its subtree); returns its index.
    template <unsigned D> std::int32_t collapse(std::vector<Node4<D>> &out, const Node *node) const
    {
        const Node *slots[4];
        int used = 0;
        for (const Node *c : {node->children[0], node->children[1]})
        {
            if (c->isLeaf())
                slots[used++] = c;
            else
            {
                slots[used++] = c->children[0];
                slots[used++] = c->children[1];
            }
        }
        const auto i = static_cast<std::int32_t>(out.size());
        out.emplace_back();
        for (int l = 0; l < 4; ++l)
        {
            if (l >= used)
            {
                for (unsigned k = 0; k < D; ++k)
                {
                    out[i].lo[k][l] = std::numeric_limits<float>::infinity();
                    out[i].hi[k][l] = -std::numeric_limits<float>::infinity();
                }
                out[i].child[l] = kEmpty;
                continue;
            }
            float lo[D], hi[D];
            subtreeBox<D>(slots[l], lo, hi);
            for (unsigned k = 0; k < D; ++k)
            {
                out[i].lo[k][l] = lo[k];
                out[i].hi[k][l] = hi[k];
            }
            std::int32_t c;
            if (slots[l]->isLeaf())
                c = ~static_cast<std::int32_t>(reinterpret_cast<std::size_t>(
                    static_cast<const fcl::CollisionObject<double> *>(slots[l]->data)->getUserData()));
            else
                c = collapse(out, slots[l]);
            out[i].child[l] = c;
        }
        return i;
    }

    template <unsigned D> void flatten(std::vector<Node4<D>> &out, const Node *top)
    {
        if (top->isLeaf())
        {
            // One part: a root with a single leaf slot.
            out.emplace_back();
            float lo[D], hi[D];
            subtreeBox<D>(top, lo, hi);
            for (int l = 0; l < 4; ++l)
                for (unsigned k = 0; k < D; ++k)
                {
                    out[0].lo[k][l] = l == 0 ? lo[k] : std::numeric_limits<float>::infinity();
                    out[0].hi[k][l] = l == 0 ? hi[k] : -std::numeric_limits<float>::infinity();
                }
            out[0].child[0] = ~static_cast<std::int32_t>(reinterpret_cast<std::size_t>(
                static_cast<const fcl::CollisionObject<double> *>(top->data)->getUserData()));
            out[0].child[1] = out[0].child[2] = out[0].child[3] = kEmpty;
            root = 0;
            return;
        }
        root = collapse(out, top);
    }

    // Recursion depth is half the height of FCL's tree (balanced by setup(): about log2 N).
    template <unsigned D>
    bool scan(const std::vector<Node4<D>> &nodes, std::int32_t index, const float *qlo, const float *qhi,
              const double *lo, const double *hi, Visitor visit, void *context) const
    {
        const Node4<D> &node = nodes[static_cast<std::size_t>(index)];
        bool meets[4] = {true, true, true, true};
        for (unsigned k = 0; k < D; ++k)
            for (int l = 0; l < 4; ++l)
                meets[l] = meets[l] & (node.hi[k][l] >= qlo[k]) & (node.lo[k][l] <= qhi[k]);
        for (int l = 0; l < 4; ++l)
        {
            if (!meets[l])
                continue;
            const std::int32_t c = node.child[l];
            if (c >= 0)
            {
                if (!scan(nodes, c, qlo, qhi, lo, hi, visit, context))
                    return false;
                continue;
            }
            const auto j = static_cast<std::size_t>(~c);
            bool exact = true;
            for (unsigned k = 0; k < D; ++k)
                exact = exact && !(upper[j * D + k] < lo[k] || lower[j * D + k] > hi[k]);
            if (exact && !visit(context, j))
                return false;
        }
        return true;
    }

    template <unsigned D>
    bool query(const std::vector<Node4<D>> &nodes, const double *lo, const double *hi, Visitor visit,
               void *context) const
    {
        if (root == kEmpty)
            return true;
        float qlo[D], qhi[D];
        for (unsigned k = 0; k < D; ++k)
        {
            // A NaN bound meets everything (the exact leaf test is false for no part then either),
            // so that a broken belief is never cleared by culling.
            qlo[k] = std::isnan(lo[k]) ? -std::numeric_limits<float>::infinity() : down(lo[k]);
            qhi[k] = std::isnan(hi[k]) ? std::numeric_limits<float>::infinity() : up(hi[k]);
        }
        return scan(nodes, root, qlo, qhi, lo, hi, visit, context);
    }
};

CollisionWorld::CollisionWorld(const std::vector<ConvexPolytope> &parts, unsigned dimension,
                               const util::ProgressSink &progress)
  : impl_(std::make_unique<Impl>())
{
    if (dimension != 2 && dimension != 3)
        throw std::invalid_argument("CollisionWorld: workspace dimension must be 2 or 3");
    Impl &w = *impl_;
    w.d = dimension;
    w.n = parts.size();
    if (parts.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
        throw std::invalid_argument("CollisionWorld: too many parts");
    w.faceBegin.push_back(0);
    std::vector<fcl::CollisionObject<double> *> raw;
    // One unit per part, and one for the tree (FCL's setup and the flattening).
    util::Progress report("culling world", parts.size() + 1, progress, "parts");
    for (std::size_t j = 0; j < parts.size(); ++j, report.advance())
    {
        const ConvexPolytope &p = parts[j];
        if (p.dimension() != dimension)
            throw std::invalid_argument("CollisionWorld: part " + std::to_string(j) + " has the wrong dimension");
        if (p.vertices().size() < dimension + 1)
            throw std::invalid_argument("CollisionWorld: part " + std::to_string(j) + " has too few vertices");
        for (unsigned f = 0; f < p.numFaces(); ++f)
        {
            for (unsigned k = 0; k < dimension; ++k)
                w.normals.push_back(p.normals()(f, k));
            w.offsets.push_back(p.offsets()[f]);
        }
        w.faceBegin.push_back(w.offsets.size());
        for (unsigned k = 0; k < dimension; ++k)
        {
            w.lower.push_back(p.lower()[k]);
            w.upper.push_back(p.upper()[k]);
        }
        auto object = std::make_unique<fcl::CollisionObject<double>>(makeConvex(p, dimension));
        object->computeAABB();
        object->setUserData(reinterpret_cast<void *>(j));
        raw.push_back(object.get());
        w.objects.push_back(std::move(object));
    }
    if (!raw.empty())
    {
        w.manager.registerObjects(raw);
        w.manager.setup();
        if (dimension == 2)
            w.flatten(w.nodes2, w.manager.getTree().getRoot());
        else
            w.flatten(w.nodes3, w.manager.getTree().getRoot());
    }
    report.advance();
    report.finish();
}

CollisionWorld::~CollisionWorld() = default;

std::size_t CollisionWorld::size() const
{
    return impl_->n;
}

unsigned CollisionWorld::dimension() const
{
    return impl_->d;
}

bool CollisionWorld::visitOverlaps(const double *lo, const double *hi, Visitor visit, void *context) const
{
    const Impl &w = *impl_;
    return w.d == 2 ? w.query(w.nodes2, lo, hi, visit, context) : w.query(w.nodes3, lo, hi, visit, context);
}

std::vector<std::size_t> CollisionWorld::overlapping(const double *lo, const double *hi) const
{
    std::vector<std::size_t> out;
    forEachOverlap(lo, hi,
                   [&out](std::size_t j)
                   {
                       out.push_back(j);
                       return true;
                   });
    std::sort(out.begin(), out.end());
    return out;
}

bool CollisionWorld::segmentMeetsPart(std::size_t j, const double *a, const double *b) const
{
    // Cyrus-Beck: the points a + t (b - a), t in [0, 1], with n^T x <= c on every face form
    // [t0, t1]; the closed part is met iff t0 <= t1 (touching counts, so it never misses).
    const Impl &w = *impl_;
    double t0 = 0.0, t1 = 1.0;
    for (std::size_t f = w.faceBegin[j]; f < w.faceBegin[j + 1]; ++f)
    {
        const double *nrm = w.normals.data() + f * w.d;
        double na = 0.0, nd = 0.0;
        for (unsigned k = 0; k < w.d; ++k)
        {
            na += nrm[k] * a[k];
            nd += nrm[k] * (b[k] - a[k]);
        }
        const double slack = w.offsets[f] - na; // n^T x(t) <= c  <=>  t nd <= slack
        if (nd > 0.0)
            t1 = std::min(t1, slack / nd);
        else if (nd < 0.0)
            t0 = std::max(t0, slack / nd);
        else if (slack < 0.0)
            return false;
        if (t0 > t1)
            return false;
    }
    return true;
}

long CollisionWorld::segmentHit(const double *a, const double *b) const
{
    double lo[3], hi[3];
    for (unsigned k = 0; k < impl_->d; ++k)
    {
        lo[k] = std::min(a[k], b[k]);
        hi[k] = std::max(a[k], b[k]);
    }
    long hit = -1;
    forEachOverlap(lo, hi,
                   [&](std::size_t j)
                   {
                       if (!segmentMeetsPart(j, a, b))
                           return true;
                       hit = static_cast<long>(j);
                       return false;
                   });
    return hit;
}
} // namespace gbt::geometry
