// assimp stays in this translation unit: the public header only names gbt types.
#include "gbt/io/SceneExport.h"

#include "gbt/geometry/MeshLoader.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace gbt::io
{
namespace
{
using geometry::TriangleMesh;

void append(TriangleMesh &to, const TriangleMesh &from)
{
    const int base = static_cast<int>(to.vertices.size());
    to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
    for (const auto &t : from.triangles)
        to.triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

aiMesh *toAssimp(const ExportMesh &m)
{
    auto *out = new aiMesh;
    out->mName = aiString(m.name);
    out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    out->mNumVertices = static_cast<unsigned>(m.mesh.vertices.size());
    out->mVertices = new aiVector3D[out->mNumVertices];
    for (unsigned i = 0; i < out->mNumVertices; ++i)
    {
        const Eigen::Vector3d &v = m.mesh.vertices[i];
        out->mVertices[i] =
            aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z()));
    }
    out->mNumFaces = static_cast<unsigned>(m.mesh.triangles.size());
    out->mFaces = new aiFace[out->mNumFaces];
    for (unsigned f = 0; f < out->mNumFaces; ++f)
    {
        out->mFaces[f].mNumIndices = 3;
        out->mFaces[f].mIndices = new unsigned[3];
        for (int k = 0; k < 3; ++k)
            out->mFaces[f].mIndices[k] = static_cast<unsigned>(m.mesh.triangles[f][static_cast<std::size_t>(k)]);
    }
    return out;
}

/// The colour goes in opaque and its alpha as the opacity: assimp's glTF exporter multiplies the
/// base colour's alpha by the opacity, which would apply a translucent colour's alpha twice.
aiMaterial *material(const std::string &name, const Eigen::Vector4d &c)
{
    auto *mat = new aiMaterial;
    const aiString n(name);
    mat->AddProperty(&n, AI_MATKEY_NAME);
    const aiColor4D color(static_cast<ai_real>(c[0]), static_cast<ai_real>(c[1]), static_cast<ai_real>(c[2]), 1);
    mat->AddProperty(&color, 1, AI_MATKEY_COLOR_DIFFUSE);
    mat->AddProperty(&color, 1, AI_MATKEY_BASE_COLOR);
    const float opacity = static_cast<float>(c[3]);
    mat->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
    return mat;
}

/// A UV sphere of unit radius (closed, outward).
TriangleMesh unitSphere(int slices = 16, int stacks = 8)
{
    TriangleMesh s;
    s.vertices.emplace_back(0, 0, 1);
    for (int i = 1; i < stacks; ++i)
    {
        const double th = M_PI * i / stacks;
        for (int j = 0; j < slices; ++j)
        {
            const double ph = 2.0 * M_PI * j / slices;
            s.vertices.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        }
    }
    s.vertices.emplace_back(0, 0, -1);
    const int south = static_cast<int>(s.vertices.size()) - 1;
    auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
    for (int j = 0; j < slices; ++j)
    {
        s.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
        s.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    }
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j)
        {
            s.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
            s.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
        }
    return s;
}

Eigen::Vector3d lift(const Eigen::VectorXd &x)
{
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p.head(std::min<Eigen::Index>(3, x.size())) = x.head(std::min<Eigen::Index>(3, x.size()));
    return p;
}

/// A square tube of half-width r along the polyline.
TriangleMesh tube(const std::vector<Eigen::Vector3d> &points, double r)
{
    TriangleMesh t;
    for (std::size_t k = 0; k + 1 < points.size(); ++k)
    {
        const Eigen::Vector3d a = points[k], b = points[k + 1], d = b - a;
        if (!(d.norm() > 0.0))
            continue;
        const Eigen::Vector3d axis = d.normalized();
        Eigen::Vector3d u = axis.cross(std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX());
        u = r * u.normalized();
        const Eigen::Vector3d w = r * axis.cross(u).normalized();
        const int base = static_cast<int>(t.vertices.size());
        const std::array<Eigen::Vector3d, 4> offsets{u + w, -u + w, -u - w, u - w}; // counter-clockwise about d
        for (const Eigen::Vector3d &end : {a, b})
            for (const Eigen::Vector3d &off : offsets)
                t.vertices.push_back(end + off);
        for (int s = 0; s < 4; ++s)
        {
            const int i0 = base + s, i1 = base + (s + 1) % 4, j0 = i0 + 4, j1 = i1 + 4;
            t.triangles.push_back({i0, i1, j1});
            t.triangles.push_back({i0, j1, j0});
        }
        t.triangles.push_back({base, base + 2, base + 1});
        t.triangles.push_back({base, base + 3, base + 2});
        t.triangles.push_back({base + 4, base + 5, base + 6});
        t.triangles.push_back({base + 4, base + 6, base + 7});
    }
    return t;
}

/// The region's convex parts clipped to the workspace [lo, hi], as one mesh.
ExportMesh regionMesh(const geometry::Region &region, bool overApproximate, const Eigen::VectorXd &lo,
                      const Eigen::VectorXd &hi, const std::string &name, const Eigen::Vector4d &color)
{
    ExportMesh m{name, {}, color};
    for (const auto &p : geometry::convexParts(region, overApproximate))
    {
        const geometry::ConvexPolytope clipped = clipToBox(p, lo, hi);
        if (!clipped.vertices().empty())
            append(m.mesh, polytopeMesh(clipped));
    }
    return m;
}

/// The sigmaScale ellipsoid {x : (x - mu)^T P^-1 (x - mu) <= k^2} of a position belief (W, d = 2
/// or 3; a flat disc of height \a flat in 2D).
TriangleMesh ellipsoidMesh(const Eigen::VectorXd &mu, const Eigen::MatrixXd &P, double k, double flat)
{
    const auto d = mu.size();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (P + P.transpose()));
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    A.topLeftCorner(d, d) = k * eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    if (d == 2)
        A(2, 2) = flat;
    TriangleMesh m = unitSphere();
    const Eigen::Vector3d c = lift(mu);
    for (auto &v : m.vertices)
        v = c + A * v;
    return m;
}
} // namespace

std::string exportFormat(const std::string &path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".gltf")
        return "gltf2";
    if (ext == ".glb")
        return "glb2";
    if (ext == ".obj")
        return "obj";
    if (ext == ".ply")
        return "ply";
    if (ext == ".stl")
        return "stl";
    if (ext == ".dae")
        return "collada";
    throw std::invalid_argument("export: unknown file extension '" + ext + "' of " + path +
                                " (expected .gltf, .glb, .obj, .ply, .stl or .dae)");
}

geometry::ConvexPolytope clipToBox(const geometry::ConvexPolytope &part, const Eigen::VectorXd &lo,
                                   const Eigen::VectorXd &hi)
{
    const auto d = static_cast<Eigen::Index>(part.dimension());
    if (lo.size() != d || hi.size() != d)
        throw std::invalid_argument("export: clipping box of dimension " + std::to_string(lo.size()) +
                                    " for a part of dimension " + std::to_string(d));
    if ((part.lower().array() >= lo.array()).all() && (part.upper().array() <= hi.array()).all())
        return part; // inside already
    const Eigen::Index m = part.normals().rows();
    Eigen::MatrixXd A(m + 2 * d, d);
    Eigen::VectorXd b(m + 2 * d);
    A.topRows(m) = part.normals();
    b.head(m) = part.offsets();
    for (Eigen::Index i = 0; i < d; ++i)
    {
        A.row(m + 2 * i) = Eigen::RowVectorXd::Unit(d, i);
        b[m + 2 * i] = hi[i];
        A.row(m + 2 * i + 1) = -Eigen::RowVectorXd::Unit(d, i);
        b[m + 2 * i + 1] = -lo[i];
    }
    // The vertices of {x : A x <= b}: every feasible intersection of d of its planes.
    const double scale =
        std::max({1.0, part.upper().cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff(), lo.cwiseAbs().maxCoeff()});
    const double tol = 1e-9 * scale;
    std::vector<Eigen::VectorXd> vertices;
    std::vector<Eigen::Index> rows(static_cast<std::size_t>(d));
    const Eigen::Index n = A.rows();
    auto consider = [&]()
    {
        Eigen::MatrixXd M(d, d);
        Eigen::VectorXd r(d);
        for (Eigen::Index k = 0; k < d; ++k)
        {
            M.row(k) = A.row(rows[static_cast<std::size_t>(k)]);
            r[k] = b[rows[static_cast<std::size_t>(k)]];
        }
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
        if (!lu.isInvertible())
            return;
        const Eigen::VectorXd x = lu.solve(r);
        if (((A * x - b).array() > tol).any())
            return;
        for (const auto &v : vertices)
            if ((v - x).cwiseAbs().maxCoeff() <= tol)
                return;
        vertices.push_back(x);
    };
    if (d == 2)
        for (rows[0] = 0; rows[0] < n; ++rows[0])
            for (rows[1] = rows[0] + 1; rows[1] < n; ++rows[1])
                consider();
    else
        for (rows[0] = 0; rows[0] < n; ++rows[0])
            for (rows[1] = rows[0] + 1; rows[1] < n; ++rows[1])
                for (rows[2] = rows[1] + 1; rows[2] < n; ++rows[2])
                    consider();
    if (vertices.size() < static_cast<std::size_t>(d + 1))
        return {};
    return geometry::ConvexPolytope(A, b, vertices);
}

geometry::TriangleMesh polytopeMesh(const geometry::ConvexPolytope &part)
{
    TriangleMesh m;
    const auto &V = part.vertices();
    if (part.dimension() == 2)
    {
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto &v : V)
            c += v.head<2>();
        c /= static_cast<double>(V.size());
        std::vector<Eigen::Vector2d> sorted;
        for (const auto &v : V)
            sorted.emplace_back(v.head<2>());
        std::sort(sorted.begin(), sorted.end(),
                  [&](const Eigen::Vector2d &a, const Eigen::Vector2d &b)
                  { return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x()); });
        for (const auto &v : sorted)
            m.vertices.emplace_back(v.x(), v.y(), 0.0);
        for (int k = 1; k + 1 < static_cast<int>(sorted.size()); ++k)
            m.triangles.push_back({0, k, k + 1});
        return m;
    }
    const double size = (part.upper() - part.lower()).norm();
    const double tol = 1e-6 * std::max(1.0, size);
    for (unsigned i = 0; i < part.numFaces(); ++i)
    {
        const Eigen::Vector3d n = part.normals().row(i).transpose();
        std::vector<Eigen::Vector3d> on;
        for (const auto &v : V)
            if (std::abs(n.dot(v) - part.offsets()[i]) <= tol)
                on.emplace_back(v);
        if (on.size() < 3)
            continue;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const auto &v : on)
            c += v;
        c /= static_cast<double>(on.size());
        const Eigen::Vector3d e1 =
                                  (n.cross(std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()))
                                      .normalized(),
                              e2 = n.cross(e1);
        std::sort(
            on.begin(), on.end(),
            [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
            { return std::atan2((a - c).dot(e2), (a - c).dot(e1)) < std::atan2((b - c).dot(e2), (b - c).dot(e1)); });
        const int base = static_cast<int>(m.vertices.size());
        m.vertices.insert(m.vertices.end(), on.begin(), on.end());
        for (int k = 1; k + 1 < static_cast<int>(on.size()); ++k)
            m.triangles.push_back({base, base + k, base + k + 1}); // counter-clockwise about n (e1 x e2 = n)
    }
    return m;
}

std::vector<std::string> writeMeshes(const std::vector<ExportMesh> &input, const std::string &path)
{
    const std::string format = exportFormat(path);
    std::vector<ExportMesh> meshes;
    for (const auto &m : input)
        if (!m.mesh.triangles.empty())
            meshes.push_back(m);
    if (meshes.empty())
        throw std::invalid_argument("export: nothing to write to " + path + " (no triangles)");
    if (format == "ply" || format == "stl")
    {
        // Single-mesh formats: one merged mesh (assimp would write only the first).
        ExportMesh all{"gbt", {}, meshes.front().color};
        for (const auto &m : meshes)
            append(all.mesh, m.mesh);
        meshes = {all};
    }
    // Every mesh has its own material: assimp 5.2 fails (and then crashes) exporting a scene
    // without one (docs/dependencies.md).
    auto scene = std::make_unique<aiScene>();
    scene->mNumMeshes = static_cast<unsigned>(meshes.size());
    scene->mMeshes = new aiMesh *[meshes.size()];
    scene->mNumMaterials = scene->mNumMeshes;
    scene->mMaterials = new aiMaterial *[meshes.size()];
    scene->mRootNode = new aiNode("gbt");
    // glTF is Y up by definition and assimp's COLLADA files declare Y_UP; W is Z up: the root
    // node turns (x, y, z) into (x, z, -y).
    if (format == "gltf2" || format == "glb2" || format == "collada")
        scene->mRootNode->mTransformation = aiMatrix4x4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);
    scene->mRootNode->mNumChildren = scene->mNumMeshes;
    scene->mRootNode->mChildren = new aiNode *[meshes.size()];
    for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    {
        scene->mMeshes[i] = toAssimp(meshes[i]);
        scene->mMeshes[i]->mMaterialIndex = i;
        scene->mMaterials[i] = material(meshes[i].name, meshes[i].color);
        auto *node = new aiNode(meshes[i].name);
        node->mParent = scene->mRootNode;
        node->mNumMeshes = 1;
        node->mMeshes = new unsigned[1]{i};
        scene->mRootNode->mChildren[i] = node;
    }
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), format, path) != AI_SUCCESS)
        throw std::runtime_error("export: cannot write " + path + ": " + exporter.GetErrorString());
    std::vector<std::string> files{path};
    const char *side = format == "gltf2" ? ".bin" : format == "obj" ? ".mtl" : nullptr;
    std::error_code ec;
    if (side != nullptr && std::filesystem::exists(std::filesystem::path(path).replace_extension(side), ec))
        files.push_back(std::filesystem::path(path).replace_extension(side).string());
    return files;
}

std::vector<std::string> writeSceneExport(const Scene &scene, const problem::Plan *plan, const std::string &path,
                                          const ExportOptions &options)
{
    if (!(options.sigmaScale > 0.0) || options.pathRadius < 0.0)
        throw std::invalid_argument("export: sigmaScale must be positive and pathRadius non-negative");
    const Eigen::Vector4d obstacle(0.84, 0.15, 0.16, 1.0), measurement(0.6, 0.6, 0.6, 0.3), goal(0.17, 0.63, 0.17, 0.6),
        path3(0.12, 0.23, 0.55, 1.0), ellipsoid(1.0, 0.5, 0.05, 0.35), start(0.45, 0.1, 0.6, 0.6);
    const Eigen::VectorXd &lo = scene.workspaceLower, &hi = scene.workspaceUpper;
    const unsigned d = scene.workspaceDim();
    const double radius = options.pathRadius > 0.0 ? options.pathRadius : 0.002 * (hi - lo).norm();
    std::vector<ExportMesh> meshes;
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
    {
        const ObstacleSpec &o = scene.obstacles[k];
        const std::string name = "obstacle_" + std::to_string(k);
        if (o.isMesh)
            meshes.push_back({name, geometry::loadMesh(o.meshFile, o.placement), obstacle});
        else
            meshes.push_back(regionMesh(o.region, true, lo, hi, name, obstacle));
    }
    for (std::size_t k = 0; k < scene.measurementRegions.size(); ++k)
        meshes.push_back(regionMesh(scene.measurementRegions[k].region, false, lo, hi,
                                    "measurement_region_" + std::to_string(k), measurement));
    meshes.push_back(regionMesh(scene.goal, false, lo, hi, "goal", goal));
    if (scene.startMean.size() >= d && scene.startCovariance.rows() >= d)
        meshes.push_back({"start",
                          ellipsoidMesh(scene.startMean.head(d), scene.startCovariance.topLeftCorner(d, d),
                                        options.sigmaScale, 1e-3 * radius),
                          start});

    if (plan != nullptr && !plan->states.empty())
    {
        std::vector<Eigen::Vector3d> points;
        for (const auto &s : plan->states)
            points.push_back(lift(s.mean.head(d)));
        meshes.push_back({"path", tube(points, radius), path3});

        const std::size_t T = plan->states.size();
        const std::size_t count = std::min<std::size_t>(options.ellipsoids, T);
        for (std::size_t e = 0; e < count; ++e)
        {
            const std::size_t k = count == 1 ? 0 : e * (T - 1) / (count - 1);
            const problem::PlanState &s = plan->states[k];
            meshes.push_back({"ellipsoid_step_" + std::to_string(s.step),
                              ellipsoidMesh(s.mean.head(d), (s.sigma + s.lambda).topLeftCorner(d, d),
                                            options.sigmaScale, 1e-3 * radius),
                              ellipsoid});
        }
    }
    return writeMeshes(meshes, path);
}
} // namespace gbt::io
