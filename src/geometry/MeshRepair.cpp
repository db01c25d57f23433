#include "gbt/geometry/MeshRepair.h"

#include "cgal/MeshRepairCgal.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace gbt::geometry
{
namespace
{
using Cell = std::tuple<long long, long long, long long>;

struct CellHash
{
    static std::uint64_t mix(std::uint64_t x)
    {
        // splitmix64 finaliser: every input bit reaches every output bit (raw double bits of
        // round coordinates end in long runs of zeros).
        x += 0x9e3779b97f4a7c15ULL;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        return x ^ (x >> 31);
    }
    std::size_t operator()(const Cell &c) const
    {
        return static_cast<std::size_t>(
            mix(static_cast<std::uint64_t>(std::get<0>(c)) ^
                mix(static_cast<std::uint64_t>(std::get<1>(c)) ^ mix(static_cast<std::uint64_t>(std::get<2>(c))))));
    }
};

Cell cellOf(const Eigen::Vector3d &p, double size)
{
    return {static_cast<long long>(std::floor(p.x() / size)), static_cast<long long>(std::floor(p.y() / size)),
            static_cast<long long>(std::floor(p.z() / size))};
}

std::array<int, 3> sortedKey(const std::array<int, 3> &t)
{
    std::array<int, 3> k = t;
    std::sort(k.begin(), k.end());
    return k;
}

std::pair<int, int> undirected(int a, int b)
{
    return {std::min(a, b), std::max(a, b)};
}

struct PairHash
{
    std::size_t operator()(const std::pair<int, int> &e) const
    {
        return std::hash<std::uint64_t>()((static_cast<std::uint64_t>(static_cast<std::uint32_t>(e.first)) << 32) |
                                          static_cast<std::uint32_t>(e.second));
    }
};

struct TriangleHash
{
    std::size_t operator()(const std::array<int, 3> &t) const
    {
        return PairHash()({t[0], t[1]}) * 31u + std::hash<int>()(t[2]);
    }
};

/// Per-component counts while the components are not known yet (attributed to a vertex).
struct VertexCounts
{
    std::vector<std::size_t> merged, degenerate, duplicates, tJunctions;
    explicit VertexCounts(std::size_t n) : merged(n, 0), degenerate(n, 0), duplicates(n, 0), tJunctions(n, 0) {}
};

/// Removes collapsed and repeated triangles; collapsed ones whose snapped segment or point is no
/// edge or vertex of a kept triangle are returned in \a isolated (indices into the input).
std::vector<std::array<int, 3>> dropDegenerate(const std::vector<std::array<int, 3>> &in, VertexCounts &counts,
                                               std::vector<std::size_t> &isolated)
{
    std::unordered_set<std::array<int, 3>, TriangleHash> seen;
    seen.reserve(in.size());
    std::vector<std::array<int, 3>> kept;
    std::vector<std::size_t> collapsed;
    for (std::size_t i = 0; i < in.size(); ++i)
    {
        const auto &t = in[i];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        {
            collapsed.push_back(i);
            continue;
        }
        if (!seen.insert(sortedKey(t)).second)
        {
            ++counts.duplicates[static_cast<std::size_t>(t[0])];
            continue;
        }
        kept.push_back(t);
    }
    std::unordered_set<std::pair<int, int>, PairHash> edges;
    std::unordered_set<int> vertices;
    if (collapsed.empty())
        return kept;
    for (const auto &t : kept)
        for (std::size_t k = 0; k < 3; ++k)
        {
            edges.insert(undirected(t[k], t[(k + 1) % 3]));
            vertices.insert(t[k]);
        }
    for (std::size_t i : collapsed)
    {
        const auto &t = in[i];
        const int a = t[0], b = t[0] == t[1] ? t[2] : t[1];
        const bool onSurface = a == b ? vertices.count(a) > 0 : edges.count(undirected(a, b)) > 0;
        if (onSurface)
            ++counts.degenerate[static_cast<std::size_t>(a)];
        else
            isolated.push_back(i);
    }
    return kept;
}

/// Splits border edges at border vertices lying within \a tol of them; returns the largest
/// distance of such a vertex from its edge.
double splitTJunctions(const std::vector<Eigen::Vector3d> &points, std::vector<std::array<int, 3>> &triangles,
                       double tol, VertexCounts &counts)
{
    double worst = 0.0;
    for (int pass = 0; pass < 4; ++pass)
    {
        // (edge, triangle) sorted by edge: an edge that occurs once is a border edge.
        std::vector<std::pair<std::pair<int, int>, std::size_t>> edges;
        edges.reserve(3 * triangles.size());
        for (std::size_t i = 0; i < triangles.size(); ++i)
            for (std::size_t k = 0; k < 3; ++k)
                edges.push_back({undirected(triangles[i][k], triangles[i][(k + 1) % 3]), i});
        std::sort(edges.begin(), edges.end());
        std::vector<std::pair<int, int>> border;
        std::map<std::pair<int, int>, std::size_t> owner;
        std::set<int> borderVertices;
        double length = 0.0;
        for (std::size_t i = 0; i < edges.size();)
        {
            std::size_t j = i + 1;
            while (j < edges.size() && edges[j].first == edges[i].first)
                ++j;
            if (j == i + 1)
            {
                const auto e = edges[i].first;
                border.push_back(e);
                owner[e] = edges[i].second;
                borderVertices.insert(e.first);
                borderVertices.insert(e.second);
                length +=
                    (points[static_cast<std::size_t>(e.first)] - points[static_cast<std::size_t>(e.second)]).norm();
            }
            i = j;
        }
        if (border.empty())
            return worst;
        const double size = std::max(tol, length / static_cast<double>(border.size()));
        std::unordered_map<Cell, std::vector<int>, CellHash> grid;
        for (int v : borderVertices)
            grid[cellOf(points[static_cast<std::size_t>(v)], size)].push_back(v);
        // Per triangle: the points to insert on each of its edges (parameter along the edge).
        std::map<std::size_t, std::array<std::vector<std::pair<double, int>>, 3>> splits;
        for (const auto &e : border)
        {
            const Eigen::Vector3d a = points[static_cast<std::size_t>(e.first)];
            const Eigen::Vector3d b = points[static_cast<std::size_t>(e.second)];
            const Eigen::Vector3d d = b - a;
            const double len2 = d.squaredNorm();
            if (!(len2 > 0.0))
                continue;
            const Cell lo = cellOf(a.cwiseMin(b) - Eigen::Vector3d::Constant(tol), size);
            const Cell hi = cellOf(a.cwiseMax(b) + Eigen::Vector3d::Constant(tol), size);
            const double cells = static_cast<double>(std::get<0>(hi) - std::get<0>(lo) + 1) *
                                 static_cast<double>(std::get<1>(hi) - std::get<1>(lo) + 1) *
                                 static_cast<double>(std::get<2>(hi) - std::get<2>(lo) + 1);
            if (cells > 1e5)
                continue; // a very long edge among short ones: left as it is (no surface is lost)
            const std::size_t tri = owner.at(e);
            const auto &t = triangles[tri];
            std::size_t slot = 0;
            for (std::size_t k = 0; k < 3; ++k)
                if (undirected(t[k], t[(k + 1) % 3]) == e)
                    slot = k;
            const bool forward = t[slot] == e.first;
            for (long long x = std::get<0>(lo); x <= std::get<0>(hi); ++x)
                for (long long y = std::get<1>(lo); y <= std::get<1>(hi); ++y)
                    for (long long z = std::get<2>(lo); z <= std::get<2>(hi); ++z)
                    {
                        const auto it = grid.find({x, y, z});
                        if (it == grid.end())
                            continue;
                        for (int v : it->second)
                        {
                            if (v == e.first || v == e.second)
                                continue;
                            const Eigen::Vector3d p = points[static_cast<std::size_t>(v)];
                            const double s = (p - a).dot(d) / len2;
                            const double L = std::sqrt(len2);
                            if (s * L <= tol || (1.0 - s) * L <= tol)
                                continue;
                            const double dist = (a + s * d - p).norm();
                            if (dist > tol)
                                continue;
                            worst = std::max(worst, dist);
                            splits[tri][slot].emplace_back(forward ? s : 1.0 - s, v);
                            ++counts.tJunctions[static_cast<std::size_t>(v)];
                        }
                    }
        }
        if (splits.empty())
            return worst;
        std::vector<std::array<int, 3>> out;
        for (std::size_t i = 0; i < triangles.size(); ++i)
        {
            const auto it = splits.find(i);
            if (it == splits.end())
            {
                out.push_back(triangles[i]);
                continue;
            }
            // Split one edge per pass (the others, if any, in the next pass): a fan from the
            // opposite corner keeps the orientation.
            const auto &t = triangles[i];
            std::size_t slot = 0;
            while (it->second[slot].empty())
                ++slot;
            auto pts = it->second[slot];
            std::sort(pts.begin(), pts.end());
            const int a = t[slot], b = t[(slot + 1) % 3], c = t[(slot + 2) % 3];
            int prev = a;
            for (const auto &[s, v] : pts)
            {
                if (v == prev)
                    continue;
                out.push_back({prev, v, c});
                prev = v;
            }
            out.push_back({prev, b, c});
        }
        triangles = std::move(out);
    }
    return worst;
}
} // namespace

std::string ComponentRepair::summary() const
{
    std::ostringstream s;
    const char *sep = "";
    auto item = [&](std::size_t n, const char *what)
    {
        if (n == 0)
            return;
        s << sep << n << ' ' << what;
        sep = ", ";
    };
    item(mergedPoints, "points merged");
    item(degenerate, "degenerate removed");
    item(duplicates, "duplicates removed");
    item(tJunctions, "T-junctions split");
    item(flipped, "flipped");
    item(stitched, "edges stitched");
    item(holesFilled, "holes filled");
    item(holeTriangles, "hole triangles");
    if (closedByRepair)
        s << sep << "closed by repair";
    const std::string out = s.str();
    return out.empty() ? "none" : out;
}

RepairReport repairMesh(TriangleMesh &mesh, const RepairOptions &options)
{
    if (!(options.weldTolerance >= 0.0) || !(options.maxHoleSize >= 0.0))
        throw std::invalid_argument("repairMesh: weldTolerance and maxHoleSize must be non-negative");
    const auto t0 = std::chrono::steady_clock::now();
    RepairReport report;
    Eigen::Vector3d lo, hi;
    mesh.bounds(lo, hi);
    const double diagonal = mesh.vertices.empty() ? 0.0 : (hi - lo).norm();
    const double exactTol = 1e-9 * std::max(1.0, diagonal);
    if (!options.enabled)
    {
        mesh.weld(exactTol);
        report.tolerance = exactTol;
        report.maxDisplacement = std::sqrt(3.0) * exactTol;
        for (const TriangleMesh &c : mesh.components())
        {
            ComponentRepair r;
            r.closed = c.isClosed() && c.signedVolume() > 0.0;
            report.components.push_back(r);
        }
        report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return report;
    }
    const double tol = std::max(options.weldTolerance * diagonal, exactTol);
    report.tolerance = tol;
    const TriangleMesh original = mesh;

    // (1) Merge: every point goes to the first earlier representative within tol (searched in
    // the 27 grid cells around it), or becomes a representative.
    std::unordered_map<Cell, std::vector<int>, CellHash> cells;
    std::vector<int> remap(mesh.vertices.size());
    std::vector<Eigen::Vector3d> points;
    std::vector<char> used(mesh.vertices.size(), 0);
    for (const auto &t : mesh.triangles)
        for (int v : t)
            used[static_cast<std::size_t>(v)] = 1;
    std::vector<std::size_t> sources; // referenced points moved onto each kept point
    double moved = 0.0;
    // Exact copies first (formats and importers repeat a point per face): one search per
    // distinct point.
    std::unordered_map<Cell, std::size_t, CellHash> exactCopies;
    exactCopies.reserve(mesh.vertices.size());
    auto bits = [](double x)
    {
        std::int64_t b = 0;
        x = x == 0.0 ? 0.0 : x; // -0 == +0
        std::memcpy(&b, &x, sizeof b);
        return static_cast<long long>(b);
    };
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    {
        const Eigen::Vector3d &p = mesh.vertices[i];
        const auto [copy, fresh] = exactCopies.emplace(Cell{bits(p.x()), bits(p.y()), bits(p.z())}, i);
        if (!fresh)
        {
            remap[i] = remap[copy->second];
            continue;
        }
        int found = -1;
        const Cell c = cellOf(p, tol);
        for (long long dx = -1; dx <= 1 && found < 0; ++dx)
            for (long long dy = -1; dy <= 1 && found < 0; ++dy)
                for (long long dz = -1; dz <= 1 && found < 0; ++dz)
                {
                    const auto it = cells.find({std::get<0>(c) + dx, std::get<1>(c) + dy, std::get<2>(c) + dz});
                    if (it == cells.end())
                        continue;
                    for (int r : it->second)
                        if ((points[static_cast<std::size_t>(r)] - p).norm() <= tol)
                        {
                            found = r;
                            break;
                        }
                }
        if (found < 0)
        {
            found = static_cast<int>(points.size());
            points.push_back(p);
            sources.push_back(0);
            cells[c].push_back(found);
        }
        remap[i] = found;
        const double d = (p - points[static_cast<std::size_t>(found)]).norm();
        moved = std::max(moved, d);
        // Exact copies (formats and importers repeat a point per face) are not repairs.
        sources[static_cast<std::size_t>(found)] += d > 0.0 && used[i] ? 1 : 0;
    }
    VertexCounts counts(points.size());
    for (std::size_t v = 0; v < points.size(); ++v)
        counts.merged[v] = sources[v];
    std::vector<std::array<int, 3>> snapped;
    snapped.reserve(mesh.triangles.size());
    for (const auto &t : mesh.triangles)
        snapped.push_back({remap[static_cast<std::size_t>(t[0])], remap[static_cast<std::size_t>(t[1])],
                           remap[static_cast<std::size_t>(t[2])]});

    // (3) before (2), so that repeated faces do not hide border edges; again after the splits.
    std::vector<std::size_t> isolated;
    std::vector<std::array<int, 3>> kept = dropDegenerate(snapped, counts, isolated);
    const double tDist = splitTJunctions(points, kept, tol, counts);
    {
        std::vector<std::size_t> none;
        kept = dropDegenerate(kept, counts, none);
    }
    report.maxDisplacement = moved + tDist + exactTol;

    // Compact and split into components.
    TriangleMesh snappedMesh;
    std::vector<int> compact(points.size(), -1);
    for (auto &t : kept)
        for (int &v : t)
        {
            auto &c = compact[static_cast<std::size_t>(v)];
            if (c < 0)
            {
                c = static_cast<int>(snappedMesh.vertices.size());
                snappedMesh.vertices.push_back(points[static_cast<std::size_t>(v)]);
            }
            v = c;
        }
    snappedMesh.triangles = std::move(kept);
    const std::vector<int> label = snappedMesh.componentLabels();
    const std::vector<TriangleMesh> comps = snappedMesh.components();
    std::vector<ComponentRepair> pre(comps.size());
    for (std::size_t v = 0; v < points.size(); ++v)
    {
        const int c = compact[v] < 0 ? -1 : label[static_cast<std::size_t>(compact[v])];
        if (c < 0)
            continue; // counts of points no kept triangle uses are not attributed
        ComponentRepair &r = pre[static_cast<std::size_t>(c)];
        r.mergedPoints += counts.merged[v];
        r.degenerate += counts.degenerate[v];
        r.duplicates += counts.duplicates[v];
        r.tJunctions += counts.tJunctions[v];
    }

    // (4) Per component: CGAL PMP where it is not closed already.
    util::Progress progress("repair", comps.size(), options.progress, "components");
    TriangleMesh result;
    std::vector<std::size_t> origin; // pre-component of each result triangle
    const double holeDiagonal = options.maxHoleSize * diagonal;
    auto append =
        [&](const std::vector<Eigen::Vector3d> &pts, const std::vector<std::array<int, 3>> &tris, std::size_t from)
    {
        const int base = static_cast<int>(result.vertices.size());
        result.vertices.insert(result.vertices.end(), pts.begin(), pts.end());
        for (const auto &t : tris)
        {
            result.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
            origin.push_back(from);
        }
    };
    for (std::size_t c = 0; c < comps.size(); ++c)
    {
        TriangleMesh comp = comps[c];
        ComponentRepair &r = pre[c];
        if (comp.isClosed())
        {
            if (comp.signedVolume() < 0.0)
            {
                for (auto &t : comp.triangles)
                    std::swap(t[1], t[2]);
                r.flipped += comp.triangles.size();
            }
            append(comp.vertices, comp.triangles, c);
        }
        else
        {
            try
            {
                const ComponentRepairCgal fixed =
                    repairComponentCgal(comp.vertices, comp.triangles, options.maxHoleEdges, holeDiagonal);
                r.duplicates += fixed.removed;
                r.flipped += fixed.flipped;
                r.stitched += fixed.stitched;
                r.holesFilled += fixed.holesFilled;
                r.holeTriangles += fixed.holeTriangles;
                append(fixed.points, fixed.triangles, c);
            }
            catch (const std::exception &)
            {
                append(comp.vertices, comp.triangles, c); // as after snapping (still covers the surface)
            }
        }
        progress.advance();
    }
    progress.finish();
    // Collapsed triangles off the repaired surface: kept apart with their original corners.
    for (std::size_t i : isolated)
    {
        const auto &t = original.triangles[i];
        const Eigen::Vector3d &a = original.vertices[static_cast<std::size_t>(t[0])];
        if (!((original.vertices[static_cast<std::size_t>(t[1])] - a)
                  .cross(original.vertices[static_cast<std::size_t>(t[2])] - a)
                  .norm() > 0.0))
            continue; // no area even as given: a segment or a point, of measure zero
        append({original.vertices[static_cast<std::size_t>(t[0])], original.vertices[static_cast<std::size_t>(t[1])],
                original.vertices[static_cast<std::size_t>(t[2])]},
               {{0, 1, 2}}, comps.size());
        ++report.isolatedSlivers;
    }

    // Report per component of the result (PMP may split a component at a non-manifold vertex:
    // the counts go to the first piece).
    const std::vector<int> finalLabel = result.componentLabels();
    const std::vector<TriangleMesh> finalComps = result.components();
    report.components.resize(finalComps.size());
    std::vector<char> attributed(comps.size() + 1, 0);
    for (std::size_t i = 0; i < result.triangles.size(); ++i)
    {
        const auto fc = static_cast<std::size_t>(finalLabel[static_cast<std::size_t>(result.triangles[i][0])]);
        const std::size_t from = origin[i];
        if (attributed[from] || from >= comps.size())
            continue;
        attributed[from] = 1;
        ComponentRepair &dst = report.components[fc];
        const ComponentRepair &src = pre[from];
        dst.mergedPoints += src.mergedPoints;
        dst.degenerate += src.degenerate;
        dst.duplicates += src.duplicates;
        dst.tJunctions += src.tJunctions;
        dst.flipped += src.flipped;
        dst.stitched += src.stitched;
        dst.holesFilled += src.holesFilled;
        dst.holeTriangles += src.holeTriangles;
    }
    for (std::size_t c = 0; c < finalComps.size(); ++c)
    {
        ComponentRepair &r = report.components[c];
        r.closed = finalComps[c].isClosed() && finalComps[c].signedVolume() > 0.0;
        r.closedByRepair = r.closed && r.summary() != "none";
    }
    mesh = std::move(result);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
}
} // namespace gbt::geometry
