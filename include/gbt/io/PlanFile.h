/// \file PlanFile.h
/// \brief Reading and writing plan files (JSON, format: docs/plan-format.md).
#pragma once

#include "gbt/problem/Plan.h"

#include <string>

namespace gbt::io
{
/// \brief The plan as JSON text (every propagation step, controls, summary).
std::string planToJson(const problem::Plan &plan);
/// \brief Parses a plan from JSON text. \throws std::runtime_error naming the missing/bad key.
problem::Plan planFromJson(const std::string &json);
/// \brief Writes the plan file. \throws std::runtime_error if the file cannot be written.
void writePlan(const problem::Plan &plan, const std::string &path);
/// \brief Reads a plan file. \throws std::runtime_error naming the file and the problem.
problem::Plan readPlan(const std::string &path);
} // namespace gbt::io
