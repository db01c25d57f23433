/// \file Plan.h
/// \brief The plan structs (problem/Plan.h) under planning's names, for code that plans.
#pragma once

#include "gbt/problem/Plan.h"

namespace gbt::planning
{
using problem::Plan;
using problem::PlanControl;
using problem::PlanState;
using problem::TreeEdge;
} // namespace gbt::planning
