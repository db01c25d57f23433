#include "gbt/risk/EllipsoidChecker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <stdexcept>
#include <utility>
#include <vector>

namespace gbt::risk
{
namespace
{
/// Half height of the prisms that stand for 2D parts, and the ellipsoid's z semi-axis in 2D:
/// the ellipsoid lies inside the prisms' z range, so it meets a prism iff its ellipse (the
/// projection onto the plane) meets the polygon.
constexpr double kPrismHalfHeight = 2.0;
constexpr double kPlanarZRadius = 1.0;

/// The vertices and faces of the bounded polytope {x : N x <= c} in 3D (vertex enumeration over
/// triples of planes), independent of the vertex list the part carries.
struct Hull
{
    std::vector<fcl::Vector3d> vertices;
    std::vector<int> faces; // FCL encoding: count, then indices counter-clockwise seen from outside
    int numFaces{0};
};

Hull polytopeHull(const Eigen::MatrixX3d &N, const Eigen::VectorXd &c)
{
    Hull h;
    const Eigen::Index m = N.rows();
    const double scale = 1.0 + c.cwiseAbs().maxCoeff();
    const double tol = 1e-9 * scale;
    for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = i + 1; j < m; ++j)
            for (Eigen::Index k = j + 1; k < m; ++k)
            {
                Eigen::Matrix3d M;
                M.row(0) = N.row(i);
                M.row(1) = N.row(j);
                M.row(2) = N.row(k);
                if (std::abs(M.determinant()) < 1e-10)
                    continue;
                const Eigen::Vector3d x = M.partialPivLu().solve(Eigen::Vector3d(c[i], c[j], c[k]));
                if ((N * x - c).maxCoeff() > tol)
                    continue;
                const bool known = std::any_of(h.vertices.begin(), h.vertices.end(),
                                               [&](const fcl::Vector3d &v) { return (v - x).norm() <= tol; });
                if (!known)
                    h.vertices.push_back(x);
            }
    for (Eigen::Index f = 0; f < m; ++f)
    {
        const Eigen::Vector3d n = N.row(f).transpose();
        std::vector<int> on;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (std::size_t v = 0; v < h.vertices.size(); ++v)
            if (std::abs(n.dot(h.vertices[v]) - c[f]) <= 10.0 * tol)
            {
                on.push_back(static_cast<int>(v));
                centre += h.vertices[v];
            }
        if (on.size() < 3)
            continue;
        centre /= static_cast<double>(on.size());
        const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
        std::sort(on.begin(), on.end(),
                  [&](int a, int b)
                  {
                      const Eigen::Vector3d pa = h.vertices[a] - centre, pb = h.vertices[b] - centre;
                      return std::atan2(pa.dot(w), pa.dot(u)) < std::atan2(pb.dot(w), pb.dot(u));
                  });
        h.faces.push_back(static_cast<int>(on.size()));
        h.faces.insert(h.faces.end(), on.begin(), on.end());
        ++h.numFaces;
    }
    return h;
}

/// The position belief in the (lifted, for 2D) 3D frame: principal axes and variances.
struct Query
{
    Eigen::Vector3d mean;
    Eigen::Matrix3d axes;     // columns: unit principal axes of P_W (a proper rotation)
    Eigen::Vector3d variance; // eigenvalues of P_W along the axes (unused z entry in 2D)
    double trace{0.0};
    unsigned d{3};
};
} // namespace

struct EllipsoidChecker::Impl
{
    struct Object
    {
        std::shared_ptr<const fcl::CollisionGeometryd> geometry;
        Eigen::Vector3d lower, upper; // bounds in the 3D frame
        double inflation{0.0};        // robot radius to add to the ellipsoid (raw meshes)
        std::size_t part{0};          // the part (convex objects)
        int mesh{-1};                 // the closed mesh, or -1 for a convex part
    };
    std::vector<Object> objects;
    unsigned d{3};
    double slack{0.0};

    Query query(const WorkspaceBelief &b) const
    {
        if (b.mean.size() != d || b.P.rows() != d || b.P.cols() != d)
            throw std::invalid_argument("EllipsoidChecker: belief of the wrong dimension");
        Query q;
        q.d = d;
        q.mean.setZero();
        q.mean.head(d) = b.mean;
        q.axes.setIdentity();
        q.variance.setZero();
        const Eigen::SelfAdjointEigenSolver<WorkspaceMatrix> eig(b.P);
        if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0))
            throw std::invalid_argument("EllipsoidChecker: covariance is not positive definite");
        q.axes.topLeftCorner(d, d) = eig.eigenvectors();
        q.variance.head(d) = eig.eigenvalues();
        if (q.axes.determinant() < 0.0)
            q.axes.col(0) = -q.axes.col(0);
        q.trace = eig.eigenvalues().sum();
        return q;
    }

    /// Semi-axes of an ellipsoid that contains E_k + B_r: the outer approximation of the
    /// Minkowski sum of two ellipsoids, Q = (1 + 1/p) k^2 P + (1 + p) r^2 I for any p > 0
    /// (Kurzhanski and Valyi), with p = k sqrt(tr P / d) / r (the minimal-trace choice). Adding r
    /// to each semi-axis would not contain the sum for elongated ellipsoids.
    Eigen::Vector3d radii(const Query &q, double k, double r) const
    {
        Eigen::Vector3d a;
        a.setConstant(kPlanarZRadius);
        const double p = (r > 0.0 && k > 0.0) ? k * std::sqrt(q.trace / q.d) / r : 0.0;
        for (unsigned i = 0; i < q.d; ++i)
        {
            if (r <= 0.0)
                a[i] = k * std::sqrt(q.variance[i]);
            else if (k <= 0.0)
                a[i] = r;
            else
                a[i] = std::sqrt((1.0 + 1.0 / p) * k * k * q.variance[i] + (1.0 + p) * r * r);
            a[i] += slack;
        }
        return a;
    }

    bool collides(const Object &o, const Query &q, double k) const
    {
        const Eigen::Vector3d a = radii(q, k, o.inflation);
        const Eigen::Vector3d half = (q.axes.cwiseAbs2() * a.cwiseAbs2()).cwiseSqrt();
        if (((q.mean - half).array() > o.upper.array()).any() || ((q.mean + half).array() < o.lower.array()).any())
            return false;
        const fcl::Ellipsoidd ellipsoid(a);
        fcl::Transform3d pose = fcl::Transform3d::Identity();
        pose.linear() = q.axes;
        pose.translation() = q.mean;
        const fcl::CollisionRequestd request; // GST_LIBCCD, boolean, one contact
        fcl::CollisionResultd result;
        fcl::collide(o.geometry.get(), fcl::Transform3d::Identity(), &ellipsoid, pose, request, result);
        return result.isCollision();
    }
};

EllipsoidChecker::EllipsoidChecker(geometry::ObstacleSetPtr obstacles, double delta,
                                   const EllipsoidCheckerOptions &options)
  : ChanceChecker(std::move(obstacles), delta), options_(options)
{
    if (!(options_.kTolerance > 0.0) || !(options_.minTail > 0.0 && options_.minTail < delta_) ||
        !(options_.slack >= 0.0))
        throw std::invalid_argument("EllipsoidChecker: need kTolerance > 0, 0 < minTail < Delta and slack >= 0");
    segmentChecker_ = makeChecker("sum_of_bounds", obstacles_, delta_);
    const geometry::ObstacleSet &obs = *obstacles_;
    const unsigned d = obs.dimension();
    auto impl = std::make_unique<Impl>();
    impl->d = d;
    impl->slack = options_.slack;
    kDelta_ = std::sqrt(2.0 * boost::math::gamma_q_inv(0.5 * d, delta_));
    kMax_ = std::sqrt(2.0 * boost::math::gamma_q_inv(0.5 * d, options_.minTail));

    for (std::size_t j = 0; j < obs.size(); ++j)
    {
        if (obs.coveredByClosedMesh(j))
            continue;
        const geometry::ConvexPolytope &part = obs.parts()[j];
        Eigen::MatrixX3d N;
        Eigen::VectorXd c;
        if (d == 3)
        {
            N = part.normals();
            c = part.offsets();
        }
        else
        {
            const Eigen::Index m = part.numFaces();
            N = Eigen::MatrixX3d::Zero(m + 2, 3);
            c.resize(m + 2);
            N.topLeftCorner(m, 2) = part.normals();
            c.head(m) = part.offsets();
            N(m, 2) = 1.0;
            N(m + 1, 2) = -1.0;
            c[m] = c[m + 1] = kPrismHalfHeight;
        }
        Hull h = polytopeHull(N, c);
        if (h.vertices.size() < 4 || h.numFaces < 4)
            continue; // no volume: no probability mass
        Impl::Object o;
        o.lower = o.upper = h.vertices.front();
        for (const auto &v : h.vertices)
        {
            o.lower = o.lower.cwiseMin(v);
            o.upper = o.upper.cwiseMax(v);
        }
        const int numFaces = h.numFaces;
        auto convex =
            std::make_shared<fcl::Convexd>(std::make_shared<const std::vector<fcl::Vector3d>>(std::move(h.vertices)),
                                           numFaces, std::make_shared<const std::vector<int>>(std::move(h.faces)));
        convex->computeLocalAABB();
        o.geometry = convex;
        o.part = j;
        impl->objects.push_back(std::move(o));
    }
    for (std::size_t m = 0; m < obs.closedMeshes().size(); ++m)
    {
        const geometry::TriangleMesh &s = obs.closedMeshes()[m].surface();
        std::vector<fcl::Vector3d> vertices(s.vertices.begin(), s.vertices.end());
        std::vector<fcl::Triangle> triangles;
        triangles.reserve(s.triangles.size());
        for (const auto &t : s.triangles)
            triangles.emplace_back(t[0], t[1], t[2]);
        auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
        model->addSubModel(vertices, triangles);
        model->endModel();
        model->computeLocalAABB();
        Impl::Object o;
        s.bounds(o.lower, o.upper);
        o.geometry = model;
        o.inflation = obs.closedMeshes()[m].inflation();
        o.mesh = static_cast<int>(m);
        impl->objects.push_back(std::move(o));
    }
    impl_ = std::move(impl);
}

EllipsoidChecker::~EllipsoidChecker() = default;

double EllipsoidChecker::tail(double k, unsigned d)
{
    if (k <= 0.0)
        return 1.0;
    return boost::math::gamma_q(0.5 * d, 0.5 * k * k);
}

namespace
{
bool meanInside(const geometry::ObstacleSet &obs, const WorkspaceBelief &b, const Query &q)
{
    for (std::size_t j = 0; j < obs.size(); ++j)
        if (!obs.coveredByClosedMesh(j) && obs.parts()[j].contains(b.mean))
            return true;
    for (const auto &m : obs.closedMeshes())
        if (m.contains(q.mean.data()))
            return true;
    return false;
}
} // namespace

double EllipsoidChecker::freeRadius(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return 0.0;
    const Query q = impl_->query(belief);
    if (meanInside(*obstacles_, belief, q))
        return 0.0;
    // Nearest objects first (by their bounding boxes' distance in units of the largest standard
    // deviation), so that k* drops early and farther objects are culled by their boxes.
    const auto &objects = impl_->objects;
    std::vector<std::pair<double, std::size_t>> order(objects.size());
    const double sigmaMax = std::sqrt(q.variance.maxCoeff());
    for (std::size_t i = 0; i < objects.size(); ++i)
    {
        const double gap =
            (objects[i].lower - q.mean).cwiseMax(q.mean - objects[i].upper).cwiseMax(0.0).head(q.d).norm();
        order[i] = {(gap - objects[i].inflation) / sigmaMax, i};
    }
    std::sort(order.begin(), order.end());
    double best = kMax_;
    for (const auto &entry : order)
    {
        const Impl::Object &o = objects[entry.second];
        if (!impl_->collides(o, q, best))
            continue;
        // E_lo is verified free (or lo = 0, which claims nothing); E_hi touches the object.
        double lo = 0.0, hi = best;
        if (kDelta_ < hi)
            (impl_->collides(o, q, kDelta_) ? hi : lo) = kDelta_;
        while (hi - lo > options_.kTolerance)
        {
            const double mid = 0.5 * (lo + hi);
            (impl_->collides(o, q, mid) ? hi : lo) = mid;
        }
        best = lo;
        if (best <= 0.0)
            return 0.0;
    }
    return best;
}

double EllipsoidChecker::collisionBound(const WorkspaceBelief &belief) const
{
    // Every obstacle lies outside E_{k*} (the ellipsoids are nested in k), so P(collision) <= P(x not in E_{k*}).
    return tail(freeRadius(belief), obstacles_->dimension());
}

bool EllipsoidChecker::isSafe(const WorkspaceBelief &belief) const
{
    if (!isValidBelief(belief, obstacles_->dimension()))
        return false;
    const Query q = impl_->query(belief);
    if (meanInside(*obstacles_, belief, q))
        return false;
    for (const auto &o : impl_->objects)
        if (impl_->collides(o, q, kDelta_))
            return false;
    return true;
}
double EllipsoidChecker::segmentBound(const WorkspaceSegment &segment) const
{
    return segmentChecker_->segmentBound(segment);
}

bool EllipsoidChecker::segmentWithinBudget(const WorkspaceSegment &segment, double budget) const
{
    return segmentChecker_->segmentWithinBudget(segment, budget);
}
} // namespace gbt::risk
