// The decomposition cache: a second decomposition comes from the cache and equals the first, a
// changed option or mesh misses, a corrupted file, one of an older format (5: parts grown by a
// margin with the vertices of their ungrown faces) or one whose name collides with another mesh's
// is recomputed, an unusable directory is bypassed, and the test run never touches the user's
// cache.
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/MeshLoader.h"
#include "support/CacheEnv.h"
#include "support/Cli.h"
#include "support/TempDir.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <sstream>

namespace gbt::geometry
{
namespace
{
namespace fs = std::filesystem;

fs::path freshDir(const std::string &name)
{
    const fs::path dir = gbt::test::tempPath("gbt_cache_test_" + name);
    fs::remove_all(dir);
    return dir;
}

std::string meshPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}

void expectSameParts(const std::vector<ConvexPolytope> &a, const std::vector<ConvexPolytope> &b)
{
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        ASSERT_EQ(a[i].dimension(), b[i].dimension());
        ASSERT_EQ(a[i].numFaces(), b[i].numFaces());
        ASSERT_EQ(a[i].vertices().size(), b[i].vertices().size());
        // Re-normalising unit normals may change the last bit; the halfspaces are the same.
        EXPECT_TRUE(a[i].normals().isApprox(b[i].normals(), 1e-15));
        EXPECT_TRUE(a[i].offsets().isApprox(b[i].offsets(), 1e-15));
        for (std::size_t k = 0; k < a[i].vertices().size(); ++k)
            EXPECT_EQ(a[i].vertices()[k], b[i].vertices()[k]);
    }
}

/// A hash collision, forged: \a from's bytes written to \a to, with every copy of \a from's key (the
/// file name's stem) in them replaced by \a to's, as if the two inputs had the same 128-bit key.
void forgeCollision(const fs::path &from, const fs::path &to)
{
    std::ifstream in(from, std::ios::binary);
    std::stringstream all;
    all << in.rdbuf();
    std::string bytes = all.str();
    const std::string fromKey = from.stem().string(), toKey = to.stem().string();
    ASSERT_EQ(fromKey.size(), toKey.size());
    for (std::size_t at = bytes.find(fromKey); at != std::string::npos; at = bytes.find(fromKey, at))
        bytes.replace(at, fromKey.size(), toKey);
    std::ofstream(to, std::ios::binary | std::ios::trunc) << bytes;
}

/// The corners of the bounding box of every vertex of \a parts.
std::pair<Eigen::VectorXd, Eigen::VectorXd> bounds(const std::vector<ConvexPolytope> &parts)
{
    Eigen::VectorXd lo = parts.at(0).vertices().at(0), hi = lo;
    for (const auto &p : parts)
        for (const auto &v : p.vertices())
        {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
        }
    return {lo, hi};
}

/// \a path's existence and modification time ("" if absent).
std::string stamp(const fs::path &path)
{
    std::error_code ec;
    const auto t = fs::last_write_time(path, ec);
    return ec ? "" : std::to_string(t.time_since_epoch().count());
}
} // namespace

TEST(DecompositionCacheTest, SecondDecompositionIsLoadedAndEqual)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    CacheSettings settings;
    settings.directory = freshDir("3d").string();
    DecompositionCache cache(settings);
    ASSERT_EQ(cache.directory(), settings.directory);
    const TriangleMesh mesh = loadMesh(meshPath("forest.obj"));
    DecompositionOptions options;
    bool hit = true;
    const Decomposition first = cache.decompose(mesh, options, &hit);
    EXPECT_FALSE(hit);
    EXPECT_TRUE(fs::exists(cache.fileFor(mesh, options)));
    const Decomposition second = cache.decompose(mesh, options, &hit);
    EXPECT_TRUE(hit);
    expectSameParts(first.parts, second.parts);
    ASSERT_EQ(first.components.size(), second.components.size());
    for (std::size_t c = 0; c < first.components.size(); ++c)
    {
        EXPECT_EQ(first.components[c].method, second.components[c].method);
        EXPECT_EQ(first.components[c].parts, second.components[c].parts);
        EXPECT_EQ(first.components[c].closed, second.components[c].closed);
        EXPECT_EQ(first.components[c].triangles, second.components[c].triangles);
    }
    EXPECT_EQ(first.seconds, second.seconds);

    // A changed option, or a moved mesh, is another key.
    options.fallback = MeshFallback::Hull;
    cache.decompose(mesh, options, &hit);
    EXPECT_FALSE(hit);
    MeshPlacement moved;
    moved.translation.x() = 1.0;
    cache.decompose(loadMesh(meshPath("forest.obj"), moved), options, &hit);
    EXPECT_FALSE(hit);
}

TEST(DecompositionCacheTest, FootprintsAreCachedSeparately)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    CacheSettings settings;
    settings.directory = freshDir("2d").string();
    DecompositionCache cache(settings);
    const TriangleMesh mesh = loadMesh(meshPath("maze_floor.obj"));
    bool hit = true;
    const Footprint first = cache.footprint(mesh, {}, &hit);
    EXPECT_FALSE(hit);
    const Footprint second = cache.footprint(mesh, {}, &hit);
    EXPECT_TRUE(hit);
    expectSameParts(first.parts, second.parts);
    EXPECT_EQ(first.report.area, second.report.area);
    EXPECT_EQ(first.report.polygons, second.report.polygons);
    EXPECT_EQ(first.report.summary(), second.report.summary());
    FootprintOptions thicker;
    thicker.minThickness = 0.3;
    cache.footprint(mesh, thicker, &hit);
    EXPECT_FALSE(hit);
    EXPECT_NE(cache.fileFor(mesh, FootprintOptions{}), cache.fileFor(mesh, thicker));
    EXPECT_NE(cache.fileFor(mesh, FootprintOptions{}), cache.fileFor(mesh, DecompositionOptions{}));
}

TEST(DecompositionCacheTest, CorruptedFileIsRecomputed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    CacheSettings settings;
    settings.directory = freshDir("corrupt").string();
    DecompositionCache cache(settings);
    const TriangleMesh mesh = loadMesh(meshPath("l_building.obj"));
    const Decomposition reference = cache.decompose(mesh, {});
    const std::string file = cache.fileFor(mesh, DecompositionOptions{});
    const auto size = fs::file_size(file);
    for (const std::string how : {"older format", "truncate", "flip", "garbage", "empty"})
    {
        if (how == "older format")
        {
            std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(8); // after the magic
            const std::uint32_t older = 5;
            f.write(reinterpret_cast<const char *>(&older), sizeof older);
        }
        else if (how == "truncate")
            fs::resize_file(file, size / 2);
        else if (how == "flip")
        {
            std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(static_cast<std::streamoff>(size - 20));
            f.put('\x7f');
        }
        else
        {
            std::ofstream f(file, std::ios::trunc | std::ios::binary);
            if (how == "garbage")
                f << std::string(size, 'x');
        }
        bool hit = true;
        const Decomposition again = cache.decompose(mesh, {}, &hit);
        EXPECT_FALSE(hit) << how;
        expectSameParts(reference.parts, again.parts);
        // The recomputed result was written back: the next call hits.
        cache.decompose(mesh, {}, &hit);
        EXPECT_TRUE(hit) << how;
    }
}

namespace
{
/// The one cache file in \a dir.
fs::path onlyCacheFile(const fs::path &dir)
{
    std::vector<fs::path> files;
    for (const auto &e : fs::directory_iterator(dir))
        if (e.path().extension() == ".gbtdc")
            files.push_back(e.path());
    EXPECT_EQ(files.size(), 1u);
    return files.empty() ? fs::path() : files.front();
}
} // namespace

TEST(DecompositionCacheTest, MeshFileHitSkipsReaderAndRepair)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const fs::path dir = freshDir("file");
    CacheSettings settings;
    settings.directory = (dir / "cache").string();
    DecompositionCache cache(settings);
    const fs::path mesh = dir / "cracked.obj";
    fs::copy_file(meshPath("cracked.obj"), mesh);
    MeshPlacement placement;
    placement.translation = Eigen::Vector3d(1.0, 2.0, 3.0);
    bool hit = true;
    const MeshDecomposition first = cache.decomposeFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_FALSE(hit);
    const MeshDecomposition second = cache.decomposeFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_TRUE(hit);
    // The repaired mesh, the repair report (with the seconds of the original repair, which a new
    // run would not reproduce) and the parts are those stored.
    EXPECT_EQ(first.mesh.vertices, second.mesh.vertices);
    EXPECT_EQ(first.mesh.triangles, second.mesh.triangles);
    EXPECT_EQ(first.repair.seconds, second.repair.seconds);
    EXPECT_EQ(first.repair.maxDisplacement, second.repair.maxDisplacement);
    ASSERT_EQ(first.repair.components.size(), second.repair.components.size());
    for (std::size_t c = 0; c < first.repair.components.size(); ++c)
        EXPECT_EQ(first.repair.components[c].summary(), second.repair.components[c].summary());
    EXPECT_EQ(first.decomposition.seconds, second.decomposition.seconds);
    expectSameParts(first.decomposition.parts, second.decomposition.parts);
    // It is what loadMesh() and decomposeMesh() give, with the margin of the repair.
    RepairReport report;
    const TriangleMesh loaded = loadMesh(mesh.string(), placement, {}, &report);
    DecompositionOptions withMargin;
    withMargin.margin = report.maxDisplacement;
    expectSameParts(decomposeMesh(loaded, withMargin).parts, second.decomposition.parts);

    // A corrupted cache file is recomputed and rewritten.
    const fs::path file = onlyCacheFile(dir / "cache");
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(file) - 20));
        f.put('\x7f');
    }
    cache.decomposeFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_FALSE(hit);
    cache.decomposeFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_TRUE(hit);

    // Another placement, repair option, decomposition option or file content is another key.
    MeshPlacement moved = placement;
    moved.rotationRpy.z() = 0.5;
    cache.decomposeFile(mesh.string(), moved, {}, {}, &hit);
    EXPECT_FALSE(hit);
    RepairOptions repair;
    repair.maxHoleEdges = 3;
    cache.decomposeFile(mesh.string(), placement, repair, {}, &hit);
    EXPECT_FALSE(hit);
    DecompositionOptions thick;
    thick.minThickness = 0.3;
    cache.decomposeFile(mesh.string(), placement, {}, thick, &hit);
    EXPECT_FALSE(hit);
    std::ofstream(mesh, std::ios::app) << "v 100 100 100\n";
    cache.decomposeFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_FALSE(hit);
    // The footprint of the same file is cached apart from its 3D decomposition.
    const MeshFootprint f = cache.footprintFile(mesh.string(), placement, {}, {}, &hit);
    EXPECT_FALSE(hit);
    EXPECT_EQ(f.footprint.parts.size(),
              cache.footprintFile(mesh.string(), placement, {}, {}, &hit).footprint.parts.size());
    EXPECT_TRUE(hit);
}

TEST(DecompositionCacheTest, ChangedBufferOfAGltfFileIsAMiss)
{
    // A glTF tetrahedron whose vertices live in an external buffer: the cache key holds the .gltf's
    // bytes only, so a hit must also find the buffer unchanged.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const fs::path dir = freshDir("gltf");
    fs::create_directories(dir);
    const auto writeBuffer = [&](float top)
    {
        const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, top};
        const std::uint16_t t[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
        std::ofstream out(dir / "tet.bin", std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(v), sizeof(v));
        out.write(reinterpret_cast<const char *>(t), sizeof(t));
    };
    std::ofstream(dir / "tet.gltf")
        << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
"buffers": [{"uri": "tet.bin", "byteLength": 72}],
"bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 2]},
              {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}]})";
    writeBuffer(1.0f);
    CacheSettings settings;
    settings.directory = (dir / "cache").string();
    DecompositionCache cache(settings);
    const std::string file = (dir / "tet.gltf").string();
    bool hit = true;
    const MeshDecomposition low = cache.decomposeFile(file, {}, {}, {}, &hit);
    EXPECT_FALSE(hit);
    ASSERT_EQ(low.mesh.triangles.size(), 4u);
    cache.decomposeFile(file, {}, {}, {}, &hit);
    EXPECT_TRUE(hit);
    writeBuffer(2.0f);
    const MeshDecomposition high = cache.decomposeFile(file, {}, {}, {}, &hit);
    EXPECT_FALSE(hit);
    ASSERT_EQ(high.decomposition.parts.size(), 1u);
    EXPECT_NEAR(high.decomposition.parts[0].upper().z(), 2.0, 1e-6);
}

TEST(DecompositionCacheTest, CollidingFileOfAnotherMeshIsRecomputed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    CacheSettings settings;
    settings.directory = freshDir("collision").string();
    DecompositionCache cache(settings);
    MeshPlacement moved;
    moved.translation.x() = 5.0;

    // 3D: the file of the moved building under the name of the building.
    const TriangleMesh building = loadMesh(meshPath("l_building.obj"));
    const TriangleMesh other = loadMesh(meshPath("l_building.obj"), moved);
    const Decomposition reference = decomposeMesh(building, {});
    cache.decompose(other, {});
    forgeCollision(cache.fileFor(other, DecompositionOptions{}), cache.fileFor(building, DecompositionOptions{}));
    bool hit = true;
    const Decomposition loaded = cache.decompose(building, {}, &hit);
    EXPECT_FALSE(hit);
    expectSameParts(reference.parts, loaded.parts);
    cache.decompose(building, {}, &hit);
    EXPECT_TRUE(hit) << "the recomputed result is written back";

    // 2D: the same with footprints, and with the options: a thicker partition of the same mesh.
    const TriangleMesh floor = loadMesh(meshPath("maze_floor.obj"));
    const Footprint reference2 = footprintPartition(floor, {});
    FootprintOptions thicker;
    thicker.minThickness = 0.3;
    for (const auto &[mesh, options] :
         {std::pair{loadMesh(meshPath("maze_floor.obj"), moved), FootprintOptions{}}, std::pair{floor, thicker}})
    {
        fs::remove(cache.fileFor(floor, FootprintOptions{}));
        cache.footprint(mesh, options);
        forgeCollision(cache.fileFor(mesh, options), cache.fileFor(floor, FootprintOptions{}));
        const Footprint loaded2 = cache.footprint(floor, {}, &hit);
        EXPECT_FALSE(hit);
        // The floor's parts, not the other input's (the order of the parts may differ between
        // two partitions in one process): the same number and the same bounding box.
        EXPECT_EQ(loaded2.parts.size(), reference2.parts.size());
        EXPECT_EQ(bounds(loaded2.parts), bounds(reference2.parts));
    }
}

TEST(DecompositionCacheTest, CollidingFileOfAnotherMeshFileIsRecomputed)
{
    // Two mesh files of 150 kB (the cracked cube and comments, so that they are hashed and
    // compared in several reads) that differ in their last byte only: the cache file of one under
    // the name of the other is a miss, recomputed and rewritten.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const fs::path dir = freshDir("file_collision");
    fs::create_directories(dir);
    std::ifstream in(meshPath("cracked.obj"));
    std::stringstream cube;
    cube << in.rdbuf();
    const auto write = [&](const fs::path &path, char last)
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out << cube.str();
        for (int i = 0; i < 15000; ++i)
            out << "# padding\n";
        out << "# " << last << '\n';
    };
    const std::string a = (dir / "a.obj").string(), b = (dir / "b.obj").string();
    write(a, 'a');
    write(b, 'b');
    CacheSettings settings;
    settings.directory = (dir / "cache").string();
    DecompositionCache cache(settings);
    bool hit = true;
    const MeshDecomposition reference = cache.decomposeFile(b, {}, {}, {}, &hit);
    EXPECT_FALSE(hit);
    const std::string fileA = cache.fileFor(a, {}, {}, DecompositionOptions{});
    const std::string fileB = cache.fileFor(b, {}, {}, DecompositionOptions{});
    // fileFor() hashes the file as it reads it; the file was named after the bytes it stores.
    EXPECT_EQ(fs::path(fileB), onlyCacheFile(dir / "cache"));
    ASSERT_NE(fileA, fileB);
    forgeCollision(fileB, fileA);
    const MeshDecomposition loaded = cache.decomposeFile(a, {}, {}, {}, &hit);
    EXPECT_FALSE(hit);
    expectSameParts(reference.decomposition.parts, loaded.decomposition.parts);
    cache.decomposeFile(a, {}, {}, {}, &hit);
    EXPECT_TRUE(hit) << "the recomputed result is written back";
    cache.decomposeFile(b, {}, {}, {}, &hit);
    EXPECT_TRUE(hit);
    // A file that is a proper prefix of the stored one is a miss too.
    const std::string prefix = (dir / "prefix.obj").string();
    fs::copy_file(b, prefix);
    fs::resize_file(prefix, fs::file_size(b) - 2);
    forgeCollision(fileB, cache.fileFor(prefix, {}, {}, DecompositionOptions{}));
    cache.decomposeFile(prefix, {}, {}, {}, &hit);
    EXPECT_FALSE(hit);
}

TEST(DecompositionCacheTest, TestRunDoesNotTouchTheUsersCache)
{
    // support/CacheEnv points GBT_CACHE_DIR at the build tree for the whole test process and the
    // CLI runs it starts; a mesh decomposed with the default directory lands there, and the file
    // of the same name in ~/.cache/gbt is neither created nor rewritten.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ASSERT_EQ(defaultCacheDirectory(), gbt::test::testCacheDirectory());
    // The file and options exactly as `gbt decompose` gives them, so that its cache file is the one
    // named here.
    const std::string mesh = meshPath("l_building.obj");
    CacheSettings settings;
    settings.directory = gbt::test::testCacheDirectory();
    const fs::path testFile = DecompositionCache(settings).fileFor(mesh, {}, {}, DecompositionOptions{});
    fs::remove(testFile);
    const char *home = std::getenv("HOME");
    const fs::path userFile =
        fs::path(home != nullptr ? home : "/nonexistent") / ".cache" / "gbt" / testFile.filename();
    const std::string before = stamp(userFile);

    DecompositionCache().decomposeFile(mesh, {}, {}, {});
    EXPECT_TRUE(fs::exists(testFile));
    fs::remove(testFile);
    const auto r = gbt::test::runCli("decompose " + meshPath("l_building.obj"));
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(testFile)) << r.output;
    EXPECT_EQ(stamp(userFile), before);
}

TEST(DecompositionCacheTest, DisabledOrUnwritableCacheIsBypassed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    CacheSettings off;
    off.enabled = false;
    off.directory = freshDir("off").string();
    DecompositionCache disabled(off);
    EXPECT_EQ(disabled.directory(), "");
    const TriangleMesh mesh = loadMesh(meshPath("maze_floor.obj"));
    bool hit = true;
    disabled.footprint(mesh, {}, &hit);
    EXPECT_FALSE(hit);
    EXPECT_FALSE(fs::exists(off.directory));

    // A regular file where the directory should be: cannot be created, so no cache.
    const fs::path blocker = freshDir("blocked");
    std::ofstream(blocker.string()) << "not a directory";
    CacheSettings blocked;
    blocked.directory = (blocker / "sub").string();
    DecompositionCache none(blocked);
    EXPECT_EQ(none.directory(), "");
    none.footprint(mesh, {}, &hit);
    EXPECT_FALSE(hit);
    fs::remove(blocker);
}

TEST(DecompositionCacheTest, DefaultDirectoryFollowsTheEnvironment)
{
    const char *saved = std::getenv("GBT_CACHE_DIR");
    const std::string keep = saved != nullptr ? saved : "";
    setenv("GBT_CACHE_DIR", "/tmp/gbt_env_cache", 1);
    EXPECT_EQ(defaultCacheDirectory(), "/tmp/gbt_env_cache");
    if (saved != nullptr)
        setenv("GBT_CACHE_DIR", keep.c_str(), 1);
    else
        unsetenv("GBT_CACHE_DIR");
}
} // namespace gbt::geometry
