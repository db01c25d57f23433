// gbt decompose: decomposes a mesh into convex parts (3D: exact or fallback per component; 2D:
// the partition of its footprint), reports what was done and writes the parts as a mesh.
#include "CliSupport.h"
#include "Commands.h"

#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/io/SceneExport.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

namespace gbt::cli
{
namespace
{
struct DecomposeArgs
{
    std::string mesh;
    std::string out;
    std::string fallback{"slabs"};
    double scale{1.0};
    geometry::DecompositionOptions decomposition;
    geometry::RepairOptions repair;
    bool noRepair{false};
    bool planar{false};
    bool noCache{false};
    bool quiet{false};
    std::string cacheDir;
};

int runDecompose(const DecomposeArgs &args)
{
    using Clock = std::chrono::steady_clock;
    if (!args.out.empty())
    {
        io::exportFormat(args.out); // a bad extension is an error before any work
        requireWritable("--out", args.out);
    }
    geometry::MeshPlacement placement;
    placement.scale = args.scale;
    const util::ProgressSink progress = [quiet = args.quiet](const std::string &line)
    {
        if (!quiet)
            std::cerr << "gbt: " << line << '\n';
    };
    geometry::RepairOptions repair = args.repair;
    repair.enabled = !args.noRepair;
    repair.progress = progress;
    geometry::CacheSettings settings;
    settings.enabled = !args.noCache;
    settings.directory = args.cacheDir;
    geometry::DecompositionCache cache(settings);

    // Load, repair and decompose in one cache lookup keyed on the file's bytes: a hit reads
    // neither the file's format nor repairs it.
    const auto t0 = Clock::now();
    bool hit = false;
    std::vector<geometry::ConvexPolytope> parts;
    double computeSeconds = 0.0;
    geometry::TriangleMesh mesh;
    geometry::RepairReport repairs;
    geometry::Decomposition decomposition;
    geometry::FootprintReport footprint;
    try
    {
        if (args.planar)
        {
            geometry::FootprintOptions options;
            options.minThickness = args.decomposition.minThickness;
            geometry::MeshFootprint f = cache.footprintFile(args.mesh, placement, repair, options, &hit);
            mesh = std::move(f.mesh);
            repairs = std::move(f.repair);
            footprint = f.footprint.report;
            parts = std::move(f.footprint.parts);
            computeSeconds = footprint.seconds;
        }
        else
        {
            geometry::DecompositionOptions options = args.decomposition;
            options.fallback = args.fallback == "hull" ? geometry::MeshFallback::Hull : geometry::MeshFallback::Slabs;
            options.progress = progress;
            geometry::MeshDecomposition m = cache.decomposeFile(args.mesh, placement, repair, options, &hit);
            mesh = std::move(m.mesh);
            repairs = std::move(m.repair);
            decomposition = std::move(m.decomposition);
            parts = std::move(decomposition.parts);
            computeSeconds = decomposition.seconds;
        }
    }
    catch (const geometry::MeshError &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kBadInput;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::cout << "mesh " << args.mesh << ": " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
              << " triangles after repair (" << seconds(repairs.seconds) << " s, snapping tolerance "
              << repairs.tolerance << " m, surface moved by at most " << repairs.maxDisplacement << " m";
    if (repairs.isolatedSlivers > 0)
        std::cout << ", " << repairs.isolatedSlivers << " collapsed triangles kept apart";
    std::cout << ")\n";
    if (args.planar)
        std::cout << "footprint (2D): " << footprint.summary() << '\n';
    else
    {
        const geometry::Decomposition &d = decomposition;
        const auto components = mesh.components();
        for (std::size_t c = 0; c < d.components.size(); ++c)
        {
            const geometry::ComponentReport &r = d.components[c];
            std::cout << "component " << c << ": " << r.triangles << " triangles, " << (r.closed ? "closed" : "open")
                      << ", " << r.method << ", " << r.parts << " parts";
            if (r.closed && c < components.size())
                std::cout << ", volume " << components[c].signedVolume() << " m^3";
            if (r.droppedSlivers > 0)
                std::cout << ", " << r.droppedSlivers << " zero-volume slivers dropped";
            if (c < repairs.components.size())
                std::cout << "; repairs: " << repairs.components[c].summary();
            std::cout << '\n';
        }
    }
    std::cout << "total: " << parts.size() << " convex parts in " << seconds(elapsed) << " s ("
              << (hit ? "cache hit; computed in " + seconds(computeSeconds) + " s"
                      : (cache.directory().empty() ? std::string("no cache")
                                                   : "computed, cached in " + cache.directory()))
              << ")\n";
    if (!args.out.empty())
    {
        std::vector<io::ExportMesh> meshes;
        for (std::size_t i = 0; i < parts.size(); ++i)
            meshes.push_back({"part_" + std::to_string(i), io::polytopeMesh(parts[i]), {0.84, 0.15, 0.16, 1.0}});
        std::cout << "wrote " << joinNames(io::writeMeshes(meshes, args.out)) << '\n';
    }
    return kSolved;
}
} // namespace

Command addDecomposeCommand(CLI::App &app)
{
    auto args = std::make_shared<DecomposeArgs>();
    CLI::App *cmd = app.add_subcommand("decompose", "Decompose a mesh into convex parts and report what was done");
    cmd->add_option("mesh", args->mesh, "Mesh file (OBJ, STL, PLY, DAE, glTF)")->required();
    cmd->add_option("--out", args->out, "Write the parts as a mesh (.obj, .ply, .gltf, .glb, .stl, .dae)");
    cmd->add_option("--fallback", args->fallback, "Cover of open components: slabs (thin shell) or hull (3D)")
        ->check(CLI::IsMember({"hull", "slabs"}))
        ->capture_default_str();
    cmd->add_option("--scale", args->scale, "Uniform scale applied to the mesh (e.g. 0.01 for centimetres)")
        ->check(CLI::PositiveNumber);
    geometry::DecompositionOptions &d = args->decomposition;
    geometry::RepairOptions &r = args->repair;
    cmd->add_option("--thickness", d.minThickness, "Shell thickness (3D) or width of edge-on triangles (2D), m")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--max-exact-faces", d.maxExactFaces, "Closed components of more faces get the fast cover (3D)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--exact-seconds", d.exactSeconds, "Time budget for exact decompositions, s (3D)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--cover-resolution", d.coverResolution, "Cells along the longest side in the fast cover (3D)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--threads", d.threads, "Worker threads (0: one per core)")->capture_default_str();
    cmd->add_flag("--no-repair", args->noRepair, "Do not repair the mesh (weld exact duplicates only)");
    cmd->add_option("--weld-tolerance", r.weldTolerance, "Snapping grid relative to the mesh diagonal")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--max-hole-edges", r.maxHoleEdges, "Close holes of at most this many edges")
        ->capture_default_str();
    cmd->add_option("--max-hole-size", r.maxHoleSize, "...that fit in a box of this diagonal relative to the mesh's")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_flag("-q,--quiet", args->quiet, "No progress lines");
    cmd->add_flag("--2d", args->planar, "Partition the footprint on the plane z = 0 (2D worlds)");
    cmd->add_flag("--no-cache", args->noCache, "Do not read or write the decomposition cache");
    cmd->add_option("--cache-dir", args->cacheDir, "Cache directory (default: $GBT_CACHE_DIR or ~/.cache/gbt)");
    return {cmd, [args] { return runDecompose(*args); }};
}
} // namespace gbt::cli
