#include "FuzzEntry.h"

#include "gbt/io/PlanFile.h"

namespace gbt::fuzz
{
std::string checkPlan(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    problem::Plan plan;
    try
    {
        plan = io::planFromJson(text);
    }
    catch (const std::runtime_error &e)
    {
        return std::string(e.what()).rfind("plan file:", 0) == 0 ? "" : unexpected(e);
    }
    catch (const std::exception &e)
    {
        return unexpected(e);
    }
    try
    {
        const std::string once = io::planToJson(plan);
        const std::string twice = io::planToJson(io::planFromJson(once));
        return once == twice ? "" : "a plan read back from its own text differs";
    }
    catch (const std::exception &e)
    {
        return std::string("an accepted plan does not round-trip: ") + e.what();
    }
}

} // namespace gbt::fuzz
