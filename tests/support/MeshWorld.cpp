#include "support/MeshWorld.h"

#include "gbt/geometry/ConvexDecomposition.h"
#include "gbt/geometry/FootprintPartition.h"
#include "gbt/geometry/TriangleMesh.h"

#include <cmath>
#include <stdexcept>

namespace gbt::test
{
namespace
{
/// Centres on a jittered grid of pitch 10 (the shapes span at most 6, so they stay disjoint).
Eigen::Vector3d gridCentre(std::mt19937 &rng, int j, int perRow, unsigned d)
{
    std::uniform_real_distribution<double> jitter(-1.0, 1.0);
    Eigen::Vector3d c(10.0 * (j % perRow) + 5.0 + jitter(rng), 10.0 * ((j / perRow) % perRow) + 5.0 + jitter(rng), 0.0);
    if (d == 3)
        c.z() = 10.0 * (j / (perRow * perRow)) + 5.0 + jitter(rng);
    return c;
}

/// A k-gon of random radii (1 to 2.5) and random rotation around the origin in the xy plane,
/// counter-clockwise; convex because the radii vary less than the angles allow (k <= 8).
std::vector<Eigen::Vector3d> randomRing(std::mt19937 &rng, int k)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double phase = 2.0 * M_PI * u(rng), radius = 1.0 + 1.5 * u(rng), sx = 0.6 + 0.8 * u(rng);
    std::vector<Eigen::Vector3d> ring;
    for (int i = 0; i < k; ++i)
    {
        const double a = phase + 2.0 * M_PI * i / k;
        ring.emplace_back(sx * radius * std::cos(a), radius * std::sin(a), 0.0);
    }
    return ring;
}
} // namespace

std::vector<geometry::ConvexPolytope> meshWorld2D(std::mt19937 &rng, int count)
{
    const int perRow = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
    std::uniform_int_distribution<int> sides(3, 8);
    geometry::TriangleMesh mesh;
    for (int j = 0; j < count; ++j)
    {
        const Eigen::Vector3d c = gridCentre(rng, j, perRow, 2);
        const int base = static_cast<int>(mesh.vertices.size());
        const auto ring = randomRing(rng, sides(rng));
        for (const auto &p : ring)
            mesh.vertices.push_back(c + p);
        for (int i = 1; i + 1 < static_cast<int>(ring.size()); ++i)
            mesh.triangles.push_back({base, base + i, base + i + 1});
    }
    auto parts = geometry::footprintPartition(mesh).parts;
    if (static_cast<int>(parts.size()) < count)
        throw std::logic_error("meshWorld2D: fewer parts than polygons");
    return parts;
}

std::vector<geometry::ConvexPolytope> meshWorld3D(std::mt19937 &rng, int count)
{
    const int perRow = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count))));
    std::uniform_int_distribution<int> sides(4, 8);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    geometry::TriangleMesh mesh;
    for (int j = 0; j < count; ++j)
    {
        const Eigen::Vector3d c = gridCentre(rng, j, perRow, 3);
        const auto ring = randomRing(rng, sides(rng));
        const int k = static_cast<int>(ring.size());
        const int apex = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(c + Eigen::Vector3d(0.5 * (u(rng) - 0.5), 0.5 * (u(rng) - 0.5), 1.0 + 2.0 * u(rng)));
        for (const auto &p : ring)
            mesh.vertices.push_back(c + p + Eigen::Vector3d(0.0, 0.0, -1.0));
        for (int i = 0; i < k; ++i)
            mesh.triangles.push_back({apex, apex + 1 + i, apex + 1 + (i + 1) % k});
    }
    geometry::DecompositionOptions options;
    options.fallback = geometry::MeshFallback::Hull;
    auto parts = geometry::decomposeMesh(mesh, options).parts;
    if (static_cast<int>(parts.size()) != count)
        throw std::logic_error("meshWorld3D: expected one hull per pyramid");
    return parts;
}

Eigen::VectorXd shellPoint(std::mt19937 &rng, const geometry::ConvexPolytope &part, double r, double share)
{
    const auto d = static_cast<int>(part.dimension());
    std::uniform_int_distribution<int> axis(0, 2 * d - 1);
    const int a = axis(rng);
    const double sign = a % 2 == 0 ? 1.0 : -1.0;
    const Eigen::VectorXd *best = &part.vertices().front();
    for (const auto &v : part.vertices())
        if (sign * v[a / 2] > sign * (*best)[a / 2])
            best = &v;
    Eigen::VectorXd x = *best;
    x[a / 2] += sign * share * r;
    return x;
}
} // namespace gbt::test
