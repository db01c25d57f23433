/// \file Svg.cpp
/// \brief SVG picture of a 2D scene and plan.
///
/// Workspace coordinates are mapped to pixels here (y up in the workspace, y down in SVG), so
/// strokes and text keep their pixel sizes whatever the workspace scale. The drawing order is:
/// gray workspace (no measurement), white measurement regions, goal, obstacles, dashed outlines of
/// their inflated convex parts, tree, 2-sigma ellipses, path, start; then the measurement labels,
/// the workspace frame, the title and the legend. Everything inside the workspace is clipped to it.
#include "gbt/io/Svg.h"

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/MeshLoader.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gbt::io
{
namespace
{
constexpr double kMargin = 12.0;
constexpr double kTitleHeight = 30.0;
constexpr double kLegendRowHeight = 20.0;
constexpr double kLegendFontPx = 11.0;
constexpr double kLegendCharPx = 6.3;

constexpr const char *kNoMeasurementFill = "#d9d9d9";
constexpr const char *kMeasurementFill = "#ffffff";
constexpr const char *kObstacleFill = "#d62728";
constexpr const char *kObstacleStroke = "#7f0000";
constexpr const char *kGoalFill = "#2ca02c";
constexpr const char *kGoalStroke = "#1a661a";
constexpr const char *kTreeStroke = "#8fb3d9";
constexpr const char *kPathStroke = "#1f3a93";
constexpr const char *kEllipseStroke = "#e66100";
constexpr const char *kStartFill = "#1f77b4";

/// \brief The convex parts of a 2D mesh obstacle's footprint as the planner uses them: repaired
/// with the scene's repair keys, edge-on triangles as wide as its `thickness` (through the cache).
std::vector<geometry::ConvexPolytope> meshFootprintParts(const ObstacleSpec &o)
{
    geometry::FootprintOptions options;
    options.minThickness = o.decomposition.minThickness;
    return geometry::DecompositionCache().footprintFile(o.meshFile, o.placement, o.repair, options).footprint.parts;
}

/// \brief A number in pixels with at most two decimals and no trailing zeros.
std::string num(double v)
{
    if (!std::isfinite(v))
    {
        return "0";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    std::string s(buf);
    while (!s.empty() && s.back() == '0')
    {
        s.pop_back();
    }
    if (!s.empty() && s.back() == '.')
    {
        s.pop_back();
    }
    return s == "-0" ? "0" : s;
}

/// \brief A value for text (noise, cost, probabilities): 4 significant digits.
std::string value(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

/// \brief Text escaped for XML character data and attribute values (control characters that
/// XML 1.0 forbids become '?').
std::string escape(const std::string &text)
{
    std::string out;
    out.reserve(text.size());
    for (const char c : text)
    {
        switch (c)
        {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
            {
                out += '?';
            }
            else
            {
                out += c;
            }
        }
    }
    return out;
}

/// \brief Maps workspace coordinates to picture pixels.
struct Frame
{
    double scale{1.0};
    double left{0.0}, top{0.0};
    Eigen::Vector2d lower, upper;

    double x(double wx) const { return left + (wx - lower.x()) * scale; }
    double y(double wy) const { return top + (upper.y() - wy) * scale; }
    double width() const { return (upper.x() - lower.x()) * scale; }
    double height() const { return (upper.y() - lower.y()) * scale; }
    std::string point(double wx, double wy) const { return num(x(wx)) + "," + num(y(wy)); }
};

/// \brief The shape of a region with the given class and style attributes.
void drawRegion(std::ostream &out, const Frame &f, const geometry::Region &region, const std::string &cls,
                const std::string &style)
{
    const std::string attrs = "class=\"" + cls + "\" " + style;
    switch (region.kind)
    {
    case geometry::Region::Kind::Box:
        out << "<rect " << attrs << " x=\"" << num(f.x(region.min[0])) << "\" y=\"" << num(f.y(region.max[1]))
            << "\" width=\"" << num((region.max[0] - region.min[0]) * f.scale) << "\" height=\""
            << num((region.max[1] - region.min[1]) * f.scale) << "\"/>\n";
        break;
    case geometry::Region::Kind::Polygon:
    {
        out << "<polygon " << attrs << " points=\"";
        for (std::size_t i = 0; i < region.vertices.size(); ++i)
        {
            out << (i ? " " : "") << f.point(region.vertices[i].x(), region.vertices[i].y());
        }
        out << "\"/>\n";
        break;
    }
    case geometry::Region::Kind::Ball:
        out << "<circle " << attrs << " cx=\"" << num(f.x(region.center[0])) << "\" cy=\"" << num(f.y(region.center[1]))
            << "\" r=\"" << num(region.radius * f.scale) << "\"/>\n";
        break;
    }
}

/// \brief The dashed outline of a convex 2D part (vertices sorted around their centroid).
void drawConvexOutline(std::ostream &out, const Frame &f, const geometry::ConvexPolytope &part)
{
    std::vector<Eigen::Vector2d> v;
    for (const auto &p : part.vertices())
    {
        v.emplace_back(p[0], p[1]);
    }
    if (v.size() < 3)
    {
        return;
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto &p : v)
    {
        c += p;
    }
    c /= static_cast<double>(v.size());
    std::sort(v.begin(), v.end(),
              [&c](const Eigen::Vector2d &a, const Eigen::Vector2d &b)
              { return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x()); });
    out << "<polygon class=\"inflated\" fill=\"none\" stroke=\"" << kObstacleStroke
        << "\" stroke-width=\"1\" stroke-dasharray=\"4 3\" points=\"";
    for (std::size_t i = 0; i < v.size(); ++i)
    {
        out << (i ? " " : "") << f.point(v[i].x(), v[i].y());
    }
    out << "\"/>\n";
}

/// \brief The 2-sigma ellipse of the 2x2 position covariance \a P around \a mean; nothing if P
/// is not finite.
void drawEllipse(std::ostream &out, const Frame &f, const Eigen::Vector2d &mean, const Eigen::Matrix2d &P,
                 const std::string &cls, const std::string &style)
{
    const Eigen::Matrix2d sym = 0.5 * (P + P.transpose());
    if (!sym.allFinite() || !mean.allFinite())
    {
        return;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(sym);
    if (eig.info() != Eigen::Success)
    {
        return;
    }
    // Eigenvalues are ascending: column 1 is the major axis.
    const double major = 2.0 * std::sqrt(std::max(eig.eigenvalues()[1], 0.0));
    const double minor = 2.0 * std::sqrt(std::max(eig.eigenvalues()[0], 0.0));
    const Eigen::Vector2d axis = eig.eigenvectors().col(1);
    // The picture's y axis points down, so a counter-clockwise workspace angle turns clockwise.
    const double angleDeg = -std::atan2(axis.y(), axis.x()) * 180.0 / M_PI;
    const std::string cx = num(f.x(mean.x())), cy = num(f.y(mean.y()));
    out << "<ellipse class=\"" << cls << "\" " << style << " cx=\"" << cx << "\" cy=\"" << cy << "\" rx=\""
        << num(major * f.scale) << "\" ry=\"" << num(minor * f.scale) << "\" transform=\"rotate(" << num(angleDeg)
        << " " << cx << " " << cy << ")\"/>\n";
}

/// \brief The top-left (position) 2x2 block of a covariance.
Eigen::Matrix2d positionBlock(const Eigen::MatrixXd &P)
{
    return P.topLeftCorner(2, 2);
}

/// \brief One legend entry: a swatch (SVG at the origin, 18 x 12 px) and its label.
struct LegendItem
{
    std::string swatch;
    std::string label;
};

std::vector<LegendItem> legendItems(const problem::Plan *plan, const SvgOptions &options)
{
    const std::string box = "<rect class=\"legend\" x=\"0\" y=\"0\" width=\"18\" height=\"12\" ";
    std::vector<LegendItem> items{
        {box + "fill=\"" + kNoMeasurementFill + "\" stroke=\"#333333\" stroke-width=\"0.5\"/>", "no measurement"},
        {box + "fill=\"" + kMeasurementFill + "\" stroke=\"#999999\" stroke-width=\"0.5\"/>", "measurement (tr R)"},
        {box + "fill=\"" + kObstacleFill + "\" stroke=\"" + kObstacleStroke + "\" stroke-width=\"0.8\"/>", "obstacle"},
        {box + "fill=\"none\" stroke=\"" + kObstacleStroke + "\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>",
         "inflated convex part"},
        {box + "fill=\"" + kGoalFill + "\" fill-opacity=\"0.6\" stroke=\"" + kGoalStroke + "\"/>", "goal"},
        {std::string("<circle cx=\"9\" cy=\"6\" r=\"4\" fill=\"") + kStartFill + "\"/>", "start (2\xcf\x83)"}};
    if (plan != nullptr)
    {
        if (options.drawTree && !plan->tree.empty())
        {
            items.push_back({std::string("<line x1=\"0\" y1=\"6\" x2=\"18\" y2=\"6\" stroke=\"") + kTreeStroke +
                                 "\" stroke-width=\"1\"/>",
                             "tree"});
        }
        items.push_back({std::string("<line x1=\"0\" y1=\"6\" x2=\"18\" y2=\"6\" stroke=\"") + kPathStroke +
                             "\" stroke-width=\"2.5\"/>",
                         "path"});
        if (options.ellipseEvery > 0)
        {
            items.push_back({std::string("<circle cx=\"9\" cy=\"6\" r=\"5\" fill=\"") + kEllipseStroke +
                                 "\" fill-opacity=\"0.15\" stroke=\"" + kEllipseStroke + "\"/>",
                             "2\xcf\x83 of \xce\xa3+\xce\x9b"});
        }
    }
    return items;
}

/// \brief Approximate width in pixels of a legend label (UTF-8 continuation bytes not counted).
double labelWidth(const std::string &label)
{
    const auto chars = std::count_if(label.begin(), label.end(),
                                     [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
    return static_cast<double>(chars) * kLegendCharPx;
}

struct PlacedItem
{
    double x, y;
    const LegendItem *item;
};

/// \brief Lays the legend out in rows that fit the picture width; returns the number of rows.
int layoutLegend(const std::vector<LegendItem> &items, double width, double top, std::vector<PlacedItem> &placed)
{
    double x = kMargin;
    int row = 0;
    for (const auto &item : items)
    {
        const double w = 18.0 + 5.0 + labelWidth(item.label) + 14.0;
        if (x > kMargin && x + w > width - kMargin)
        {
            x = kMargin;
            ++row;
        }
        placed.push_back({x, top + row * kLegendRowHeight, &item});
        x += w;
    }
    return items.empty() ? 0 : row + 1;
}

std::string title(const Scene &scene, const problem::Plan *plan)
{
    std::string name = scene.name.empty() && plan != nullptr ? plan->scene : scene.name;
    if (name.empty())
    {
        name = "scene";
    }
    if (plan == nullptr)
    {
        return name + "  |  p_safe " + value(scene.pSafe);
    }
    // "solved" as everywhere in gbt: an exact, verified solution (docs/plan-format.md).
    const std::string status = plan->exact    ? "solved"
                               : plan->solved ? "not solved (approximate path only)"
                                              : "not solved (no path)";
    const std::string cost = std::isfinite(plan->cost) ? value(plan->cost) : "none";
    return name + "  |  " + (plan->planner.empty() ? std::string("planner ?") : plan->planner) + "  |  cost " + cost +
           "  |  p_safe " + value(plan->pSafe) + "  |  " + status;
}

void checkPlan(const problem::Plan &plan)
{
    for (std::size_t i = 0; i < plan.states.size(); ++i)
    {
        const problem::PlanState &s = plan.states[i];
        if (s.mean.size() < 2 || s.sigma.rows() < 2 || s.sigma.cols() < 2 || s.lambda.rows() != s.sigma.rows() ||
            s.lambda.cols() != s.sigma.cols())
        {
            throw std::invalid_argument("sceneToSvg: plan state " + std::to_string(i) +
                                        " needs a mean of at least 2 entries and sigma, lambda of the same size, "
                                        "at least 2x2");
        }
    }
}
} // namespace

std::string sceneToSvg(const Scene &scene, const problem::Plan *plan, const SvgOptions &options)
{
    if (scene.workspaceDim() != 2 || scene.workspaceUpper.size() != 2)
    {
        throw std::invalid_argument("sceneToSvg: pictures are 2D only, scene '" + scene.name + "' has " +
                                    std::to_string(scene.workspaceDim()) + " workspace axes");
    }
    if (!scene.workspaceLower.allFinite() || !scene.workspaceUpper.allFinite() ||
        !((scene.workspaceUpper - scene.workspaceLower).array() > 0.0).all())
    {
        throw std::invalid_argument("sceneToSvg: empty or non-finite workspace bounds");
    }
    if (!std::isfinite(options.widthPx) || options.widthPx < 2.0 * kMargin + 50.0)
    {
        throw std::invalid_argument("sceneToSvg: widthPx must be at least " + num(2.0 * kMargin + 50.0));
    }
    if (plan != nullptr)
    {
        checkPlan(*plan);
    }

    Frame f;
    f.lower = scene.workspaceLower.head<2>();
    f.upper = scene.workspaceUpper.head<2>();
    f.left = kMargin;
    f.top = kTitleHeight;
    f.scale = (options.widthPx - 2.0 * kMargin) / (f.upper.x() - f.lower.x());

    const std::vector<LegendItem> items = legendItems(plan, options);
    std::vector<PlacedItem> placed;
    const double legendTop = f.top + f.height() + 10.0;
    const int rows = layoutLegend(items, options.widthPx, legendTop, placed);
    const double height = legendTop + rows * kLegendRowHeight + kMargin - 6.0;

    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(options.widthPx)
        << "\" height=\"" << num(height) << "\" viewBox=\"0 0 " << num(options.widthPx) << " " << num(height)
        << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
    out << "<title>" << escape(title(scene, plan)) << "</title>\n";
    out << "<defs><clipPath id=\"gbt-workspace\"><rect x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\""
        << num(f.width()) << "\" height=\"" << num(f.height()) << "\"/></clipPath></defs>\n";
    out << "<rect x=\"0\" y=\"0\" width=\"" << num(options.widthPx) << "\" height=\"" << num(height)
        << "\" fill=\"#ffffff\"/>\n";

    out << "<g clip-path=\"url(#gbt-workspace)\">\n";
    out << "<rect class=\"workspace\" x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\"" << num(f.width())
        << "\" height=\"" << num(f.height()) << "\" fill=\"" << kNoMeasurementFill << "\"/>\n";

    for (const auto &m : scene.measurementRegions)
    {
        drawRegion(out, f, m.region, "measurement",
                   std::string("fill=\"") + kMeasurementFill + "\" stroke=\"#999999\" stroke-width=\"0.5\"");
    }
    drawRegion(out, f, scene.goal, "goal",
               std::string("fill=\"") + kGoalFill + "\" fill-opacity=\"0.6\" stroke=\"" + kGoalStroke +
                   "\" stroke-width=\"1\"");
    // A 2D mesh obstacle is drawn as the convex parts of its footprint (from the decomposition cache).
    std::vector<std::vector<geometry::ConvexPolytope>> parts;
    for (const auto &o : scene.obstacles)
    {
        parts.push_back(o.isMesh ? meshFootprintParts(o) : geometry::convexParts(o.region, true));
    }
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
    {
        if (!scene.obstacles[k].isMesh)
        {
            drawRegion(out, f, scene.obstacles[k].region, "obstacle",
                       std::string("fill=\"") + kObstacleFill + "\" stroke=\"" + kObstacleStroke +
                           "\" stroke-width=\"0.8\"");
            continue;
        }
        for (const auto &part : parts[k])
        {
            out << "<polygon class=\"obstacle\" fill=\"" << kObstacleFill << "\" stroke=\"" << kObstacleFill
                << "\" stroke-width=\"0.5\" points=\"";
            for (std::size_t i = 0; i < part.vertices().size(); ++i)
            {
                out << (i ? " " : "") << f.point(part.vertices()[i][0], part.vertices()[i][1]);
            }
            out << "\"/>\n";
        }
    }
    for (const auto &obstacle : parts)
    {
        for (const auto &part : obstacle)
        {
            drawConvexOutline(out, f, part.inflated(scene.robotRadius));
        }
    }

    if (plan != nullptr)
    {
        if (options.drawTree && !plan->tree.empty())
        {
            out << "<path class=\"tree\" fill=\"none\" stroke=\"" << kTreeStroke
                << "\" stroke-width=\"0.6\" stroke-opacity=\"0.9\" d=\"";
            bool first = true;
            for (const auto &e : plan->tree)
            {
                if (e.from.size() < 2 || e.to.size() < 2 || !e.from.allFinite() || !e.to.allFinite())
                {
                    continue;
                }
                out << (first ? "" : " ") << "M" << f.point(e.from[0], e.from[1]) << "L" << f.point(e.to[0], e.to[1]);
                first = false;
            }
            out << "\"/>\n";
        }
        if (options.rollouts != nullptr)
        {
            // Simulated executions: thin polylines of true positions, under the plan.
            for (const auto &traj : *options.rollouts)
            {
                out << "<polyline class=\"rollout\" fill=\"none\" stroke=\"#444444\" stroke-width=\"0.7\" "
                       "stroke-opacity=\"0.5\" points=\"";
                for (std::size_t i = 0; i < traj.size(); ++i)
                    if (traj[i].size() >= 2)
                        out << (i ? " " : "") << f.point(traj[i][0], traj[i][1]);
                out << "\"/>\n";
            }
        }
        const std::size_t n = plan->states.size();
        if (options.ellipseEvery > 0)
        {
            const std::string style = std::string("fill=\"") + kEllipseStroke + "\" fill-opacity=\"0.12\" stroke=\"" +
                                      kEllipseStroke + "\" stroke-width=\"1\"";
            for (std::size_t i = 0; i < n; ++i)
            {
                if (i % options.ellipseEvery == 0 || i + 1 == n)
                {
                    const problem::PlanState &s = plan->states[i];
                    drawEllipse(out, f, s.mean.head<2>(), positionBlock(s.sigma + s.lambda), "belief", style);
                }
            }
        }
        if (n > 0)
        {
            out << "<polyline class=\"path\" fill=\"none\" stroke=\"" << kPathStroke
                << "\" stroke-width=\"2.5\" stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"";
            for (std::size_t i = 0; i < n; ++i)
            {
                out << (i ? " " : "") << f.point(plan->states[i].mean[0], plan->states[i].mean[1]);
            }
            out << "\"/>\n";
        }
    }

    if (scene.startMean.size() >= 2)
    {
        const Eigen::Vector2d start = scene.startMean.head<2>();
        if (scene.startCovariance.rows() >= 2 && scene.startCovariance.cols() >= 2)
        {
            drawEllipse(out, f, start, positionBlock(scene.startCovariance), "start",
                        std::string("fill=\"none\" stroke=\"") + kStartFill + "\" stroke-width=\"1.2\"");
        }
        out << "<circle class=\"start\" cx=\"" << num(f.x(start.x())) << "\" cy=\"" << num(f.y(start.y()))
            << "\" r=\"4\" fill=\"" << kStartFill << "\"/>\n";
    }

    for (const auto &m : scene.measurementRegions)
    {
        Eigen::VectorXd lo, hi;
        m.region.bounds(lo, hi);
        if (lo.size() < 2 || hi.size() < 2)
        {
            continue;
        }
        out << "<text class=\"measurement-label\" x=\"" << num(f.x(lo[0]) + 3.0) << "\" y=\"" << num(f.y(hi[1]) + 12.0)
            << "\" font-size=\"10\" fill=\"#555555\">tr R = " << value(m.R.trace()) << "</text>\n";
    }
    out << "</g>\n";

    out << "<rect class=\"frame\" x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\"" << num(f.width())
        << "\" height=\"" << num(f.height()) << "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    out << "<text class=\"title\" x=\"" << num(kMargin) << "\" y=\"" << num(kTitleHeight - 10.0)
        << "\" font-size=\"14\" fill=\"#222222\">" << escape(title(scene, plan)) << "</text>\n";

    out << "<g class=\"legend\" font-size=\"" << num(kLegendFontPx) << "\" fill=\"#222222\">\n";
    for (const auto &p : placed)
    {
        out << "<g transform=\"translate(" << num(p.x) << " " << num(p.y) << ")\">" << p.item->swatch
            << "<text x=\"23\" y=\"10\">" << escape(p.item->label) << "</text></g>\n";
    }
    out << "</g>\n</svg>\n";
    return out.str();
}

void writeSvg(const Scene &scene, const problem::Plan *plan, const std::string &path, const SvgOptions &options)
{
    const std::string svg = sceneToSvg(scene, plan, options);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out)
    {
        throw std::runtime_error("cannot open SVG file '" + path + "': " + std::strerror(errno));
    }
    out << svg;
    out.close();
    if (!out)
    {
        throw std::runtime_error("cannot write SVG file '" + path + "': " + std::strerror(errno));
    }
}
} // namespace gbt::io
