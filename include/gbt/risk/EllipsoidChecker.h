/// \file EllipsoidChecker.h
/// \brief The k-sigma ellipsoid checker: the confidence ellipsoid of the position belief tested
/// against the obstacles with FCL (kept out of this header).
#pragma once

#include "gbt/risk/ChanceChecker.h"

#include <memory>

namespace gbt::risk
{
/// \brief Options of the EllipsoidChecker.
struct EllipsoidCheckerOptions
{
    /// \brief Absolute tolerance of the bisection on k (standard deviations) in collisionBound().
    double kTolerance{1e-3};
    /// \brief Tail probability of the largest ellipsoid tried: a belief whose ellipsoid of that
    /// size touches nothing gets this bound (it is not 0, the Gaussian has unbounded support).
    double minTail{1e-12};
    /// \brief Slack added to every ellipsoid semi-axis (metres), above FCL's GJK tolerance
    /// (1e-6), so that a near-touching contact that GJK misses cannot make the check unsound.
    double slack{1e-5};
};

/// \brief The k-sigma ellipsoid E_k = {x : (x - mu)^T P^-1 (x - mu) <= k^2} (mu, P: the position
/// marginal in W, d = 2 or 3) against the obstacles, P(x not in E_k) = 1 - F_chi2(k^2; d).
///
/// The obstacles are: every closed mesh of the ObstacleSet as its raw surface (an FCL BVHModel,
/// OBBRSS) with the robot radius r handled by testing an ellipsoid that contains E_k + B_r, and
/// a winding-number test for a mean inside the closed solid (FCL meshes are surfaces only); and
/// every convex part not covered by a closed mesh (these are inflated already) as an fcl::Convex
/// built from the part's halfspaces (2D parts become prisms, the ellipse an ellipsoid of the same
/// cross-section). Open mesh components are therefore checked through their fallback parts, the
/// same obstacle the other checkers and the Monte Carlo truth use.
///
/// isSafe: k_Delta^2 is the chi-square quantile F^-1(1 - Delta; d) with d the workspace
/// dimension (the marginal's dimension, not the state dimension n: collision depends on the
/// position only); safe iff the mean is in no obstacle and E_{k_Delta} (grown by r) touches none.
/// collisionBound: 1 - F_chi2(k*^2; d) with k* the largest k verified obstacle-free by bisection
/// (1 if the mean is inside an obstacle). Sound: the obstacles lie outside E_{k*}. FCL is used
/// with its default GJK solver (libccd) and boolean collision only (no signed distance).
/// Thread-safe: const FCL geometry shared read-only, the query ellipsoid built per call.
class EllipsoidChecker : public ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta in (0, 1).
    EllipsoidChecker(geometry::ObstacleSetPtr obstacles, double delta, const EllipsoidCheckerOptions &options = {});
    ~EllipsoidChecker() override;
    /// \brief The name in scene files and in the checker registry: "ellipsoid".
    static constexpr const char *kName = "ellipsoid";
    /// \brief kName.
    std::string name() const override { return kName; }
    /// \brief 1 - F_chi2(k*^2; d), k* the largest verified obstacle-free k (1 if the mean is inside).
    double collisionBound(const WorkspaceBelief &belief) const override;
    /// \brief Mean outside every obstacle and E_{k_Delta} touching none.
    bool isSafe(const WorkspaceBelief &belief) const override;
    /// \brief The step's segment bound of the sum of bounds (makeChecker("sum_of_bounds"), culled in
    /// large worlds): an ellipsoid swept along a segment is not one FCL shape, so the segment is
    /// bounded face by face (docs/math.md, "Between time steps").
    double segmentBound(const WorkspaceSegment &segment) const override;
    /// \brief That checker's segmentWithinBudget().
    bool segmentWithinBudget(const WorkspaceSegment &segment, double budget) const override;
    /// \brief k_Delta = sqrt(F_chi2^-1(1 - Delta; d)).
    double safeRadius() const { return kDelta_; }
    /// \brief k*: the largest k (within the tolerance, from below) for which E_k is verified free
    /// of obstacles; 0 if the mean is inside one or the belief is not isValidBelief().
    double freeRadius(const WorkspaceBelief &belief) const;
    /// \brief 1 - F_chi2(k^2; d) = Q(d / 2, k^2 / 2), the mass outside E_k.
    static double tail(double k, unsigned d);

private:
    struct Impl;
    std::unique_ptr<const Impl> impl_;
    ChanceCheckerPtr segmentChecker_; // the sum of bounds, for segments
    EllipsoidCheckerOptions options_;
    double kDelta_;
    double kMax_;
};
} // namespace gbt::risk
