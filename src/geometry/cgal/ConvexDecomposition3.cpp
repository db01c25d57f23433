// CGAL's Nef polyhedra live in this translation unit only (compiled into the internal gbt_cgal
// library: see CMakeLists.txt). It takes ~40 s and ~1.7 GB to compile.
#include "gbt/geometry/TriangleMesh.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_decomposition_3.h>
#include <CGAL/convex_hull_3.h>
#include <Eigen/Geometry>

#include <stdexcept>

// convexDecompositionCgal() runs on several threads at once (one component each; decomposeMesh()).
// That is safe in CGAL 5.5 built with CGAL_HAS_THREADS (checked here), because every CGAL object
// of one call is made from doubles inside the call and dies there, so threads share no geometry,
// and the state that CGAL does share is thread-safe: reference counts of handles (Handle,
// Handle_for: Gmpq, Lazy_exact_nt) are std::atomic (mpq_class and Boost's gmp_rational, the other
// choices of exact field type, are plain values); the lazy kernel (Epeck) computes a lazy
// object's exact value under std::call_once and keeps its shared zero objects thread_local
// (CGAL_STATIC_THREAD_LOCAL_VARIABLE); the only static data of Nef_3 and Box_intersection_d are
// std::atomic index counters (Nef_3/Index_generator, Box_d ids); the FPU rounding mode that the
// interval filters switch (Protect_FPU_rounding) is per thread; GMP is reentrant on distinct
// numbers, and MPFR's exponent range, which Gmpq's to_interval() sets and restores, is thread-local
// in Debian's MPFR 4 (built thread-safe: mpfr_buildopt_tls_p() is 1). (Nef_2's debug counter is only used with
// CGAL_NEF_DEBUG.)
#if !defined(CGAL_HAS_THREADS)
#error "gbt decomposes components in parallel: CGAL must be built with CGAL_HAS_THREADS"
#endif

namespace gbt::geometry
{
/// Exact convex decomposition of a closed, outward-oriented triangle mesh: vertex sets of the
/// convex parts. Throws std::runtime_error if CGAL cannot do it. Thread-safe (see above).
std::vector<std::vector<Eigen::Vector3d>> convexDecompositionCgal(const TriangleMesh &mesh)
{
    using K = CGAL::Exact_predicates_exact_constructions_kernel;
    using Mesh = CGAL::Surface_mesh<K::Point_3>;
    using Nef = CGAL::Nef_polyhedron_3<K>;
    using Polyhedron = CGAL::Polyhedron_3<K>;
    Mesh sm;
    std::vector<Mesh::Vertex_index> vi;
    vi.reserve(mesh.vertices.size());
    for (const auto &v : mesh.vertices)
        vi.push_back(sm.add_vertex(K::Point_3(v.x(), v.y(), v.z())));
    for (const auto &t : mesh.triangles)
        if (sm.add_face(vi[static_cast<std::size_t>(t[0])], vi[static_cast<std::size_t>(t[1])],
                        vi[static_cast<std::size_t>(t[2])]) == Mesh::null_face())
            throw std::runtime_error("the surface is not a 2-manifold (CGAL refused a face)");
    try
    {
        Nef nef(sm);
        if (!nef.is_simple())
            throw std::runtime_error("the solid is not simple (self-intersecting or non-manifold)");
        CGAL::convex_decomposition_3(nef);
        std::vector<std::vector<Eigen::Vector3d>> parts;
        auto ci = nef.volumes_begin();
        for (++ci; ci != nef.volumes_end(); ++ci)
        {
            if (!ci->mark())
                continue;
            Polyhedron p;
            nef.convert_inner_shell_to_polyhedron(ci->shells_begin(), p);
            std::vector<Eigen::Vector3d> pts;
            for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
                pts.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()),
                                 CGAL::to_double(v->point().z()));
            parts.push_back(std::move(pts));
        }
        return parts;
    }
    catch (const CGAL::Failure_exception &e)
    {
        throw std::runtime_error(std::string("CGAL failed: ") + e.what());
    }
}

/// Convex hull of points: outward unit normals, offsets and hull vertices. Throws
/// std::invalid_argument if the points are coplanar (no volume).
void convexHullCgal(const std::vector<Eigen::Vector3d> &points, std::vector<Eigen::Vector3d> &normals,
                    std::vector<double> &offsets, std::vector<Eigen::Vector3d> &vertices)
{
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Mesh = CGAL::Surface_mesh<K::Point_3>;
    std::vector<K::Point_3> pts;
    pts.reserve(points.size());
    for (const auto &p : points)
        pts.emplace_back(p.x(), p.y(), p.z());
    if (pts.size() < 4)
        throw std::invalid_argument("fewer than four points span no volume");
    Mesh hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    if (hull.number_of_faces() < 4)
        throw std::invalid_argument("the points are coplanar: no volume");
    for (auto v : hull.vertices())
    {
        const auto &p = hull.point(v);
        vertices.emplace_back(p.x(), p.y(), p.z());
    }
    for (auto f : hull.faces())
    {
        std::vector<Eigen::Vector3d> corner;
        for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull))
        {
            const auto &p = hull.point(v);
            corner.emplace_back(p.x(), p.y(), p.z());
        }
        const Eigen::Vector3d n = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
        if (!(n.norm() > 0.0))
            continue;
        normals.push_back(n.normalized());
        offsets.push_back(normals.back().dot(corner[0]));
    }
}
} // namespace gbt::geometry
