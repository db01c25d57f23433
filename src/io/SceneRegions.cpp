/// \file SceneRegions.cpp
/// \brief The regions of a scene (box, polygon, ball) and the measurement regions.
#include "SceneParser.h"

#include "gbt/util/Names.h"

#include <cmath>

namespace gbt::io::detail
{
using yaml::at;
using yaml::formatNumber;
using yaml::join;

geometry::Region SceneParser::box(const YAML::Node &node, const std::string &path) const
{
    requireMap(node, path);
    Eigen::VectorXd lo, hi;
    readKeys(node, path,
             {{"min", [&](const YAML::Node &v, const std::string &p) { lo = vector(v, p, d_); }, true},
              {"max", [&](const YAML::Node &v, const std::string &p) { hi = vector(v, p, d_); }, true}});
    for (unsigned i = 0; i < d_; ++i)
        if (!(lo[i] < hi[i]))
            fail(path, "empty box: min[" + std::to_string(i) + "] = " + formatNumber(lo[i]) + " is not below max[" +
                           std::to_string(i) + "] = " + formatNumber(hi[i]));
    return geometry::Region::box(lo, hi);
}

geometry::Region SceneParser::polygon(const YAML::Node &node, const std::string &path) const
{
    if (d_ != 2)
        fail(path, "polygons need a 2D workspace (this one is " + std::to_string(d_) + "D)");
    if (!node.IsSequence())
        fail(path, "expected a list of [x, y] vertices");
    std::vector<Eigen::Vector2d> vertices;
    for (std::size_t i = 0; i < node.size(); ++i)
        vertices.emplace_back(vector(node[i], at(path, i), 2));
    if (vertices.size() > 1 && vertices.front() == vertices.back())
        vertices.pop_back();
    if (vertices.size() < 3)
        fail(path, "a polygon needs at least 3 distinct vertices");
    if (!geometry::isSimplePolygon(vertices))
        fail(path, "not a simple polygon (edges intersect or a vertex repeats)");
    if (!(std::abs(geometry::signedArea(vertices)) > 0.0))
        fail(path, "the polygon has zero area");
    return geometry::Region::polygon(std::move(vertices));
}

geometry::Region SceneParser::ball(const YAML::Node &node, const std::string &path) const
{
    requireMap(node, path);
    Eigen::VectorXd c;
    double r = 0.0;
    readKeys(node, path,
             {{"center", [&](const YAML::Node &v, const std::string &p) { c = vector(v, p, d_); }, true},
              {"radius", [&](const YAML::Node &v, const std::string &p) { r = positive(v, p); }, true}});
    return geometry::Region::ball(c, r);
}

geometry::Region SceneParser::region(const YAML::Node &node, const std::string &path,
                                     const std::set<std::string> &shapes, const std::set<std::string> &extra) const
{
    requireMap(node, path);
    std::set<std::string> allowed = shapes;
    allowed.insert(extra.begin(), extra.end());
    checkKeys(node, path, allowed);
    std::vector<std::string> given;
    for (const std::string &s : shapes)
        if (node[s].IsDefined())
            given.push_back(s);
    const std::vector<std::string> names(shapes.begin(), shapes.end());
    if (given.empty())
        fail(path, "expected one shape: " + util::listOf(names));
    if (given.size() > 1)
        fail(path, "more than one shape given (" + util::listOf(given, "and") + ")");
    const std::string &s = given.front();
    const std::string shapePath = join(path, s);
    if (s == "box")
        return box(node[s], shapePath);
    if (s == "polygon")
        return polygon(node[s], shapePath);
    if (s == "ball")
        return ball(node[s], shapePath);
    fail(shapePath, "mesh obstacles are not supported yet (issue 3)");
}

void SceneParser::parseMeasurementRegions(const YAML::Node &node, Scene &scene) const
{
    if (!node.IsDefined() || node.IsNull())
        return;
    if (!node.IsSequence())
        fail("measurement_regions", "expected a list of regions");
    const unsigned p = scene.system.measurementDim();
    for (std::size_t i = 0; i < node.size(); ++i)
    {
        const std::string path = at("measurement_regions", i);
        model::MeasurementRegion mr;
        mr.region = region(node[i], path, {"box", "polygon", "ball"}, {"noise"});
        mr.R = spdScalarOrMatrix(require(node[i], path, "noise"), join(path, "noise"), p);
        scene.measurementRegions.push_back(std::move(mr));
    }
}
} // namespace gbt::io::detail
