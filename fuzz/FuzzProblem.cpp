// The Python-level scene edits: an input is a list of edits of the fields that gbt.Scene lets code
// set, applied to a bundled scene before its problem is built and planned for a few iterations.
#include "FuzzEntry.h"

#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "gbt/planning/SetupError.h"

#include <array>
#include <cstring>
#include <functional>
#include <limits>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <vector>

namespace gbt::fuzz
{
namespace
{
/// Planner iterations of one input: enough to sample, extend and prune, cheap under the sanitizers.
constexpr unsigned long long kIterations = 20;

/// The extreme numbers a value byte selects first.
const std::array<double, 24> kExtremes{0.0,
                                       -0.0,
                                       1.0,
                                       -1.0,
                                       0.5,
                                       100.0,
                                       1e-300,
                                       -1e-300,
                                       std::numeric_limits<double>::denorm_min(),
                                       1e-9,
                                       1e10,
                                       -1e10,
                                       1e12,
                                       1e13,
                                       1e307,
                                       -1e307,
                                       1e308,
                                       -1e308,
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::quiet_NaN(),
                                       -std::numeric_limits<double>::quiet_NaN()};

/// The scene every input edits: examples/scenes/env3_block.yaml (an obstacle, a measurement region,
/// a ball goal and a fixed lambda_max, so that no input pays for lambda_max auto).
const io::Scene &baseScene()
{
    static const io::Scene scene = io::loadScene(std::string(GBT_SOURCE_DIR) + "/examples/scenes/env3_block.yaml");
    return scene;
}

/// Reads the edits of the input: records of a field byte, a value byte and (value byte 255) the
/// 8 bytes of a raw double.
class EditReader
{
public:
    EditReader(const std::uint8_t *data, std::size_t size) : data_(data), size_(size) {}

    bool next(unsigned &field, unsigned &index, double &value)
    {
        if (pos_ + 2 > size_)
            return false;
        field = data_[pos_] % kFields;
        index = data_[pos_] / kFields;
        const std::uint8_t v = data_[pos_ + 1];
        pos_ += 2;
        if (v < kExtremes.size())
            value = kExtremes[v];
        else if (v == 255 && pos_ + sizeof(double) <= size_)
        {
            std::memcpy(&value, data_ + pos_, sizeof(double));
            pos_ += sizeof(double);
        }
        else
            value = static_cast<double>(v) - static_cast<double>(kExtremes.size()) - 50.0;
        return true;
    }

    /// Number of editable fields (see applyEdit()).
    static constexpr unsigned kFields = 20;

private:
    const std::uint8_t *data_;
    std::size_t size_;
    std::size_t pos_{0};
};

/// Sets field \a field (entry \a index, wrapped to the field's size) of \a s to \a v, as the
/// Python module's attributes can (gbt.Scene: bounds, start, goal, noise, system, settings).
void applyEdit(io::Scene &s, unsigned field, unsigned index, double v)
{
    const auto entry = [&](Eigen::VectorXd &x) -> double & { return x[static_cast<Eigen::Index>(index % x.size())]; };
    const auto symmetric = [&](Eigen::MatrixXd &M)
    {
        const Eigen::Index n = M.rows(), i = static_cast<Eigen::Index>(index % n),
                           j = static_cast<Eigen::Index>((index / n) % n);
        M(i, j) = M(j, i) = v;
    };
    // Step counts up to 100 (a control of billions of steps is slow, not wrong); others give 0.
    const auto count = [&](double x) { return x >= 0.0 && x <= 100.0 ? static_cast<unsigned>(x) : 0u; };
    switch (field)
    {
    case 0:
        entry(s.controlLower) = v;
        break;
    case 1:
        entry(s.controlUpper) = v;
        break;
    case 2:
        entry(s.workspaceLower) = v;
        break;
    case 3:
        entry(s.workspaceUpper) = v;
        break;
    case 4:
        entry(s.startMean) = v;
        break;
    case 5:
        symmetric(s.startCovariance);
        break;
    case 6:
        entry(s.goal.center) = v;
        break;
    case 7:
        s.goal.radius = v;
        break;
    case 8:
        if (!s.measurementRegions.empty())
            symmetric(s.measurementRegions.front().R);
        break;
    case 9:
        if (!s.obstacles.empty())
            entry(s.obstacles.front().region.min) = v;
        break;
    case 10:
        if (!s.obstacles.empty())
            entry(s.obstacles.front().region.max) = v;
        break;
    case 11:
        s.robotRadius = v;
        break;
    case 12:
        s.pSafe = v;
        break;
    case 13:
        s.system.dt = v;
        break;
    case 14:
        symmetric(s.system.Q);
        break;
    case 15:
        s.minSteps = count(v);
        break;
    case 16:
        s.maxSteps = count(v);
        break;
    case 17:
        s.planner.time = v;
        break;
    case 18:
        s.planner.lambdaLow = v;
        break;
    default:
        s.planner.samplingBias = v;
        break;
    }
}
} // namespace

std::string checkProblem(const std::uint8_t *data, std::size_t size)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    io::Scene scene = baseScene();
    EditReader edits(data, size);
    unsigned field = 0, index = 0;
    double value = 0.0;
    while (edits.next(field, index, value))
        applyEdit(scene, field, index, value);
    try
    {
        ompl::RNG::setSeed(1);
        planning::BeliefProblem problem(io::problemDescription(scene));
        try
        {
            problem.solve(scene.planner.time, {}, kIterations);
        }
        catch (const std::invalid_argument &e)
        {
            // The documented refusal of a time limit that is not a number.
            if (std::string(e.what()).rfind("planning time:", 0) != 0)
                return unexpected(e);
        }
        return "";
    }
    catch (const planning::SetupError &e)
    {
        return e.key().empty() || e.reason().empty() ? std::string("setup error without a key or a reason: ") + e.what()
                                                     : "";
    }
    catch (const io::SceneError &e)
    {
        return e.key().empty() || e.reason().empty() ? std::string("scene error without a key or a reason: ") + e.what()
                                                     : "";
    }
    catch (const std::exception &e)
    {
        return unexpected(e);
    }
}
} // namespace gbt::fuzz
