#include "gbt/geometry/Region.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gbt::geometry
{
namespace
{
std::string text(double v)
{
    std::ostringstream out;
    out << v;
    return out.str();
}

[[noreturn]] void refuse(const char *shape, const std::string &reason)
{
    throw std::invalid_argument(std::string(shape) + ": " + reason);
}

/// Refuses a corner or centre \a v (named \a name) of \a shape unless it has 2 or 3 finite entries.
void checkPoint(const char *shape, const char *name, const Eigen::VectorXd &v)
{
    if (v.size() != 2 && v.size() != 3)
        refuse(shape,
               std::string(name) + ": expected 2 or 3 entries (a 2D or 3D workspace), got " + std::to_string(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            refuse(shape,
                   std::string(name) + "[" + std::to_string(i) + "] = " + text(v[i]) + " is not a finite number");
}
} // namespace

Region Region::box(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi)
{
    Region r;
    r.kind = Kind::Box;
    r.min = lo;
    r.max = hi;
    r.validate();
    return r;
}

Region Region::polygon(std::vector<Eigen::Vector2d> vertices)
{
    Region r;
    r.kind = Kind::Polygon;
    r.vertices = std::move(vertices);
    r.validate();
    return r;
}

Region Region::ball(const Eigen::VectorXd &c, double radius)
{
    Region r;
    r.kind = Kind::Ball;
    r.center = c;
    r.radius = radius;
    r.validate();
    return r;
}

void Region::validate() const
{
    switch (kind)
    {
    case Kind::Box:
        checkPoint("box", "min", min);
        checkPoint("box", "max", max);
        if (min.size() != max.size())
            refuse("box", "min has " + std::to_string(min.size()) + " entries, max " + std::to_string(max.size()));
        for (Eigen::Index i = 0; i < min.size(); ++i)
            if (min[i] > max[i])
                refuse("box", "min[" + std::to_string(i) + "] = " + text(min[i]) + " is above max[" +
                                  std::to_string(i) + "] = " + text(max[i]));
        return;
    case Kind::Ball:
        checkPoint("ball", "center", center);
        if (!(radius > 0.0) || !std::isfinite(radius))
            refuse("ball", "the radius must be a positive finite number (got " + text(radius) + ")");
        return;
    case Kind::Polygon:
        if (vertices.size() < 3)
            refuse("polygon", "needs at least 3 vertices (got " + std::to_string(vertices.size()) + ")");
        for (std::size_t i = 0; i < vertices.size(); ++i)
            if (!vertices[i].allFinite())
                refuse("polygon", "vertices[" + std::to_string(i) + "] = [" + text(vertices[i].x()) + ", " +
                                      text(vertices[i].y()) + "] is not a finite point");
        return;
    }
    throw std::invalid_argument("region: unknown kind");
}

unsigned Region::dimension() const
{
    switch (kind)
    {
    case Kind::Box:
        return static_cast<unsigned>(min.size());
    case Kind::Polygon:
        return 2;
    case Kind::Ball:
        return static_cast<unsigned>(center.size());
    }
    return 0;
}

bool Region::contains(const double *x) const
{
    switch (kind)
    {
    case Kind::Box:
        for (Eigen::Index i = 0; i < min.size(); ++i)
            if (x[i] < min[i] || x[i] > max[i])
                return false;
        return true;
    case Kind::Ball:
    {
        double s = 0.0;
        for (Eigen::Index i = 0; i < center.size(); ++i)
            s += (x[i] - center[i]) * (x[i] - center[i]);
        return s <= radius * radius;
    }
    case Kind::Polygon:
    {
        // Crossing-number test on the closed polygon.
        bool inside = false;
        const std::size_t n = vertices.size();
        for (std::size_t i = 0, j = n - 1; i < n; j = i++)
        {
            const Eigen::Vector2d &a = vertices[i];
            const Eigen::Vector2d &b = vertices[j];
            if ((a.y() > x[1]) != (b.y() > x[1]))
            {
                const double xc = a.x() + (x[1] - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
                if (x[0] < xc)
                    inside = !inside;
            }
        }
        return inside;
    }
    }
    return false;
}

void Region::bounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
{
    switch (kind)
    {
    case Kind::Box:
        lo = min;
        hi = max;
        return;
    case Kind::Ball:
        lo = center.array() - radius;
        hi = center.array() + radius;
        return;
    case Kind::Polygon:
        lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
        hi = -lo;
        for (const auto &v : vertices)
        {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
        }
        return;
    }
}

std::string Region::describe() const
{
    std::ostringstream out;
    switch (kind)
    {
    case Kind::Box:
        out << "box";
        for (Eigen::Index i = 0; i < min.size(); ++i)
            out << (i ? "x" : " ") << '[' << min[i] << ',' << max[i] << ']';
        break;
    case Kind::Ball:
        out << "ball r=" << radius;
        break;
    case Kind::Polygon:
        out << "polygon (" << vertices.size() << " vertices)";
        break;
    }
    return out.str();
}

double signedArea(const std::vector<Eigen::Vector2d> &p)
{
    double a = 0.0;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
    return 0.5 * a;
}

namespace
{
double cross(const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool onSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &q, const Eigen::Vector2d &r)
{
    return q.x() <= std::max(p.x(), r.x()) && q.x() >= std::min(p.x(), r.x()) && q.y() <= std::max(p.y(), r.y()) &&
           q.y() >= std::min(p.y(), r.y());
}

bool segmentsIntersect(const Eigen::Vector2d &p1, const Eigen::Vector2d &q1, const Eigen::Vector2d &p2,
                       const Eigen::Vector2d &q2)
{
    const double d1 = cross(p1, q1, p2), d2 = cross(p1, q1, q2), d3 = cross(p2, q2, p1), d4 = cross(p2, q2, q1);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return true;
    return (d1 == 0 && onSegment(p1, p2, q1)) || (d2 == 0 && onSegment(p1, q2, q1)) ||
           (d3 == 0 && onSegment(p2, p1, q2)) || (d4 == 0 && onSegment(p2, q1, q2));
}
} // namespace

bool isSimplePolygon(const std::vector<Eigen::Vector2d> &p)
{
    const std::size_t n = p.size();
    if (n < 3)
        return false;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            if (p[i] == p[j])
                return false;
    for (std::size_t i = 0; i < n; ++i)
    {
        const std::size_t i2 = (i + 1) % n;
        for (std::size_t j = i + 1; j < n; ++j)
        {
            const std::size_t j2 = (j + 1) % n;
            if (j == i2 || j2 == i)
                continue; // adjacent edges share a vertex
            if (segmentsIntersect(p[i], p[i2], p[j], p[j2]))
                return false;
        }
    }
    return std::abs(signedArea(p)) > 0.0;
}

bool isConvexPolygon(const std::vector<Eigen::Vector2d> &p)
{
    const std::size_t n = p.size();
    if (n < 3)
        return false;
    int sign = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % n], &d = p[(i + 2) % n];
        const double c = cross(a, b, d);
        if (std::abs(c) <= 1e-12 * (b - a).norm() * (d - a).norm())
            continue; // collinear up to rounding
        const int s = c > 0 ? 1 : -1;
        if (sign != 0 && s != sign)
            return false;
        sign = s;
    }
    return sign != 0 && isSimplePolygon(p);
}
} // namespace gbt::geometry
