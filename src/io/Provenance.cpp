/// \file Provenance.cpp
/// \brief Provenance of plans and benchmark runs (the FNV-1a content hash, the state layout).
#include "gbt/io/Provenance.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gbt::io
{
std::string contentHash(const std::string &bytes)
{
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : bytes)
    {
        h ^= static_cast<unsigned char>(c);
        h *= 1099511628211ULL;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return std::string("fnv1a64:") + hex;
}

std::string fileContentHash(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || in.bad())
        throw std::runtime_error("cannot read '" + path + "' to hash it");
    return contentHash(text.str());
}

std::vector<std::string> stateLayout(const Scene &scene)
{
    static const char *const axes[] = {"x", "y", "z"};
    const unsigned d = scene.workspaceDim();
    const auto n = static_cast<unsigned>(scene.system.stateDim());
    const bool secondOrder = scene.system.model == "double_integrator" || scene.system.model == "linearized_unicycle";
    std::vector<std::string> names;
    for (unsigned i = 0; i < n; ++i)
    {
        if (i < d && i < 3)
            names.emplace_back(axes[i]);
        else if (secondOrder && i < 2 * d && i - d < 3)
            names.emplace_back(std::string("v") + axes[i - d]);
        else
            names.push_back("s" + std::to_string(i));
    }
    return names;
}

Provenance sceneProvenance(const Scene &scene, const std::string &version, const std::string &revision)
{
    Provenance p;
    p.gbtVersion = version;
    p.gitRevision = revision;
    std::error_code ec;
    if (!scene.sourcePath.empty() && std::filesystem::is_regular_file(scene.sourcePath, ec))
    {
        p.scenePath = std::filesystem::absolute(scene.sourcePath).lexically_normal().string();
        p.sceneHash = fileContentHash(scene.sourcePath);
    }
    p.dt = scene.system.dt;
    p.stateLayout = stateLayout(scene);
    return p;
}
} // namespace gbt::io
