/// \file Text.h
/// \brief Number formatting and small file helpers shared by the study's writers.
#pragma once

#include <string>

namespace gbt::cli::bench
{
/// \brief \a v with \a digits significant digits ("%.*g"); "" for NaN (an empty CSV field).
std::string formatNumber(double v, int digits = 10);
/// \brief A p_bias value as written in labels and tables (6 significant digits).
std::string pBiasText(double p);
/// \brief A time in seconds as written in column names and tables (6 significant digits).
std::string timeLabel(double t);
/// \brief Writes \a text to \a path. \throws std::runtime_error if the file cannot be written.
void writeFile(const std::string &path, const std::string &text);
/// \brief \a s with every run of characters other than letters, digits, '.' and '-' replaced by one '_'
/// (names of OMPL log experiments and planners, which become SQL table names).
std::string sanitise(const std::string &s);
} // namespace gbt::cli::bench
