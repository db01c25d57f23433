/// \file BeliefStateSpace.h
/// \brief The OMPL state space of Gaussian beliefs N(x_nominal, Sigma + Lambda) of a linear system.
#pragma once

#include "gbt/belief/BeliefMetric.h"
#include "gbt/belief/CovarianceSampler.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorBounds.h>

namespace gbt::belief
{
/// \brief Number of values of an n x n symmetric matrix stored packed: n (n + 1) / 2.
constexpr unsigned packedSymmetricCount(unsigned n)
{
    return n * (n + 1) / 2;
}

/// \brief Position of entry (r, c) (and (c, r)) of a symmetric matrix in its packed storage: the
/// upper triangle column by column (LAPACK's 'U' packed order: (0,0), (0,1), (1,1), (0,2), ...).
constexpr unsigned packedSymmetricIndex(unsigned r, unsigned c)
{
    return r <= c ? r + c * (c + 1) / 2 : c + r * (r + 1) / 2;
}

/// \brief Writes the symmetric matrix stored packed in \a packed (packedSymmetricIndex() order) into
/// \a M, which must already be n x n (fixed or dynamic size; both triangles are written).
template <class Derived> void unpackSymmetric(const double *packed, const Eigen::MatrixBase<Derived> &M)
{
    auto &out = const_cast<Eigen::MatrixBase<Derived> &>(M); // Eigen's idiom for an output expression
    const Eigen::Index n = out.rows();
    for (Eigen::Index c = 0, k = 0; c < n; ++c)
    {
        for (Eigen::Index r = 0; r < c; ++r, ++k)
            out(r, c) = out(c, r) = packed[k];
        out(c, c) = packed[k++];
    }
}

/// \brief Stores the symmetric part (M + M^T) / 2 of the square matrix \a M packed into \a packed
/// (packedSymmetricCount(n) values in packedSymmetricIndex() order). A symmetric M is stored
/// exactly; a matrix symmetric only up to round-off (a propagated or a given covariance) keeps the
/// mean of its two triangles rather than one of them.
template <class Derived> void packSymmetric(const Eigen::MatrixBase<Derived> &M, double *packed)
{
    const Eigen::Index n = M.rows();
    for (Eigen::Index c = 0, k = 0; c < n; ++c)
        for (Eigen::Index r = 0; r <= c; ++r, ++k)
            packed[k] = 0.5 * (M(r, c) + M(c, r));
}

/// \brief Trace of the n x n symmetric matrix stored packed in \a packed.
inline double packedTrace(const double *packed, unsigned n)
{
    double t = 0.0;
    for (unsigned i = 0; i < n; ++i)
        t += packed[packedSymmetricIndex(i, i)];
    return t;
}

/// \brief Belief space for an n-dimensional state: each state holds the nominal mean x_nominal
/// (n), the estimation-error covariance Sigma and the estimate spread Lambda (both symmetric
/// n x n, each stored packed: its upper triangle column by column, n (n + 1) / 2 values in
/// packedSymmetricIndex() order), all in the state frame and contiguous. The first d mean entries
/// are the workspace position (d = workspace dimension). Bounds apply to the mean only.
/// Distances use a BeliefMetric on (mean, Sigma + Lambda).
///
/// After the belief come two numbers of missed-measurement accounting (model::BeliefPropagator):
/// missCharge, a bound on the probability that some measurement the plan counted on at an earlier
/// step of the branch was missed (charged to this step's chance constraint), and missHere, the
/// bound for the measurement counted on at this step itself (charged from the next step on).
/// Both are 0 for samples and fresh states.
///
/// The raw layout (mean | Sigma packed | Lambda packed | missCharge | missHere) is also that of the
/// arrays of model::BeliefPropagator::step() and advance(); read and write the covariances through
/// the accessors below (sigmaOf(), setSigma(), ...), which also work on such raw arrays.
///
/// Blocked steps (markBlocked(), isBlocked()): OMPL's control planners check only the states a
/// propagation reaches (SpaceInformation::propagateWhileValid calls the StatePropagator once per
/// step of dt, then the validity checker), and a StatePropagator has no way to report that a step
/// is inadmissible. So model::BeliefPropagator::propagate() reports a step it refuses (its mean
/// segment meets an obstacle part, or its segment test fails) by ending the propagation on a state
/// no validity check accepts: markBlocked() writes NaN into the mean, which fails every bounds
/// check (satisfiesBounds(), and so risk::BeliefValidityChecker), and the planners keep only the
/// steps before it. gbt's own planners test the step directly (planning::EdgePropagator) and fail
/// it in the same way.
class BeliefStateSpace : public ompl::base::StateSpace
{
public:
    /// \brief A belief: mean, Sigma and Lambda (packed) in one array of beliefValueCount(n) =
    /// n + n (n + 1) doubles, then the two miss-accounting numbers (valueCount(n) doubles in all).
    class StateType : public ompl::base::State
    {
    public:
        /// \brief The valueCount(n) values.
        double *values{nullptr};
        /// \brief Nominal mean (n values).
        double *mean() { return values; }
        /// \brief Nominal mean (n values).
        const double *mean() const { return values; }
        /// \brief Sigma packed (packedSymmetricCount(n) values), placed after the mean.
        double *sigmaPacked(unsigned n) { return values + sigmaOffset(n); }
        /// \brief Sigma packed (packedSymmetricCount(n) values), placed after the mean.
        const double *sigmaPacked(unsigned n) const { return values + sigmaOffset(n); }
        /// \brief Lambda packed (packedSymmetricCount(n) values), placed after Sigma.
        double *lambdaPacked(unsigned n) { return values + lambdaOffset(n); }
        /// \brief Lambda packed (packedSymmetricCount(n) values), placed after Sigma.
        const double *lambdaPacked(unsigned n) const { return values + lambdaOffset(n); }
        /// \brief Sigma as a full n x n matrix.
        Eigen::MatrixXd sigma(unsigned n) const { return sigmaOf(values, n); }
        /// \brief Lambda as a full n x n matrix.
        Eigen::MatrixXd lambda(unsigned n) const { return lambdaOf(values, n); }
        /// \brief Stores the n x n matrix \a S as Sigma (its symmetric part, packed).
        template <class Derived> void setSigma(unsigned n, const Eigen::MatrixBase<Derived> &S)
        {
            BeliefStateSpace::setSigma(values, n, S);
        }
        /// \brief Stores the n x n matrix \a L as Lambda (its symmetric part, packed).
        template <class Derived> void setLambda(unsigned n, const Eigen::MatrixBase<Derived> &L)
        {
            BeliefStateSpace::setLambda(values, n, L);
        }
        /// \brief Bound on P(a measurement counted on before this step was missed), after Lambda.
        double &missCharge(unsigned n) { return values[beliefValueCount(n)]; }
        /// \brief Bound on P(a measurement counted on before this step was missed), after Lambda.
        double missCharge(unsigned n) const { return values[beliefValueCount(n)]; }
        /// \brief Bound on P(the measurement counted on at this step is missed); 0 if none is.
        double &missHere(unsigned n) { return values[beliefValueCount(n) + 1]; }
        /// \brief Bound on P(the measurement counted on at this step is missed); 0 if none is.
        double missHere(unsigned n) const { return values[beliefValueCount(n) + 1]; }
    };

    /// \brief n: where packed Sigma starts in the values.
    static constexpr unsigned sigmaOffset(unsigned n) { return n; }
    /// \brief n + n (n + 1) / 2: where packed Lambda starts in the values.
    static constexpr unsigned lambdaOffset(unsigned n) { return n + packedSymmetricCount(n); }
    /// \brief n + n (n + 1): the values of mean, Sigma and Lambda.
    static constexpr unsigned beliefValueCount(unsigned n) { return n + 2 * packedSymmetricCount(n); }
    /// \brief beliefValueCount(n) + 2: every value of a state (the miss accounting included).
    static constexpr unsigned valueCount(unsigned n) { return beliefValueCount(n) + 2; }

    /// \brief Marks the raw state \a values (StateType layout, dimension n) as the end of a blocked
    /// step: NaN in every mean entry, which no bounds check accepts (see the class comment).
    static void markBlocked(double *values, unsigned n)
    {
        std::fill(values, values + n, std::numeric_limits<double>::quiet_NaN());
    }
    /// \brief True if the mean of the raw state \a values (StateType layout, dimension n) has a NaN
    /// entry, as markBlocked() leaves it.
    static bool isBlocked(const double *values, unsigned n)
    {
        return std::any_of(values, values + n, [](double v) { return std::isnan(v); });
    }

    /// \brief Sigma of the raw belief \a values (StateType layout) as a full n x n matrix.
    static Eigen::MatrixXd sigmaOf(const double *values, unsigned n)
    {
        Eigen::MatrixXd S(n, n);
        unpackSymmetric(values + sigmaOffset(n), S);
        return S;
    }
    /// \brief Lambda of the raw belief \a values (StateType layout) as a full n x n matrix.
    static Eigen::MatrixXd lambdaOf(const double *values, unsigned n)
    {
        Eigen::MatrixXd L(n, n);
        unpackSymmetric(values + lambdaOffset(n), L);
        return L;
    }
    /// \brief Stores the n x n matrix \a S as Sigma (its symmetric part) of the raw belief \a values.
    template <class Derived> static void setSigma(double *values, unsigned n, const Eigen::MatrixBase<Derived> &S)
    {
        checkSquare(S.rows(), S.cols(), n);
        packSymmetric(S, values + sigmaOffset(n));
    }
    /// \brief Stores the n x n matrix \a L as Lambda (its symmetric part) of the raw belief \a values.
    template <class Derived> static void setLambda(double *values, unsigned n, const Eigen::MatrixBase<Derived> &L)
    {
        checkSquare(L.rows(), L.cols(), n);
        packSymmetric(L, values + lambdaOffset(n));
    }
    /// \brief Writes Sigma + Lambda of the raw belief \a values into P (n x n, column-major, both
    /// triangles).
    static void totalCovariance(const double *values, unsigned n, double *P)
    {
        const double *S = values + sigmaOffset(n), *L = values + lambdaOffset(n);
        for (unsigned c = 0, k = 0; c < n; ++c)
        {
            for (unsigned r = 0; r < c; ++r, ++k)
                P[r + c * n] = P[c + r * n] = S[k] + L[k];
            P[c + c * n] = S[k] + L[k];
            ++k;
        }
    }

    /// \brief A space for n-dimensional states whose first \a workspaceDim entries are positions.
    /// \throws std::invalid_argument if n is 0 or above kMaxStateDim or workspaceDim > n.
    BeliefStateSpace(unsigned n, unsigned workspaceDim, BeliefMetricPtr metric);

    /// \brief State dimension n.
    unsigned stateDim() const { return n_; }
    /// \brief Workspace dimension d.
    unsigned workspaceDim() const { return d_; }
    /// \brief Sets the bounds on the mean (n axes).
    void setBounds(const ompl::base::RealVectorBounds &bounds);
    /// \brief The bounds on the mean.
    const ompl::base::RealVectorBounds &getBounds() const { return bounds_; }
    /// \brief Sets the metric used by distance().
    void setMetric(BeliefMetricPtr metric);
    /// \brief The metric used by distance().
    const BeliefMetricPtr &getMetric() const { return metric_; }
    /// \brief Sets the covariance sampling used by samplers allocated from now on.
    void setCovarianceSampling(const CovarianceSamplingOptions &options);
    /// \brief The covariance sampling options.
    const CovarianceSamplingOptions &getCovarianceSampling() const { return sampling_; }

    /// \brief Writes Sigma + Lambda of \a state into P (n x n column-major, both triangles).
    void totalCovariance(const ompl::base::State *state, double *P) const
    {
        totalCovariance(state->as<StateType>()->values, n_, P);
    }

    /// \brief Length of the metric's lower-bound key (BeliefMetric::keyDim; 0: no key).
    unsigned keyDim() const { return metric_->keyDim(n_); }
    /// \brief Writes the metric's lower-bound key of \a state (keyDim() values) into k: the
    /// Euclidean distance of two keys is at most distance() of the states.
    void key(const ompl::base::State *state, double *k) const;

    /// \brief A query belief prepared for distanceExceeds(): one query against many states.
    struct DistanceQuery
    {
        /// \brief True if distanceExceeds() has a bound (W2 with n >= 3); false: it always answers false.
        bool bounded{false};
        /// \brief The W2 bounds of the query (if bounded).
        WassersteinQuery w2;
    };
    /// \brief Prepares \a query for distanceExceeds(). The W2 metric with n >= 3 gets the bounds
    /// of WassersteinQuery (an eigen decomposition and a Cholesky factor of the query's Sigma +
    /// Lambda, about one distance() in cost); other metrics, and n = 2 (whose closed form costs
    /// less than the bound), none.
    void prepareDistanceQuery(const ompl::base::State *query, DistanceQuery &out) const;
    /// \brief True only if distance(query, state) > bound for certain, decided without distance():
    /// a search skips such a state. False says nothing.
    bool distanceExceeds(const DistanceQuery &query, const ompl::base::State *state, double bound) const;
    /// \brief A certain lower bound on distance(query, state)^2 (WassersteinQuery::
    /// certainLowerBoundSquared; 0 without bounds), computed only as far as needed to exceed
    /// \a bound2.
    double distanceLowerBoundSquared(const DistanceQuery &query, const ompl::base::State *state, double bound2) const;

    /// \brief n: the dimension of the mean (the covariances are not counted as free dimensions).
    unsigned int getDimension() const override { return n_; }
    /// \brief An upper bound on distance() over the bounded space.
    double getMaximumExtent() const override;
    /// \brief Volume of the mean bounds.
    double getMeasure() const override;
    /// \brief Clamps the mean into the bounds.
    void enforceBounds(ompl::base::State *state) const override;
    /// \brief True if the mean is inside the bounds.
    bool satisfiesBounds(const ompl::base::State *state) const override;
    /// \brief Copies every value (belief and miss accounting).
    void copyState(ompl::base::State *destination, const ompl::base::State *source) const override;
    /// \brief valueCount(n) doubles.
    unsigned int getSerializationLength() const override;
    /// \brief Writes the values as raw doubles.
    void serialize(void *serialization, const ompl::base::State *state) const override;
    /// \brief Reads the values written by serialize().
    void deserialize(ompl::base::State *state, const void *serialization) const override;
    /// \brief The metric's distance between two beliefs.
    double distance(const ompl::base::State *state1, const ompl::base::State *state2) const override;
    /// \brief True if every value is within 1e-12 (absolute).
    bool equalStates(const ompl::base::State *state1, const ompl::base::State *state2) const override;
    /// \brief Linear interpolation of every value (convex combinations of covariances stay SPD).
    void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                     ompl::base::State *state) const override;
    /// \brief A BeliefStateSampler with the current covariance sampling options.
    ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
    /// \brief A zero mean with Sigma = I, Lambda = 0, no miss charge.
    ompl::base::State *allocState() const override;
    /// \brief Frees a state from allocState().
    void freeState(ompl::base::State *state) const override;
    /// \brief Address of value i (the mean, then packed Sigma, then packed Lambda: i below
    /// beliefValueCount(n); nullptr for the miss accounting and beyond).
    double *getValueAddressAtIndex(ompl::base::State *state, unsigned int index) const override;
    /// \brief Prints mean, Sigma and Lambda.
    void printState(const ompl::base::State *state, std::ostream &out) const override;
    /// \brief Prints the space's settings.
    void printSettings(std::ostream &out) const override;
    /// \brief Registers the projection onto the workspace position (for EST, KPIECE1, PDST).
    void registerProjections() override;
    /// \brief Checks that bounds and sampling options are set and consistent.
    void setup() override;

private:
    /// \throws std::invalid_argument unless rows = cols = n.
    static void checkSquare(Eigen::Index rows, Eigen::Index cols, unsigned n);

    unsigned n_;
    unsigned d_;
    BeliefMetricPtr metric_;
    ompl::base::RealVectorBounds bounds_;
    CovarianceSamplingOptions sampling_;
    bool fastW2x2_{false};  // W2 with n = 2: distance() inlines the closed form
    bool boundedW2_{false}; // W2 with n >= 3: distanceExceeds() bounds
};

/// \brief Samples beliefs: means uniform in the bounds (or near/Gaussian around a mean), covariance
/// Sigma from CovarianceSampler, Lambda = 0 (a sample carries no estimate spread).
class BeliefStateSampler : public ompl::base::StateSampler
{
public:
    /// \brief A sampler for \a space with its current covariance sampling options.
    explicit BeliefStateSampler(const BeliefStateSpace *space);
    /// \brief Uniform mean in the bounds, sampled covariance.
    void sampleUniform(ompl::base::State *state) override;
    /// \brief Mean uniform within \a distance of near's mean (per axis), sampled covariance.
    void sampleUniformNear(ompl::base::State *state, const ompl::base::State *near, double distance) override;
    /// \brief Mean Gaussian around mean's mean with std dev \a stdDev, sampled covariance.
    void sampleGaussian(ompl::base::State *state, const ompl::base::State *mean, double stdDev) override;
    /// \brief Samples only the covariance part of \a state (Sigma sampled, Lambda = 0, no miss charge).
    void sampleCovariance(ompl::base::State *state);

private:
    const BeliefStateSpace *belief_;
    CovarianceSampler covariance_;
};
} // namespace gbt::belief
