#include "gbt/geometry/TriangleMesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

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

std::vector<TriangleMesh> TriangleMesh::components() const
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
    std::map<int, std::size_t> index;
    std::vector<TriangleMesh> out;
    std::vector<std::map<int, int>> local;
    for (const auto &t : triangles)
    {
        const int root = find(t[0]);
        auto it = index.find(root);
        if (it == index.end())
        {
            it = index.emplace(root, out.size()).first;
            out.emplace_back();
            local.emplace_back();
        }
        TriangleMesh &m = out[it->second];
        auto &map = local[it->second];
        std::array<int, 3> nt{};
        for (int k = 0; k < 3; ++k)
        {
            auto v = map.find(t[static_cast<std::size_t>(k)]);
            if (v == map.end())
            {
                v = map.emplace(t[static_cast<std::size_t>(k)], static_cast<int>(m.vertices.size())).first;
                m.vertices.push_back(vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
            }
            nt[static_cast<std::size_t>(k)] = v->second;
        }
        m.triangles.push_back(nt);
    }
    return out;
}

bool TriangleMesh::isClosed() const
{
    if (triangles.empty())
        return false;
    std::map<std::pair<int, int>, int> directed;
    for (const auto &t : triangles)
        for (int k = 0; k < 3; ++k)
            if (++directed[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}] > 1)
                return false; // an edge used twice in the same direction: inconsistent or non-manifold
    for (const auto &[edge, count] : directed)
        if (directed.find({edge.second, edge.first}) == directed.end())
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
