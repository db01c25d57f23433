/// \file Trajectory.cpp
/// \brief Trajectories (format: docs/trajectory-format.md). Numbers are written with 17
/// significant digits, so reading them back gives the plan's doubles exactly (in YAML, an
/// exponent form always has a '.', which YAML 1.1 readers such as PyYAML need to see a float).
#include "gbt/io/Trajectory.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gbt::io
{
namespace
{
/// \brief The ROS pose covariance's size (x, y, z, rotation about x, y, z).
constexpr int kPoseDim = 6;
/// \brief The value on the orientation diagonal: orientation is not estimated (ROS convention of
/// -1 for a quantity without an estimate).
constexpr double kUnknown = -1.0;

std::ostringstream numberStream()
{
    std::ostringstream out;
    out.precision(std::numeric_limits<double>::max_digits10);
    return out;
}

std::string lowerExtension(const std::string &path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

/// \brief The 6 x 6 ROS pose covariance (row-major): the position block from \a p (d x d), z exactly
/// known in 2D, the orientation diagonal unknown.
Eigen::Matrix<double, kPoseDim, kPoseDim, Eigen::RowMajor> poseCovariance(const Eigen::MatrixXd &p)
{
    Eigen::Matrix<double, kPoseDim, kPoseDim, Eigen::RowMajor> c;
    c.setZero();
    c.topLeftCorner(p.rows(), p.cols()) = p;
    for (int i = 3; i < kPoseDim; ++i)
        c(i, i) = kUnknown;
    return c;
}

/// \brief A double as YAML 1.1 reads it back exactly (PyYAML needs a '.' in an exponent form).
std::string yamlNumber(double v)
{
    if (std::isnan(v))
        return ".nan";
    if (std::isinf(v))
        return v > 0 ? ".inf" : "-.inf";
    std::ostringstream out = numberStream();
    out << v;
    std::string text = out.str();
    const std::size_t e = text.find('e');
    if (e != std::string::npos && text.find('.') == std::string::npos)
        text.insert(e, ".0");
    return text;
}

void writeList(std::ostream &out, const double *v, Eigen::Index n)
{
    out << '[';
    for (Eigen::Index i = 0; i < n; ++i)
        out << (i > 0 ? ", " : "") << yamlNumber(v[i]);
    out << ']';
}

/// \brief A YAML double-quoted string.
std::string quoted(const std::string &s)
{
    std::string q = "\"";
    for (char c : s)
    {
        if (c == '"' || c == '\\')
            q += '\\';
        q += c;
    }
    return q + '"';
}

void writeStamp(std::ostream &out, double t, const std::string &indent)
{
    const double sec = std::floor(t);
    const auto nanosec = static_cast<long long>(std::llround((t - sec) * 1e9));
    out << indent << "stamp: {sec: " << static_cast<long long>(sec) << ", nanosec: " << nanosec << "}\n";
}
} // namespace

std::vector<TrajectoryPoint> planTrajectory(const problem::Plan &plan, const TrajectoryOptions &options)
{
    if (!(options.dt > 0.0) || !std::isfinite(options.dt))
        throw std::invalid_argument("trajectory: dt must be positive (got " + std::to_string(options.dt) + ")");
    const unsigned d = options.workspaceDim;
    if (d != 2 && d != 3)
        throw std::invalid_argument("trajectory: the workspace dimension must be 2 or 3 (got " + std::to_string(d) +
                                    ")");
    std::size_t steps = 0;
    for (const auto &c : plan.controls)
        steps += c.steps;
    if (!plan.states.empty() && steps != plan.states.size() - 1)
        throw std::invalid_argument("trajectory: the controls hold " + std::to_string(steps) + " steps but the plan " +
                                    std::to_string(plan.states.size()) + " states");
    std::vector<TrajectoryPoint> out;
    out.reserve(plan.states.size());
    std::size_t control = 0, held = 0;
    for (std::size_t k = 0; k < plan.states.size(); ++k)
    {
        const problem::PlanState &s = plan.states[k];
        if (s.mean.size() < d || s.sigma.rows() < d || s.lambda.rows() < d)
            throw std::invalid_argument("trajectory: state " + std::to_string(k) +
                                        " is shorter than the workspace dimension " + std::to_string(d));
        TrajectoryPoint p;
        p.step = static_cast<unsigned>(k);
        p.t = static_cast<double>(k) * options.dt;
        p.state = s.mean;
        p.positionCovariance = (s.sigma + s.lambda).topLeftCorner(d, d);
        p.collisionBound = s.collisionBound;
        if (k + 1 < plan.states.size())
        {
            while (held == plan.controls[control].steps) // skips controls held for 0 steps
            {
                ++control;
                held = 0;
            }
            p.control = plan.controls[control].u;
            ++held;
        }
        out.push_back(std::move(p));
    }
    return out;
}

std::string trajectoryCsv(const problem::Plan &plan, const TrajectoryOptions &options)
{
    const std::vector<TrajectoryPoint> points = planTrajectory(plan, options);
    const Eigen::Index n = points.empty() ? 0 : points.front().state.size();
    const Eigen::Index m = plan.controls.empty() ? 0 : plan.controls.front().u.size();
    const unsigned d = options.workspaceDim;
    std::ostringstream out = numberStream();
    out << "t,step";
    for (Eigen::Index i = 0; i < n; ++i)
        out << ",x" << i;
    for (Eigen::Index i = 0; i < m; ++i)
        out << ",u" << i;
    for (unsigned i = 0; i < d; ++i)
        for (unsigned j = 0; j < d; ++j)
            out << ",cov" << i << j;
    out << ",collision_bound\n";
    for (const TrajectoryPoint &p : points)
    {
        out << p.t << ',' << p.step;
        for (Eigen::Index i = 0; i < n; ++i)
            out << ',' << p.state[i];
        for (Eigen::Index i = 0; i < m; ++i)
        {
            out << ',';
            if (p.control.size() == m)
                out << p.control[i];
        }
        for (unsigned i = 0; i < d; ++i)
            for (unsigned j = 0; j < d; ++j)
                out << ',' << p.positionCovariance(i, j);
        out << ',' << p.collisionBound << '\n';
    }
    return out.str();
}

std::string trajectoryYaml(const problem::Plan &plan, const TrajectoryOptions &options)
{
    const std::vector<TrajectoryPoint> points = planTrajectory(plan, options);
    const std::string frame = quoted(options.frameId);
    std::ostringstream out = numberStream();
    out << "# gbt trajectory (docs/trajectory-format.md): nav_msgs/Path with PoseWithCovariance entries\n";
    out << "scene: " << quoted(plan.scene) << "\ndt: " << yamlNumber(options.dt) << '\n';
    out << "header:\n  frame_id: " << frame << '\n';
    writeStamp(out, 0.0, "  ");
    out << "poses:" << (points.empty() ? " []" : "") << '\n';
    for (const TrajectoryPoint &p : points)
    {
        out << "  - header:\n      frame_id: " << frame << '\n';
        writeStamp(out, p.t, "      ");
        out << "    pose:\n      pose:\n        position: {x: " << yamlNumber(p.state[0])
            << ", y: " << yamlNumber(p.state[1]) << ", z: " << yamlNumber(options.workspaceDim == 3 ? p.state[2] : 0.0)
            << "}\n";
        out << "        orientation: {x: 0, y: 0, z: 0, w: 1}\n      covariance: ";
        const auto c = poseCovariance(p.positionCovariance);
        writeList(out, c.data(), c.size());
        out << "\n    t: " << yamlNumber(p.t) << "\n    step: " << p.step << "\n    state: ";
        writeList(out, p.state.data(), p.state.size());
        out << "\n    control: ";
        writeList(out, p.control.data(), p.control.size());
        out << "\n    collision_bound: " << yamlNumber(p.collisionBound) << '\n';
    }
    return out.str();
}

void requireTrajectoryPath(const std::string &path)
{
    const std::string ext = lowerExtension(path);
    if (ext != ".csv" && ext != ".yaml" && ext != ".yml")
        throw std::invalid_argument("trajectory file '" + path + "': unknown extension '" + ext +
                                    "' (use .csv, .yaml or .yml)");
}

void writeTrajectory(const problem::Plan &plan, const TrajectoryOptions &options, const std::string &path)
{
    requireTrajectoryPath(path);
    const std::string text =
        lowerExtension(path) == ".csv" ? trajectoryCsv(plan, options) : trajectoryYaml(plan, options);
    std::ofstream out(path, std::ios::binary);
    if (!out || !(out << text) || !out.flush())
        throw std::runtime_error("trajectory file '" + path + "': cannot be written");
}
} // namespace gbt::io
