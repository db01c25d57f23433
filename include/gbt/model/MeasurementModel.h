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
class MeasurementModel
{
public:
    /// \brief No regions: the robot is never measured.
    MeasurementModel() = default;
    /// \brief A model with the given regions.
    explicit MeasurementModel(std::vector<MeasurementRegion> regions);
    /// \brief R at the workspace position x_W, or nullptr if there is no measurement there.
    const Eigen::MatrixXd *noiseAt(const double *x_W) const;
    /// \brief The regions.
    const std::vector<MeasurementRegion> &regions() const { return regions_; }

private:
    std::vector<MeasurementRegion> regions_;
};
using MeasurementModelPtr = std::shared_ptr<const MeasurementModel>;
} // namespace gbt::model
