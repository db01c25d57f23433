/// \file Study.h
/// \brief The `gbt bench` study: its file, runs.csv and the reports written from the runs.
#pragma once

#include "bench/Reports.h"
#include "bench/RunsCsv.h"
#include "bench/StudyFile.h"
