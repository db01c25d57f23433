#include "FuzzEntry.h"

#include "gbt/io/Scene.h"

#include <cmath>

namespace gbt::fuzz
{
namespace
{
/// Where a scene "comes from": relative mesh paths resolve as in examples/scenes.
const std::string kSceneOrigin = std::string(GBT_SOURCE_DIR) + "/examples/scenes/fuzz_input.yaml";

std::string sceneProblem(const io::Scene &s)
{
    const unsigned d = s.workspaceDim();
    if (d != 2 && d != 3)
        return "workspace dimension " + std::to_string(d);
    if (!s.workspaceLower.allFinite() || !s.workspaceUpper.allFinite() ||
        !(s.workspaceLower.array() < s.workspaceUpper.array()).all())
        return "workspace bounds not finite and ordered";
    if (!(s.robotRadius >= 0.0) || !std::isfinite(s.robotRadius))
        return "robot radius";
    if (!(s.pSafe > 0.0 && s.pSafe < 1.0))
        return "p_safe outside (0, 1)";
    if (!std::isfinite(s.measurementMargin) || !std::isfinite(s.planner.time) || !(s.planner.time > 0.0))
        return "non-finite margin or planning time";
    if (s.minSteps < 1 || s.minSteps > s.maxSteps)
        return "step range";
    if (s.startMean.size() != s.system.A.rows() || !s.startMean.allFinite() || !s.startCovariance.allFinite())
        return "start belief";
    if (s.controlLower.size() != s.controlUpper.size() || !s.controlLower.allFinite() || !s.controlUpper.allFinite())
        return "control bounds";
    try
    {
        s.system.validate();
    }
    catch (const std::exception &e)
    {
        return std::string("the parsed system does not validate: ") + e.what();
    }
    return "";
}
} // namespace

std::string checkScene(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    try
    {
        const std::string problem = sceneProblem(io::parseScene(text, kSceneOrigin));
        return problem.empty() ? "" : "accepted a broken scene: " + problem;
    }
    catch (const io::SceneError &e)
    {
        if (std::string(e.what()).find(kSceneOrigin) == std::string::npos || e.reason().empty())
            return std::string("error without the file or a reason: ") + e.what();
        return "";
    }
    catch (const std::exception &e)
    {
        return unexpected(e);
    }
}

} // namespace gbt::fuzz
