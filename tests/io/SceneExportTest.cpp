// 3D export: a scene and plan written as glTF / GLB / PLY and read back with assimp has one named
// node per item, the expected meshes and bounds; parts as meshes keep their extent.
#include "gbt/io/SceneExport.h"
#include "gbt/geometry/MeshLoader.h"
#include "support/TempDir.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

namespace gbt::io
{
namespace
{
namespace fs = std::filesystem;

fs::path tempFile(const std::string &name)
{
    const fs::path dir = gbt::test::tempPath("gbt_export_test");
    fs::create_directories(dir);
    return dir / name;
}

/// Mesh bounds by node name (node transforms applied; all identity here).
void collect(const aiScene *s, const aiNode *n, std::map<std::string, std::pair<aiVector3D, aiVector3D>> &out)
{
    for (unsigned k = 0; k < n->mNumMeshes; ++k)
    {
        const aiMesh *m = s->mMeshes[n->mMeshes[k]];
        aiVector3D lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
        for (unsigned v = 0; v < m->mNumVertices; ++v)
            for (int i = 0; i < 3; ++i)
            {
                lo[i] = std::min(lo[i], m->mVertices[v][i]);
                hi[i] = std::max(hi[i], m->mVertices[v][i]);
            }
        out[n->mName.C_Str()] = {lo, hi};
    }
    for (unsigned c = 0; c < n->mNumChildren; ++c)
        collect(s, n->mChildren[c], out);
}

problem::Plan straightPlan(unsigned states)
{
    problem::Plan plan;
    for (unsigned k = 0; k < states; ++k)
    {
        problem::PlanState s;
        s.step = k;
        s.mean = Eigen::VectorXd::Zero(6);
        s.mean.head(3) = Eigen::Vector3d(5.0 + 10.0 * k, 5.0, 20.0);
        s.sigma = 0.25 * Eigen::MatrixXd::Identity(6, 6);
        s.lambda = Eigen::MatrixXd::Zero(6, 6);
        plan.states.push_back(s);
    }
    return plan;
}
} // namespace

TEST(SceneExportTest, GltfHoldsOneNamedNodePerItemWithBounds)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scene scene = loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/uav3d_forest.yaml");
    const problem::Plan plan = straightPlan(5);
    for (const std::string ext : {".gltf", ".glb", ".dae"})
    {
        const fs::path out = tempFile("forest" + ext);
        fs::remove(out);
        writeSceneExport(scene, &plan, out.string());
        Assimp::Importer importer;
        const aiScene *s = importer.ReadFile(out.string(), 0);
        ASSERT_NE(s, nullptr) << ext << ": " << importer.GetErrorString();
        // One obstacle, one measurement region, the goal, the start, the path and 5 ellipsoids.
        EXPECT_EQ(s->mNumMeshes, 10u) << ext;
        EXPECT_GE(s->mNumMaterials, 10u) << ext;
        std::map<std::string, std::pair<aiVector3D, aiVector3D>> nodes;
        collect(s, s->mRootNode, nodes);
        ASSERT_EQ(nodes.size(), 10u) << ext;
        for (const std::string name : {"obstacle_0", "measurement_region_0", "goal", "path", "ellipsoid_step_0",
                                       "ellipsoid_step_1", "ellipsoid_step_4"})
            ASSERT_EQ(nodes.count(name), 1u) << ext << " " << name;
        Eigen::Vector3d lo, hi;
        geometry::loadMesh(scene.obstacles[0].meshFile, scene.obstacles[0].placement).bounds(lo, hi);
        for (int i = 0; i < 3; ++i)
        {
            EXPECT_NEAR(nodes["obstacle_0"].first[i], lo[i], 1e-4) << ext;
            EXPECT_NEAR(nodes["obstacle_0"].second[i], hi[i], 1e-4) << ext;
        }
        // The 2-sigma ellipsoid of P = 0.25 I at step 4 (mean (45, 5, 20)): a ball of radius 1.
        const auto &e = nodes["ellipsoid_step_4"];
        EXPECT_NEAR(e.first.x, 44.0, 1e-4);
        EXPECT_NEAR(e.second.x, 46.0, 1e-4);
        EXPECT_NEAR(e.first.z, 19.0, 1e-4);
        EXPECT_NEAR(e.second.z, 21.0, 1e-4);
        // The path tube runs from the first to the last mean.
        EXPECT_NEAR(nodes["path"].first.x, 5.0, 1e-4);
        EXPECT_NEAR(nodes["path"].second.x, 45.0, 1e-4);
        EXPECT_LT(nodes["path"].first.y, 5.0);
        EXPECT_GT(nodes["path"].second.y, 5.0);
    }
}

TEST(SceneExportTest, GltfHasOpacityOnceYUpRootClippedRegionsStartAndNamesSideFiles)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scene scene = loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/uav3d_forest.yaml");
    const fs::path out = tempFile("viewer.gltf");
    const std::vector<std::string> files = writeSceneExport(scene, nullptr, out.string());
    EXPECT_EQ(files, (std::vector<std::string>{out.string(), fs::path(out).replace_extension(".bin").string()}));

    std::ifstream in(out);
    const auto gltf = nlohmann::json::parse(in);
    // The measurement region's colour has alpha 0.3: written once, not 0.3 * 0.3.
    bool found = false;
    for (const auto &m : gltf.at("materials"))
        if (m.value("name", "") == "measurement_region_0")
        {
            found = true;
            EXPECT_NEAR(m.at("pbrMetallicRoughness").at("baseColorFactor")[3].get<double>(), 0.3, 1e-6);
        }
    EXPECT_TRUE(found);
    // The root node turns W's z axis (up) into glTF's y axis (up): column 2 of the matrix.
    found = false;
    for (const auto &n : gltf.at("nodes"))
        if (n.value("name", "") == "gbt")
        {
            found = true;
            EXPECT_TRUE(n.contains("matrix")) << n.dump();
            const auto m = n.value("matrix", nlohmann::json::array()); // column-major
            EXPECT_EQ(m.size(), 16u);
            if (m.size() == 16)
            {
                EXPECT_NEAR(m[8].get<double>(), 0.0, 1e-9);
                EXPECT_NEAR(m[9].get<double>(), 1.0, 1e-9);
                EXPECT_NEAR(m[10].get<double>(), 0.0, 1e-9);
            }
        }
    EXPECT_TRUE(found);

    Assimp::Importer importer;
    const aiScene *s = importer.ReadFile(out.string(), 0);
    ASSERT_NE(s, nullptr) << importer.GetErrorString();
    std::map<std::string, std::pair<aiVector3D, aiVector3D>> nodes;
    collect(s, s->mRootNode, nodes);
    // The measurement region reaches 1000 m beyond the workspace: exported clipped to it.
    const auto &region = nodes["measurement_region_0"];
    for (int i = 0; i < 3; ++i)
    {
        EXPECT_GE(region.first[i], scene.workspaceLower[i] - 1e-4) << i;
        EXPECT_LE(region.second[i], scene.workspaceUpper[i] + 1e-4) << i;
    }
    EXPECT_NEAR(region.second[2], scene.workspaceUpper[2], 1e-4);
    // The start: the 2-sigma ball of Sigma_0 = 0.25 I around (5, 5, 20).
    ASSERT_EQ(nodes.count("start"), 1u);
    EXPECT_NEAR(nodes["start"].first.x, 4.0, 1e-4);
    EXPECT_NEAR(nodes["start"].second.z, 21.0, 1e-4);

    const fs::path obj = tempFile("viewer.obj");
    EXPECT_EQ(writeSceneExport(scene, nullptr, obj.string()),
              (std::vector<std::string>{obj.string(), fs::path(obj).replace_extension(".mtl").string()}));
}

TEST(SceneExportTest, PlyMergesEverythingIntoOneMesh)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scene scene = loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/uav3d_forest.yaml");
    const fs::path out = tempFile("forest.ply");
    writeSceneExport(scene, nullptr, out.string());
    Assimp::Importer importer;
    const aiScene *s = importer.ReadFile(out.string(), 0);
    ASSERT_NE(s, nullptr) << importer.GetErrorString();
    EXPECT_EQ(s->mNumMeshes, 1u);
    EXPECT_THROW(writeSceneExport(scene, nullptr, tempFile("forest.xyz").string()), std::invalid_argument);
}

TEST(SceneExportTest, PolytopeMeshesSpanTheirParts)
{
    const geometry::ConvexPolytope box =
        geometry::ConvexPolytope::box(Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(3, 5, 7));
    const geometry::TriangleMesh m = polytopeMesh(box);
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_NEAR(m.signedVolume(), 3.0 * 4.0 * 5.0, 1e-9); // closed and outward
    const geometry::ConvexPolytope square = geometry::ConvexPolytope::convexPolygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
    EXPECT_EQ(polytopeMesh(square).triangles.size(), 2u);
}
} // namespace gbt::io
