// Mesh loading: every format through assimp, node transforms, placement, topology, and errors.
#include "gbt/geometry/MeshLoader.h"
#include "support/TempDir.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace gbt::geometry
{
namespace
{
namespace fs = std::filesystem;

std::string meshPath(const std::string &name)
{
    return std::string(GBT_SOURCE_DIR) + "/meshes/" + name;
}

fs::path tempFile(const std::string &name)
{
    const fs::path dir = gbt::test::tempPath("gbt_mesh_test");
    fs::create_directories(dir);
    return dir / name;
}

// Area of the L footprint (20 x 8 plus 8 x 22) times the 20 m height.
constexpr double kLVolume = (20.0 * 8.0 + 8.0 * 22.0) * 20.0;
} // namespace

TEST(MeshLoaderTest, ClosedNonConvexBuilding)
{
    const TriangleMesh m = loadMesh(meshPath("l_building.obj"));
    EXPECT_TRUE(m.isClosed());
    EXPECT_EQ(m.components().size(), 1u);
    EXPECT_NEAR(m.signedVolume(), kLVolume, 1e-9 * kLVolume);
}

TEST(MeshLoaderTest, ForestHasTwelveClosedComponents)
{
    const TriangleMesh m = loadMesh(meshPath("forest.obj"));
    const auto parts = m.components();
    ASSERT_EQ(parts.size(), 12u);
    double volume = 0.0;
    for (const auto &p : parts)
    {
        EXPECT_TRUE(p.isClosed());
        EXPECT_GT(p.signedVolume(), 0.0);
        volume += p.signedVolume();
    }
    // Six trunks of 1 x 1 x 8 and six octahedra of radius 4 (volume 4/3 r^3).
    EXPECT_NEAR(volume, 6 * 8.0 + 6 * 4.0 / 3.0 * 64.0, 1e-9 * volume);
}

TEST(MeshLoaderTest, OpenAndPlanarMeshesAreNotClosed)
{
    EXPECT_FALSE(loadMesh(meshPath("open_box.obj")).isClosed());
    const TriangleMesh floor = loadMesh(meshPath("maze_floor.obj"));
    EXPECT_FALSE(floor.isClosed());
    // Five walls; two of them share the corner (60, 70), a non-manifold vertex that the repair
    // (orient_polygon_soup) splits: five connected components.
    EXPECT_EQ(floor.components().size(), 5u);
    Eigen::Vector3d lo, hi;
    floor.bounds(lo, hi);
    EXPECT_EQ(lo.z(), 0.0);
    EXPECT_EQ(hi.z(), 0.0);
}

TEST(MeshLoaderTest, EveryFormatLoadsTheSameSolid)
{
    // Re-export the building with assimp itself into each format, then load it back.
    Assimp::Importer importer;
    const aiScene *scene = importer.ReadFile(meshPath("l_building.obj"), 0);
    ASSERT_NE(scene, nullptr);
    ASSERT_GT(scene->mNumMaterials, 0u) << "assimp exports need a material (docs/dependencies.md)";
    Assimp::Exporter exporter;
    for (const auto &[format, ext] : std::vector<std::pair<std::string, std::string>>{{"stl", ".stl"},
                                                                                      {"stlb", ".stl"},
                                                                                      {"ply", ".ply"},
                                                                                      {"collada", ".dae"},
                                                                                      {"gltf2", ".gltf"},
                                                                                      {"glb2", ".glb"}})
    {
        const fs::path out = tempFile("building_" + format + ext);
        ASSERT_EQ(exporter.Export(scene, format, out.string()), AI_SUCCESS)
            << format << ": " << exporter.GetErrorString();
        const TriangleMesh m = loadMesh(out.string());
        EXPECT_TRUE(m.isClosed()) << format;
        EXPECT_NEAR(m.signedVolume(), kLVolume, 1e-6 * kLVolume) << format;
    }
}

TEST(MeshLoaderTest, NodeTransformsAreApplied)
{
    Assimp::Importer importer;
    const aiScene *scene = importer.ReadFile(meshPath("l_building.obj"), 0);
    ASSERT_NE(scene, nullptr);
    aiScene *copy = nullptr;
    aiCopyScene(scene, &copy);
    aiMatrix4x4::Translation(aiVector3D(100, -5, 2), copy->mRootNode->mTransformation);
    const fs::path out = tempFile("moved.dae");
    Assimp::Exporter exporter;
    ASSERT_EQ(exporter.Export(copy, "collada", out.string()), AI_SUCCESS) << exporter.GetErrorString();
    aiFreeScene(copy);
    const TriangleMesh m = loadMesh(out.string());
    Eigen::Vector3d lo, hi;
    m.bounds(lo, hi);
    EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(100, -5, 2), 1e-9)) << lo.transpose();
    EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(120, 25, 22), 1e-9)) << hi.transpose();
}

TEST(MeshLoaderTest, NodeTransformsSurviveEveryFormat)
{
    // A child node rotated by 90 degrees about z and translated, under a scaled root: formats
    // with a node hierarchy (DAE, glTF, GLB) keep the transforms, the flat ones (OBJ, STL, PLY)
    // get them baked in by assimp's exporter; either way the loaded solid is placed the same.
    Assimp::Importer importer;
    const aiScene *scene = importer.ReadFile(meshPath("l_building.obj"), 0);
    ASSERT_NE(scene, nullptr);
    aiScene *copy = nullptr;
    aiCopyScene(scene, &copy);
    aiNode *root = copy->mRootNode;
    auto *child = new aiNode("moved");
    child->mParent = root;
    child->mNumMeshes = root->mNumMeshes;
    child->mMeshes = root->mMeshes;
    root->mMeshes = nullptr;
    root->mNumMeshes = 0;
    for (unsigned c = 0; c < root->mNumChildren; ++c)
    {
        // Meshes of OBJ groups live in children: move them under the transformed child too.
        root->mChildren[c]->mParent = child;
    }
    child->mNumChildren = root->mNumChildren;
    child->mChildren = root->mChildren;
    root->mChildren = new aiNode *[1] { child };
    root->mNumChildren = 1;
    aiMatrix4x4 rot, move, scale;
    aiMatrix4x4::RotationZ(static_cast<ai_real>(M_PI / 2), rot);
    aiMatrix4x4::Translation(aiVector3D(100, -5, 2), move);
    aiMatrix4x4::Scaling(aiVector3D(2, 2, 2), scale);
    child->mTransformation = move * rot;
    root->mTransformation = scale;
    // Expected: x_W = 2 (T + R x): the L's bounds [0,20]x[0,30]x[0,20] rotate to [-30,0]x[0,20]x[0,20].
    const Eigen::Vector3d lo(2 * (100 - 30), 2 * (-5 + 0), 2 * 2), hi(2 * 100, 2 * (-5 + 20), 2 * (2 + 20));
    Assimp::Exporter exporter;
    for (const auto &[format, ext] : std::vector<std::pair<std::string, std::string>>{{"collada", ".dae"},
                                                                                      {"gltf2", ".gltf"},
                                                                                      {"glb2", ".glb"},
                                                                                      {"obj", ".obj"},
                                                                                      {"stl", ".stl"},
                                                                                      {"ply", ".ply"}})
    {
        const fs::path out = tempFile("transformed_" + format + ext);
        ASSERT_EQ(exporter.Export(copy, format, out.string()), AI_SUCCESS)
            << format << ": " << exporter.GetErrorString();
        const TriangleMesh m = loadMesh(out.string());
        Eigen::Vector3d mlo, mhi;
        m.bounds(mlo, mhi);
        EXPECT_TRUE(mlo.isApprox(lo, 1e-6)) << format << ": " << mlo.transpose();
        EXPECT_TRUE(mhi.isApprox(hi, 1e-6)) << format << ": " << mhi.transpose();
        EXPECT_NEAR(m.signedVolume(), 8.0 * kLVolume, 1e-6 * kLVolume) << format;
    }
    aiFreeScene(copy);
}

TEST(MeshLoaderTest, PlacementScalesRotatesAndTranslates)
{
    MeshPlacement place;
    place.scale = 2.0;
    place.rotationRpy = Eigen::Vector3d(0, 0, M_PI / 2); // yaw 90 degrees: (x, y) -> (-y, x)
    place.translation = Eigen::Vector3d(50, 0, 0);
    const TriangleMesh m = loadMesh(meshPath("l_building.obj"), place);
    EXPECT_NEAR(m.signedVolume(), 8.0 * kLVolume, 1e-9 * kLVolume);
    Eigen::Vector3d lo, hi;
    m.bounds(lo, hi);
    EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(50 - 60, 0, 0), 1e-9)) << lo.transpose();
    EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(50, 40, 40), 1e-9)) << hi.transpose();
}

TEST(MeshLoaderTest, DuplicateBackFacesAreWelded)
{
    // A tetrahedron whose every face is written twice (front and back), as some COLLADA
    // exporters do: welding keeps one of each and the solid is closed again.
    const fs::path out = tempFile("double_faces.obj");
    {
        std::ofstream f(out);
        f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
        f << "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
        f << "f 1 2 3\nf 1 4 2\nf 2 4 3\nf 3 4 1\n";
    }
    const TriangleMesh m = loadMesh(out.string());
    EXPECT_EQ(m.triangles.size(), 4u);
    EXPECT_TRUE(m.isClosed());
    EXPECT_NEAR(m.signedVolume(), 1.0 / 6.0, 1e-12);
}

TEST(MeshLoaderTest, BrokenInputGivesSpecificErrors)
{
    auto reasonOf = [](const std::string &path, const MeshPlacement &place = {})
    {
        try
        {
            loadMesh(path, place);
        }
        catch (const MeshError &e)
        {
            EXPECT_EQ(e.file(), path);
            return e.reason();
        }
        return std::string("no error");
    };
    EXPECT_EQ(reasonOf("/nonexistent/mesh.obj"), "no such file");
    EXPECT_EQ(reasonOf(fs::temp_directory_path().string()), "is a directory, not a mesh file");

    const fs::path unsupported = tempFile("mesh.notaformat");
    std::ofstream(unsupported) << "hello\n";
    EXPECT_NE(reasonOf(unsupported.string()).find("unsupported mesh format"), std::string::npos);

    const fs::path points = tempFile("points.obj");
    std::ofstream(points) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string noTriangles = reasonOf(points.string());
    EXPECT_TRUE(noTriangles.find("no triangles") != std::string::npos ||
                noTriangles.find("cannot read mesh") != std::string::npos)
        << noTriangles;

    const fs::path garbage = tempFile("garbage.stl");
    std::ofstream(garbage) << "solid x\n facet normal oops\n";
    EXPECT_NE(reasonOf(garbage.string()), "no error");

    const fs::path degenerate = tempFile("degenerate.obj");
    std::ofstream(degenerate) << "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n";
    EXPECT_EQ(reasonOf(degenerate.string()), "every triangle is degenerate");

    MeshPlacement bad;
    bad.scale = 0.0;
    EXPECT_NE(reasonOf(meshPath("l_building.obj"), bad).find("positive scale"), std::string::npos);
}
} // namespace gbt::geometry
