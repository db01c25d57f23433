#include "FuzzEntry.h"

#include "gbt/geometry/MeshLoader.h"

#include <array>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace gbt::fuzz
{
namespace
{
constexpr std::array<const char *, 6> kMeshExtensions{".obj", ".stl", ".ply", ".dae", ".gltf", ".glb"};
} // namespace

std::string meshExtension(std::uint8_t selector)
{
    return kMeshExtensions[selector % kMeshExtensions.size()];
}

std::string checkMesh(const std::uint8_t *data, std::size_t size)
{
    if (size == 0)
        return "";
    // One directory per process: glTF buffers or OBJ material files the input names resolve there.
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("gbt_fuzz_mesh_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / ("input" + meshExtension(data[0]))).string();
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try
    {
        const geometry::TriangleMesh mesh = geometry::loadMesh(path);
        if (mesh.triangles.empty())
            return "accepted a mesh without triangles";
        for (const auto &v : mesh.vertices)
            if (!v.allFinite())
                return "accepted a non-finite vertex";
        const int n = static_cast<int>(mesh.vertices.size());
        for (const auto &t : mesh.triangles)
            for (int i : t)
                if (i < 0 || i >= n)
                    return "accepted a triangle with vertex index " + std::to_string(i) + " of " + std::to_string(n);
        return "";
    }
    catch (const geometry::MeshError &e)
    {
        return std::string(e.what()).find(path) == std::string::npos
                   ? std::string("error without the file: ") + e.what()
                   : "";
    }
    catch (const std::exception &e)
    {
        return unexpected(e);
    }
}
} // namespace gbt::fuzz
