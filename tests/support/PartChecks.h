/// \file PartChecks.h
/// \brief Whether a convex part's vertices, faces and bounding box agree, and whether the export of
/// `gbt decompose --out` (io::polytopeMesh) writes its boundary.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"

#include <cstddef>
#include <string>
#include <vector>

namespace gbt::test
{
/// \brief Relative tolerance of the checks: a vertex "satisfies" or "lies on" a face within this
/// share of the part's largest coordinate (at least 1 m).
constexpr double kPartTolerance = 1e-11;

/// \brief What checkParts() saw.
struct PartStats
{
    /// \brief Parts checked.
    std::size_t parts{0};
    /// \brief Parts whose every feasible vertex (intersection of d face planes) was also compared
    /// with the box and the listed vertices (parts of few faces).
    std::size_t bruteForced{0};
    /// \brief Parts with a defect.
    std::size_t defective{0};
    /// \brief The first defects found, one line each.
    std::vector<std::string> defects;
};

/// \brief "" if \a part is consistent, else what is wrong. Consistent: at least d + 1 vertices;
/// every vertex satisfies every face and lies on at least d faces (within kPartTolerance) and
/// lies in the bounding box (exactly); the export (io::polytopeMesh) writes triangles that enclose
/// a positive volume (3D); and, for parts of at most 24 faces, every intersection of d face planes
/// that satisfies every face lies in the box and near a listed vertex (so the listed vertices are
/// all of the polytope's, and the box contains the polytope). \a bruteForced (if given) tells
/// whether the last check ran.
std::string partDefect(const geometry::ConvexPolytope &part, bool *bruteForced = nullptr);

/// \brief partDefect() of every part, counted into \a stats; the first defects are kept, prefixed
/// by \a label and the part's index.
void checkParts(const std::vector<geometry::ConvexPolytope> &parts, const std::string &label, PartStats &stats);
} // namespace gbt::test
