/// \file MeasurementModel.h
/// \brief State-dependent measurement noise R(x) from measurement regions (GPS-like zones).
#pragma once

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

/// \brief R(x): the noise of the region containing the workspace position of x, or no
/// measurement at all (Kalman gain 0) outside every region. Where regions overlap, the one with
/// the smallest trace of R (the most precise sensor) wins.
///
/// The paper evaluates R at the nominal mean. In execution the robot is measured where its true
/// position is, so a plan that merely grazes a region counts on measurements that often do not
/// come, and its executions then violate the chance constraint (gbt's closed-loop simulation
/// shows 13 % collisions for a 5 % plan). With a margin of k standard deviations, planning counts
/// on a measurement only where the k-sigma box of the predicted position belief (mean +- k
/// sqrt(P_ii) per axis; a disc of radius k sqrt(tr P) for polygons and balls) lies inside the
/// region. Missing a measurement the plan did not count on never increases Sigma + Lambda, so
/// the margin makes the plan conservative; k = 0 reproduces the paper.
class MeasurementModel
{
public:
    /// \brief No regions: the robot is never measured.
    MeasurementModel() = default;
    /// \brief A model with the given regions and a margin of \a marginSigmas standard deviations.
    explicit MeasurementModel(std::vector<MeasurementRegion> regions, double marginSigmas = 0.0);
    /// \brief R at the workspace position x_W, or nullptr if there is no measurement there.
    const Eigen::MatrixXd *noiseAt(const double *x_W) const;
    /// \brief R for the position belief N(x_W, P_W) (d x d, column-major, W frame): the region
    /// must hold the margin box around x_W (see the class comment), or nullptr.
    const Eigen::MatrixXd *noiseAt(const double *x_W, const double *P_W, unsigned d) const;
    /// \brief The margin in standard deviations.
    double marginSigmas() const { return margin_; }
    /// \brief The regions.
    const std::vector<MeasurementRegion> &regions() const { return regions_; }

private:
    std::vector<MeasurementRegion> regions_;
    double margin_{0.0};
};
using MeasurementModelPtr = std::shared_ptr<const MeasurementModel>;
} // namespace gbt::model
