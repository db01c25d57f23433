/// \file ChanceChecker.h
/// \brief Collision-probability checkers for Gaussian beliefs against convex obstacle parts.
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/TriangleMesh.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace gbt::geometry
{
class CollisionWorld;
}

namespace gbt::risk
{
/// \brief Position vector in W (d = 2 or 3), stored on the stack.
using WorkspaceVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
/// \brief Position covariance in W (d x d), stored on the stack.
using WorkspaceMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

/// \brief The position marginal of a belief: mean mu_W and covariance P_W (world frame W).
struct WorkspaceBelief
{
    /// \brief Mean position in W.
    WorkspaceVector mean;
    /// \brief Position covariance in W (SPD).
    WorkspaceMatrix P;
};

/// \brief True if a checker can bound \a belief: a finite mean and a finite covariance that is
/// symmetric (to 1e-9 of its largest variance) and positive definite. Every checker reports any
/// other belief as certainly colliding (bound 1, unsafe), whatever the obstacles.
/// \throws std::invalid_argument if the mean or the covariance is not of dimension \a d.
bool isValidBelief(const WorkspaceBelief &belief, unsigned d);

/// \brief A closed obstacle mesh component kept as its raw surface (W frame, not inflated): the
/// exact solid for the ground truth and the ellipsoid checker. The obstacle is every point within
/// \a inflation (the robot radius) of the solid the surface encloses.
class ClosedMesh
{
public:
    /// \brief The solid bounded by \a surface (closed and consistently oriented, either
    /// orientation) grown by \a inflation >= 0; \a parts are the indices (into the ObstacleSet) of
    /// the convex parts decomposed from it, which this mesh replaces where the exact solid is used.
    /// \throws std::invalid_argument if the surface is not closed or the inflation is negative.
    ClosedMesh(geometry::TriangleMesh surface, double inflation, std::vector<std::size_t> parts);
    /// \brief The raw surface in W.
    const geometry::TriangleMesh &surface() const { return surface_; }
    /// \brief The inflation radius r (metres).
    double inflation() const { return inflation_; }
    /// \brief Indices of the convex parts it replaces.
    const std::vector<std::size_t> &parts() const { return parts_; }
    /// \brief True if x_W (3 values) lies inside the surface (generalised winding number >= 1/2).
    bool solidContains(const double *x_W) const;
    /// \brief True if x_W lies in the solid or within the inflation radius of its surface.
    bool contains(const double *x_W) const;

private:
    geometry::TriangleMesh surface_;
    double inflation_;
    std::vector<std::size_t> parts_;
    Eigen::Vector3d lower_, upper_; // bounds of the surface grown by the inflation
};

/// \brief Obstacles as convex parts (already inflated by the robot radius), W frame, with their
/// faces stored flat for the hot loops; optionally with the raw closed meshes the parts came from.
class ObstacleSet
{
public:
    /// \brief Parts in W, each bounded; all of one dimension.
    explicit ObstacleSet(std::vector<geometry::ConvexPolytope> parts, unsigned dimension);
    /// \brief Parts as above plus closed meshes (3D only) whose solids the listed parts cover.
    /// \throws std::invalid_argument on a part index out of range or a closed mesh in 2D.
    ObstacleSet(std::vector<geometry::ConvexPolytope> parts, unsigned dimension, std::vector<ClosedMesh> closedMeshes);
    /// \brief Number of convex parts N.
    std::size_t size() const { return parts_.size(); }
    /// \brief Workspace dimension d.
    unsigned dimension() const { return d_; }
    /// \brief The parts.
    const std::vector<geometry::ConvexPolytope> &parts() const { return parts_; }
    /// \brief Index of the first face of part j in the flat arrays (faceBegin(N) = total faces).
    std::size_t faceBegin(std::size_t j) const { return faceBegin_[j]; }
    /// \brief Unit normal of face f (d values).
    const double *normal(std::size_t f) const { return normals_.data() + f * d_; }
    /// \brief Offset of face f.
    double offset(std::size_t f) const { return offsets_[f]; }
    /// \brief True if the point lies in some part.
    bool containsPoint(const double *x_W) const;
    /// \brief The closed meshes (empty unless given).
    const std::vector<ClosedMesh> &closedMeshes() const { return closedMeshes_; }
    /// \brief True if part j is replaced by a closed mesh's exact solid.
    bool coveredByClosedMesh(std::size_t j) const { return !covered_.empty() && covered_[j]; }
    /// \brief True if the point lies in the exact obstacle: in a part not covered by a closed
    /// mesh, or in a closed mesh's inflated solid (equals containsPoint() without closed meshes).
    bool insideObstacle(const double *x_W) const;

    /// \brief The parts in an FCL AABB tree (broadphase culling, segment tests), built on first use
    /// (thread-safe) and shared by every checker of this set.
    const geometry::CollisionWorld &world() const;
    /// \brief world() as a shared pointer (for owners that outlive this set's users).
    std::shared_ptr<const geometry::CollisionWorld> worldPtr() const;

private:
    std::vector<geometry::ConvexPolytope> parts_;
    std::vector<ClosedMesh> closedMeshes_;
    std::vector<char> covered_;
    mutable std::once_flag worldOnce_;
    mutable std::shared_ptr<const geometry::CollisionWorld> world_;
    unsigned d_;
    std::vector<std::size_t> faceBegin_;
    std::vector<double> normals_;
    std::vector<double> offsets_;
};
using ObstacleSetPtr = std::shared_ptr<const ObstacleSet>;

/// \brief An upper bound on P(collision) of a Gaussian position belief with the obstacle set,
/// compared against the risk budget Delta = 1 - p_safe. Implementations are thread-safe.
/// Every bound must over-approximate the true probability.
class ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta in (0, 1).
    ChanceChecker(ObstacleSetPtr obstacles, double delta);
    virtual ~ChanceChecker() = default;
    /// \brief Name used in scene files ("sum_of_bounds", "blackmore", "ellipsoid", "monte_carlo").
    virtual std::string name() const = 0;
    /// \brief An upper bound on P(x in some obstacle) for x ~ N(mean, P); 1 for a belief that is
    /// not isValidBelief() (NaN, infinite, not symmetric positive definite).
    virtual double collisionBound(const WorkspaceBelief &belief) const = 0;
    /// \brief True if the belief satisfies the chance constraint (default: bound <= Delta); false
    /// for a belief that is not isValidBelief().
    virtual bool isSafe(const WorkspaceBelief &belief) const;
    /// \brief True if collisionBound(belief) <= \a budget (the chance constraint with a budget other
    /// than Delta, e.g. what a missed-measurement charge leaves). Default: computes the bound.
    virtual bool withinBudget(const WorkspaceBelief &belief, double budget) const;
    /// \brief The risk budget Delta.
    double delta() const { return delta_; }
    /// \brief The obstacles.
    const ObstacleSetPtr &obstacles() const { return obstacles_; }

protected:
    /// \brief For part j: min over faces of t_i = (b_i - a_i^T mu) / sigma_i, so that
    /// P(x in part j) <= Phi(t_min) (each face's halfspace contains the part).
    double minStandardisedMargin(std::size_t j, const WorkspaceBelief &belief) const;

    ObstacleSetPtr obstacles_;
    double delta_;
};
using ChanceCheckerPtr = std::shared_ptr<const ChanceChecker>;

/// \brief Options of makeChecker().
struct CheckerOptions
{
    /// \brief Monte Carlo samples per check (monte_carlo only).
    std::size_t monteCarloSamples{10000};
    /// \brief Confidence level of the Monte Carlo interval (monte_carlo only).
    double monteCarloConfidence{0.99};
    /// \brief Seed of the Monte Carlo estimator (monte_carlo only).
    std::uint64_t seed{1};
    /// \brief sum_of_bounds only: the share of Delta spent on the tail alpha = P(x outside E) of
    /// the culling ellipsoid E (CulledSumOfBoundsChecker), in (0, 1). Default 0.1: alpha = 0.1 Delta.
    double cullingTailShare{0.1};
    /// \brief sum_of_bounds only: the smallest tail a culled check charges, as a share of Delta, in
    /// (0, cullingTailShare] (CulledSumOfBoundsChecker grows its box down to it where nothing is
    /// near). Default 1e-6: 10^4 steps of a path-wise plan spend 1 % of Delta on tails.
    double cullingMinTailShare{1e-6};
    /// \brief sum_of_bounds only: worlds of at least this many parts use broadphase culling
    /// (CulledSumOfBoundsChecker), smaller ones the plain sum; 0 never culls. Default 16, from
    /// bench/culling.cpp: culling is already faster from about 4 parts, but below 16 the plain sum
    /// costs under 0.5 us a check, so there the tighter bound (no tail alpha) is worth more.
    std::size_t cullingMinParts{kDefaultCullingMinParts};
    /// \brief Default of cullingMinParts.
    static constexpr std::size_t kDefaultCullingMinParts = 16;
};

/// \brief The checker of that name: "sum_of_bounds" (CulledSumOfBoundsChecker for worlds of at
/// least options.cullingMinParts parts, SumOfBoundsChecker below), "blackmore", "ellipsoid" or
/// "monte_carlo". \throws std::invalid_argument for other names, a Delta outside (0, 1) or a culling
/// tail share outside (0, 1).
ChanceCheckerPtr makeChecker(const std::string &name, ObstacleSetPtr obstacles, double delta,
                             const CheckerOptions &options = {});
} // namespace gbt::risk
