#include "gbt/model/MeasurementModel.h"

namespace gbt::model
{
MeasurementModel::MeasurementModel(std::vector<MeasurementRegion> regions) : regions_(std::move(regions)) {}

const Eigen::MatrixXd *MeasurementModel::noiseAt(const double *x_W) const
{
    const Eigen::MatrixXd *best = nullptr;
    double bestTrace = 0.0;
    for (const auto &r : regions_)
        if (r.region.contains(x_W))
        {
            const double tr = r.R.trace();
            if (best == nullptr || tr < bestTrace)
            {
                best = &r.R;
                bestTrace = tr;
            }
        }
    return best;
}
} // namespace gbt::model
