#include "gbt/util/Progress.h"

#include <iostream>
#include <ompl/util/Console.h>

namespace gbt::util
{
ProgressSink omplProgressSink()
{
    // Progress is shown at OMPL's default level (WARN) too, as a plain line on stderr: a long step
    // must say what it does unless the user silenced the log (LOG_ERROR or LOG_NONE).
    return [](const std::string &line)
    {
        const auto level = ompl::msg::getLogLevel();
        if (level <= ompl::msg::LOG_INFO)
            OMPL_INFORM("gbt: %s", line.c_str());
        else if (level <= ompl::msg::LOG_WARN)
            std::cerr << "gbt: " << line << std::endl;
    };
}
} // namespace gbt::util
