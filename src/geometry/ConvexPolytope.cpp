#include "gbt/geometry/ConvexPolytope.h"

#include "gbt/geometry/PolygonPartition.h"
#include "gbt/geometry/Region.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gbt::geometry
{
ConvexPolytope::ConvexPolytope(Eigen::MatrixXd normals, Eigen::VectorXd offsets, std::vector<Eigen::VectorXd> vertices)
  : normals_(std::move(normals)), offsets_(std::move(offsets)), vertices_(std::move(vertices))
{
    if (normals_.rows() != offsets_.size())
        throw std::invalid_argument("ConvexPolytope: normals and offsets differ in count");
    if (vertices_.empty())
        throw std::invalid_argument("ConvexPolytope: no vertices");
    if (!normals_.allFinite() || !offsets_.allFinite())
        throw std::invalid_argument("ConvexPolytope: non-finite face");
    for (Eigen::Index i = 0; i < normals_.rows(); ++i)
    {
        const double len = normals_.row(i).norm();
        if (!(len > 0.0))
            throw std::invalid_argument("ConvexPolytope: zero face normal");
        normals_.row(i) /= len;
        offsets_[i] /= len;
    }
    lower_ = upper_ = vertices_.front();
    for (const auto &v : vertices_)
    {
        if (v.size() != normals_.cols() || !v.allFinite())
            throw std::invalid_argument("ConvexPolytope: bad vertex");
        lower_ = lower_.cwiseMin(v);
        upper_ = upper_.cwiseMax(v);
    }
}

ConvexPolytope ConvexPolytope::box(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi)
{
    const auto d = lo.size();
    if (hi.size() != d || (d != 2 && d != 3) || !((hi - lo).array() > 0.0).all())
        throw std::invalid_argument("ConvexPolytope::box: need lo < hi in 2 or 3 dimensions");
    Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(2 * d, d);
    Eigen::VectorXd offsets(2 * d);
    for (Eigen::Index i = 0; i < d; ++i)
    {
        normals(2 * i, i) = 1.0;
        offsets[2 * i] = hi[i];
        normals(2 * i + 1, i) = -1.0;
        offsets[2 * i + 1] = -lo[i];
    }
    std::vector<Eigen::VectorXd> vertices;
    if (d == 2)
    {
        // Counter-clockwise, so that drawing code can use the order.
        vertices = {Eigen::Vector2d(lo[0], lo[1]), Eigen::Vector2d(hi[0], lo[1]), Eigen::Vector2d(hi[0], hi[1]),
                    Eigen::Vector2d(lo[0], hi[1])};
    }
    else
    {
        for (int k = 0; k < 8; ++k)
            vertices.push_back(Eigen::Vector3d(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]));
    }
    return ConvexPolytope(std::move(normals), std::move(offsets), std::move(vertices));
}

ConvexPolytope ConvexPolytope::convexPolygon(const std::vector<Eigen::Vector2d> &input)
{
    std::vector<Eigen::Vector2d> poly = input;
    const double area = signedArea(poly);
    if (!(std::abs(area) > 0.0))
        throw std::invalid_argument("convex polygon has zero area");
    if (area < 0.0)
        std::reverse(poly.begin(), poly.end());
    // Drop collinear vertices: they would give duplicate faces.
    std::vector<Eigen::Vector2d> v;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        const Eigen::Vector2d &a = poly[(i + n - 1) % n], &b = poly[i], &c = poly[(i + 1) % n];
        const double cr = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        const double scale = (b - a).norm() * (c - a).norm();
        if (cr < -1e-12 * scale)
            throw std::invalid_argument("polygon is not convex");
        if (cr > 1e-12 * scale)
            v.push_back(b);
    }
    if (v.size() < 3)
        throw std::invalid_argument("convex polygon has fewer than three corners");
    Eigen::MatrixXd normals(v.size(), 2);
    Eigen::VectorXd offsets(v.size());
    std::vector<Eigen::VectorXd> vertices;
    for (std::size_t i = 0; i < v.size(); ++i)
    {
        const Eigen::Vector2d e = v[(i + 1) % v.size()] - v[i];
        normals.row(i) << e.y(), -e.x(); // outward for a counter-clockwise polygon
        // The largest offset over all input vertices: corners dropped as collinear (or put
        // slightly outside by rounding) still satisfy every face, so the polytope contains the
        // polygon.
        double off = -std::numeric_limits<double>::infinity();
        for (const auto &p : poly)
            off = std::max(off, normals.row(i).dot(p));
        offsets[i] = off;
        vertices.emplace_back(v[i]);
    }
    return ConvexPolytope(std::move(normals), std::move(offsets), std::move(vertices));
}

namespace
{
constexpr int kBallSides = 16;

ConvexPolytope regularPolygon(const Eigen::VectorXd &c, double circumradius)
{
    std::vector<Eigen::Vector2d> v;
    for (int k = 0; k < kBallSides; ++k)
    {
        const double th = 2.0 * M_PI * k / kBallSides;
        v.emplace_back(c[0] + circumradius * std::cos(th), c[1] + circumradius * std::sin(th));
    }
    return ConvexPolytope::convexPolygon(v);
}
} // namespace

ConvexPolytope ConvexPolytope::inscribedInBall(const Eigen::VectorXd &c, double r)
{
    if (!(r > 0.0))
        throw std::invalid_argument("ball radius must be positive");
    if (c.size() == 2)
        return regularPolygon(c, r);
    if (c.size() != 3)
        throw std::invalid_argument("ball must be 2D or 3D");
    // Cube |x_i| <= s cut by the octahedron |x|+|y|+|z| <= t; its vertices are the permutations
    // of (+-s, +-s, +-(t - 2s)), at distance sqrt(2 s^2 + (t - 2s)^2) = r from the centre.
    // s = 0.7 r maximises the volume 8 s^3 - (4/3) (s - u)^3 (about 60 % of the ball's).
    const double s = 0.7 * r;
    const double u = std::sqrt(r * r - 2.0 * s * s);
    const double t = 2.0 * s + u;
    Eigen::MatrixXd normals(14, 3);
    Eigen::VectorXd offsets(14);
    int f = 0;
    for (int i = 0; i < 3; ++i)
        for (int sg : {1, -1})
        {
            Eigen::Vector3d a = Eigen::Vector3d::Zero();
            a[i] = sg;
            normals.row(f) = a.transpose();
            offsets[f++] = s + a.dot(c);
        }
    for (int k = 0; k < 8; ++k)
    {
        const Eigen::Vector3d a(k & 1 ? -1 : 1, k & 2 ? -1 : 1, k & 4 ? -1 : 1);
        normals.row(f) = a.transpose();
        offsets[f++] = t + a.dot(c);
    }
    std::vector<Eigen::VectorXd> vertices;
    for (int small = 0; small < 3; ++small)
        for (int k = 0; k < 8; ++k)
        {
            Eigen::Vector3d v;
            int bit = 0;
            for (int i = 0; i < 3; ++i)
            {
                const double mag = i == small ? u : s;
                v[i] = ((k >> bit++) & 1 ? -mag : mag);
            }
            vertices.emplace_back(c + v);
        }
    return ConvexPolytope(std::move(normals), std::move(offsets), std::move(vertices));
}

bool ConvexPolytope::contains(const Eigen::Ref<const Eigen::VectorXd> &x) const
{
    return signedDistanceBound(x) <= 0.0;
}

double ConvexPolytope::signedDistanceBound(const Eigen::Ref<const Eigen::VectorXd> &x) const
{
    return (normals_ * x - offsets_).maxCoeff();
}

namespace
{
/// Clips the convex polygon \a poly (vertices in cyclic order, in 2D or on a plane in 3D) by the
/// halfspace n^T x <= c (Sutherland-Hodgman). The new corners on the plane n^T x = c, and kept
/// corners exactly on it, are appended to \a onPlane. A new corner is interpolated from the inner
/// end of its edge towards the outer one, so the two faces sharing an edge compute bitwise the
/// same point.
std::vector<Eigen::VectorXd> clipPolygon(const std::vector<Eigen::VectorXd> &poly, const Eigen::VectorXd &n, double c,
                                         std::vector<Eigen::VectorXd> *onPlane)
{
    std::vector<Eigen::VectorXd> out;
    for (std::size_t i = 0; i < poly.size(); ++i)
    {
        const Eigen::VectorXd &a = poly[i], &b = poly[(i + 1) % poly.size()];
        const double da = n.dot(a) - c, db = n.dot(b) - c;
        if (da <= 0.0)
        {
            out.push_back(a);
            if (da == 0.0 && onPlane != nullptr)
                onPlane->push_back(a);
        }
        if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
        {
            const Eigen::VectorXd &in = da < 0.0 ? a : b, &outer = da < 0.0 ? b : a;
            const double din = std::min(da, db), dout = std::max(da, db);
            out.push_back(in + (outer - in) * (din / (din - dout)));
            if (onPlane != nullptr)
                onPlane->push_back(out.back());
        }
    }
    return out;
}

/// The distinct points of \a points (exact comparison) in counter-clockwise order about the unit
/// normal \a n (seen from the side n points to), by angle around their centroid.
std::vector<Eigen::VectorXd> planarRing(std::vector<Eigen::VectorXd> points, const Eigen::Vector3d &n)
{
    std::vector<Eigen::VectorXd> unique;
    for (auto &p : points)
        if (std::none_of(unique.begin(), unique.end(), [&](const Eigen::VectorXd &q) { return q == p; }))
            unique.push_back(std::move(p));
    if (unique.size() < 3)
        return {};
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto &p : unique)
        centre += p;
    centre /= static_cast<double>(unique.size());
    const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
    std::vector<std::pair<double, std::size_t>> keyed;
    for (std::size_t i = 0; i < unique.size(); ++i)
    {
        const Eigen::Vector3d q = unique[i] - centre;
        keyed.emplace_back(std::atan2(q.dot(w), q.dot(u)), i);
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<Eigen::VectorXd> ring;
    for (const auto &k : keyed)
        ring.push_back(unique[k.second]);
    return ring;
}

/// A face polygon of the clipped polyhedron (or the 2D polygon) with the bounding box of its points.
struct ClipFace
{
    std::vector<Eigen::VectorXd> points;
    Eigen::VectorXd lo, hi;

    explicit ClipFace(std::vector<Eigen::VectorXd> p) : points(std::move(p))
    {
        lo = hi = points.front();
        for (const auto &x : points)
        {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    }
    /// True if every point lies strictly inside n^T x < c, whatever the rounding of n^T x: the
    /// support of the face's box in direction n, with a bound on the rounding of the dot product,
    /// stays below c. Such a face is kept as it is and adds no point to the cap.
    bool strictlyInside(const Eigen::VectorXd &n, double c) const
    {
        double support = 0.0, size = 0.0;
        for (Eigen::Index k = 0; k < n.size(); ++k)
        {
            support += n[k] >= 0.0 ? n[k] * hi[k] : n[k] * lo[k];
            size += std::abs(n[k]) * std::max(std::abs(lo[k]), std::abs(hi[k]));
        }
        return support + 1e-12 * (size + std::abs(c)) < c;
    }
};

/// The distinct points of \a faces (exact comparison), in the order they first occur.
std::vector<Eigen::VectorXd> distinctPoints(const std::vector<ClipFace> &faces)
{
    std::vector<const Eigen::VectorXd *> all;
    for (const auto &f : faces)
        for (const auto &v : f.points)
            all.push_back(&v);
    // Sorted by value, then by first occurrence: the first of each run of equal points is kept.
    std::vector<std::size_t> order(all.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    auto less = [&](std::size_t a, std::size_t b)
    {
        const Eigen::VectorXd &x = *all[a], &y = *all[b];
        for (Eigen::Index k = 0; k < x.size(); ++k)
            if (x[k] != y[k])
                return x[k] < y[k];
        return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    std::vector<char> keep(all.size(), 0);
    for (std::size_t i = 0; i < order.size(); ++i)
        keep[order[i]] = i == 0 || !(*all[order[i]] == *all[order[i - 1]]) ? 1 : 0;
    std::vector<Eigen::VectorXd> vertices;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (keep[i] != 0)
            vertices.push_back(*all[i]);
    return vertices;
}

/// The vertices of the box [lo, hi] cut by every halfspace N.row(i) x <= c[i], by clipping the
/// box with one halfspace after another: every step is an exact convex clip (no tolerance decides
/// which faces meet at a vertex), so degenerate vertices (more than d faces) and faces that pass
/// near but not through a vertex are handled alike. 3D keeps the polyhedron as its face polygons;
/// each clip closes it with the cap polygon of the new corners. A face whose box lies strictly
/// inside a halfspace is kept without visiting its points (the clip would return it unchanged), so
/// that a part of F faces costs O(F) box tests per halfspace and points only near its plane.
std::vector<Eigen::VectorXd> clippedBoxVertices(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi,
                                                const Eigen::MatrixXd &N, const Eigen::VectorXd &c)
{
    const auto d = lo.size();
    std::vector<ClipFace> faces;
    if (d == 2)
        faces.emplace_back(std::vector<Eigen::VectorXd>{Eigen::Vector2d(lo[0], lo[1]), Eigen::Vector2d(hi[0], lo[1]),
                                                        Eigen::Vector2d(hi[0], hi[1]), Eigen::Vector2d(lo[0], hi[1])});
    else
    {
        auto corner = [&](int k) -> Eigen::VectorXd
        { return Eigen::Vector3d(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]); };
        // The six faces, each as the corner bits that vary over it (any cyclic order will do).
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side)
            {
                const int fixed = side << axis, b1 = 1 << ((axis + 1) % 3), b2 = 1 << ((axis + 2) % 3);
                faces.emplace_back(std::vector<Eigen::VectorXd>{corner(fixed), corner(fixed | b1),
                                                                corner(fixed | b1 | b2), corner(fixed | b2)});
            }
    }
    for (Eigen::Index i = 0; i < N.rows(); ++i)
    {
        const Eigen::VectorXd n = N.row(i).transpose();
        std::vector<Eigen::VectorXd> cap;
        std::vector<ClipFace> next;
        next.reserve(faces.size() + 1);
        for (auto &f : faces)
        {
            if (f.strictlyInside(n, c[i]))
            {
                next.push_back(std::move(f));
                continue;
            }
            auto clipped = clipPolygon(f.points, n, c[i], d == 3 ? &cap : nullptr);
            if (clipped.size() >= 3)
                next.emplace_back(std::move(clipped));
        }
        if (d == 3)
        {
            auto ring = planarRing(std::move(cap), n);
            if (!ring.empty())
                next.emplace_back(std::move(ring));
        }
        faces = std::move(next);
    }
    return distinctPoints(faces);
}
} // namespace

ConvexPolytope ConvexPolytope::inflated(double r) const
{
    if (r == 0.0)
        return *this;
    if (!(r > 0.0) || !std::isfinite(r))
        throw std::invalid_argument("inflation radius must be non-negative and finite");
    const unsigned d = dimension();
    // The faces grow by r (normals are unit). Alone they would turn sharp corners into long
    // spikes, so the result is also cut by the bounding box grown by r: both contain every point
    // within r of the polytope, hence so does their intersection (still an over-approximation).
    // The grown box is exactly the bounding box of P + B_r (rounded outwards), and it is the
    // result's box: culling and the segment broadphase skip a part by its box, so the box must
    // contain the whole inflated part.
    Eigen::VectorXd lo(d), hi(d);
    for (unsigned i = 0; i < d; ++i)
    {
        lo[i] = std::nextafter(lower_[i] - r, -std::numeric_limits<double>::infinity());
        hi[i] = std::nextafter(upper_[i] + r, std::numeric_limits<double>::infinity());
    }

    std::vector<Eigen::RowVectorXd> normals;
    std::vector<double> offsets;
    for (Eigen::Index i = 0; i < normals_.rows(); ++i)
    {
        normals.push_back(normals_.row(i));
        offsets.push_back(std::nextafter(offsets_[i] + r, std::numeric_limits<double>::infinity()));
    }
    const auto grownFaces = static_cast<Eigen::Index>(normals.size());
    for (unsigned i = 0; i < d; ++i)
        for (int sg : {1, -1})
        {
            Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(d);
            a[i] = sg;
            const double off = sg > 0 ? hi[i] : -lo[i];
            bool duplicate = false;
            for (std::size_t k = 0; k < normals.size() && !duplicate; ++k)
                duplicate = (normals[k] - a).norm() < 1e-12 && offsets[k] <= off + 1e-12;
            if (!duplicate)
            {
                normals.push_back(a);
                offsets.push_back(off);
            }
        }
    Eigen::MatrixXd N(normals.size(), d);
    Eigen::VectorXd c(offsets.size());
    for (std::size_t k = 0; k < normals.size(); ++k)
    {
        N.row(k) = normals[k];
        c[k] = offsets[k];
    }

    // The vertices of the grown faces cut by the box, from the halfspaces alone; clamped into the
    // box against rounding of the new corners.
    std::vector<Eigen::VectorXd> vertices = clippedBoxVertices(lo, hi, N.topRows(grownFaces), c.head(grownFaces));
    for (auto &v : vertices)
        v = v.cwiseMax(lo).cwiseMin(hi);
    if (vertices.size() < d + 1)
        throw std::invalid_argument("ConvexPolytope::inflated: the grown faces leave no volume");
    ConvexPolytope out(std::move(N), std::move(c), std::move(vertices));
    out.lower_ = lo;
    out.upper_ = hi;
    return out;
}

std::vector<ConvexPolytope> convexParts(const Region &region, bool overApproximate)
{
    region.validate();
    switch (region.kind)
    {
    case Region::Kind::Box:
        return {ConvexPolytope::box(region.min, region.max)};
    case Region::Kind::Polygon:
    {
        if (isConvexPolygon(region.vertices))
            return {ConvexPolytope::convexPolygon(region.vertices)};
        std::vector<ConvexPolytope> parts;
        for (const auto &p : partitionConvex(region.vertices))
            parts.push_back(ConvexPolytope::convexPolygon(p));
        return parts;
    }
    case Region::Kind::Ball:
        if (!overApproximate)
            return {ConvexPolytope::inscribedInBall(region.center, region.radius)};
        if (region.center.size() == 2)
            return {regularPolygon(region.center, region.radius / std::cos(M_PI / kBallSides))};
        return {ConvexPolytope::box(region.center.array() - region.radius, region.center.array() + region.radius)};
    }
    return {};
}
} // namespace gbt::geometry
