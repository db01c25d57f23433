#include "gbt/io/Svg.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
using gbt::geometry::Region;

/// A 100 x 100 scene with two box obstacles, an L-shaped polygon (two convex parts), a ball goal
/// and one measurement region, built in memory.
gbt::io::Scene makeScene()
{
    gbt::io::Scene scene;
    scene.name = "svg <test> & \"quotes\"";
    scene.workspaceLower = Eigen::Vector2d(0.0, 0.0);
    scene.workspaceUpper = Eigen::Vector2d(100.0, 100.0);
    scene.robotRadius = 1.0;
    scene.obstacles.push_back({Region::box(Eigen::Vector2d(20.0, 50.0), Eigen::Vector2d(40.0, 80.0))});
    scene.obstacles.push_back({Region::box(Eigen::Vector2d(60.0, 10.0), Eigen::Vector2d(70.0, 40.0))});
    scene.obstacles.push_back(
        {Region::polygon({{45.0, 85.0}, {75.0, 85.0}, {75.0, 90.0}, {50.0, 90.0}, {50.0, 98.0}, {45.0, 98.0}})});
    gbt::model::MeasurementRegion m;
    m.region = Region::box(Eigen::Vector2d(50.0, 0.0), Eigen::Vector2d(100.0, 30.0));
    m.R = 0.01 * Eigen::Matrix2d::Identity();
    scene.measurementRegions.push_back(m);
    scene.startMean = Eigen::Vector2d(10.0, 10.0);
    scene.startCovariance = Eigen::Matrix2d::Identity();
    scene.goal = Region::ball(Eigen::Vector2d(90.0, 90.0), 5.0);
    return scene;
}

/// A straight plan of \a n states from the start, with a rotated covariance at the last state.
gbt::problem::Plan makePlan(unsigned n)
{
    gbt::problem::Plan plan;
    plan.scene = "svg";
    plan.planner = "sst";
    plan.cost = 113.137;
    plan.pSafe = 0.95;
    plan.solved = plan.exact = true;
    for (unsigned k = 0; k < n; ++k)
    {
        gbt::problem::PlanState s;
        s.step = k;
        const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
        s.mean = Eigen::Vector2d(10.0 + 80.0 * t, 10.0 + 80.0 * t);
        s.sigma = Eigen::Matrix2d::Identity() * (1.0 + k);
        s.lambda = Eigen::Matrix2d::Identity() * 0.5;
        plan.states.push_back(s);
    }
    // Last state: Sigma + Lambda = R diag(4, 1) R^T with R a rotation by 30 degrees.
    const double a = 30.0 * M_PI / 180.0;
    Eigen::Matrix2d rot;
    rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    plan.states.back().sigma = rot * Eigen::Vector2d(3.75, 0.75).asDiagonal() * rot.transpose();
    plan.states.back().lambda = Eigen::Matrix2d::Identity() * 0.25;
    for (unsigned k = 0; k + 1 < n; ++k)
    {
        plan.tree.push_back({plan.states[k].mean, plan.states[k + 1].mean});
    }
    plan.tree.push_back({plan.states[0].mean, Eigen::Vector2d(30.0, 5.0)});
    return plan;
}

std::size_t count(const std::string &text, const std::string &what)
{
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size()))
    {
        ++n;
    }
    return n;
}

/// The start tags that begin with \a prefix (e.g. "<rect class=\"obstacle\"").
std::vector<std::string> elements(const std::string &svg, const std::string &prefix)
{
    std::vector<std::string> out;
    for (auto pos = svg.find(prefix); pos != std::string::npos; pos = svg.find(prefix, pos + 1))
    {
        out.push_back(svg.substr(pos, svg.find('>', pos) - pos + 1));
    }
    return out;
}

double attribute(const std::string &element, const std::string &name)
{
    const std::regex re("\\s" + name + "=\"([^\"]*)\"");
    std::smatch m;
    if (!std::regex_search(element, m, re))
    {
        ADD_FAILURE() << "no attribute " << name << " in " << element;
        return std::nan("");
    }
    return std::stod(m[1].str());
}

/// Minimal well-formedness: every start tag is closed in order, nothing outside the root.
::testing::AssertionResult wellFormed(const std::string &svg)
{
    const std::regex tag("<(/?)([A-Za-z][\\w:-]*)((?:\\s+[\\w:-]+=\"[^\"<]*\")*)\\s*(/?)>");
    std::vector<std::string> stack;
    std::size_t last = 0;
    bool rootClosed = false;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tag); it != std::sregex_iterator(); ++it)
    {
        const auto &m = *it;
        const std::string between = svg.substr(last, static_cast<std::size_t>(m.position()) - last);
        if (between.find('<') != std::string::npos || between.find('>') != std::string::npos)
        {
            return ::testing::AssertionFailure() << "stray markup: " << between;
        }
        if (rootClosed)
        {
            return ::testing::AssertionFailure() << "content after the root element";
        }
        last = static_cast<std::size_t>(m.position() + m.length());
        if (m[1].length() > 0)
        {
            if (stack.empty() || stack.back() != m[2].str())
            {
                return ::testing::AssertionFailure() << "unexpected </" << m[2] << ">";
            }
            stack.pop_back();
            rootClosed = stack.empty();
        }
        else if (m[4].length() == 0)
        {
            stack.push_back(m[2].str());
        }
    }
    if (!stack.empty())
    {
        return ::testing::AssertionFailure() << "unclosed <" << stack.back() << ">";
    }
    if (svg.find_first_not_of(" \n", last) != std::string::npos)
    {
        return ::testing::AssertionFailure() << "trailing content";
    }
    return ::testing::AssertionSuccess();
}

struct Layout
{
    double left, top, scale;
};

/// Picture position and scale, read from the workspace background rectangle.
Layout layout(const std::string &svg)
{
    const auto ws = elements(svg, "<rect class=\"workspace\"");
    EXPECT_EQ(ws.size(), 1u);
    if (ws.empty())
    {
        return {0.0, 0.0, 1.0};
    }
    return {attribute(ws[0], "x"), attribute(ws[0], "y"), attribute(ws[0], "width") / 100.0};
}
} // namespace

TEST(Svg, StructureOfScenePicture)
{
    const std::string svg = gbt::io::sceneToSvg(makeScene(), nullptr);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_TRUE(wellFormed(svg));
    EXPECT_EQ(count(svg, "<polyline"), 0u);
    EXPECT_EQ(count(svg, "<ellipse"), 1u); // the start's 2-sigma ellipse
    EXPECT_EQ(count(svg, "class=\"tree\""), 0u);
    EXPECT_EQ(count(svg, "<rect class=\"obstacle\""), 2u);
    EXPECT_EQ(count(svg, "<polygon class=\"obstacle\""), 1u);
    EXPECT_EQ(count(svg, "<circle class=\"goal\""), 1u);
    // Two boxes and the two convex parts of the L-shaped polygon.
    EXPECT_EQ(count(svg, "class=\"inflated\""), 4u);
    EXPECT_NE(svg.find("tr R = 0.02"), std::string::npos);
    // The name is escaped.
    EXPECT_NE(svg.find("svg &lt;test&gt; &amp; &quot;quotes&quot;"), std::string::npos);
    EXPECT_EQ(svg.find("<test>"), std::string::npos);
}

TEST(Svg, ObstacleRectsAreFlippedAndScaled)
{
    const std::string svg = gbt::io::sceneToSvg(makeScene(), nullptr);
    const Layout l = layout(svg);
    EXPECT_NEAR(l.scale * 100.0, attribute(elements(svg, "<svg")[0], "width") - 2.0 * l.left, 1e-9);
    const auto rects = elements(svg, "<rect class=\"obstacle\"");
    ASSERT_EQ(rects.size(), 2u);
    // Box [20, 40] x [50, 80]: its top edge (y = 80) is 20 units below the top of the workspace.
    EXPECT_NEAR(attribute(rects[0], "x"), l.left + 20.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(rects[0], "y"), l.top + 20.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(rects[0], "width"), 20.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(rects[0], "height"), 30.0 * l.scale, 0.01);
    // The start (10, 10) is drawn near the bottom.
    const auto start = elements(svg, "<circle class=\"start\"");
    ASSERT_EQ(start.size(), 1u);
    EXPECT_NEAR(attribute(start[0], "cy"), l.top + 90.0 * l.scale, 0.01);
}

TEST(Svg, MeshWallIsDrawnAtTheScenesThickness)
{
    // A vertical wall from (20, 50) to (60, 50), 5 m high: seen from above, an edge-on rectangle as
    // wide as the obstacle's `thickness` (4 m here, not the 0.1 m default).
    const std::filesystem::path dir = gbt::test::tempPath("gbt_svg_wall");
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "wall.obj").string();
    std::ofstream(file) << "v 20 50 0\nv 60 50 0\nv 60 50 5\nv 20 50 5\nf 1 2 3\nf 1 3 4\n";
    gbt::io::Scene scene = makeScene();
    scene.obstacles.clear();
    gbt::io::ObstacleSpec wall;
    wall.isMesh = true;
    wall.footprint = true;
    wall.meshFile = file;
    wall.decomposition.minThickness = 4.0;
    scene.obstacles.push_back(wall);
    const std::string svg = gbt::io::sceneToSvg(scene, nullptr);
    const Layout l = layout(svg);
    double top = 1e300, bottom = -1e300;
    const std::regex pair("([-0-9.]+),([-0-9.]+)");
    for (const auto &polygon : elements(svg, "<polygon class=\"obstacle\""))
    {
        const std::regex points("points=\"([^\"]*)\"");
        std::smatch m;
        ASSERT_TRUE(std::regex_search(polygon, m, points));
        const std::string list = m[1].str();
        for (auto it = std::sregex_iterator(list.begin(), list.end(), pair); it != std::sregex_iterator(); ++it)
        {
            top = std::min(top, std::stod((*it)[2].str()));
            bottom = std::max(bottom, std::stod((*it)[2].str()));
        }
    }
    // y in [48, 52] in the workspace; pixel coordinates are rounded to 0.01.
    EXPECT_NEAR((bottom - top) / l.scale, 4.0, 0.05);
    EXPECT_NEAR(top, l.top + 48.0 * l.scale, 0.05);
}

TEST(Svg, PlanPathTreeAndEllipses)
{
    const gbt::io::Scene scene = makeScene();
    const gbt::problem::Plan plan = makePlan(12);
    gbt::io::SvgOptions options;
    options.ellipseEvery = 5;
    const std::string svg = gbt::io::sceneToSvg(scene, &plan, options);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_TRUE(wellFormed(svg));
    EXPECT_EQ(count(svg, "<polyline"), 1u);
    // States 0, 5, 10 and the last one (11), plus the start's ellipse.
    EXPECT_EQ(count(svg, "<ellipse class=\"belief\""), 4u);
    EXPECT_EQ(count(svg, "<ellipse"), 5u);
    EXPECT_EQ(count(svg, "<path class=\"tree\""), 1u);
    EXPECT_NE(svg.find("sst"), std::string::npos);
    EXPECT_NE(svg.find("cost 113.1"), std::string::npos);
    EXPECT_NE(svg.find("p_safe 0.95"), std::string::npos);

    const auto path = elements(svg, "<polyline");
    const std::string points = path[0].substr(path[0].find("points=\""));
    EXPECT_EQ(count(points, ","), 12u);

    options.ellipseEvery = 0;
    EXPECT_EQ(count(gbt::io::sceneToSvg(scene, &plan, options), "<ellipse class=\"belief\""), 0u);
    options.ellipseEvery = 1;
    EXPECT_EQ(count(gbt::io::sceneToSvg(scene, &plan, options), "<ellipse class=\"belief\""), 12u);
    options.ellipseEvery = 11;
    EXPECT_EQ(count(gbt::io::sceneToSvg(scene, &plan, options), "<ellipse class=\"belief\""), 2u);
    const gbt::problem::Plan plan11 = makePlan(11);
    options.ellipseEvery = 5;
    EXPECT_EQ(count(gbt::io::sceneToSvg(scene, &plan11, options), "<ellipse class=\"belief\""), 3u);

    options.drawTree = false;
    EXPECT_EQ(count(gbt::io::sceneToSvg(scene, &plan, options), "class=\"tree\""), 0u);
}

TEST(Svg, EllipseIsTwoSigmaOfThePositionCovariance)
{
    gbt::io::Scene scene = makeScene();
    gbt::problem::Plan plan = makePlan(3);
    // A 4D state (position, velocity): only the top-left block counts.
    for (auto &s : plan.states)
    {
        Eigen::MatrixXd sigma = Eigen::MatrixXd::Identity(4, 4) * 100.0;
        sigma.topLeftCorner(2, 2) = s.sigma;
        s.sigma = sigma;
        Eigen::MatrixXd lambda = Eigen::MatrixXd::Identity(4, 4) * 100.0;
        lambda.topLeftCorner(2, 2) = s.lambda;
        s.lambda = lambda;
        s.mean.conservativeResize(4);
        s.mean.tail<2>().setZero();
    }
    gbt::io::SvgOptions options;
    options.ellipseEvery = 100;
    const std::string svg = gbt::io::sceneToSvg(scene, &plan, options);
    const Layout l = layout(svg);
    const auto ellipses = elements(svg, "<ellipse class=\"belief\"");
    ASSERT_EQ(ellipses.size(), 2u); // first and last state
    // First state: Sigma + Lambda = 1.5 I.
    EXPECT_NEAR(attribute(ellipses[0], "rx"), 2.0 * std::sqrt(1.5) * l.scale, 0.01);
    EXPECT_NEAR(attribute(ellipses[0], "ry"), 2.0 * std::sqrt(1.5) * l.scale, 0.01);
    // Last state: eigenvalues 4 and 1, major axis at 30 degrees (-30 with y down).
    const std::string &last = ellipses[1];
    EXPECT_NEAR(attribute(last, "rx"), 4.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(last, "ry"), 2.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(last, "cx"), l.left + 90.0 * l.scale, 0.01);
    EXPECT_NEAR(attribute(last, "cy"), l.top + 10.0 * l.scale, 0.01);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(last, m, std::regex("rotate\\(([-0-9.]+) ")));
    const double angle = std::stod(m[1].str());
    // An axis has no direction: -30 and 150 are the same ellipse.
    EXPECT_NEAR(std::remainder(angle + 30.0, 180.0), 0.0, 0.01) << last;
}

TEST(Svg, ThreeDimensionalSceneThrows)
{
    gbt::io::Scene scene = makeScene();
    scene.workspaceLower = Eigen::Vector3d(0.0, 0.0, 0.0);
    scene.workspaceUpper = Eigen::Vector3d(100.0, 100.0, 100.0);
    EXPECT_THROW(gbt::io::sceneToSvg(scene, nullptr), std::invalid_argument);
}

TEST(Svg, WriteSvgWritesTheFile)
{
    const auto path = std::filesystem::temp_directory_path() / ("gbt-svg-" + std::to_string(::getpid()) + ".svg");
    const gbt::problem::Plan plan = makePlan(4);
    gbt::io::writeSvg(makeScene(), &plan, path.string());
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), gbt::io::sceneToSvg(makeScene(), &plan));
    std::filesystem::remove(path);
    EXPECT_THROW(gbt::io::writeSvg(makeScene(), &plan, (path / "no-such-dir" / "x.svg").string()), std::runtime_error);
}
