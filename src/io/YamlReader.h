/// \file YamlReader.h
/// \brief Path-aware typed readers of YAML values (internal to the scene parser): every error is a
/// SceneError that names the file, the key path ("obstacles[2].box.min") and the reason.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace gbt::io::yaml
{
/// \brief "a.b" from "a" and "b"; "b" at the top level.
std::string join(const std::string &path, const std::string &key);
/// \brief "a[i]".
std::string at(const std::string &path, std::size_t i);
/// \brief \a v as the default stream output writes it ("0.5", "1e-09").
std::string formatNumber(double v);
/// \brief "RxC".
std::string shape(Eigen::Index rows, Eigen::Index cols);

/// \brief One key of a map: its name, whether it must be given, and what reads its value.
struct KeyReader
{
    /// \brief The key.
    std::string key;
    /// \brief Reads the value of the key, given with its path; called only if the key is present.
    std::function<void(const YAML::Node &value, const std::string &path)> read;
    /// \brief True if a missing key is an error ("missing (required)").
    bool required{false};
    /// \brief False if the key is not allowed here (such as a 3D-only key in a 2D scene).
    bool enabled{true};
};

/// \brief The typed readers of one YAML document: each takes the node and its key path and throws
/// SceneError(file, path, reason) if the value does not fit.
class YamlReader
{
public:
    /// \brief Readers whose errors name \a file.
    explicit YamlReader(std::string file) : file_(std::move(file)) {}

    /// \brief Throws SceneError(file, \a key, \a reason).
    [[noreturn]] void fail(const std::string &key, const std::string &reason) const;

    /// \brief Rejects unknown ("unknown key") and duplicate keys of the map \a node at \a path.
    void checkKeys(const YAML::Node &node, const std::string &path, const std::set<std::string> &allowed) const;
    /// \brief The keys of the map \a node at \a path declared once: checkKeys() with the enabled keys of
    /// \a table, then, in table order, "missing (required)" or the reader of each key present.
    void readKeys(const YAML::Node &node, const std::string &path, const std::vector<KeyReader> &table) const;
    /// \brief The value of the required \a key of the map \a node at \a path.
    YAML::Node require(const YAML::Node &node, const std::string &path, const std::string &key) const;
    /// \brief Fails with "expected a map" unless \a node is a map.
    void requireMap(const YAML::Node &node, const std::string &path) const;

    /// \brief A scalar, as written.
    std::string string(const YAML::Node &node, const std::string &path) const;
    /// \brief One of \a names; otherwise "unknown <what> '<value>' (expected a, b or c)".
    std::string oneOf(const YAML::Node &node, const std::string &path, const std::vector<std::string> &names,
                      const std::string &what) const;
    /// \brief true or false.
    bool boolean(const YAML::Node &node, const std::string &path) const;
    /// \brief A finite number.
    double number(const YAML::Node &node, const std::string &path) const;
    /// \brief A number > 0.
    double positive(const YAML::Node &node, const std::string &path) const;
    /// \brief A number >= 0.
    double nonNegative(const YAML::Node &node, const std::string &path) const;
    /// \brief A number in [0, 1].
    double probability(const YAML::Node &node, const std::string &path) const;
    /// \brief An integer.
    long long integer(const YAML::Node &node, const std::string &path) const;
    /// \brief An integer >= 1.
    long long positiveInteger(const YAML::Node &node, const std::string &path) const;
    /// \brief An integer >= 0.
    long long nonNegativeInteger(const YAML::Node &node, const std::string &path) const;
    /// \brief A list of \a n numbers.
    Eigen::VectorXd vector(const YAML::Node &node, const std::string &path, unsigned n) const;
    /// \brief A matrix given as a list of rows; rows/cols < 0 mean "any".
    Eigen::MatrixXd matrix(const YAML::Node &node, const std::string &path, Eigen::Index rows, Eigen::Index cols) const;
    /// \brief A positive scalar c (meaning c I) or an n x n symmetric positive definite matrix.
    Eigen::MatrixXd spdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const;
    /// \brief A non-negative scalar c (c I) or an n x n symmetric positive semidefinite matrix.
    Eigen::MatrixXd psdScalarOrMatrix(const YAML::Node &node, const std::string &path, unsigned n) const;
    /// \brief A pair [lo, hi] with lo < hi.
    std::pair<double, double> interval(const YAML::Node &node, const std::string &path) const;
    /// \brief [lo, hi] for every axis, or one [lo, hi] pair per axis (\a axes of them; \a what names an axis).
    void perAxisBounds(const YAML::Node &node, const std::string &path, unsigned axes, const std::string &what,
                       Eigen::VectorXd &lo, Eigen::VectorXd &hi) const;

    /// \brief A KeyReader::read that stores (this->*\a reader)(value, path) in \a out, such as
    /// store(settings.time, &YamlReader::positive).
    template <typename T, typename R>
    std::function<void(const YAML::Node &, const std::string &)>
    store(T &out, R (YamlReader::*reader)(const YAML::Node &, const std::string &) const) const
    {
        return [this, &out, reader](const YAML::Node &value, const std::string &path)
        { out = static_cast<T>((this->*reader)(value, path)); };
    }

private:
    std::string file_;
};
} // namespace gbt::io::yaml
