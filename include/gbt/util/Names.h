/// \file Names.h
/// \brief Lists of registry names in messages and help texts ("a, b or c").
#pragma once

#include <string>
#include <vector>

namespace gbt::util
{
/// \brief The names joined by ", " with \a conjunction before the last one: "a, b or c" ("" if none).
std::string listOf(const std::vector<std::string> &names, const std::string &conjunction = "or");
} // namespace gbt::util
