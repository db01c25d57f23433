/// \file MeasurementModel.h
/// \brief State-dependent measurement noise R(x) from measurement regions (GPS-like zones).
#pragma once

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/Region.h"

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace gbt::model
{
/// \brief A workspace region inside which the robot is measured with noise covariance R.
struct MeasurementRegion
{
    /// \brief The region (W frame).
    geometry::Region region;
    /// \brief Measurement noise covariance (p x p, SPD) inside the region.
    Eigen::MatrixXd R;
};

/// \brief Throws std::invalid_argument with the reason ("noise R: ...") unless \a R is a noise
/// covariance: a non-empty square matrix, finite, symmetric and positive definite (a 1 x 1 R, a
/// scalar noise, must be positive).
void validateNoise(const Eigen::MatrixXd &R);

/// \brief R(x): the noise of the region containing the workspace position of x, or no
/// measurement at all (Kalman gain 0) outside every region. Where regions overlap, the one with
/// the smallest trace of R (the most precise sensor) wins; among equal traces the first.
///
/// The paper evaluates R at the nominal mean. In execution the robot is measured where its true
/// position is, so a plan that merely grazes a region counts on measurements that often do not
/// come. With a margin of k standard deviations, planning counts on a measurement only where the
/// k-sigma box of the predicted position belief (mean +- k sqrt(P_ii) per axis; a disc of radius
/// k sqrt(tr P) for polygons and balls) lies inside the region; k = 0 reproduces the paper.
///
/// The margin alone is not a guarantee: a counted measurement is still missed with the
/// probability that the true position lies outside the region (or inside a region of another
/// noise that wins there), and a measurement the plan did NOT count on can raise a later position
/// variance too (for a second-order model the Kalman gain moves the velocity estimate, and the
/// feedback then acts on it). gbt therefore executes (sim::ClosedLoopSimulator) with exactly the
/// measurements the plan counted on and charges their misses: missBound() bounds P(miss) at a
/// counted step, and model::BeliefPropagator adds the bounds of the steps before t to step t's
/// chance constraint (docs/math.md, "3. Measurement accounting", has the argument).
class MeasurementModel
{
public:
    /// \brief No regions: the robot is never measured.
    MeasurementModel() = default;
    /// \brief A model with the given regions and a margin of \a marginSigmas standard deviations.
    /// \throws std::invalid_argument naming the region ("region 2: ...") if a region is malformed
    /// (geometry::Region::validate()) or its R is not a noise covariance (validateNoise()), or if
    /// the margin is negative or not finite.
    explicit MeasurementModel(std::vector<MeasurementRegion> regions, double marginSigmas = 0.0);
    /// \brief R at the workspace position x_W, or nullptr if there is no measurement there.
    const Eigen::MatrixXd *noiseAt(const double *x_W) const;
    /// \brief R for the position belief N(x_W, P_W) (d x d, column-major, W frame): the region
    /// must hold the margin box around x_W (see the class comment), or nullptr.
    const Eigen::MatrixXd *noiseAt(const double *x_W, const double *P_W, unsigned d) const;
    /// \brief The index of the region whose R noiseAt(x_W, P_W, d) returns, or -1.
    int regionAt(const double *x_W, const double *P_W, unsigned d) const;
    /// \brief An upper bound on the probability that the measurement of region \a k is missed for
    /// x ~ N(x_W, P_W) (W frame, d x d column-major): x outside region k, or inside a region of
    /// another R whose trace is not larger (that region's noise would win there). Union bound of
    /// Gaussian tails: outside a box, convex polygon or ball, sum over the faces of an inner
    /// polytope (the region itself, or the polytope inscribed in the ball) of
    /// Phi((a_i^T x_W - b_i) / sigma_i); outside a non-convex polygon, the same over the polytope
    /// inscribed in the largest disc around x_W inside it; inside another region, the smallest
    /// face term of its bounding box. In [0, 1]; 1 if x_W is not inside region k. Thread-safe.
    double missBound(int k, const double *x_W, const double *P_W, unsigned d) const;
    /// \brief The margin in standard deviations.
    double marginSigmas() const { return margin_; }
    /// \brief The regions.
    const std::vector<MeasurementRegion> &regions() const { return regions_; }

private:
    std::vector<MeasurementRegion> regions_;
    std::vector<geometry::ConvexPolytope> inner_; // per region: a convex polytope inside it (empty: none)
    double margin_{0.0};
};
using MeasurementModelPtr = std::shared_ptr<const MeasurementModel>;
} // namespace gbt::model
