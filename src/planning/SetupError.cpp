#include "gbt/planning/SetupError.h"

namespace gbt::planning
{
SetupError::SetupError(const std::string &key, const std::string &reason)
  : std::invalid_argument(key + ": " + reason), key_(key), reason_(reason)
{
}
} // namespace gbt::planning
