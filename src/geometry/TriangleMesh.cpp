#include "gbt/geometry/TriangleMesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <unordered_set>

namespace gbt::geometry
{
void TriangleMesh::weld(double tolerance)
{
    // Snap to a grid of cell size tolerance and merge vertices in the same cell.
    std::map<std::tuple<long long, long long, long long>, int> cells;
    std::vector<int> remap(vertices.size());
    std::vector<Eigen::Vector3d> merged;
    const double inv = tolerance > 0.0 ? 1.0 / tolerance : 1e12;
    for (std::size_t i = 0; i < vertices.size(); ++i)
    {
        const auto key = std::make_tuple(std::llround(vertices[i].x() * inv), std::llround(vertices[i].y() * inv),
                                         std::llround(vertices[i].z() * inv));
        const auto it = cells.find(key);
        if (it != cells.end())
            remap[i] = it->second;
        else
        {
            remap[i] = static_cast<int>(merged.size());
            cells.emplace(key, remap[i]);
            merged.push_back(vertices[i]);
        }
    }
    std::set<std::array<int, 3>> seen;
    std::vector<std::array<int, 3>> kept;
    for (const auto &t : triangles)
    {
        const std::array<int, 3> r{remap[static_cast<std::size_t>(t[0])], remap[static_cast<std::size_t>(t[1])],
                                   remap[static_cast<std::size_t>(t[2])]};
        if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2])
            continue;
        std::array<int, 3> key = r;
        std::sort(key.begin(), key.end());
        if (!seen.insert(key).second)
            continue; // the same triangle again (either orientation)
        kept.push_back(r);
    }
    vertices = std::move(merged);
    triangles = std::move(kept);
}

std::vector<int> TriangleMesh::componentLabels() const
{
    std::vector<int> parent(vertices.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&parent](int v)
    {
        while (parent[static_cast<std::size_t>(v)] != v)
            v = parent[static_cast<std::size_t>(v)] =
                parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
        return v;
    };
    for (const auto &t : triangles)
        for (int k = 1; k < 3; ++k)
            parent[static_cast<std::size_t>(find(t[0]))] = find(t[k]);
    std::vector<int> rootLabel(vertices.size(), -1), label(vertices.size(), -1);
    int next = 0;
    for (const auto &t : triangles)
    {
        int &l = rootLabel[static_cast<std::size_t>(find(t[0]))];
        if (l < 0)
            l = next++;
        for (int v : t)
            label[static_cast<std::size_t>(v)] = l;
    }
    return label;
}

std::vector<TriangleMesh> TriangleMesh::components() const
{
    const std::vector<int> label = componentLabels();
    int count = 0;
    for (int l : label)
        count = std::max(count, l + 1);
    std::vector<TriangleMesh> out(static_cast<std::size_t>(count));
    // Sizes first (one allocation per component and array, no regrowth).
    std::vector<std::size_t> vertexCount(out.size(), 0), triangleCount(out.size(), 0);
    for (int l : label)
        if (l >= 0)
            ++vertexCount[static_cast<std::size_t>(l)];
    for (const auto &t : triangles)
        ++triangleCount[static_cast<std::size_t>(label[static_cast<std::size_t>(t[0])])];
    for (std::size_t c = 0; c < out.size(); ++c)
    {
        out[c].vertices.reserve(vertexCount[c]);
        out[c].triangles.reserve(triangleCount[c]);
    }
    std::vector<int> local(vertices.size(), -1);
    for (const auto &t : triangles)
    {
        TriangleMesh &m = out[static_cast<std::size_t>(label[static_cast<std::size_t>(t[0])])];
        std::array<int, 3> nt{};
        for (std::size_t k = 0; k < 3; ++k)
        {
            int &v = local[static_cast<std::size_t>(t[k])];
            if (v < 0)
            {
                v = static_cast<int>(m.vertices.size());
                m.vertices.push_back(vertices[static_cast<std::size_t>(t[k])]);
            }
            nt[k] = v;
        }
        m.triangles.push_back(nt);
    }
    return out;
}

bool TriangleMesh::isClosed() const
{
    if (triangles.empty())
        return false;
    // Directed edges as 64-bit keys: each must occur once, and its reverse too.
    auto key = [](int a, int b)
    { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
    std::unordered_set<std::uint64_t> directed;
    directed.reserve(3 * triangles.size());
    for (const auto &t : triangles)
        for (std::size_t k = 0; k < 3; ++k)
            if (!directed.insert(key(t[k], t[(k + 1) % 3])).second)
                return false; // an edge used twice in the same direction: inconsistent or non-manifold
    for (const auto &t : triangles)
        for (std::size_t k = 0; k < 3; ++k)
            if (directed.count(key(t[(k + 1) % 3], t[k])) == 0)
                return false; // a boundary edge
    return true;
}

double TriangleMesh::signedVolume() const
{
    double v = 0.0;
    for (const auto &t : triangles)
        v += vertices[static_cast<std::size_t>(t[0])].dot(
            vertices[static_cast<std::size_t>(t[1])].cross(vertices[static_cast<std::size_t>(t[2])]));
    return v / 6.0;
}

void TriangleMesh::bounds(Eigen::Vector3d &lo, Eigen::Vector3d &hi) const
{
    lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const auto &v : vertices)
    {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
}
} // namespace gbt::geometry
