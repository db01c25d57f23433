// assimp stays in this translation unit: the public header only names gbt types.
#include "gbt/geometry/MeshLoader.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace gbt::geometry
{
namespace
{
Eigen::Matrix4d toEigen(const aiMatrix4x4 &m)
{
    Eigen::Matrix4d out;
    out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
    return out;
}

/// Forwards assimp's reading progress (percent) to a gbt progress sink.
class ReadProgress : public Assimp::ProgressHandler
{
public:
    ReadProgress(const std::string &path, util::ProgressSink sink)
      : progress_("load " + path, 100, std::move(sink), "%")
    {
    }
    ~ReadProgress() override { progress_.finish(); }
    bool Update(float percentage) override
    {
        if (percentage >= 0.0f)
            progress_.set(static_cast<std::size_t>(std::min(100.0f, percentage * 100.0f)));
        return true;
    }

private:
    util::Progress progress_;
};

/// The default file system of assimp, recording the name of every file it opens.
class RecordingIOSystem : public Assimp::DefaultIOSystem
{
public:
    explicit RecordingIOSystem(std::vector<std::string> *opened) : opened_(opened) {}
    Assimp::IOStream *Open(const char *file, const char *mode) override
    {
        Assimp::IOStream *stream = Assimp::DefaultIOSystem::Open(file, mode);
        if (stream != nullptr && opened_ != nullptr)
            opened_->emplace_back(file);
        return stream;
    }

private:
    std::vector<std::string> *opened_;
};

void collect(const aiScene *scene, const aiNode *node, const Eigen::Matrix4d &parent, TriangleMesh &out,
             const std::string &path)
{
    const Eigen::Matrix4d T = parent * toEigen(node->mTransformation);
    for (unsigned k = 0; k < node->mNumMeshes; ++k)
    {
        if (node->mMeshes[k] >= scene->mNumMeshes)
            throw MeshError(path, "a node names mesh " + std::to_string(node->mMeshes[k]) + " of " +
                                      std::to_string(scene->mNumMeshes));
        const aiMesh *mesh = scene->mMeshes[node->mMeshes[k]];
        const int base = static_cast<int>(out.vertices.size());
        for (unsigned v = 0; v < mesh->mNumVertices; ++v)
        {
            const aiVector3D &p = mesh->mVertices[v];
            const Eigen::Vector4d x = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
            if (!x.allFinite())
                throw MeshError(path,
                                "vertex " + std::to_string(v) + " of mesh '" + mesh->mName.C_Str() + "' is not finite");
            out.vertices.emplace_back(x.head<3>());
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f)
        {
            const aiFace &face = mesh->mFaces[f];
            if (face.mNumIndices != 3)
                continue; // points and lines carry no volume
            out.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                                     base + static_cast<int>(face.mIndices[1]),
                                     base + static_cast<int>(face.mIndices[2])});
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
        collect(scene, node->mChildren[c], T, out, path);
}
/// Throws MeshError unless \a path starts with a well-formed PLY header: assimp 5.2's PLY reader
/// loops forever on some malformed header lines (e.g. an unknown keyword where "property" belongs).
void checkPlyHeader(const std::string &path)
{
    static const std::set<std::string> types{"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                             "float", "double", "int8",    "uint8",  "int16", "uint16",
                                             "int32", "uint32", "float32", "float64"};
    std::ifstream in(path, std::ios::binary);
    std::string line;
    for (unsigned n = 1; std::getline(in, line); ++n)
    {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        std::istringstream words(line);
        std::string keyword, a, b, c, extra;
        words >> keyword >> a >> b >> c;
        const bool more = static_cast<bool>(words >> extra);
        bool ok = false;
        if (n == 1)
            ok = line == "ply";
        else if (keyword == "format")
            ok = (a == "ascii" || a == "binary_little_endian" || a == "binary_big_endian") && !b.empty() && c.empty();
        else if (keyword == "comment" || keyword == "obj_info")
            ok = true;
        else if (keyword == "element")
            ok = !a.empty() && !b.empty() && b.find_first_not_of("0123456789") == std::string::npos && c.empty();
        else if (keyword == "property" && a == "list")
            ok = types.count(b) == 1 && types.count(c) == 1 && !extra.empty();
        else if (keyword == "property")
            ok = types.count(a) == 1 && !b.empty() && c.empty();
        else if (keyword == "end_header")
            return;
        if (!ok || (keyword == "property" && a == "list" && more && words >> extra))
            throw MeshError(path,
                            "malformed PLY header at line " + std::to_string(n) + ": '" + line.substr(0, 80) + "'");
    }
    throw MeshError(path, "PLY header without end_header");
}
} // namespace

std::string meshReaderVersion()
{
    return "assimp " + std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
           std::to_string(aiGetVersionPatch());
}

TriangleMesh loadMesh(const std::string &path, const MeshPlacement &placement, const RepairOptions &repair,
                      RepairReport *report, std::vector<std::string> *filesRead)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw MeshError(path, fs::is_directory(path, ec) ? "is a directory, not a mesh file"
                              : fs::exists(path, ec)     ? "not a regular file"
                                                         : "no such file");
    if (!(placement.scale > 0.0) || !std::isfinite(placement.scale) || !placement.translation.allFinite() ||
        !placement.rotationRpy.allFinite())
        throw MeshError(path, "placement needs a positive scale and finite translation and rotation");

    Assimp::Importer importer;
    std::string ext = fs::path(path).extension().string();
    if (ext.size() > 1 && !importer.IsExtensionSupported(ext))
        throw MeshError(path, "unsupported mesh format '" + ext + "'");
    if (ext == ".ply" || ext == ".PLY")
        checkPlyHeader(path);
    if (repair.progress)
        importer.SetProgressHandler(new ReadProgress(path, repair.progress)); // the importer owns it
    std::vector<std::string> opened;
    importer.SetIOHandler(new RecordingIOSystem(&opened)); // the importer owns it
    const aiScene *scene = importer.ReadFile(path, 0);
    if (filesRead != nullptr)
    {
        filesRead->clear();
        std::error_code same;
        for (const auto &f : opened)
            if (!fs::equivalent(f, path, same) &&
                std::find(filesRead->begin(), filesRead->end(), f) == filesRead->end())
                filesRead->push_back(f);
    }
    if (scene == nullptr || scene->mRootNode == nullptr)
        throw MeshError(path, std::string("cannot read mesh: ") + importer.GetErrorString());
    // A malformed file (e.g. PLY with a cut face list) can give faces without indices or with
    // missing vertices, or primitive type flags the faces do not match, on which assimp's
    // triangulation aborts the process (ai_assert) or reads out of bounds: refuse the first two,
    // set the flags from the faces.
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    {
        aiMesh *mesh = scene->mMeshes[m];
        unsigned types = 0;
        for (unsigned f = 0; f < mesh->mNumFaces; ++f)
        {
            const unsigned n = mesh->mFaces[f].mNumIndices;
            if (n == 0)
                throw MeshError(path,
                                "face " + std::to_string(f) + " of mesh '" + mesh->mName.C_Str() + "' has no vertices");
            for (unsigned i = 0; i < n; ++i)
                if (mesh->mFaces[f].mIndices[i] >= mesh->mNumVertices)
                    throw MeshError(path, "face " + std::to_string(f) + " of mesh '" + mesh->mName.C_Str() +
                                              "' names vertex " + std::to_string(mesh->mFaces[f].mIndices[i]) + " of " +
                                              std::to_string(mesh->mNumVertices));
            types |= n == 1   ? aiPrimitiveType_POINT
                     : n == 2 ? aiPrimitiveType_LINE
                     : n == 3 ? aiPrimitiveType_TRIANGLE
                              : aiPrimitiveType_POLYGON;
        }
        if (types != 0) // a mesh without faces keeps its flags (assimp refuses a mesh of no type)
            mesh->mPrimitiveTypes = types;
    }
    // Triangulate polygons; keep vertices as written (welding is done by gbt with a tolerance).
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
    if (scene == nullptr || scene->mRootNode == nullptr)
        throw MeshError(path, std::string("cannot triangulate mesh: ") + importer.GetErrorString());

    TriangleMesh mesh;
    collect(scene, scene->mRootNode, Eigen::Matrix4d::Identity(), mesh, path);
    if (mesh.triangles.empty())
        throw MeshError(path, "the file holds no triangles");

    const Eigen::Matrix3d R = (Eigen::AngleAxisd(placement.rotationRpy.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(placement.rotationRpy.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(placement.rotationRpy.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    for (auto &v : mesh.vertices)
        v = R * (placement.scale * v) + placement.translation;
    try
    {
        RepairReport r = repairMesh(mesh, repair);
        if (report != nullptr)
            *report = std::move(r);
    }
    catch (const std::invalid_argument &e)
    {
        throw MeshError(path, e.what());
    }
    if (mesh.triangles.empty())
        throw MeshError(path, "every triangle is degenerate");
    return mesh;
}
} // namespace gbt::geometry
