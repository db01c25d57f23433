#include "gbt/geometry/ConvexDecomposition.h"

#include "gbt/geometry/SolidCover.h"
#include "gbt/geometry/SurfaceShell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace gbt::geometry
{
// Defined in cgal/ConvexDecomposition3.cpp (the internal CGAL library).
std::vector<std::vector<Eigen::Vector3d>> convexDecompositionCgal(const TriangleMesh &mesh);

namespace
{
using Clock = std::chrono::steady_clock;

/// True if every vertex lies on the inner side of every face plane (within \a tol): the solid is
/// its hull. (The hull covers the solid in any case; the test only decides whether it is tight.)
bool isConvex(const TriangleMesh &c, double tol)
{
    for (const auto &t : c.triangles)
    {
        const Eigen::Vector3d a = c.vertices[static_cast<std::size_t>(t[0])];
        const Eigen::Vector3d n =
            (c.vertices[static_cast<std::size_t>(t[1])] - a).cross(c.vertices[static_cast<std::size_t>(t[2])] - a);
        const double len = n.norm();
        if (!(len > 0.0))
            continue;
        for (const auto &v : c.vertices)
            if (n.dot(v - a) > tol * len)
                return false;
    }
    return true;
}

struct ComponentResult
{
    std::vector<ConvexPolytope> parts;
    ComponentReport report;
};

/// Shared state of one decomposeMesh() call.
struct Context
{
    const DecompositionOptions &options;
    double eps;
    Clock::time_point start;
};

ComponentResult decomposeComponent(const TriangleMesh &c, Context &ctx)
{
    const DecompositionOptions &o = ctx.options;
    ComponentResult out;
    ComponentReport &report = out.report;
    report.triangles = c.triangles.size();
    report.closed = c.isClosed() && c.signedVolume() > 0.0;
    if (report.closed)
    {
        Eigen::Vector3d lo, hi;
        c.bounds(lo, hi);
        if (isConvex(c, 1e-9 * std::max(1.0, (hi - lo).norm())))
        {
            try
            {
                out.parts.push_back(hullWithMargin(c.vertices, ctx.eps));
                report.method = "convex";
                report.parts = 1;
                return out;
            }
            catch (const std::invalid_argument &)
            {
                // flat (no volume): decomposed below like any other solid
            }
        }
        std::string why;
        if (c.triangles.size() > o.maxExactFaces)
            why = std::to_string(c.triangles.size()) + " faces > max_exact_faces " + std::to_string(o.maxExactFaces);
        else if (std::chrono::duration<double>(Clock::now() - ctx.start).count() > o.exactSeconds)
            why = "exact_seconds budget of " + std::to_string(o.exactSeconds) + " s spent";
        else
        {
            try
            {
                // Concurrent calls are safe (see cgal/ConvexDecomposition3.cpp): exact
                // decompositions of different components run in parallel.
                const std::vector<std::vector<Eigen::Vector3d>> pieces = convexDecompositionCgal(c);
                for (const auto &pts : pieces)
                {
                    try
                    {
                        out.parts.push_back(hullWithMargin(pts, ctx.eps));
                    }
                    catch (const std::invalid_argument &)
                    {
                        ++report.droppedSlivers; // flat part: zero volume, no probability mass
                    }
                }
                report.method = "exact";
                report.parts = out.parts.size();
                return out;
            }
            catch (const std::exception &e)
            {
                out.parts.clear();
                report.droppedSlivers = 0;
                why = std::string("exact failed: ") + e.what();
            }
        }
        SolidCoverOptions cover;
        cover.resolution = o.coverResolution;
        cover.margin = ctx.eps;
        out.parts = solidCover(c, cover);
        report.method = "cover (" + why + ")";
        report.parts = out.parts.size();
        return out;
    }
    report.method = "not closed, ";
    bool slabs = o.fallback == MeshFallback::Slabs;
    if (!slabs)
    {
        try
        {
            out.parts.push_back(hullWithMargin(c.vertices, ctx.eps));
            report.method += "hull";
        }
        catch (const std::invalid_argument &)
        {
            slabs = true; // a planar component has no volume to hull
            report.method += "planar, ";
        }
    }
    if (slabs)
    {
        report.method += "slabs";
        out.parts = surfaceShell(c, o.minThickness, ctx.eps);
    }
    report.parts = out.parts.size();
    return out;
}
} // namespace

ConvexPolytope convexHull3(const std::vector<Eigen::Vector3d> &points)
{
    return hullWithMargin(points, 0.0);
}

Decomposition decomposeMesh(const TriangleMesh &mesh, const DecompositionOptions &options)
{
    if (!(options.minThickness > 0.0) || !std::isfinite(options.minThickness))
        throw std::invalid_argument("decomposeMesh: minThickness must be positive");
    if (!(options.margin >= 0.0) || !std::isfinite(options.margin))
        throw std::invalid_argument("decomposeMesh: margin must be non-negative");
    if (options.coverResolution == 0)
        throw std::invalid_argument("decomposeMesh: coverResolution must be positive");
    if (!(options.exactSeconds >= 0.0))
        throw std::invalid_argument("decomposeMesh: exactSeconds must be non-negative");
    Eigen::Vector3d lo, hi;
    mesh.bounds(lo, hi);
    Context ctx{options, std::max(options.margin, 1e-9 * std::max(1.0, (hi - lo).norm())), Clock::now()};

    const std::vector<TriangleMesh> components = mesh.components();
    const std::size_t K = components.size();
    std::vector<ComponentResult> results(K);
    // Largest first (better load balance), results stored by component index.
    std::vector<std::size_t> order(K);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b)
                     { return components[a].triangles.size() > components[b].triangles.size(); });
    util::Progress progress("decompose", mesh.triangles.size(), options.progress, "triangles");
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failureMutex;
    auto worker = [&]
    {
        for (std::size_t i = next++; i < K; i = next++)
        {
            const std::size_t c = order[i];
            try
            {
                results[c] = decomposeComponent(components[c], ctx);
            }
            catch (...)
            {
                std::lock_guard<std::mutex> lock(failureMutex);
                if (!failure)
                    failure = std::current_exception();
            }
            progress.advance(components[c].triangles.size());
        }
    };
    unsigned threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(K, 1)));
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t)
        pool.emplace_back(worker);
    worker();
    for (auto &t : pool)
        t.join();
    progress.finish();
    if (failure)
        std::rethrow_exception(failure);

    Decomposition out;
    for (auto &r : results)
    {
        out.parts.insert(out.parts.end(), std::make_move_iterator(r.parts.begin()),
                         std::make_move_iterator(r.parts.end()));
        out.components.push_back(std::move(r.report));
    }
    out.seconds = std::chrono::duration<double>(Clock::now() - ctx.start).count();
    return out;
}
} // namespace gbt::geometry
