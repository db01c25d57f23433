// Cost-over-time plots of a study (SVG), one per scene.
#include "bench/Reports.h"
#include "bench/Statistics.h"
#include "bench/Text.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace gbt::cli::bench
{
namespace
{
namespace fs = std::filesystem;
} // namespace

std::vector<std::string> writeCostPlots(const std::string &dir, const Study &study,
                                        const std::vector<RunResult> &results)
{
    static const char *colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                    "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"};
    constexpr std::size_t kSamples = 200;
    constexpr double W = 760, H = 440, L = 70, R = 250, T = 40, B = 50;
    std::vector<std::string> paths;
    for (const StudyScene &s : study.scenes)
    {
        struct Curve
        {
            std::vector<double> t, mean, sem;
            std::size_t solved{0}, runs{0};
        };
        std::vector<Curve> curves(study.configs.size());
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t c = 0; c < study.configs.size(); ++c)
        {
            const auto rs = cell(results, s.name, study.configs[c].label);
            curves[c].runs = rs.size();
            for (const RunResult *r : rs)
                curves[c].solved += r->solved ? 1 : 0;
            for (std::size_t k = 0; k <= kSamples; ++k)
            {
                const double t = study.time * static_cast<double>(k) / kSamples;
                std::vector<double> v;
                for (const RunResult *r : rs)
                    if (r->solved)
                        v.push_back(k == kSamples ? r->costFinal : costAtTime(r->history, t));
                const Stat st = stat(v);
                if (st.n == 0)
                    continue;
                const double e = std::isnan(st.sem) ? 0.0 : st.sem;
                curves[c].t.push_back(t);
                curves[c].mean.push_back(st.mean);
                curves[c].sem.push_back(e);
                lo = std::min(lo, st.mean - e);
                hi = std::max(hi, st.mean + e);
            }
        }
        if (!std::isfinite(lo))
        {
            lo = 0.0;
            hi = 1.0;
        }
        if (hi - lo < 1e-9)
        {
            lo -= 1.0;
            hi += 1.0;
        }
        const double pad = 0.05 * (hi - lo);
        lo -= pad;
        hi += pad;
        auto X = [&](double t) { return L + (W - L - R) * t / study.time; };
        auto Y = [&](double c) { return H - B - (H - T - B) * (c - lo) / (hi - lo); };
        std::ostringstream o;
        o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 "
          << W << ' ' << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
        o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
        o << "<text x=\"" << L << "\" y=\"22\" font-size=\"14\">" << s.name
          << ": best cost over time (mean ± s.e.m. over runs solved by then)</text>\n";
        o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
          << "\" fill=\"none\" stroke=\"black\"/>\n";
        for (int k = 0; k <= 5; ++k)
        {
            const double t = study.time * k / 5.0, c = lo + (hi - lo) * k / 5.0;
            o << "<text x=\"" << X(t) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << formatNumber(t, 3)
              << "</text>\n";
            o << "<text x=\"" << L - 6 << "\" y=\"" << Y(c) + 4 << "\" text-anchor=\"end\">" << formatNumber(c, 4)
              << "</text>\n";
            o << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << Y(c) << "\" y2=\"" << Y(c)
              << "\" stroke=\"#ddd\"/>\n";
        }
        o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">time (s)</text>\n";
        o << "<text transform=\"translate(18," << (T + H - B) / 2
          << ") rotate(-90)\" text-anchor=\"middle\">cost (path length)</text>\n";
        for (std::size_t c = 0; c < curves.size(); ++c)
        {
            const Curve &cv = curves[c];
            const char *colour = colours[c % (sizeof colours / sizeof *colours)];
            if (!cv.t.empty())
            {
                o << "<polygon fill=\"" << colour << "\" fill-opacity=\"0.2\" stroke=\"none\" points=\"";
                for (std::size_t k = 0; k < cv.t.size(); ++k)
                    o << X(cv.t[k]) << ',' << Y(cv.mean[k] + cv.sem[k]) << ' ';
                for (std::size_t k = cv.t.size(); k-- > 0;)
                    o << X(cv.t[k]) << ',' << Y(cv.mean[k] - cv.sem[k]) << ' ';
                o << "\"/>\n<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
                for (std::size_t k = 0; k < cv.t.size(); ++k)
                    o << X(cv.t[k]) << ',' << Y(cv.mean[k]) << ' ';
                o << "\"/>\n";
            }
            const double ly = T + 10 + 18.0 * static_cast<double>(c);
            o << "<line x1=\"" << W - R + 10 << "\" x2=\"" << W - R + 30 << "\" y1=\"" << ly << "\" y2=\"" << ly
              << "\" stroke=\"" << colour << "\" stroke-width=\"3\"/>\n";
            std::string label = study.configs[c].label;
            for (const auto &[from, to] :
                 std::vector<std::pair<std::string, std::string>>{{"&", "&amp;"}, {"<", "&lt;"}})
                for (std::size_t p = label.find(from); p != std::string::npos; p = label.find(from, p + to.size()))
                    label.replace(p, from.size(), to);
            o << "<text x=\"" << W - R + 36 << "\" y=\"" << ly + 4 << "\">" << label << " (" << cv.solved << "/"
              << cv.runs << ")</text>\n";
        }
        o << "</svg>\n";
        const std::string path = (fs::path(dir) / ("cost_" + s.name + ".svg")).string();
        writeFile(path, o.str());
        paths.push_back(path);
    }
    return paths;
}
} // namespace gbt::cli::bench
