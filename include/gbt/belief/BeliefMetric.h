/// \file BeliefMetric.h
/// \brief Distances between Gaussian beliefs: the 2-Wasserstein metric and Euclidean on means.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gbt::belief
{
/// \brief Largest supported state dimension (keeps per-call scratch memory on the stack).
constexpr unsigned kMaxStateDim = 12;

/// \brief A distance between Gaussian beliefs N(mu1, P1) and N(mu2, P2) in R^n, with P the
/// total covariance Sigma + Lambda (state frame, column-major n x n). Implementations are
/// stateless and thread-safe.
class BeliefMetric
{
public:
    virtual ~BeliefMetric() = default;
    /// \brief Name used in scene files and on the command line.
    virtual std::string name() const = 0;
    /// \brief The distance; every implementation is a metric on beliefs (or a pseudometric
    /// that ignores covariances), as OMPL's GNAT nearest-neighbour structure requires.
    virtual double distance(const double *mu1, const double *P1, const double *mu2, const double *P2,
                            unsigned n) const = 0;
    /// \brief Length of the lower-bound key of key() for beliefs in R^n; 0 (the default): the
    /// metric has no key and nearest-neighbour searches cannot prune with one.
    virtual unsigned keyDim(unsigned n) const
    {
        (void)n;
        return 0;
    }
    /// \brief Writes the key k(mu, P) (keyDim(n) values) of a belief: the Euclidean distance of two
    /// keys is at most the distance of the beliefs, |k1 - k2| <= distance(mu1, P1, mu2, P2), and
    /// the key starts with the mean (its first n values are mu), so a spatial index over the means
    /// can prune exactly. Does nothing by default.
    virtual void key(const double *mu, const double *P, unsigned n, double *k) const
    {
        (void)mu;
        (void)P;
        (void)n;
        (void)k;
    }
};
using BeliefMetricPtr = std::shared_ptr<const BeliefMetric>;

/// \brief The true 2-Wasserstein distance
/// W2 = sqrt(|mu1 - mu2|^2 + tr P1 + tr P2 - 2 tr((P1^1/2 P2 P1^1/2)^1/2)), a metric on
/// Gaussians (Givens and Shortt 1984), unlike the squared form printed in the paper.
/// tr((P1^1/2 P2 P1^1/2)^1/2) = sum_i sqrt(eig_i(P1 P2)) is computed in closed form for n = 2,
/// with a fixed-size self-adjoint eigen solver on L^T P2 L (P1 = L L^T) for n = 3, 4 and 6, and
/// with a general self-adjoint eigen solver otherwise.
class WassersteinMetric : public BeliefMetric
{
public:
    /// \brief The name in scene files, plans and the metric registry: "wasserstein".
    static constexpr const char *kName = "wasserstein";
    /// \brief kName.
    std::string name() const override { return kName; }
    /// \brief W2 between the two beliefs.
    double distance(const double *mu1, const double *P1, const double *mu2, const double *P2,
                    unsigned n) const override;
    /// \brief tr((P1^1/2 P2 P1^1/2)^1/2) by the fastest path for n.
    static double traceSqrtProduct(const double *P1, const double *P2, unsigned n);
    /// \brief tr((P1^1/2 P2 P1^1/2)^1/2) by the general eigen-solver path (any n).
    static double traceSqrtProductGeneral(const double *P1, const double *P2, unsigned n);
    /// \brief n + 1: the mean and sqrt(tr P).
    unsigned keyDim(unsigned n) const override { return n + 1; }
    /// \brief (mu, sqrt(tr P)): W2^2 >= |mu1 - mu2|^2 + (sqrt(tr P1) - sqrt(tr P2))^2, since
    /// tr((P1^1/2 P2 P1^1/2)^1/2) = |P1^1/2 P2^1/2|_* <= |P1^1/2|_F |P2^1/2|_F = sqrt(tr P1 tr P2).
    void key(const double *mu, const double *P, unsigned n, double *k) const override;
};

/// \brief Lower bounds on W2 from one query belief N(mu1, P1) to many others, cheap enough to skip
/// most exact evaluations (the eigenvalue solve) of a nearest-neighbour search. For any factor
/// P1 = F F^T, tr((P1^1/2 P2 P1^1/2)^1/2) = tr((F^T P2 F)^1/2) <= sum_i sqrt((F^T P2 F)_ii): the
/// diagonal of a symmetric PSD matrix is majorized by its eigenvalues (Schur-Horn) and sqrt is
/// concave. Two factors are tried, the Cholesky factor of P1 and V D^1/2 from its eigen
/// decomposition P1 = V D V^T; the bound uses the smaller sum. n x n matrices are column-major,
/// in the state frame. After prepare(), the const methods are thread-safe.
class WassersteinQuery
{
public:
    /// \brief Prepares the bounds from query (mu, P) in R^n, n <= kMaxStateDim.
    void prepare(const double *mu, const double *P, unsigned n);
    /// \brief A lower bound on W2^2 between the query and N(mu2, P2) (P2 is the total covariance),
    /// up to round-off: compare it with a margin of roundOff(), as exceeds() does.
    double lowerBoundSquared(const double *mu2, const double *P2) const;
    /// \brief True if W2(query, N(mu2, P2)) > bound for certain (round-off included); false means
    /// nothing (W2 may or may not exceed it).
    bool exceeds(const double *mu2, const double *P2, double bound) const;
    /// \brief A certain lower bound on W2^2 between the query and N(mu2, P2): lowerBoundSquared()
    /// with the round-off margin of exceeds() taken off, so W2^2 >= it. Computed only as far as
    /// needed to exceed \a bound2 (the cheapest bounds first): a value above bound2 may be below
    /// the full bound. exceeds(mu2, P2, b) is certainLowerBoundSquared(mu2, P2, b^2) > b^2.
    double certainLowerBoundSquared(const double *mu2, const double *P2, double bound2) const;

private:
    // Adds |mu1 - mu2|^2 to d2 and tr P2 to trace2.
    void meanAndTrace(const double *mu2, const double *P2, double &d2, double &trace2) const;
    // The bound from P2 with |mu1 - mu2|^2 = d2 and tr P2 = trace2 already summed.
    double lowerBoundSquared(const double *P2, double d2, double trace2) const;

    // Not zeroed on construction (a search makes one per query and may never prepare it); n_ = 0
    // until prepare() makes every bound read nothing.
    unsigned n_{0};
    double mu_[kMaxStateDim];
    double trace_{0.0};
    double factor_[2][kMaxStateDim * kMaxStateDim]; // Cholesky factor, V D^1/2 (column-major)
};

/// \brief Euclidean distance of the means (covariances ignored: a pseudometric).
class EuclideanMetric : public BeliefMetric
{
public:
    /// \brief The name in scene files, plans and the metric registry: "euclidean".
    static constexpr const char *kName = "euclidean";
    /// \brief kName.
    std::string name() const override { return kName; }
    /// \brief |mu1 - mu2|.
    double distance(const double *mu1, const double *P1, const double *mu2, const double *P2,
                    unsigned n) const override;
    /// \brief n: the mean.
    unsigned keyDim(unsigned n) const override { return n; }
    /// \brief The mean (the distance itself).
    void key(const double *mu, const double *P, unsigned n, double *k) const override;
};

/// \brief A metric of the registry (metricRegistry()): the single list that the scene parser
/// (planner.metric), the CLI help and makeMetric() use.
struct MetricInfo
{
    /// \brief Name used in scene files and plans.
    std::string name;
    /// \brief Other names accepted for it ("w2" for "wasserstein").
    std::vector<std::string> aliases;
    /// \brief One line for help texts.
    std::string description;
    /// \brief Builds the metric.
    std::function<BeliefMetricPtr()> make;
};

/// \brief Every metric; the first one ("wasserstein") is the default of planner.metric.
const std::vector<MetricInfo> &metricRegistry();
/// \brief The metric names of metricRegistry(), in its order (without aliases).
std::vector<std::string> metricNames();
/// \brief Every accepted name, each metric's name followed by its aliases ("wasserstein", "w2", ...).
std::vector<std::string> metricNamesAndAliases();
/// \brief The metric name for a name or an alias ("w2" gives "wasserstein"); "" if unknown.
std::string canonicalMetricName(const std::string &name);

/// \brief The metric of that name or alias: "wasserstein" (or "w2") or "euclidean" (or "l2").
/// \throws std::invalid_argument for other names.
BeliefMetricPtr makeMetric(const std::string &name);
} // namespace gbt::belief
