#include "support/PartChecks.h"

#include "gbt/io/SceneExport.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <sstream>

namespace gbt::test
{
namespace
{
/// Parts of at most this many faces get the brute-force vertex enumeration.
constexpr unsigned kBruteForceFaces = 24;
/// Defects kept in PartStats::defects.
constexpr std::size_t kKeptDefects = 8;

/// Every intersection of d face planes of \a p that satisfies every face (within \a tol) must lie
/// in the box and within 1e-7 of the scale of a listed vertex; "" if so.
template <int D> std::string bruteForceDefect(const geometry::ConvexPolytope &p, double scale, double tol)
{
    using Matrix = Eigen::Matrix<double, D, D>;
    using Vector = Eigen::Matrix<double, D, 1>;
    const auto F = static_cast<int>(p.numFaces());
    int rows[3] = {0, 1, 2};
    auto next = [&]
    {
        // The next D-subset of 0 .. F - 1 in lexicographic order; false after the last.
        for (int k = D - 1; k >= 0; --k)
            if (rows[k] < F - D + k)
            {
                ++rows[k];
                for (int j = k + 1; j < D; ++j)
                    rows[j] = rows[j - 1] + 1;
                return true;
            }
        return false;
    };
    do
    {
        Matrix M;
        Vector r;
        for (int k = 0; k < D; ++k)
        {
            M.row(k) = p.normals().row(rows[k]);
            r[k] = p.offsets()[rows[k]];
        }
        const Eigen::FullPivLU<Matrix> lu(M);
        if (!lu.isInvertible() || lu.rcond() < 1e-6)
            continue; // (nearly) parallel planes: no well-defined corner
        const Vector x = lu.solve(r);
        if ((p.normals() * x - p.offsets()).maxCoeff() > tol)
            continue; // not a point of the polytope
        std::ostringstream at;
        at << "corner (" << x.transpose() << ") of faces";
        for (int k = 0; k < D; ++k)
            at << ' ' << rows[k];
        if (((x - p.lower()).array() < -1e-7 * scale).any() || ((x - p.upper()).array() > 1e-7 * scale).any())
        {
            at << " lies outside the box [" << p.lower().transpose() << "] .. [" << p.upper().transpose() << "]";
            return at.str();
        }
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto &v : p.vertices())
            nearest = std::min(nearest, (v - x).cwiseAbs().maxCoeff());
        if (nearest > 1e-7 * scale)
        {
            std::ostringstream s;
            s << at.str() << " is " << nearest << " from every listed vertex";
            return s.str();
        }
    } while (next());
    return "";
}
} // namespace

std::string partDefect(const geometry::ConvexPolytope &p, bool *bruteForced)
{
    if (bruteForced != nullptr)
        *bruteForced = false;
    const unsigned d = p.dimension();
    const auto &V = p.vertices();
    std::ostringstream why;
    if (V.size() < d + 1)
    {
        why << V.size() << " vertices";
        return why.str();
    }
    double scale = std::max({1.0, p.lower().cwiseAbs().maxCoeff(), p.upper().cwiseAbs().maxCoeff()});
    for (const auto &v : V)
        scale = std::max(scale, v.cwiseAbs().maxCoeff());
    const double tol = kPartTolerance * scale;
    for (std::size_t k = 0; k < V.size(); ++k)
    {
        const Eigen::VectorXd s = p.normals() * V[k] - p.offsets();
        Eigen::Index worst = 0;
        if (s.maxCoeff(&worst) > tol)
        {
            why << "vertex " << k << " (" << V[k].transpose() << ") is outside face " << worst << " by " << s[worst];
            return why.str();
        }
        const auto on = (s.array().abs() <= tol).count();
        if (on < static_cast<Eigen::Index>(d))
        {
            why << "vertex " << k << " (" << V[k].transpose() << ") lies on " << on << " faces (the nearest at "
                << -s.maxCoeff() << ")";
            return why.str();
        }
        if ((V[k].array() < p.lower().array()).any() || (V[k].array() > p.upper().array()).any())
        {
            why << "vertex " << k << " (" << V[k].transpose() << ") lies outside the box [" << p.lower().transpose()
                << "] .. [" << p.upper().transpose() << "]";
            return why.str();
        }
    }
    const geometry::TriangleMesh m = io::polytopeMesh(p);
    if (m.triangles.empty())
        return "the export writes no triangles";
    if (d == 3)
    {
        // The cones from the vertices' centroid (inside the part) over the triangles: their sum is
        // the enclosed volume, or more where two nearly coinciding faces are both written.
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const auto &v : V)
            c += v;
        c /= static_cast<double>(V.size());
        double volume = 0.0;
        for (const auto &t : m.triangles)
        {
            const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(t[0])] - c,
                                  b = m.vertices[static_cast<std::size_t>(t[1])] - c,
                                  e = m.vertices[static_cast<std::size_t>(t[2])] - c;
            volume += a.dot(b.cross(e)) / 6.0;
        }
        if (!(volume > 0.0))
        {
            why << "the export's " << m.triangles.size() << " triangles enclose the volume " << volume;
            return why.str();
        }
    }
    if (p.numFaces() > kBruteForceFaces)
        return "";
    if (bruteForced != nullptr)
        *bruteForced = true;
    return d == 2 ? bruteForceDefect<2>(p, scale, tol) : bruteForceDefect<3>(p, scale, tol);
}

void checkParts(const std::vector<geometry::ConvexPolytope> &parts, const std::string &label, PartStats &stats)
{
    for (std::size_t j = 0; j < parts.size(); ++j)
    {
        bool brute = false;
        const std::string defect = partDefect(parts[j], &brute);
        ++stats.parts;
        stats.bruteForced += brute ? 1 : 0;
        if (defect.empty())
            continue;
        ++stats.defective;
        if (stats.defects.size() < kKeptDefects)
            stats.defects.push_back(label + " part " + std::to_string(j) + ": " + defect);
    }
}
} // namespace gbt::test
