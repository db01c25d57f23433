// Mesh decomposition: exact convex decomposition (CGAL Nef) of a closed ~1000-face non-convex
// solid, the same loaded from the decomposition cache, and the 2D footprint partition of it; then
// load + repair + decomposition of every mesh of the corpus (scripts/generate_corpus.py), uncached and
// cached (the cache keyed on the mesh file's bytes: a hit runs neither assimp nor the repair).
// The solid is an extruded star polygon (star-shaped around its centre, so each cap is a fan):
// n = 250 outline vertices give 2 n cap triangles and 2 n side triangles = 1000 faces.
#include "common.h"

#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/FootprintPartition.h"
#include "gbt/geometry/MeshLoader.h"

#include <benchmark/benchmark.h>
#include <chrono>
#include <cmath>
#include <filesystem>

namespace
{
using namespace gbt::geometry;

/// A closed, outward-oriented extruded star: \a n outline vertices alternating between radius 10
/// and 6 (non-convex), height 5.
TriangleMesh extrudedStar(int n)
{
    TriangleMesh m;
    for (double z : {0.0, 5.0})
    {
        for (int i = 0; i < n; ++i)
        {
            const double a = 2.0 * M_PI * i / n, r = i % 2 == 0 ? 10.0 : 6.0;
            m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
        }
    }
    const int bottom = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0.0, 0.0, 0.0);
    m.vertices.emplace_back(0.0, 0.0, 5.0);
    const int top = bottom + 1;
    for (int i = 0; i < n; ++i)
    {
        const int j = (i + 1) % n;
        m.triangles.push_back({bottom, j, i});      // bottom cap, facing -z
        m.triangles.push_back({top, n + i, n + j}); // top cap, facing +z
        m.triangles.push_back({i, j, n + j});       // side
        m.triangles.push_back({i, n + j, n + i});
    }
    return m;
}

const TriangleMesh &benchMesh()
{
    static const TriangleMesh m = extrudedStar(250);
    return m;
}

void BM_DecomposeExact1000(benchmark::State &state)
{
    const TriangleMesh &m = benchMesh();
    std::size_t parts = 0;
    for (auto _ : state)
    {
        const Decomposition d = decomposeMesh(m);
        parts = d.parts.size();
        benchmark::DoNotOptimize(parts);
    }
    state.counters["faces"] = static_cast<double>(m.triangles.size());
    state.counters["parts"] = static_cast<double>(parts);
    state.counters["closed"] = m.isClosed() ? 1.0 : 0.0;
}
BENCHMARK(BM_DecomposeExact1000)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_DecomposeCachedLoad1000(benchmark::State &state)
{
    const TriangleMesh &m = benchMesh();
    CacheSettings settings;
    settings.directory = (std::filesystem::temp_directory_path() / "gbt_bench_cache").string();
    DecompositionCache cache(settings);
    cache.decompose(m, {}); // fill (or reuse) the cache entry
    bool hit = false;
    for (auto _ : state)
    {
        const Decomposition d = cache.decompose(m, {}, &hit);
        benchmark::DoNotOptimize(d.parts.data());
    }
    state.counters["hit"] = hit ? 1.0 : 0.0;
}
BENCHMARK(BM_DecomposeCachedLoad1000)->Unit(benchmark::kMillisecond);

void BM_Footprint1000(benchmark::State &state)
{
    const TriangleMesh &m = benchMesh();
    std::size_t parts = 0;
    for (auto _ : state)
    {
        const Footprint f = footprintPartition(m);
        parts = f.parts.size();
        benchmark::DoNotOptimize(parts);
    }
    state.counters["parts"] = static_cast<double>(parts);
}
BENCHMARK(BM_Footprint1000)->Unit(benchmark::kMillisecond);
} // namespace

namespace
{
/// The corpus meshes (scripts/generate_corpus.py): the small committed ones and the full-size ones
/// generated into the build folder.
const char *const kCorpus[] = {"double_sided", "cracked",     "room_walls", "trap",  "twisted_small",
                               "city_small",   "world_small", "twisted",    "world", "city"};

/// The corpus mesh \a name's file, or "" after SkipWithError if it was not generated.
std::string corpusFile(benchmark::State &state, const std::string &name)
{
    const std::string path = gbt::bench::corpusMeshPath(name);
    if (path.empty())
        state.SkipWithError((name + ".obj not generated (needs Python 3 at configure time)").c_str());
    return path;
}

/// Load (assimp), repair and decomposition of a corpus mesh with the default options, uncached;
/// counters per mesh for the report. Iterations(1): the large ones take long.
void BM_DecomposeCorpus(benchmark::State &state, const std::string &name)
{
    const std::string path = corpusFile(state, name);
    if (path.empty())
        return;
    CacheSettings off;
    off.enabled = false;
    MeshDecomposition m;
    for (auto _ : state)
    {
        m = DecompositionCache(off).decomposeFile(path, {}, {}, {});
        benchmark::DoNotOptimize(m.decomposition.parts.data());
    }
    std::size_t closed = 0, repaired = 0;
    for (const auto &c : m.decomposition.components)
        closed += c.closed ? 1 : 0;
    for (const auto &c : m.repair.components)
        repaired += c.summary() != "none" ? 1 : 0;
    state.counters["triangles"] = static_cast<double>(m.mesh.triangles.size());
    state.counters["components"] = static_cast<double>(m.decomposition.components.size());
    state.counters["closed_components"] = static_cast<double>(closed);
    state.counters["repaired_components"] = static_cast<double>(repaired);
    state.counters["parts"] = static_cast<double>(m.decomposition.parts.size());
    state.counters["repair_s"] = m.repair.seconds;
    state.counters["decompose_s"] = m.decomposition.seconds;
}

/// The same, loaded from the decomposition cache (filled first if needed): a hit reads the mesh
/// file's bytes and the cache file, neither assimp nor the repair runs.
void BM_DecomposeCorpusCached(benchmark::State &state, const std::string &name)
{
    const std::string path = corpusFile(state, name);
    if (path.empty())
        return;
    CacheSettings settings;
    settings.directory = (std::filesystem::temp_directory_path() / "gbt_bench_cache").string();
    DecompositionCache cache(settings);
    cache.decomposeFile(path, {}, {}, {}); // fill (or reuse) the cache entry
    bool hit = false;
    std::size_t parts = 0;
    for (auto _ : state)
    {
        const MeshDecomposition m = cache.decomposeFile(path, {}, {}, {}, &hit);
        parts = m.decomposition.parts.size();
        benchmark::DoNotOptimize(m.mesh.vertices.data());
    }
    state.counters["parts"] = static_cast<double>(parts);
    state.counters["hit"] = hit ? 1.0 : 0.0;
    state.counters["mesh_file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

/// decomposeMesh() alone (the mesh loaded and repaired once) on \a threads worker threads: wall
/// and process CPU time (every thread's), so that the two runs show the parallel speed-up and
/// its overhead side by side.
void BM_DecomposeCorpusThreads(benchmark::State &state, const std::string &name, unsigned threads)
{
    const std::string path = corpusFile(state, name);
    if (path.empty())
        return;
    RepairReport repair;
    const TriangleMesh mesh = loadMesh(path, {}, {}, &repair);
    DecompositionOptions options;
    options.margin = repair.maxDisplacement;
    options.threads = threads;
    std::size_t parts = 0;
    for (auto _ : state)
    {
        const Decomposition d = decomposeMesh(mesh, options);
        parts = d.parts.size();
        benchmark::DoNotOptimize(parts);
    }
    state.counters["threads"] = threads;
    state.counters["parts"] = static_cast<double>(parts);
}

const bool kCorpusRegistered = []
{
    for (const char *name : {"city", "world"})
        for (unsigned threads : {1u, 2u})
            benchmark::RegisterBenchmark(
                (std::string("BM_DecomposeCorpusThreads/") + name + "/" + std::to_string(threads)).c_str(),
                BM_DecomposeCorpusThreads, name, threads)
                ->Unit(benchmark::kMillisecond)
                ->Iterations(1)
                ->MeasureProcessCPUTime()
                ->UseRealTime();
    for (const char *name : kCorpus)
    {
        benchmark::RegisterBenchmark((std::string("BM_DecomposeCorpus/") + name).c_str(), BM_DecomposeCorpus, name)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
        benchmark::RegisterBenchmark((std::string("BM_DecomposeCorpusCached/") + name).c_str(),
                                     BM_DecomposeCorpusCached, name)
            ->Unit(benchmark::kMillisecond);
    }
    return true;
}();
} // namespace
