#include "gbt/belief/BeliefStateSpace.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <ompl/base/ProjectionEvaluator.h>
#include <stdexcept>

namespace gbt::belief
{
namespace
{
/// Projection of a belief onto the workspace position of its mean.
class WorkspaceProjection : public ompl::base::ProjectionEvaluator
{
public:
    explicit WorkspaceProjection(const BeliefStateSpace *space) : ompl::base::ProjectionEvaluator(space), space_(space)
    {
    }
    unsigned int getDimension() const override { return space_->workspaceDim(); }
    void defaultCellSizes() override
    {
        const auto &b = space_->getBounds();
        cellSizes_.resize(space_->workspaceDim());
        for (unsigned i = 0; i < space_->workspaceDim(); ++i)
            cellSizes_[i] = (b.high[i] - b.low[i]) / 20.0;
    }
    void project(const ompl::base::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override
    {
        const double *m = state->as<BeliefStateSpace::StateType>()->mean();
        for (unsigned i = 0; i < space_->workspaceDim(); ++i)
            projection[i] = m[i];
    }

private:
    const BeliefStateSpace *space_;
};
} // namespace

BeliefStateSpace::BeliefStateSpace(unsigned n, unsigned workspaceDim, BeliefMetricPtr metric)
  : n_(n), d_(workspaceDim), metric_(std::move(metric)), bounds_(n)
{
    if (n == 0 || n > kMaxStateDim)
        throw std::invalid_argument("BeliefStateSpace: state dimension must be in [1, " + std::to_string(kMaxStateDim) +
                                    "]");
    if (workspaceDim == 0 || workspaceDim > n)
        throw std::invalid_argument("BeliefStateSpace: workspace dimension must be in [1, n]");
    if (!metric_)
        throw std::invalid_argument("BeliefStateSpace: no metric");
    fastW2x2_ = n_ == 2 && dynamic_cast<const WassersteinMetric *>(metric_.get()) != nullptr;
    boundedW2_ = n_ >= 3 && dynamic_cast<const WassersteinMetric *>(metric_.get()) != nullptr;
    setName("Belief" + std::to_string(n) + getName());
    type_ = ompl::base::STATE_SPACE_UNKNOWN;
    sampling_.lambdaMax = Eigen::VectorXd::Ones(n);
    sampling_.lambdaLow = Eigen::VectorXd::Constant(n, 0.5);
}

void BeliefStateSpace::setBounds(const ompl::base::RealVectorBounds &bounds)
{
    if (bounds.low.size() != n_ || bounds.high.size() != n_)
        throw std::invalid_argument("BeliefStateSpace: bounds must have one pair per state dimension");
    bounds.check();
    bounds_ = bounds;
}

void BeliefStateSpace::setMetric(BeliefMetricPtr metric)
{
    if (!metric)
        throw std::invalid_argument("BeliefStateSpace: no metric");
    metric_ = std::move(metric);
    fastW2x2_ = n_ == 2 && dynamic_cast<const WassersteinMetric *>(metric_.get()) != nullptr;
    boundedW2_ = n_ >= 3 && dynamic_cast<const WassersteinMetric *>(metric_.get()) != nullptr;
}

void BeliefStateSpace::setCovarianceSampling(const CovarianceSamplingOptions &options)
{
    if (options.lambdaMax.size() != n_)
        throw std::invalid_argument("BeliefStateSpace: lambda_max must have one value per state dimension");
    CovarianceSampler check(options); // validates
    sampling_ = options;
}

void BeliefStateSpace::checkSquare(Eigen::Index rows, Eigen::Index cols, unsigned n)
{
    const auto size = static_cast<Eigen::Index>(n);
    if (rows != size || cols != size)
        throw std::invalid_argument("BeliefStateSpace: a covariance must be " + std::to_string(n) + "x" +
                                    std::to_string(n) + ", not " + std::to_string(rows) + "x" + std::to_string(cols));
}

void BeliefStateSpace::key(const ompl::base::State *state, double *k) const
{
    double P[kMaxStateDim * kMaxStateDim];
    totalCovariance(state, P);
    metric_->key(state->as<StateType>()->mean(), P, n_, k);
}

void BeliefStateSpace::prepareDistanceQuery(const ompl::base::State *query, DistanceQuery &out) const
{
    out.bounded = boundedW2_;
    if (!boundedW2_)
        return;
    double P[kMaxStateDim * kMaxStateDim];
    totalCovariance(query, P);
    out.w2.prepare(query->as<StateType>()->mean(), P, n_);
}

bool BeliefStateSpace::distanceExceeds(const DistanceQuery &query, const ompl::base::State *state, double bound) const
{
    if (!query.bounded)
        return false;
    double P[kMaxStateDim * kMaxStateDim];
    totalCovariance(state, P);
    return query.w2.exceeds(state->as<StateType>()->mean(), P, bound);
}

double BeliefStateSpace::distanceLowerBoundSquared(const DistanceQuery &query, const ompl::base::State *state,
                                                   double bound2) const
{
    if (!query.bounded)
        return 0.0;
    double P[kMaxStateDim * kMaxStateDim];
    totalCovariance(state, P);
    return query.w2.certainLowerBoundSquared(state->as<StateType>()->mean(), P, bound2);
}

double BeliefStateSpace::getMaximumExtent() const
{
    // W2^2 <= |mu1 - mu2|^2 + tr P1 + tr P2; samples have tr P <= sum(lambda_max).
    double e = 0.0;
    for (unsigned i = 0; i < n_; ++i)
        e += (bounds_.high[i] - bounds_.low[i]) * (bounds_.high[i] - bounds_.low[i]);
    if (metric_->name() == "wasserstein")
        e += 2.0 * sampling_.lambdaMax.sum();
    return std::sqrt(e);
}

double BeliefStateSpace::getMeasure() const
{
    return bounds_.getVolume();
}

void BeliefStateSpace::enforceBounds(ompl::base::State *state) const
{
    double *m = state->as<StateType>()->mean();
    for (unsigned i = 0; i < n_; ++i)
        m[i] = std::clamp(m[i], bounds_.low[i], bounds_.high[i]);
}

bool BeliefStateSpace::satisfiesBounds(const ompl::base::State *state) const
{
    const double *m = state->as<StateType>()->mean();
    for (unsigned i = 0; i < n_; ++i)
        if (!(m[i] >= bounds_.low[i] && m[i] <= bounds_.high[i]))
            return false;
    return true;
}

void BeliefStateSpace::copyState(ompl::base::State *destination, const ompl::base::State *source) const
{
    std::memcpy(destination->as<StateType>()->values, source->as<StateType>()->values, valueCount(n_) * sizeof(double));
}

unsigned int BeliefStateSpace::getSerializationLength() const
{
    return valueCount(n_) * sizeof(double);
}

void BeliefStateSpace::serialize(void *serialization, const ompl::base::State *state) const
{
    std::memcpy(serialization, state->as<StateType>()->values, getSerializationLength());
}

void BeliefStateSpace::deserialize(ompl::base::State *state, const void *serialization) const
{
    std::memcpy(state->as<StateType>()->values, serialization, getSerializationLength());
}

double BeliefStateSpace::distance(const ompl::base::State *state1, const ompl::base::State *state2) const
{
    const auto *a = state1->as<StateType>();
    const auto *b = state2->as<StateType>();
    if (fastW2x2_)
    {
        // The planners' hot path: W2 for n = 2 inline, the same closed form as
        // WassersteinMetric::traceSqrtProduct (tr M + 2 sqrt(det M) for M = P1 P2).
        const double *x = a->values, *y = b->values;
        constexpr unsigned s0 = sigmaOffset(2) + packedSymmetricIndex(0, 0),
                           l0 = lambdaOffset(2) + packedSymmetricIndex(0, 0);
        constexpr unsigned s1 = sigmaOffset(2) + packedSymmetricIndex(0, 1),
                           l1 = lambdaOffset(2) + packedSymmetricIndex(0, 1);
        constexpr unsigned s3 = sigmaOffset(2) + packedSymmetricIndex(1, 1),
                           l3 = lambdaOffset(2) + packedSymmetricIndex(1, 1);
        const double p0 = x[s0] + x[l0], p1 = x[s1] + x[l1], p3 = x[s3] + x[l3];
        const double q0 = y[s0] + y[l0], q1 = y[s1] + y[l1], q3 = y[s3] + y[l3];
        const double dx = x[0] - y[0], dy = x[1] - y[1];
        const double tr = p0 * q0 + 2.0 * p1 * q1 + p3 * q3;
        const double det = (p0 * p3 - p1 * p1) * (q0 * q3 - q1 * q1);
        const double cross = std::sqrt(std::max(0.0, tr + 2.0 * std::sqrt(std::max(0.0, det))));
        return std::sqrt(std::max(0.0, dx * dx + dy * dy + p0 + p3 + q0 + q3 - 2.0 * cross));
    }
    // Identical beliefs are at distance 0 exactly (the eigen-solver paths leave ~1e-7 of
    // round-off, which OMPL planners that match states by distance, such as PDST, trip over).
    if (std::memcmp(a->values, b->values, beliefValueCount(n_) * sizeof(double)) == 0)
        return 0.0;
    double P1[kMaxStateDim * kMaxStateDim], P2[kMaxStateDim * kMaxStateDim];
    totalCovariance(a->values, n_, P1);
    totalCovariance(b->values, n_, P2);
    return metric_->distance(a->mean(), P1, b->mean(), P2, n_);
}

bool BeliefStateSpace::equalStates(const ompl::base::State *state1, const ompl::base::State *state2) const
{
    const double *a = state1->as<StateType>()->values, *b = state2->as<StateType>()->values;
    for (unsigned i = 0; i < valueCount(n_); ++i)
        if (std::abs(a[i] - b[i]) > 1e-12)
            return false;
    return true;
}

void BeliefStateSpace::interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                                   ompl::base::State *state) const
{
    const double *a = from->as<StateType>()->values, *b = to->as<StateType>()->values;
    double *r = state->as<StateType>()->values;
    for (unsigned i = 0; i < valueCount(n_); ++i)
        r[i] = a[i] + t * (b[i] - a[i]);
}

ompl::base::StateSamplerPtr BeliefStateSpace::allocDefaultStateSampler() const
{
    return std::make_shared<BeliefStateSampler>(this);
}

ompl::base::State *BeliefStateSpace::allocState() const
{
    // One block: the state object, then its values (one allocation and one cache line fewer).
    static_assert(sizeof(StateType) % alignof(double) == 0, "the values follow the state object aligned");
    void *block = ::operator new(sizeof(StateType) + valueCount(n_) * sizeof(double));
    auto *s = new (block) StateType();
    s->values = static_cast<double *>(static_cast<void *>(static_cast<char *>(block) + sizeof(StateType)));
    std::uninitialized_fill_n(s->values, valueCount(n_), 0.0);
    for (unsigned i = 0; i < n_; ++i)
        s->sigmaPacked(n_)[packedSymmetricIndex(i, i)] = 1.0;
    return s;
}

void BeliefStateSpace::freeState(ompl::base::State *state) const
{
    auto *s = state->as<StateType>();
    s->~StateType();
    ::operator delete(static_cast<void *>(s));
}

double *BeliefStateSpace::getValueAddressAtIndex(ompl::base::State *state, unsigned int index) const
{
    return index < beliefValueCount(n_) ? state->as<StateType>()->values + index : nullptr;
}

void BeliefStateSpace::printState(const ompl::base::State *state, std::ostream &out) const
{
    const auto *s = state->as<StateType>();
    const Eigen::Map<const Eigen::VectorXd> m(s->mean(), n_);
    out << "belief mean [" << m.transpose() << "]\nSigma\n" << s->sigma(n_) << "\nLambda\n" << s->lambda(n_) << '\n';
}

void BeliefStateSpace::printSettings(std::ostream &out) const
{
    out << "Belief state space '" << getName() << "' n=" << n_ << " d=" << d_ << " metric=" << metric_->name()
        << " lambda_max=[" << sampling_.lambdaMax.transpose() << "] p_bias=" << sampling_.pBias << '\n';
}

void BeliefStateSpace::registerProjections()
{
    registerDefaultProjection(std::make_shared<WorkspaceProjection>(this));
}

void BeliefStateSpace::setup()
{
    bounds_.check();
    ompl::base::StateSpace::setup();
}

BeliefStateSampler::BeliefStateSampler(const BeliefStateSpace *space)
  : ompl::base::StateSampler(space), belief_(space), covariance_(space->getCovarianceSampling())
{
}

void BeliefStateSampler::sampleCovariance(ompl::base::State *state)
{
    const unsigned n = belief_->stateDim();
    auto *s = state->as<BeliefStateSpace::StateType>();
    double P[kMaxStateDim * kMaxStateDim];
    covariance_.sample(rng_, P); // symmetric: packing keeps every value
    packSymmetric(Eigen::Map<const Eigen::MatrixXd>(P, n, n), s->sigmaPacked(n));
    std::fill_n(s->lambdaPacked(n), packedSymmetricCount(n), 0.0);
    s->missCharge(n) = 0.0;
    s->missHere(n) = 0.0;
}

void BeliefStateSampler::sampleUniform(ompl::base::State *state)
{
    const auto &b = belief_->getBounds();
    double *m = state->as<BeliefStateSpace::StateType>()->mean();
    for (unsigned i = 0; i < belief_->stateDim(); ++i)
        m[i] = rng_.uniformReal(b.low[i], b.high[i]);
    sampleCovariance(state);
}

void BeliefStateSampler::sampleUniformNear(ompl::base::State *state, const ompl::base::State *near, double distance)
{
    const auto &b = belief_->getBounds();
    double *m = state->as<BeliefStateSpace::StateType>()->mean();
    const double *c = near->as<BeliefStateSpace::StateType>()->mean();
    for (unsigned i = 0; i < belief_->stateDim(); ++i)
        m[i] = rng_.uniformReal(std::max(b.low[i], c[i] - distance), std::min(b.high[i], c[i] + distance));
    sampleCovariance(state);
}

void BeliefStateSampler::sampleGaussian(ompl::base::State *state, const ompl::base::State *mean, double stdDev)
{
    const auto &b = belief_->getBounds();
    double *m = state->as<BeliefStateSpace::StateType>()->mean();
    const double *c = mean->as<BeliefStateSpace::StateType>()->mean();
    for (unsigned i = 0; i < belief_->stateDim(); ++i)
        m[i] = std::clamp(rng_.gaussian(c[i], stdDev), b.low[i], b.high[i]);
    sampleCovariance(state);
}
} // namespace gbt::belief
