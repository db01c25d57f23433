/// \file PlanFile.h
/// \brief Reading and writing plan files (JSON, format: docs/plan-format.md).
#pragma once

#include "gbt/io/Provenance.h"
#include "gbt/problem/Plan.h"

#include <string>

namespace gbt::io
{
/// \brief The plan file format version this gbt writes and the newest it reads.
constexpr unsigned kPlanFormatVersion = 2;

/// \brief The plan as JSON text (every propagation step, controls, summary) with its
/// \a provenance ("provenance": null if \a provenance is null).
std::string planToJson(const problem::Plan &plan, const Provenance *provenance = nullptr);
/// \brief Parses a plan from JSON text; fills \a provenance (if not null) from the plan's
/// "provenance" (left empty if the plan has none or null). \throws std::runtime_error naming the
/// missing/bad key.
problem::Plan planFromJson(const std::string &json, Provenance *provenance = nullptr);
/// \brief Writes the plan file. \throws std::runtime_error if the file cannot be written.
void writePlan(const problem::Plan &plan, const std::string &path, const Provenance *provenance = nullptr);
/// \brief Reads a plan file (and its provenance, see planFromJson()). \throws std::runtime_error
/// naming the file and the problem.
problem::Plan readPlan(const std::string &path, Provenance *provenance = nullptr);
} // namespace gbt::io
