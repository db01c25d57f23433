/// \file DecompositionCache.h
/// \brief On-disk cache of mesh decompositions (3D convex decompositions and 2D footprint
/// partitions), identified by the placed mesh, the options and a format version.
#pragma once

#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/FootprintPartition.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/geometry/TriangleMesh.h"

#include <string>

namespace gbt::geometry
{
/// \brief Where and whether decompositions are cached.
struct CacheSettings
{
    /// \brief Use the cache at all (false: always decompose, write nothing).
    bool enabled{true};
    /// \brief Cache directory; empty means defaultCacheDirectory().
    std::string directory;
};

/// \brief The default cache directory: $GBT_CACHE_DIR if set, else $XDG_CACHE_HOME/gbt, else
/// $HOME/.cache/gbt, else "" (no cache).
std::string defaultCacheDirectory();

/// \brief A mesh file loaded (placed and repaired: loadMesh()) and decomposed (3D).
struct MeshDecomposition
{
    /// \brief The placed, repaired mesh (W frame), whose components() the reports follow.
    TriangleMesh mesh;
    /// \brief What the repair did.
    RepairReport repair;
    /// \brief decomposeMesh(mesh, options) with options.margin raised to repair.maxDisplacement.
    Decomposition decomposition;
};

/// \brief A mesh file loaded (placed and repaired: loadMesh()) and its footprint partition (2D).
struct MeshFootprint
{
    /// \brief The placed, repaired mesh (W frame).
    TriangleMesh mesh;
    /// \brief What the repair did.
    RepairReport repair;
    /// \brief footprintPartition(mesh, options).
    Footprint footprint;
};

/// \brief Decompositions cached in a directory, one binary file per input (\c <hash>.gbtdc, a 128-bit
/// non-cryptographic hash of the input's fingerprint) holding the fingerprint itself in full (format
/// version, options, the placed mesh's vertices and triangles, or for a mesh file its placement,
/// repair options and bytes), the parts (halfspaces and vertices) and the report, with a checksum. A
/// load compares the stored fingerprint byte for byte with the requested one, so a hash collision
/// can never load another mesh's parts; it maps the cache file (read-only) and reads the mesh file
/// through a small buffer, copying neither whole. A missing, corrupted or
/// mismatching file is a miss (the result is recomputed and the file rewritten); a directory that
/// cannot be written gives one warning (OMPL_WARN) and the cache is bypassed.
class DecompositionCache
{
public:
    /// \brief A cache as \a settings say.
    explicit DecompositionCache(const CacheSettings &settings = {});

    /// \brief The directory in use ("" if disabled or unavailable).
    const std::string &directory() const { return directory_; }

    /// \brief decomposeMesh(mesh, options), from the cache if present; \a hit (if given) tells
    /// whether it was. The report's seconds are those of the original computation.
    Decomposition decompose(const TriangleMesh &mesh, const DecompositionOptions &options, bool *hit = nullptr);
    /// \brief footprintPartition(mesh, options), from the cache if present (see decompose()).
    Footprint footprint(const TriangleMesh &mesh, const FootprintOptions &options, bool *hit = nullptr);

    /// \brief loadMesh(path, placement, repair) and decomposeMesh() of the result with
    /// options.margin raised to the repair's maxDisplacement (so the parts cover the surface as it
    /// was before repair), from the cache if present; \a hit as in decompose().
    /// \throws MeshError as loadMesh() does (a file that cannot be read is never a hit).
    MeshDecomposition decomposeFile(const std::string &path, const MeshPlacement &placement,
                                    const RepairOptions &repair, const DecompositionOptions &options,
                                    bool *hit = nullptr);
    /// \brief loadMesh(path, placement, repair) and footprintPartition() of the result, from the
    /// cache if present (see decomposeFile()).
    MeshFootprint footprintFile(const std::string &path, const MeshPlacement &placement, const RepairOptions &repair,
                                const FootprintOptions &options, bool *hit = nullptr);

    /// \brief The cache file that holds the 3D decomposition of \a mesh with \a options.
    std::string fileFor(const TriangleMesh &mesh, const DecompositionOptions &options) const;
    /// \brief The cache file that holds the footprint partition of \a mesh with \a options.
    std::string fileFor(const TriangleMesh &mesh, const FootprintOptions &options) const;
    /// \brief The cache file that holds decomposeFile(path, placement, repair, options) ("" if the
    /// file cannot be read).
    std::string fileFor(const std::string &path, const MeshPlacement &placement, const RepairOptions &repair,
                        const DecompositionOptions &options) const;
    /// \brief The cache file that holds footprintFile(path, placement, repair, options).
    std::string fileFor(const std::string &path, const MeshPlacement &placement, const RepairOptions &repair,
                        const FootprintOptions &options) const;

private:
    std::string directory_;
};
} // namespace gbt::geometry
