/// \file YamlReader.cpp
/// \brief The typed readers of YAML values with the key path in every error.
#include "YamlReader.h"

#include "gbt/io/Scene.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/util/Names.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gbt::io::yaml
{
std::string join(const std::string &path, const std::string &key)
{
    return path.empty() ? key : path + "." + key;
}

std::string at(const std::string &path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

std::string formatNumber(double v)
{
    std::ostringstream out;
    out << v;
    return out.str();
}

std::string shape(Eigen::Index rows, Eigen::Index cols)
{
    return std::to_string(rows) + "x" + std::to_string(cols);
}

void YamlReader::fail(const std::string &key, const std::string &reason) const
{
    throw SceneError(file_, key, reason);
}

void YamlReader::checkKeys(const YAML::Node &node, const std::string &path, const std::set<std::string> &allowed) const
{
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it)
    {
        if (!it->first.IsScalar())
            fail(path, "map keys must be plain names");
        const std::string key = it->first.Scalar();
        if (allowed.count(key) == 0)
            fail(join(path, key), "unknown key");
        if (!seen.insert(key).second)
            fail(join(path, key), "duplicate key");
    }
}

void YamlReader::readKeys(const YAML::Node &node, const std::string &path, const std::vector<KeyReader> &table) const
{
    std::set<std::string> allowed;
    for (const KeyReader &k : table)
        if (k.enabled)
            allowed.insert(k.key);
    checkKeys(node, path, allowed);
    for (const KeyReader &k : table)
    {
        if (!k.enabled)
            continue;
        const YAML::Node value = node[k.key];
        if (value.IsDefined())
            k.read(value, join(path, k.key));
        else if (k.required)
            fail(join(path, k.key), "missing (required)");
    }
}

YAML::Node YamlReader::require(const YAML::Node &node, const std::string &path, const std::string &key) const
{
    YAML::Node value = node[key];
    if (!value.IsDefined())
        fail(join(path, key), "missing (required)");
    return value;
}

void YamlReader::requireMap(const YAML::Node &node, const std::string &path) const
{
    if (!node.IsMap())
        fail(path, "expected a map");
}

std::string YamlReader::string(const YAML::Node &node, const std::string &path) const
{
    if (!node.IsScalar())
        fail(path, "expected a string");
    return node.Scalar();
}

std::string YamlReader::oneOf(const YAML::Node &node, const std::string &path, const std::vector<std::string> &names,
                              const std::string &what) const
{
    const std::string value = string(node, path);
    if (std::find(names.begin(), names.end(), value) == names.end())
        fail(path, "unknown " + what + " '" + value + "' (expected " + util::listOf(names) + ")");
    return value;
}

bool YamlReader::boolean(const YAML::Node &node, const std::string &path) const
{
    const std::string value = string(node, path);
    if (value != "true" && value != "false")
        fail(path, "expected true or false (got '" + value + "')");
    return value == "true";
}

double YamlReader::number(const YAML::Node &node, const std::string &path) const
{
    if (!node.IsScalar() || node.Tag() == "!")
        fail(path, "expected a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(node, v))
        fail(path, "expected a number");
    if (!std::isfinite(v))
        fail(path, "not a finite number");
    return v;
}

double YamlReader::positive(const YAML::Node &node, const std::string &path) const
{
    const double v = number(node, path);
    if (!(v > 0.0))
        fail(path, "must be positive (got " + formatNumber(v) + ")");
    return v;
}

double YamlReader::nonNegative(const YAML::Node &node, const std::string &path) const
{
    const double v = number(node, path);
    if (v < 0.0)
        fail(path, "must not be negative (got " + formatNumber(v) + ")");
    return v;
}

double YamlReader::probability(const YAML::Node &node, const std::string &path) const
{
    const double v = number(node, path);
    if (v < 0.0 || v > 1.0)
        fail(path, "must lie in [0, 1] (got " + formatNumber(v) + ")");
    return v;
}

long long YamlReader::integer(const YAML::Node &node, const std::string &path) const
{
    if (!node.IsScalar() || node.Tag() == "!")
        fail(path, "expected an integer");
    long long v = 0;
    if (!YAML::convert<long long>::decode(node, v))
        fail(path, "expected an integer");
    return v;
}

long long YamlReader::positiveInteger(const YAML::Node &node, const std::string &path) const
{
    const long long v = integer(node, path);
    if (v < 1)
        fail(path, "must be a positive integer (got " + std::to_string(v) + ")");
    return v;
}

long long YamlReader::nonNegativeInteger(const YAML::Node &node, const std::string &path) const
{
    const long long v = integer(node, path);
    if (v < 0)
        fail(path, "must not be negative (got " + std::to_string(v) + ")");
    return v;
}

Eigen::VectorXd YamlReader::vector(const YAML::Node &node, const std::string &path, unsigned n) const
{
    if (!node.IsSequence() || node.size() != n)
        fail(path, "expected a list of " + std::to_string(n) + " numbers");
    Eigen::VectorXd v(n);
    for (unsigned i = 0; i < n; ++i)
        v[i] = number(node[i], at(path, i));
    return v;
}

Eigen::MatrixXd YamlReader::matrix(const YAML::Node &node, const std::string &path, Eigen::Index rows,
                                   Eigen::Index cols) const
{
    const std::string expected = rows >= 0 && cols >= 0 ? "expected a " + shape(rows, cols) + " matrix (a list of rows)"
                                                        : "expected a matrix (a list of rows of equal length)";
    if (!node.IsSequence() || node.size() == 0 || (rows >= 0 && static_cast<Eigen::Index>(node.size()) != rows))
        fail(path, expected);
    const Eigen::Index r = static_cast<Eigen::Index>(node.size());
    if (!node[0].IsSequence() || node[0].size() == 0)
        fail(path, expected);
    const Eigen::Index c = cols >= 0 ? cols : static_cast<Eigen::Index>(node[0].size());
    Eigen::MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
    {
        const YAML::Node row = node[static_cast<std::size_t>(i)];
        if (!row.IsSequence() || static_cast<Eigen::Index>(row.size()) != c)
            fail(path, expected);
        for (Eigen::Index j = 0; j < c; ++j)
            M(i, j) = number(row[static_cast<std::size_t>(j)], at(at(path, i), j));
    }
    return M;
}

Eigen::MatrixXd YamlReader::spdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const
{
    if (node.IsScalar())
        return positive(node, path) * Eigen::MatrixXd::Identity(n, n);
    if (!node.IsSequence())
        fail(path, "expected a positive number or a " + shape(n, n) + " matrix");
    Eigen::MatrixXd M = matrix(node, path, n, n);
    if (!model::isSymmetricPositiveDefinite(M))
        fail(path, "not symmetric positive definite");
    return M;
}

Eigen::MatrixXd YamlReader::psdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const
{
    if (node.IsScalar())
        return nonNegative(node, path) * Eigen::MatrixXd::Identity(n, n);
    if (!node.IsSequence())
        fail(path, "expected a non-negative number or a " + shape(n, n) + " matrix");
    Eigen::MatrixXd M = matrix(node, path, n, n);
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
        fail(path, "not symmetric");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
    if (eig.eigenvalues().minCoeff() < -1e-12 * scale)
        fail(path, "not positive semidefinite");
    return M;
}

std::pair<double, double> YamlReader::interval(const YAML::Node &node, const std::string &path) const
{
    if (!node.IsSequence() || node.size() != 2)
        fail(path, "expected a list of 2 numbers [lo, hi]");
    const double lo = number(node[0], at(path, 0));
    const double hi = number(node[1], at(path, 1));
    if (!(lo < hi))
        fail(path, "empty interval: lo = " + formatNumber(lo) + " is not below hi = " + formatNumber(hi));
    return {lo, hi};
}

void YamlReader::perAxisBounds(const YAML::Node &node, const std::string &path, unsigned axes, const std::string &what,
                               Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
{
    if (!node.IsSequence() || node.size() == 0)
        fail(path, "expected [lo, hi] or one [lo, hi] pair per " + what + " (" + std::to_string(axes) + ")");
    lo.resize(axes);
    hi.resize(axes);
    if (!node[0].IsSequence())
    {
        const auto [l, h] = interval(node, path);
        lo.setConstant(l);
        hi.setConstant(h);
        return;
    }
    if (node.size() != axes)
        fail(path, "expected " + std::to_string(axes) + " pairs [lo, hi] (one per " + what + "), got " +
                       std::to_string(node.size()));
    for (unsigned i = 0; i < axes; ++i)
    {
        const auto [l, h] = interval(node[i], at(path, i));
        lo[i] = l;
        hi[i] = h;
    }
}
} // namespace gbt::io::yaml
