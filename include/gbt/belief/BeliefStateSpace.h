/// \file BeliefStateSpace.h
/// \brief The OMPL state space of Gaussian beliefs N(x_nominal, Sigma + Lambda) of a linear system.
#pragma once

#include "gbt/belief/BeliefMetric.h"
#include "gbt/belief/CovarianceSampler.h"

#include <Eigen/Core>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorBounds.h>

namespace gbt::belief
{
/// \brief Belief space for an n-dimensional state: each state holds the nominal mean x_nominal
/// (n), the estimation-error covariance Sigma (n x n) and the estimate spread Lambda (n x n),
/// all in the state frame, contiguous and column-major. The first d mean entries are the
/// workspace position (d = workspace dimension). Bounds apply to the mean only.
/// Distances use a BeliefMetric on (mean, Sigma + Lambda).
///
/// After the belief come two numbers of missed-measurement accounting (model::BeliefPropagator):
/// missCharge, a bound on the probability that some measurement the plan counted on at an earlier
/// step of the branch was missed (charged to this step's chance constraint), and missHere, the
/// bound for the measurement counted on at this step itself (charged from the next step on).
/// Both are 0 for samples and fresh states.
class BeliefStateSpace : public ompl::base::StateSpace
{
public:
    /// \brief A belief: mean, Sigma and Lambda in one array of n + 2 n^2 doubles, then the two
    /// miss-accounting numbers (valueCount(n) doubles in all).
    class StateType : public ompl::base::State
    {
    public:
        /// \brief The valueCount(n) values.
        double *values{nullptr};
        /// \brief Nominal mean (n values).
        double *mean() { return values; }
        /// \brief Nominal mean (n values).
        const double *mean() const { return values; }
        /// \brief Sigma, column-major n x n, placed after the mean.
        double *sigma(unsigned n) { return values + n; }
        /// \brief Sigma, column-major n x n, placed after the mean.
        const double *sigma(unsigned n) const { return values + n; }
        /// \brief Lambda, column-major n x n, placed after Sigma.
        double *lambda(unsigned n) { return values + n + n * n; }
        /// \brief Lambda, column-major n x n, placed after Sigma.
        const double *lambda(unsigned n) const { return values + n + n * n; }
        /// \brief Bound on P(a measurement counted on before this step was missed), after Lambda.
        double &missCharge(unsigned n) { return values[beliefValueCount(n)]; }
        /// \brief Bound on P(a measurement counted on before this step was missed), after Lambda.
        double missCharge(unsigned n) const { return values[beliefValueCount(n)]; }
        /// \brief Bound on P(the measurement counted on at this step is missed); 0 if none is.
        double &missHere(unsigned n) { return values[beliefValueCount(n) + 1]; }
        /// \brief Bound on P(the measurement counted on at this step is missed); 0 if none is.
        double missHere(unsigned n) const { return values[beliefValueCount(n) + 1]; }
    };

    /// \brief n + 2 n^2: the values of mean, Sigma and Lambda.
    static constexpr unsigned beliefValueCount(unsigned n) { return n + 2 * n * n; }
    /// \brief beliefValueCount(n) + 2: every value of a state (the miss accounting included).
    static constexpr unsigned valueCount(unsigned n) { return beliefValueCount(n) + 2; }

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

    /// \brief Writes Sigma + Lambda of \a state into P (n x n column-major).
    void totalCovariance(const ompl::base::State *state, double *P) const;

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
    /// \brief Address of value i (mean, then Sigma, then Lambda; nullptr for the miss accounting).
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
