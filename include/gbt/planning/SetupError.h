/// \file SetupError.h
/// \brief The error of a planning problem that cannot be set up (infeasible start, wrong sizes).
#pragma once

#include <stdexcept>
#include <string>

namespace gbt::planning
{
/// \brief A problem::ProblemDescription that planning cannot set up: names the offending field
/// (as the scene key that sets it, e.g. "start", "planner.lambda_max", "chance.p_safe") and the
/// reason. The CLI and the Python module report it at that key of the scene file.
class SetupError : public std::invalid_argument
{
public:
    /// \brief An error at \a key.
    SetupError(const std::string &key, const std::string &reason);
    /// \brief The field (scene key) of the problem description.
    const std::string &key() const { return key_; }
    /// \brief The reason, without the key.
    const std::string &reason() const { return reason_; }

private:
    std::string key_;
    std::string reason_;
};
} // namespace gbt::planning
