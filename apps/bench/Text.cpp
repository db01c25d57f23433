// Number formatting and small file helpers shared by the study's writers.
#include "bench/Text.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace gbt::cli::bench
{
std::string formatNumber(double v, int digits)
{
    if (std::isnan(v))
        return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string pBiasText(double p)
{
    return formatNumber(p, 6);
}

std::string timeLabel(double t)
{
    return formatNumber(t, 6);
}

void writeFile(const std::string &path, const std::string &text)
{
    std::ofstream out(path);
    out << text;
    if (!out)
        throw std::runtime_error("cannot write '" + path + "'");
}

std::string sanitise(const std::string &s)
{
    std::string out;
    for (char c : s)
    {
        const bool ok = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-';
        if (ok)
            out += c;
        else if (!out.empty() && out.back() != '_')
            out += '_';
    }
    while (!out.empty() && out.back() == '_')
        out.pop_back();
    return out.empty() ? "planner" : out;
}
} // namespace gbt::cli::bench
