#include "gbt/util/Progress.h"

#include <ompl/util/Console.h>

namespace gbt::util
{
ProgressSink omplProgressSink()
{
    return [](const std::string &line) { OMPL_INFORM("gbt: %s", line.c_str()); };
}
} // namespace gbt::util
