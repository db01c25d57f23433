// gbt decompose: report per component, cache hits, the parts file, and exit code 2 on broken meshes.
#include "support/Cli.h"
#include "support/SyntheticMeshes.h"
#include "support/TempDir.h"
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>

namespace
{
namespace fs = std::filesystem;
using Result = gbt::test::CliResult;
using gbt::test::runCli;

fs::path freshDir()
{
    const fs::path dir = gbt::test::tempPath("gbt_decompose_test");
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string mesh(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}
} // namespace

TEST(DecomposeCommandTest, ReportsComputesCachesAndWritesParts)
{
    const fs::path dir = freshDir();
    const std::string cache = " --cache-dir " + (dir / "cache").string();
    const fs::path out = dir / "parts.obj";
    Result r = runCli("decompose " + mesh("l_building.obj") + " --out " + out.string() + cache);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("component 0: 20 triangles, closed, exact, 2 parts, volume 6720"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("total: 2 convex parts"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("computed, cached"), std::string::npos) << r.output;
    Assimp::Importer importer;
    const aiScene *s = importer.ReadFile(out.string(), 0);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->mNumMeshes, 2u);

    r = runCli("decompose " + mesh("l_building.obj") + cache);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("cache hit"), std::string::npos) << r.output;

    r = runCli("decompose " + mesh("open_box.obj") + " --no-cache");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("open, not closed, slabs, 5 parts"), std::string::npos) << r.output;
    r = runCli("decompose " + mesh("open_box.obj") + " --fallback hull --no-cache");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("open, not closed, hull, 1 parts"), std::string::npos) << r.output;

    r = runCli("decompose " + mesh("maze_floor.obj") + " --2d --no-cache --out " + (dir / "maze.ply").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("3 polygons, 0 holes, area 596 m^2"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "maze.ply"));
}

TEST(DecomposeCommandTest, BrokenMeshesExitWithTwo)
{
    const fs::path dir = freshDir();
    std::ofstream(dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    std::ofstream(dir / "nan.obj") << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(dir / "mesh.xyz") << "0 0 0\n";
    const std::vector<std::pair<std::string, std::string>> cases{
        {(dir / "missing.obj").string(), "no such file"},
        {(dir / "points.obj").string(), "no triangles"},
        {(dir / "nan.obj").string(), "not finite"},
        {(dir / "mesh.xyz").string(), "unsupported mesh format"}};
    for (const auto &[file, reason] : cases)
    {
        const Result r = runCli("decompose " + file + " --no-cache");
        EXPECT_EQ(r.code, 2) << file << ": " << r.output;
        EXPECT_NE(r.output.find(reason), std::string::npos) << file << ": " << r.output;
    }
    const Result bad = runCli("decompose " + mesh("forest.obj") + " --fallback none");
    EXPECT_EQ(bad.code, 2) << bad.output;
    const Result out = runCli("decompose " + mesh("forest.obj") + " --no-cache --out " + (dir / "p.xyz").string());
    EXPECT_EQ(out.code, 2) << out.output;
}

// The finding: a closed convex component that repair moves by 0.0587 m (copies of its corners
// welded back) becomes its hull with that margin, and `--out` writes the hull's faces. Before the
// hull's vertices were those of its pushed faces, no vertex lay on a face and the export failed
// ("nothing to write (no triangles)", exit 2).
TEST(DecomposeCommandTest, RepairedConvexComponentIsWritten)
{
    const fs::path dir = freshDir();
    const std::string file = (dir / "octahedron.obj").string();
    gbt::test::writeObj(gbt::test::displacedOctahedron(Eigen::Vector3d(500, 400, 300), 400.0, 0.0587, 11), file);
    const fs::path out = dir / "parts.obj";
    const Result r = runCli("decompose " + file + " --no-cache --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("surface moved by at most 0.0587"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("closed, convex, 1 parts"), std::string::npos) << r.output;
    Assimp::Importer importer;
    const aiScene *s = importer.ReadFile(out.string(), 0);
    ASSERT_NE(s, nullptr);
    ASSERT_EQ(s->mNumMeshes, 1u);
    EXPECT_GE(s->mMeshes[0]->mNumFaces, 8u);
}

TEST(DecomposeCommandTest, RepairsAndBudgetsAreReportedPerComponent)
{
    const fs::path dir = freshDir();
    const std::string trap = (dir / "trap.obj").string();
    gbt::test::writeObj(gbt::test::doubleSidedTrap(10.0, 11), trap);
    Result r = runCli("decompose " + trap + " --no-cache");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("1450 triangles after repair"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("component 0: 1450 triangles, open, not closed, slabs"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("1450 duplicates removed"), std::string::npos) << r.output;

    const std::string cracked = (dir / "cracked.obj").string();
    gbt::test::writeObj(gbt::test::crackedCube(1e-10, 3), cracked);
    r = runCli("decompose " + cracked + " --no-cache");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("closed, convex, 1 parts"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("4 T-junctions split"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("closed by repair"), std::string::npos) << r.output;
    r = runCli("decompose " + cracked + " --no-cache --no-repair");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("triangles, closed"), std::string::npos) << r.output;

    r = runCli("decompose " + mesh("l_building.obj") + " --no-cache --max-exact-faces 5 --cover-resolution 8");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("closed, cover (20 faces > max_exact_faces 5)"), std::string::npos) << r.output;
    for (const std::string bad : {"--max-exact-faces 0", "--thickness -1", "--weld-tolerance -1", "--exact-seconds x"})
    {
        r = runCli("decompose " + mesh("l_building.obj") + " --no-cache " + bad);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    }
}
