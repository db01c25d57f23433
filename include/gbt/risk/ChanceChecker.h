/// \file ChanceChecker.h
/// \brief Collision-probability checkers for Gaussian beliefs against convex obstacle parts.
#pragma once

#include "gbt/geometry/ObstacleSet.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

/// \brief The motion of one propagation step in W: the position marginals of the two consecutive
/// steps and the cross covariance of the two positions. The robot moves on the straight segment
/// between the two (true) positions; a step's bound covers the whole segment (docs/math.md,
/// "Between time steps").
struct WorkspaceSegment
{
    /// \brief The earlier step's position belief.
    WorkspaceBelief from;
    /// \brief The later step's position belief.
    WorkspaceBelief to;
    /// \brief Cov(x_to, x_from) in W (d x d; row r is the later position's axis r).
    WorkspaceMatrix cross;
};

/// \brief True if a checker can bound \a belief: a finite mean and a finite covariance that is
/// symmetric (to 1e-9 of its largest variance) and positive definite. Every checker reports any
/// other belief as certainly colliding (bound 1, unsafe), whatever the obstacles.
/// \throws std::invalid_argument if the mean or the covariance is not of dimension \a d.
bool isValidBelief(const WorkspaceBelief &belief, unsigned d);

/// \brief An upper bound on P(collision) of a Gaussian position belief with the obstacle set,
/// compared against the risk budget Delta = 1 - p_safe. Implementations are thread-safe.
/// Every bound must over-approximate the true probability.
class ChanceChecker
{
public:
    /// \brief A checker for \a obstacles with budget \a delta in (0, 1).
    ChanceChecker(geometry::ObstacleSetPtr obstacles, double delta);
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
    /// \brief An upper bound on P(the straight segment between the two true positions meets an
    /// obstacle part), 1 if either end is not isValidBelief() or the cross covariance is not finite.
    /// The segment contains its later end, so this also bounds P(x_to in some obstacle). Default:
    /// the segment sum of bounds, sum_j min_i P(a_i^T x_from <= b_i or a_i^T x_to <= b_i) over every
    /// part (segmentPartBound()).
    virtual double segmentBound(const WorkspaceSegment &segment) const;
    /// \brief True if segmentBound(segment) <= \a budget. Default: decided on the parts' union bounds
    /// and lower ends (SegmentPart) where they suffice, else the sum above, stopping once it
    /// exceeds the budget.
    virtual bool segmentWithinBudget(const WorkspaceSegment &segment, double budget) const;
    /// \brief The risk budget Delta.
    double delta() const { return delta_; }
    /// \brief The obstacles.
    const geometry::ObstacleSetPtr &obstacles() const { return obstacles_; }

protected:
    /// \brief For part j: min over faces of t_i = (b_i - a_i^T mu) / sigma_i, so that
    /// P(x in part j) <= Phi(t_min) (each face's halfspace contains the part).
    double minStandardisedMargin(std::size_t j, const WorkspaceBelief &belief) const;
    /// \brief Which value of a part's segment bound segmentPartBound() computes.
    enum class SegmentPart
    {
        /// The smallest bivariate value (normalUnionBound() of the two ends' standardised margins
        /// and their correlation) over the faces near the best: the part's bound.
        Tight,
        /// The union bound Phi(t1) + Phi(t2) of the face whose larger margin M = max(t1, t2) is
        /// smallest: cheaper, never below that face's tight value.
        Union,
        /// Phi(M) of that face: no face's value lies below it (each is at least its own Phi(M)), so
        /// it is a lower end of the tight value, for deciding a budget without computing it.
        Lower
    };
    /// \brief For part j: a face's P(a_i^T x_from <= b_i or a_i^T x_to <= b_i), a bound on
    /// P(the segment meets part j) (a segment whose two ends lie beyond one face misses the part),
    /// or the lower end of the smallest such value (\a part).
    double segmentPartBound(std::size_t j, const WorkspaceSegment &segment,
                            SegmentPart part = SegmentPart::Tight) const;
    /// \brief Both cheap ends of part j's segment bound in one pass over its faces: returns
    /// segmentPartBound(j, segment, SegmentPart::Lower) and writes segmentPartBound(j, segment,
    /// SegmentPart::Union) to \a unionBound.
    double segmentPartEnds(std::size_t j, const WorkspaceSegment &segment, double &unionBound) const;
    /// \brief True if both ends are isValidBelief() and the cross covariance is finite.
    bool isValidSegment(const WorkspaceSegment &segment) const;

    geometry::ObstacleSetPtr obstacles_;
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
    /// (CulledSumOfBoundsChecker), smaller ones the plain sum; 0 never culls. Default 16: culling
    /// pays in time from a few parts on (bench/culling.cpp measures where), but in small worlds the
    /// plain sum is cheap enough that its tighter bound (no tail alpha) is worth more.
    std::size_t cullingMinParts{kDefaultCullingMinParts};
    /// \brief Default of cullingMinParts.
    static constexpr std::size_t kDefaultCullingMinParts = 16;
};

/// \brief A checker of the registry (checkerRegistry()): the single list that the scene parser
/// (chance.checker), the CLI help, `gbt check` and the shared checker test suite use.
struct CheckerInfo
{
    /// \brief Name used in scene files (chance.checker) and on the command line.
    std::string name;
    /// \brief One line for help texts.
    std::string description;
    /// \brief True for a planning bound (compared with the Monte Carlo truth by `gbt check`); false
    /// for the Monte Carlo estimator itself.
    bool isBound{true};
    /// \brief Builds the checker for an obstacle set, a budget Delta in (0, 1) and the options.
    std::function<ChanceCheckerPtr(geometry::ObstacleSetPtr, double, const CheckerOptions &)> make;
};

/// \brief Every checker; the first one is the default of chance.checker (defaultCheckerName()).
const std::vector<CheckerInfo> &checkerRegistry();
/// \brief The names of checkerRegistry(), in its order.
std::vector<std::string> checkerNames();
/// \brief The names of the planning bounds of checkerRegistry() (CheckerInfo::isBound: every
/// checker but the Monte Carlo estimator), in its order.
std::vector<std::string> boundCheckerNames();
/// \brief The default checker: "sum_of_bounds".
const std::string &defaultCheckerName();

/// \brief The checker of that name (checkerRegistry()): "sum_of_bounds" (CulledSumOfBoundsChecker for
/// worlds of at least options.cullingMinParts parts, SumOfBoundsChecker below), "blackmore",
/// "ellipsoid" or "monte_carlo". \throws std::invalid_argument for other names, a Delta outside
/// (0, 1) or a culling tail share outside (0, 1).
ChanceCheckerPtr makeChecker(const std::string &name, geometry::ObstacleSetPtr obstacles, double delta,
                             const CheckerOptions &options = {});
} // namespace gbt::risk
