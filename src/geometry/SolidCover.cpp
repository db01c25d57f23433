#include "gbt/geometry/SolidCover.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace gbt::geometry
{
namespace
{
/// Separating-axis test of a triangle (corners relative to the box centre) against a box of
/// half-size \a hs; true if they may overlap.
bool triangleMayTouchBox(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c, double hs)
{
    auto separated = [&](const Eigen::Vector3d &axis)
    {
        const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
        const double r = hs * axis.cwiseAbs().sum();
        return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
    };
    for (int k = 0; k < 3; ++k)
        if (separated(Eigen::Vector3d::Unit(k)))
            return false;
    const Eigen::Vector3d e[3] = {b - a, c - b, a - c};
    if (separated(e[0].cross(e[1])))
        return false;
    for (const auto &edge : e)
        for (int k = 0; k < 3; ++k)
            if (separated(Eigen::Vector3d::Unit(k).cross(edge)))
                return false;
    return true;
}

ConvexPolytope box(const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
{
    Eigen::MatrixXd N(6, 3);
    Eigen::VectorXd b(6);
    for (int k = 0; k < 3; ++k)
    {
        N.row(2 * k) = Eigen::Vector3d::Unit(k).transpose();
        b[2 * k] = hi[k];
        N.row(2 * k + 1) = -Eigen::Vector3d::Unit(k).transpose();
        b[2 * k + 1] = -lo[k];
    }
    std::vector<Eigen::VectorXd> vertices;
    for (int m = 0; m < 8; ++m)
        vertices.emplace_back(Eigen::Vector3d((m & 1) != 0 ? hi.x() : lo.x(), (m & 2) != 0 ? hi.y() : lo.y(),
                                              (m & 4) != 0 ? hi.z() : lo.z()));
    return ConvexPolytope(std::move(N), std::move(b), std::move(vertices));
}
} // namespace

std::vector<ConvexPolytope> solidCover(const TriangleMesh &surface, const SolidCoverOptions &options)
{
    if (surface.triangles.empty() || options.resolution == 0 || !(options.margin >= 0.0))
        throw std::invalid_argument("solidCover: needs triangles, a positive resolution and a non-negative margin");
    Eigen::Vector3d lo, hi;
    surface.bounds(lo, hi);
    const double longest = (hi - lo).maxCoeff();
    const double h = longest > 0.0 ? longest / static_cast<double>(options.resolution) : 1.0;
    // Two cells of padding on each side: the outer layer touches no triangle, so the flood fill
    // can start from all of it.
    const Eigen::Vector3d origin = lo - Eigen::Vector3d::Constant(2.0 * h);
    std::array<long, 3> n{};
    for (int k = 0; k < 3; ++k)
        n[static_cast<std::size_t>(k)] = static_cast<long>(std::ceil((hi[k] - lo[k]) / h)) + 4;
    const auto index = [&n](long i, long j, long k) { return static_cast<std::size_t>((k * n[1] + j) * n[0] + i); };
    enum : unsigned char
    {
        Unknown = 0,
        Surface = 1,
        Outside = 2
    };
    std::vector<unsigned char> cell(static_cast<std::size_t>(n[0] * n[1] * n[2]), Unknown);
    // Grown by a relative 1e-6 of a cell so that rounding never loses a touched cell.
    const double hs = 0.5 * h * (1.0 + 1e-6);
    for (const auto &t : surface.triangles)
    {
        const Eigen::Vector3d a = surface.vertices[static_cast<std::size_t>(t[0])];
        const Eigen::Vector3d b = surface.vertices[static_cast<std::size_t>(t[1])];
        const Eigen::Vector3d c = surface.vertices[static_cast<std::size_t>(t[2])];
        const Eigen::Vector3d tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
        std::array<long, 3> from{}, to{};
        for (int k = 0; k < 3; ++k)
        {
            const auto K = static_cast<std::size_t>(k);
            from[K] = std::max(0L, static_cast<long>(std::floor((tlo[k] - origin[k]) / h)) - 1);
            to[K] = std::min(n[K] - 1, static_cast<long>(std::floor((thi[k] - origin[k]) / h)) + 1);
        }
        for (long z = from[2]; z <= to[2]; ++z)
            for (long y = from[1]; y <= to[1]; ++y)
                for (long x = from[0]; x <= to[0]; ++x)
                {
                    unsigned char &s = cell[index(x, y, z)];
                    if (s == Surface)
                        continue;
                    const Eigen::Vector3d centre =
                        origin + h * Eigen::Vector3d(static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5,
                                                     static_cast<double>(z) + 0.5);
                    if (triangleMayTouchBox(a - centre, b - centre, c - centre, hs))
                        s = Surface;
                }
    }
    // Flood fill the outside through face-adjacent cells that touch no triangle.
    std::vector<std::size_t> stack;
    for (long z = 0; z < n[2]; ++z)
        for (long y = 0; y < n[1]; ++y)
            for (long x = 0; x < n[0]; ++x)
                if ((x == 0 || y == 0 || z == 0 || x == n[0] - 1 || y == n[1] - 1 || z == n[2] - 1) &&
                    cell[index(x, y, z)] == Unknown)
                {
                    cell[index(x, y, z)] = Outside;
                    stack.push_back(index(x, y, z));
                }
    while (!stack.empty())
    {
        const std::size_t i = stack.back();
        stack.pop_back();
        const long x = static_cast<long>(i) % n[0], y = (static_cast<long>(i) / n[0]) % n[1],
                   z = static_cast<long>(i) / (n[0] * n[1]);
        const long nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                               {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
        for (const auto &q : nb)
        {
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n[0] || q[1] >= n[1] || q[2] >= n[2])
                continue;
            unsigned char &s = cell[index(q[0], q[1], q[2])];
            if (s == Unknown)
            {
                s = Outside;
                stack.push_back(index(q[0], q[1], q[2]));
            }
        }
    }
    // Greedy merge of covered cells (surface or not reached) into boxes: along x, then y, then z.
    std::vector<char> taken(cell.size(), 0);
    auto pending = [&](long x, long y, long z) { return cell[index(x, y, z)] != Outside && !taken[index(x, y, z)]; };
    std::vector<ConvexPolytope> out;
    for (long z = 0; z < n[2]; ++z)
        for (long y = 0; y < n[1]; ++y)
            for (long x = 0; x < n[0]; ++x)
            {
                if (!pending(x, y, z))
                    continue;
                long x1 = x;
                while (x1 + 1 < n[0] && pending(x1 + 1, y, z))
                    ++x1;
                auto rowFree = [&](long yy, long zz)
                {
                    for (long xx = x; xx <= x1; ++xx)
                        if (!pending(xx, yy, zz))
                            return false;
                    return true;
                };
                long y1 = y;
                while (y1 + 1 < n[1] && rowFree(y1 + 1, z))
                    ++y1;
                long z1 = z;
                auto slabFree = [&](long zz)
                {
                    for (long yy = y; yy <= y1; ++yy)
                        if (!rowFree(yy, zz))
                            return false;
                    return true;
                };
                while (z1 + 1 < n[2] && slabFree(z1 + 1))
                    ++z1;
                for (long zz = z; zz <= z1; ++zz)
                    for (long yy = y; yy <= y1; ++yy)
                        for (long xx = x; xx <= x1; ++xx)
                            taken[index(xx, yy, zz)] = 1;
                const Eigen::Vector3d blo = origin + h * Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y),
                                                                         static_cast<double>(z));
                const Eigen::Vector3d bhi =
                    origin + h * Eigen::Vector3d(static_cast<double>(x1 + 1), static_cast<double>(y1 + 1),
                                                 static_cast<double>(z1 + 1));
                out.push_back(box(blo - Eigen::Vector3d::Constant(options.margin),
                                  bhi + Eigen::Vector3d::Constant(options.margin)));
            }
    return out;
}
} // namespace gbt::geometry
