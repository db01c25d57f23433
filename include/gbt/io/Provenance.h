/// \file Provenance.h
/// \brief Where a result comes from: the gbt build, the scene file (path and a hash of its
/// content), the time step and the state layout. Recorded in plan files, runs.csv and OMPL logs
/// (docs/plan-format.md, docs/bench-format.md).
#pragma once

#include "gbt/io/Scene.h"

#include <string>
#include <vector>

namespace gbt::io
{
/// \brief The provenance of a plan or a benchmark run.
struct Provenance
{
    /// \brief gbt's version ("0.1.0").
    std::string gbtVersion;
    /// \brief The git revision gbt was built from (`git describe --always --dirty`, "unknown"
    /// outside a git checkout).
    std::string gitRevision;
    /// \brief The scene file, absolute ("" for a scene built in memory).
    std::string scenePath;
    /// \brief contentHash() of the scene file's bytes ("" if unknown). Mesh files the scene names
    /// are not included.
    std::string sceneHash;
    /// \brief The time step dt of the scene's system (s).
    double dt{0.0};
    /// \brief The meaning of each state entry, in state order (stateLayout()).
    std::vector<std::string> stateLayout;
};

/// \brief The 64-bit FNV-1a hash of \a bytes as "fnv1a64:" and 16 lower-case hex digits
/// (offset basis 14695981039346656037, prime 1099511628211). A check against accidental
/// mismatch (another or an edited scene file), not against deliberate collisions.
std::string contentHash(const std::string &bytes);
/// \brief contentHash() of a file's bytes. \throws std::runtime_error naming the file if it
/// cannot be read.
std::string fileContentHash(const std::string &path);
/// \brief The names of the state entries of \a scene's system, in state order: the position
/// axes "x", "y" (, "z") first, then "vx", "vy" (, "vz") for the second-order models
/// (double_integrator, linearized_unicycle), and "s<i>" (0-based index i) for any further entry
/// of a `linear` model.
std::vector<std::string> stateLayout(const Scene &scene);
/// \brief The provenance of a result planned on \a scene by gbt \a version at \a revision: the
/// scene's file (hashed now), dt and state layout.
Provenance sceneProvenance(const Scene &scene, const std::string &version, const std::string &revision);
} // namespace gbt::io
