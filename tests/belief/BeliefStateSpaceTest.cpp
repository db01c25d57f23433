/// \file BeliefStateSpaceTest.cpp
/// \brief Tests of the belief state space (layout, copy, serialization, bounds, interpolation,
/// distance on Sigma + Lambda, projection), the covariance sampler (eigenvalue ranges, bias,
/// Haar-uniform rotations with negative controls) and exact nearest-neighbour search with
/// OMPL's GNAT under the belief metrics.
#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/belief/BeliefMetric.h"
#include "gbt/belief/CovarianceSampler.h"

#include <gtest/gtest.h>

#include "support/Random.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
namespace ob = ompl::base;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using gbt::belief::BeliefStateSampler;
using gbt::belief::BeliefStateSpace;
using gbt::belief::CovarianceSampler;
using gbt::belief::CovarianceSamplingOptions;
using gbt::belief::EuclideanMetric;
using gbt::belief::makeMetric;
using gbt::belief::WassersteinMetric;
using StateType = BeliefStateSpace::StateType;

constexpr double kPi = 3.14159265358979323846;

/// \brief A space of n-dimensional beliefs with mean bounds [-1 - i, 2 + i] on axis i.
std::shared_ptr<BeliefStateSpace> makeSpace(unsigned n, unsigned d, const std::string &metric = "wasserstein")
{
    auto space = std::make_shared<BeliefStateSpace>(n, d, makeMetric(metric));
    ob::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < n; ++i)
    {
        bounds.setLow(i, -1.0 - i);
        bounds.setHigh(i, 2.0 + i);
    }
    space->setBounds(bounds);
    return space;
}

MatrixXd randomSpd(std::mt19937 &gen, unsigned n, double lo = 0.05, double hi = 2.0)
{
    return gbt::test::randomSpdUniform(gen, n, lo, hi);
}

/// \brief Fills a belief with a random mean (inside the bounds of makeSpace), Sigma and Lambda.
void randomBelief(std::mt19937 &gen, unsigned n, ob::State *state)
{
    auto *s = state->as<StateType>();
    std::uniform_real_distribution<double> u(-1.0, 2.0);
    for (unsigned i = 0; i < n; ++i)
        s->mean()[i] = u(gen);
    s->setSigma(n, randomSpd(gen, n));
    s->setLambda(n, randomSpd(gen, n, 0.01, 0.5));
}

MatrixXd sigmaOf(const ob::State *state, unsigned n)
{
    return state->as<StateType>()->sigma(n);
}

MatrixXd lambdaOf(const ob::State *state, unsigned n)
{
    return state->as<StateType>()->lambda(n);
}

void setSigmaOf(ob::State *state, unsigned n, const MatrixXd &S)
{
    state->as<StateType>()->setSigma(n, S);
}

void setLambdaOf(ob::State *state, unsigned n, const MatrixXd &L)
{
    state->as<StateType>()->setLambda(n, L);
}

Eigen::Map<VectorXd> meanOf(ob::State *state, unsigned n)
{
    return Eigen::Map<VectorXd>(state->as<StateType>()->mean(), n);
}

/// \brief RAII for states of a space.
struct StateHolder
{
    std::shared_ptr<BeliefStateSpace> space;
    ob::State *state;
    explicit StateHolder(std::shared_ptr<BeliefStateSpace> s) : space(std::move(s)), state(space->allocState()) {}
    ~StateHolder() { space->freeState(state); }
    StateHolder(const StateHolder &) = delete;
    StateHolder &operator=(const StateHolder &) = delete;
};

/// \brief Sorted eigenvalues of a symmetric matrix.
VectorXd sortedEigenvalues(const MatrixXd &P)
{
    return Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues();
}

VectorXd sorted(VectorXd v)
{
    std::sort(v.data(), v.data() + v.size());
    return v;
}

/// \brief A BeliefStateSampler with a fixed seed (the OMPL default seeds each sampler randomly).
class SeededBeliefSampler : public BeliefStateSampler
{
public:
    SeededBeliefSampler(const BeliefStateSpace *space, std::uint_fast32_t seed) : BeliefStateSampler(space)
    {
        rng_.setLocalSeed(seed);
    }
};

// ------------------------------------------------------------------------------------------------
// Statistics helpers. Every statistical test below uses a fixed seed, so it is deterministic; its
// threshold is the quantile of the test statistic under the correct distribution at the stated
// significance, so a correct implementation would fail it with that probability for a random seed.

/// \brief One-sample Kolmogorov-Smirnov statistic D_n of \a x against the continuous CDF \a F.
double ksStatistic(std::vector<double> x, const std::function<double(double)> &F)
{
    std::sort(x.begin(), x.end());
    const double n = static_cast<double>(x.size());
    double D = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
        const double f = F(x[i]);
        D = std::max({D, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
    }
    return D;
}

/// \brief Critical value of D_n at significance 0.001: the Kolmogorov distribution gives
/// P(sqrt(n) D_n > c) -> 2 sum_k (-1)^(k-1) exp(-2 k^2 c^2) ~ 2 exp(-2 c^2), so
/// c = sqrt(-ln(0.001 / 2) / 2) = 1.9495 (asymptotic; n >= 5000 here).
double ksCritical(std::size_t n)
{
    return std::sqrt(-0.5 * std::log(0.001 / 2.0)) / std::sqrt(static_cast<double>(n));
}

/// \brief Half-width of a two-sided 4-sigma interval (false-alarm probability 6.3e-5 under the
/// normal approximation) for the mean of \a n samples of variance \a variance.
double fourSigma(double variance, std::size_t n)
{
    return 4.0 * std::sqrt(variance / static_cast<double>(n));
}

/// \brief Q of the Householder QR of a standard normal matrix WITHOUT the sign correction of
/// diag(R): not Haar (Mezzadri 2007). The negative control for the Haar tests.
MatrixXd unsignedQr(ompl::RNG &rng, unsigned n)
{
    MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = rng.gaussian01();
    return Eigen::HouseholderQR<MatrixXd>(M).householderQ();
}

/// \brief Q of the QR of a matrix with U(-1, 1) entries, with the sign correction: not Haar
/// either (a cube is not rotation invariant). A subtler negative control.
MatrixXd uniformEntriesQr(ompl::RNG &rng, unsigned n)
{
    MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = rng.uniformReal(-1.0, 1.0);
    const Eigen::HouseholderQR<MatrixXd> qr(M);
    MatrixXd O = qr.householderQ();
    for (unsigned j = 0; j < n; ++j)
        if (qr.matrixQR()(j, j) < 0.0)
            O.col(j) = -O.col(j);
    return O;
}

using OrthogonalSampler = std::function<MatrixXd(ompl::RNG &, unsigned)>;

MatrixXd haar(ompl::RNG &rng, unsigned n)
{
    return CovarianceSampler::haarOrthogonal(rng, n);
}

/// \brief Statistics of a sample of 2x2 orthogonal matrices: KS statistics of the first-column
/// angle (uniform on (-pi, pi] for Haar, for either determinant) and the count of det = -1.
struct Haar2dStats
{
    double ksRotation, ksReflection;
    std::size_t rotations, reflections;
};

Haar2dStats haar2dStats(const OrthogonalSampler &sampler, std::uint_fast32_t seed, std::size_t N)
{
    ompl::RNG rng(seed);
    std::vector<double> rot, refl;
    for (std::size_t k = 0; k < N; ++k)
    {
        const MatrixXd O = sampler(rng, 2);
        const double angle = std::atan2(O(1, 0), O(0, 0));
        (O.determinant() > 0.0 ? rot : refl).push_back(angle);
    }
    const auto F = [](double a) { return (a + kPi) / (2.0 * kPi); };
    Haar2dStats s;
    s.rotations = rot.size();
    s.reflections = refl.size();
    s.ksRotation = rot.size() > 0 ? ksStatistic(rot, F) : 1.0;
    s.ksReflection = refl.size() > 0 ? ksStatistic(refl, F) : 1.0;
    return s;
}

/// \brief For n = 3: KS statistic of the rotation angle of det(O) O in SO(3), whose Haar density
/// is (1 - cos theta) / pi on [0, pi] (CDF (theta - sin theta) / pi), and of the z coordinate of
/// the first column (uniform on [-1, 1] for a uniform point on the sphere, Archimedes).
struct Haar3dStats
{
    double ksAngle, ksColumn;
};

Haar3dStats haar3dStats(const OrthogonalSampler &sampler, std::uint_fast32_t seed, std::size_t N)
{
    ompl::RNG rng(seed);
    std::vector<double> theta, z;
    for (std::size_t k = 0; k < N; ++k)
    {
        const MatrixXd O = sampler(rng, 3);
        const MatrixXd R = O.determinant() > 0.0 ? O : MatrixXd(-O);
        theta.push_back(std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)));
        z.push_back(O(2, 0));
    }
    return Haar3dStats{ksStatistic(theta, [](double t) { return (t - std::sin(t)) / kPi; }),
                       ksStatistic(z, [](double v) { return (v + 1.0) / 2.0; })};
}

/// \brief Sample means of tr O and tr(O)^2 over N draws.
std::pair<double, double> traceMoments(const OrthogonalSampler &sampler, std::uint_fast32_t seed, unsigned n,
                                       std::size_t N)
{
    ompl::RNG rng(seed);
    double m1 = 0.0, m2 = 0.0;
    for (std::size_t k = 0; k < N; ++k)
    {
        const double t = sampler(rng, n).trace();
        m1 += t;
        m2 += t * t;
    }
    return {m1 / N, m2 / N};
}

// ------------------------------------------------------------------------------------------------
// BeliefStateSpace.

TEST(BeliefStateSpaceTest, ConstructorValidates)
{
    EXPECT_THROW(BeliefStateSpace(0, 0, makeMetric("w2")), std::invalid_argument);
    EXPECT_THROW(BeliefStateSpace(13, 2, makeMetric("w2")), std::invalid_argument);
    EXPECT_THROW(BeliefStateSpace(4, 0, makeMetric("w2")), std::invalid_argument);
    EXPECT_THROW(BeliefStateSpace(2, 3, makeMetric("w2")), std::invalid_argument);
    EXPECT_THROW(BeliefStateSpace(2, 2, nullptr), std::invalid_argument);
    EXPECT_NO_THROW(BeliefStateSpace(12, 3, makeMetric("w2")));
    BeliefStateSpace space(4, 2, makeMetric("euclidean"));
    EXPECT_EQ(space.stateDim(), 4u);
    EXPECT_EQ(space.workspaceDim(), 2u);
    EXPECT_EQ(space.getDimension(), 4u);
    EXPECT_EQ(space.getMetric()->name(), "euclidean");
    EXPECT_THROW(space.setMetric(nullptr), std::invalid_argument);
    EXPECT_THROW(space.setBounds(ob::RealVectorBounds(3)), std::invalid_argument);
}

TEST(BeliefStateSpaceTest, AllocatedStateIsZeroMeanIdentitySigmaZeroLambda)
{
    for (unsigned n : {1u, 2u, 3u, 4u, 6u, 12u})
    {
        auto space = makeSpace(n, std::min(n, 2u));
        StateHolder h(space);
        EXPECT_EQ(meanOf(h.state, n), VectorXd::Zero(n)) << "n=" << n;
        EXPECT_EQ(sigmaOf(h.state, n), MatrixXd::Identity(n, n)) << "n=" << n;
        EXPECT_EQ(lambdaOf(h.state, n), MatrixXd::Zero(n, n)) << "n=" << n;
        // Layout: mean, then Sigma packed, then Lambda packed, contiguous.
        auto *s = h.state->as<StateType>();
        EXPECT_EQ(s->mean(), s->values);
        EXPECT_EQ(s->sigmaPacked(n), s->values + n);
        EXPECT_EQ(s->lambdaPacked(n), s->values + n + n * (n + 1) / 2);
        EXPECT_EQ(BeliefStateSpace::valueCount(n), n + n * (n + 1) + 2);
    }
}

TEST(BeliefStateSpaceTest, PackedCovariancesRoundTripExactly)
{
    using gbt::belief::packedSymmetricIndex;
    std::mt19937 gen(120);
    for (unsigned n = 1; n <= gbt::belief::kMaxStateDim; ++n)
    {
        auto space = makeSpace(n, 1);
        StateHolder h(space);
        auto *s = h.state->as<StateType>();
        for (unsigned i = 0; i < n; ++i)
            s->mean()[i] = 0.25 + i;
        s->missCharge(n) = 0.125;
        s->missHere(n) = 0.0625;
        for (int trial = 0; trial < 3; ++trial)
        {
            const MatrixXd S = randomSpd(gen, n, 1e-3, 1e3), L = randomSpd(gen, n, 1e-6, 0.5);
            ASSERT_EQ(S, S.transpose()) << "the inputs are symmetric to the last bit";
            s->setSigma(n, S);
            s->setLambda(n, L);
            EXPECT_EQ(s->sigma(n), S) << "n=" << n;
            EXPECT_EQ(s->lambda(n), L) << "n=" << n;
            EXPECT_EQ(BeliefStateSpace::sigmaOf(s->values, n), S);
            EXPECT_EQ(BeliefStateSpace::lambdaOf(s->values, n), L);
            // Upper triangle column by column, Lambda right after Sigma.
            unsigned k = 0;
            for (unsigned c = 0; c < n; ++c)
                for (unsigned r = 0; r <= c; ++r, ++k)
                {
                    ASSERT_EQ(packedSymmetricIndex(r, c), k);
                    ASSERT_EQ(packedSymmetricIndex(c, r), k);
                    EXPECT_EQ(s->values[n + k], S(r, c));
                    EXPECT_EQ(s->values[n + n * (n + 1) / 2 + k], L(r, c));
                }
            EXPECT_EQ(k, gbt::belief::packedSymmetricCount(n));
            // Sigma + Lambda in both triangles, exactly the sum of the full matrices.
            MatrixXd P(n, n);
            space->totalCovariance(h.state, P.data());
            EXPECT_EQ(P, MatrixXd(S + L)) << "n=" << n;
            // The mean and the miss accounting around the covariances are untouched.
            for (unsigned i = 0; i < n; ++i)
                EXPECT_EQ(s->mean()[i], 0.25 + i);
            EXPECT_EQ(s->missCharge(n), 0.125);
            EXPECT_EQ(s->missHere(n), 0.0625);
        }
        // Fixed-size unpacking (as the propagator's kernels) gives the same matrix.
        if (n == 6)
        {
            Eigen::Matrix<double, 6, 6> F;
            gbt::belief::unpackSymmetric(s->sigmaPacked(n), F);
            EXPECT_EQ(MatrixXd(F), s->sigma(n));
        }
        EXPECT_THROW(s->setSigma(n, MatrixXd::Identity(n + 1, n + 1)), std::invalid_argument);
        EXPECT_THROW(s->setLambda(n, MatrixXd::Zero(n, n + 1)), std::invalid_argument);
    }
}

TEST(BeliefStateSpaceTest, PackingKeepsTheSymmetricPartOfANearlySymmetricMatrix)
{
    // A covariance symmetric only up to round-off (a propagated or a given one) is stored as
    // (S + S^T) / 2, not as one of its triangles; its trace is the packed trace.
    std::mt19937 gen(121);
    const unsigned n = 4;
    auto space = makeSpace(n, 2);
    StateHolder h(space);
    auto *s = h.state->as<StateType>();
    MatrixXd S = randomSpd(gen, n, 0.1, 10.0);
    S(0, 3) += 1e-9;
    S(2, 1) -= 1e-9;
    const MatrixXd half = 0.5 * (S + S.transpose());
    s->setSigma(n, S);
    EXPECT_EQ(s->sigma(n), half);
    EXPECT_NE(s->sigma(n), S);
    EXPECT_DOUBLE_EQ(gbt::belief::packedTrace(s->sigmaPacked(n), n), S.trace());
}

TEST(BeliefStateSpaceTest, CopyAndEqualStates)
{
    std::mt19937 gen(101);
    for (unsigned n : {2u, 3u, 4u, 6u})
    {
        auto space = makeSpace(n, 2);
        StateHolder a(space), b(space);
        randomBelief(gen, n, a.state);
        EXPECT_FALSE(space->equalStates(a.state, b.state));
        space->copyState(b.state, a.state);
        EXPECT_TRUE(space->equalStates(a.state, b.state));
        const auto *va = a.state->as<StateType>()->values, *vb = b.state->as<StateType>()->values;
        EXPECT_TRUE(std::equal(va, va + BeliefStateSpace::valueCount(n), vb)) << "copy is exact, n=" << n;
        EXPECT_NE(va, vb) << "deep copy";
        // The documented tolerance is 1e-12 absolute on every value, including Lambda's last.
        const unsigned last = BeliefStateSpace::beliefValueCount(n) - 1;
        b.state->as<StateType>()->values[last] += 1e-9;
        EXPECT_FALSE(space->equalStates(a.state, b.state));
        b.state->as<StateType>()->values[last] = va[last] + 1e-13;
        EXPECT_TRUE(space->equalStates(a.state, b.state));
        // A difference in Sigma only is a different state.
        space->copyState(b.state, a.state);
        MatrixXd S = sigmaOf(b.state, n);
        S(0, n - 1) += 1e-6;
        S(n - 1, 0) = S(0, n - 1);
        setSigmaOf(b.state, n, S);
        EXPECT_FALSE(space->equalStates(a.state, b.state));
    }
}

TEST(BeliefStateSpaceTest, SerializeRoundTrip)
{
    std::mt19937 gen(102);
    for (unsigned n : {2u, 3u, 4u, 6u})
    {
        auto space = makeSpace(n, 2);
        StateHolder a(space), b(space);
        randomBelief(gen, n, a.state);
        ASSERT_EQ(space->getSerializationLength(), BeliefStateSpace::valueCount(n) * sizeof(double));
        std::vector<unsigned char> buffer(space->getSerializationLength());
        space->serialize(buffer.data(), a.state);
        space->deserialize(b.state, buffer.data());
        const auto *va = a.state->as<StateType>()->values, *vb = b.state->as<StateType>()->values;
        EXPECT_TRUE(std::equal(va, va + BeliefStateSpace::valueCount(n), vb)) << "bit-exact round trip, n=" << n;
        EXPECT_TRUE(space->equalStates(a.state, b.state));
    }
}

TEST(BeliefStateSpaceTest, BoundsApplyToTheMeanOnly)
{
    const unsigned n = 4;
    auto space = makeSpace(n, 2); // bounds [-1 - i, 2 + i]
    StateHolder h(space);
    EXPECT_TRUE(space->satisfiesBounds(h.state));
    // Huge covariance entries do not matter.
    setSigmaOf(h.state, n, 1e6 * sigmaOf(h.state, n));
    setLambdaOf(h.state, n, MatrixXd::Constant(n, n, -1e6));
    EXPECT_TRUE(space->satisfiesBounds(h.state));
    // The bounds are closed.
    meanOf(h.state, n) << 2.0, -2.0, 4.0, -4.0;
    EXPECT_TRUE(space->satisfiesBounds(h.state));
    meanOf(h.state, n)[3] = 5.0 + 1e-12;
    EXPECT_FALSE(space->satisfiesBounds(h.state));
    meanOf(h.state, n)[3] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(space->satisfiesBounds(h.state)) << "NaN is out of bounds";

    meanOf(h.state, n) << -7.0, 0.5, 9.0, -4.5;
    const MatrixXd S = sigmaOf(h.state, n), L = lambdaOf(h.state, n);
    EXPECT_FALSE(space->satisfiesBounds(h.state));
    space->enforceBounds(h.state);
    EXPECT_TRUE(space->satisfiesBounds(h.state));
    EXPECT_EQ(meanOf(h.state, n), (Eigen::Vector4d() << -1.0, 0.5, 4.0, -4.0).finished());
    EXPECT_EQ(sigmaOf(h.state, n), S) << "enforceBounds leaves Sigma alone";
    EXPECT_EQ(lambdaOf(h.state, n), L) << "enforceBounds leaves Lambda alone";
    EXPECT_DOUBLE_EQ(space->getMeasure(), 3.0 * 5.0 * 7.0 * 9.0);
}

TEST(BeliefStateSpaceTest, BlockedStateFailsTheBoundsAndKeepsTheCovariances)
{
    const unsigned n = 4;
    auto space = makeSpace(n, 2);
    StateHolder h(space);
    double *values = h.state->as<BeliefStateSpace::StateType>()->values;
    EXPECT_FALSE(BeliefStateSpace::isBlocked(values, n));
    const MatrixXd S = sigmaOf(h.state, n), L = lambdaOf(h.state, n);
    BeliefStateSpace::markBlocked(values, n);
    EXPECT_TRUE(BeliefStateSpace::isBlocked(values, n));
    EXPECT_FALSE(space->satisfiesBounds(h.state)) << "no bounds check accepts a blocked state";
    EXPECT_EQ(sigmaOf(h.state, n), S);
    EXPECT_EQ(lambdaOf(h.state, n), L);
}

TEST(BeliefStateSpaceTest, InterpolateEndpointsAndMidpoint)
{
    std::mt19937 gen(103);
    for (unsigned n : {2u, 3u, 6u})
    {
        auto space = makeSpace(n, 2);
        StateHolder a(space), b(space), r(space);
        randomBelief(gen, n, a.state);
        randomBelief(gen, n, b.state);
        space->interpolate(a.state, b.state, 0.0, r.state);
        EXPECT_TRUE(space->equalStates(r.state, a.state));
        space->interpolate(a.state, b.state, 1.0, r.state);
        EXPECT_TRUE(space->equalStates(r.state, b.state));
        space->interpolate(a.state, b.state, 0.25, r.state);
        const MatrixXd S = 0.75 * sigmaOf(a.state, n) + 0.25 * sigmaOf(b.state, n);
        EXPECT_LT((sigmaOf(r.state, n) - S).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_LT((meanOf(r.state, n) - 0.75 * meanOf(a.state, n) - 0.25 * meanOf(b.state, n)).cwiseAbs().maxCoeff(),
                  1e-15);
        EXPECT_GT(sortedEigenvalues(sigmaOf(r.state, n))[0], 0.0) << "a convex combination stays SPD";
    }
}

TEST(BeliefStateSpaceTest, ValueAddressAtIndex)
{
    const unsigned n = 3;
    auto space = makeSpace(n, 2);
    StateHolder h(space);
    auto *s = h.state->as<StateType>();
    for (unsigned i = 0; i < n + n * (n + 1); ++i)
        EXPECT_EQ(space->getValueAddressAtIndex(h.state, i), s->values + i);
    // Packed upper triangle column by column: (0,0) (0,1) (1,1) (0,2) (1,2) (2,2) after the mean,
    // for Sigma and then for Lambda. Writing through the addresses shows up in both triangles.
    *space->getValueAddressAtIndex(h.state, n + 4) = 7.0;     // Sigma(1, 2)
    *space->getValueAddressAtIndex(h.state, n + 6 + 3) = 5.0; // Lambda(0, 2)
    EXPECT_EQ(sigmaOf(h.state, n)(1, 2), 7.0);
    EXPECT_EQ(sigmaOf(h.state, n)(2, 1), 7.0);
    EXPECT_EQ(lambdaOf(h.state, n)(0, 2), 5.0);
    EXPECT_EQ(lambdaOf(h.state, n)(2, 0), 5.0);
    EXPECT_EQ(sigmaOf(h.state, n)(1, 1), 1.0);
    EXPECT_EQ(space->getValueAddressAtIndex(h.state, n + n * (n + 1)), nullptr);
    EXPECT_EQ(space->getValueAddressAtIndex(h.state, 1000), nullptr);
}

TEST(BeliefStateSpaceTest, DistanceUsesSigmaPlusLambda)
{
    std::mt19937 gen(104);
    for (unsigned n : {2u, 3u, 4u, 6u})
    {
        auto space = makeSpace(n, 2);
        StateHolder a(space), b(space), c(space);
        randomBelief(gen, n, a.state);
        randomBelief(gen, n, b.state);
        const MatrixXd Pa = sigmaOf(a.state, n) + lambdaOf(a.state, n);
        const MatrixXd Pb = sigmaOf(b.state, n) + lambdaOf(b.state, n);
        MatrixXd P(n, n);
        space->totalCovariance(a.state, P.data());
        EXPECT_EQ(P, Pa);
        const double expected =
            WassersteinMetric().distance(meanOf(a.state, n).data(), Pa.data(), meanOf(b.state, n).data(), Pb.data(), n);
        EXPECT_EQ(space->distance(a.state, b.state), expected) << "n=" << n;
        // Changing Lambda (with Sigma fixed) changes W2.
        space->copyState(c.state, a.state);
        setLambdaOf(c.state, n, 3.0 * lambdaOf(c.state, n));
        const MatrixXd Pc = sigmaOf(a.state, n) + 3.0 * lambdaOf(a.state, n);
        const double expectedC =
            WassersteinMetric().distance(meanOf(a.state, n).data(), Pc.data(), meanOf(b.state, n).data(), Pb.data(), n);
        EXPECT_EQ(space->distance(c.state, b.state), expectedC) << "n=" << n;
        EXPECT_NE(expectedC, expected) << "n=" << n;
        // Same mean, P vs P + 2 Lambda: W2 >= sqrt(tr P + 2 tr Lambda) - sqrt(tr P) (Bures bound),
        // which is > 1e-3 here (tr Lambda >= 0.01 n, tr P <= 2.5 n).
        const double trP = Pa.trace(), trL = lambdaOf(a.state, n).trace();
        EXPECT_GE(space->distance(a.state, c.state), std::sqrt(trP + 2.0 * trL) - std::sqrt(trP) - 1e-9);
        EXPECT_GT(space->distance(a.state, c.state), 1e-3);
        // Moving covariance between Sigma and Lambda (same sum) does not change it.
        space->copyState(c.state, a.state);
        const MatrixXd shift = 0.5 * lambdaOf(a.state, n);
        setSigmaOf(c.state, n, sigmaOf(c.state, n) + shift);
        setLambdaOf(c.state, n, lambdaOf(c.state, n) - shift);
        EXPECT_NEAR(space->distance(c.state, b.state), expected, 1e-12 * expected);
        // The Euclidean metric ignores both.
        space->setMetric(makeMetric("euclidean"));
        EXPECT_NEAR(space->distance(c.state, b.state), (meanOf(a.state, n) - meanOf(b.state, n)).norm(), 1e-14);
    }
}

TEST(BeliefStateSpaceTest, DefaultProjectionIsTheWorkspacePosition)
{
    std::mt19937 gen(105);
    for (const auto &[n, d] : std::vector<std::pair<unsigned, unsigned>>{{4, 2}, {2, 2}, {6, 3}, {3, 2}})
    {
        auto space = makeSpace(n, d);
        space->setup();
        ASSERT_TRUE(space->hasDefaultProjection()) << "n=" << n;
        const auto proj = space->getDefaultProjection();
        ASSERT_EQ(proj->getDimension(), d) << "n=" << n;
        StateHolder h(space);
        randomBelief(gen, n, h.state);
        Eigen::VectorXd x(d);
        proj->project(h.state, x);
        EXPECT_EQ(x, meanOf(h.state, n).head(d)) << "n=" << n;
        // Cell sizes cover the position bounds (20 cells per axis).
        ASSERT_EQ(proj->getCellSizes().size(), d);
        for (unsigned i = 0; i < d; ++i)
            EXPECT_NEAR(proj->getCellSizes()[i], (3.0 + 2.0 * i) / 20.0, 1e-12);
    }
}

TEST(BeliefStateSpaceTest, MaximumExtentBoundsDistancesOfSamples)
{
    for (const std::string metric : {"wasserstein", "euclidean"})
    {
        const unsigned n = 3;
        auto space = makeSpace(n, 2, metric);
        CovarianceSamplingOptions o;
        o.lambdaMax = (Eigen::Vector3d() << 0.5, 2.0, 7.0).finished();
        o.lambdaLow = VectorXd::Constant(n, 0.1);
        o.pBias = 0.2;
        space->setCovarianceSampling(o);
        space->setup();
        SeededBeliefSampler sampler(space.get(), 7);
        StateHolder a(space), b(space);
        const double extent = space->getMaximumExtent();
        double worst = 0.0;
        for (int k = 0; k < 2000; ++k)
        {
            sampler.sampleUniform(a.state);
            sampler.sampleUniform(b.state);
            worst = std::max(worst, space->distance(a.state, b.state));
        }
        EXPECT_LE(worst, extent) << metric;
        EXPECT_GT(worst, 0.3 * extent) << metric << ": the bound is not absurdly loose";
    }
}

// ------------------------------------------------------------------------------------------------
// CovarianceSampler.

TEST(CovarianceSamplerTest, OptionsAreValidated)
{
    CovarianceSamplingOptions good;
    good.lambdaMax = VectorXd::Ones(3);
    good.lambdaLow = VectorXd::Constant(3, 0.5);
    EXPECT_NO_THROW(CovarianceSampler{good});
    auto bad = good;
    bad.lambdaMax = VectorXd();
    bad.lambdaLow = VectorXd();
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    bad = good;
    bad.lambdaLow = VectorXd::Ones(2);
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    bad = good;
    bad.lambdaMax[1] = 0.0;
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    bad = good;
    bad.lambdaMax[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    bad = good;
    bad.lambdaMax[1] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    bad = good;
    bad.lambdaLow[0] = -1.0;
    EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument);
    for (double p : {-0.1, 1.1, std::numeric_limits<double>::quiet_NaN()})
    {
        bad = good;
        bad.pBias = p;
        EXPECT_THROW(CovarianceSampler{bad}, std::invalid_argument) << p;
    }
    // The space checks the dimension.
    auto space = makeSpace(4, 2);
    EXPECT_THROW(space->setCovarianceSampling(good), std::invalid_argument);
}

TEST(CovarianceSamplerTest, EigenvaluesLieInZeroToLambdaMax)
{
    for (const VectorXd &lambdaMax : {VectorXd((Eigen::Vector3d() << 0.5, 2.0, 7.0).finished()),
                                      VectorXd((VectorXd(6) << 3.0, 0.1, 1.0, 10.0, 0.5, 2.0).finished()),
                                      VectorXd((Eigen::Vector2d() << 4.0, 0.25).finished())})
    {
        const unsigned n = static_cast<unsigned>(lambdaMax.size());
        CovarianceSamplingOptions o;
        o.lambdaMax = lambdaMax;
        o.lambdaLow = VectorXd::Constant(n, 0.05);
        o.pBias = 0.0;
        const CovarianceSampler sampler(o);
        ompl::RNG rng(201);
        const VectorXd maxSorted = sorted(lambdaMax);
        const double top = lambdaMax.maxCoeff();
        const std::size_t N = 5000;
        double sumTrace = 0.0, sumTrace2 = 0.0;
        VectorXd sumDiag = VectorXd::Zero(n);
        double sumOff = 0.0;
        bool allInRange = true, allSorted = true, allSymmetric = true;
        for (std::size_t k = 0; k < N; ++k)
        {
            MatrixXd P(n, n);
            sampler.sample(rng, P.data());
            allSymmetric = allSymmetric && P == P.transpose();
            const VectorXd ev = sortedEigenvalues(P);
            // Eigenvalues are the sampled lambda_i in (0, lambda_max_i] up to the eigen solver's
            // round-off (a few eps |P|; 1e-12 |P| is a wide margin). Because lambda_i <= lambda_max_i
            // for each i, the k-th smallest eigenvalue is <= the k-th smallest lambda_max.
            allInRange = allInRange && ev[0] > 0.0 && ev[n - 1] <= top * (1.0 + 1e-12);
            allSorted = allSorted && (ev.array() <= maxSorted.array() + 1e-12 * top).all();
            sumTrace += P.trace();
            sumTrace2 += (P * P).trace();
            sumDiag += P.diagonal();
            sumOff += P(0, n - 1);
        }
        EXPECT_TRUE(allSymmetric);
        EXPECT_TRUE(allInRange) << "n=" << n;
        EXPECT_TRUE(allSorted) << "n=" << n;
        // tr P = sum lambda_i with lambda_i ~ U(0, lambda_max_i]: mean sum lambda_max / 2,
        // variance sum lambda_max^2 / 12. tr P^2 = sum lambda_i^2: mean sum lambda_max^2 / 3,
        // variance sum lambda_max^4 (1/5 - 1/9).
        EXPECT_NEAR(sumTrace / N, lambdaMax.sum() / 2.0, fourSigma(lambdaMax.squaredNorm() / 12.0, N));
        EXPECT_NEAR(sumTrace2 / N, lambdaMax.squaredNorm() / 3.0,
                    fourSigma(lambdaMax.array().pow(4).sum() * (1.0 / 5.0 - 1.0 / 9.0), N));
        // A Haar rotation averages E[D] into E[P] = (sum lambda_max / 2n) I. Each P_jj lies in
        // [0, top] and each P_ij in [-top/2, top/2], so by Popoviciu's inequality their variances
        // are at most top^2 / 4.
        for (unsigned j = 0; j < n; ++j)
            EXPECT_NEAR(sumDiag[j] / N, lambdaMax.sum() / (2.0 * n), fourSigma(top * top / 4.0, N)) << "j=" << j;
        EXPECT_NEAR(sumOff / N, 0.0, fourSigma(top * top / 4.0, N));
    }
}

TEST(CovarianceSamplerTest, FullBiasGivesLambdaLowExactly)
{
    const unsigned n = 3;
    CovarianceSamplingOptions o;
    o.lambdaMax = VectorXd::Constant(n, 5.0);
    o.lambdaLow = (Eigen::Vector3d() << 0.3, 0.1, 0.2).finished();
    o.pBias = 1.0;
    const CovarianceSampler sampler(o);
    ompl::RNG rng(202);
    const VectorXd low = sorted(o.lambdaLow);
    double maxOffDiagonal = 0.0;
    for (int k = 0; k < 2000; ++k)
    {
        MatrixXd P(n, n);
        sampler.sample(rng, P.data());
        const VectorXd ev = sortedEigenvalues(P);
        // Round-off of O D O^T and the eigen solver: a few eps |P|.
        ASSERT_LT((ev - low).cwiseAbs().maxCoeff(), 1e-14) << "sample " << k << ": " << ev.transpose();
        maxOffDiagonal = std::max(maxOffDiagonal, P(0, 1));
    }
    // The rotation is still random: the samples are not all diagonal.
    EXPECT_GT(maxOffDiagonal, 0.01);
}

TEST(CovarianceSamplerTest, PartialBiasFractionMatchesBinomial)
{
    const unsigned n = 2;
    CovarianceSamplingOptions o;
    o.lambdaMax = (Eigen::Vector2d() << 1.0, 3.0).finished();
    o.lambdaLow = (Eigen::Vector2d() << 0.2, 0.4).finished();
    o.pBias = 0.3;
    const CovarianceSampler sampler(o);
    ompl::RNG rng(203);
    const std::size_t N = 20000;
    std::size_t low = 0;
    for (std::size_t k = 0; k < N; ++k)
    {
        MatrixXd P(n, n);
        sampler.sample(rng, P.data());
        // A uniform draw matches (0.2, 0.4) to 1e-12 with probability ~1e-24: the test is exact.
        if ((sortedEigenvalues(P) - o.lambdaLow).cwiseAbs().maxCoeff() < 1e-12)
            ++low;
    }
    // low ~ Binomial(N, 0.3): mean 6000, sd sqrt(N p (1 - p)) = 64.8; 4 sd = 259.
    const double sd = std::sqrt(N * 0.3 * 0.7);
    EXPECT_NEAR(static_cast<double>(low), 0.3 * N, 4.0 * sd);
}

TEST(CovarianceSamplerTest, HaarOrthogonalIsOrthogonal)
{
    ompl::RNG rng(204);
    for (unsigned n = 1; n <= 12; ++n)
        for (int k = 0; k < 50; ++k)
        {
            const MatrixXd O = CovarianceSampler::haarOrthogonal(rng, n);
            ASSERT_EQ(O.rows(), n);
            ASSERT_EQ(O.cols(), n);
            EXPECT_LT((O.transpose() * O - MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-13) << "n=" << n;
            EXPECT_NEAR(std::abs(O.determinant()), 1.0, 1e-12);
        }
}

TEST(CovarianceSamplerTest, HaarIn2dHasUniformAngleAndHalfReflections)
{
    // N = 200000 so that the subtle negative control (uniform entries, angle CDF off by at most
    // ~0.011) is detectable: the KS critical value at 0.001 is 1.95 / sqrt(1e5) = 0.0062 per class.
    const std::size_t N = 200000;
    const Haar2dStats s = haar2dStats(haar, 301, N);
    EXPECT_LT(s.ksRotation, ksCritical(s.rotations)) << "rotation angle not uniform";
    EXPECT_LT(s.ksReflection, ksCritical(s.reflections)) << "reflection angle not uniform";
    // det = -1 ~ Binomial(N, 1/2) for Haar on O(2): 4 sd = 4 sqrt(N / 4).
    EXPECT_NEAR(static_cast<double>(s.reflections), N / 2.0, 4.0 * std::sqrt(N / 4.0));

    // Negative controls: the same statistics reject non-Haar samplers.
    const Haar2dStats u = haar2dStats(unsignedQr, 301, N);
    EXPECT_TRUE(u.rotations == 0 || u.reflections == 0 ||
                std::abs(static_cast<double>(u.reflections) - N / 2.0) > 4.0 * std::sqrt(N / 4.0))
        << "unsigned QR: reflections " << u.reflections;
    EXPECT_TRUE(u.ksRotation > ksCritical(std::max<std::size_t>(u.rotations, 1)) ||
                u.ksReflection > ksCritical(std::max<std::size_t>(u.reflections, 1)))
        << "unsigned QR angle KS " << u.ksRotation << ", " << u.ksReflection;
    const Haar2dStats c = haar2dStats(uniformEntriesQr, 301, N);
    EXPECT_GT(c.ksRotation, ksCritical(c.rotations)) << "uniform-entries QR passes the rotation KS test";
    EXPECT_GT(c.ksReflection, ksCritical(c.reflections)) << "uniform-entries QR passes the reflection KS test";
}

TEST(CovarianceSamplerTest, HaarIn3dHasHaarRotationAngle)
{
    const std::size_t N = 20000;
    const Haar3dStats s = haar3dStats(haar, 302, N);
    EXPECT_LT(s.ksAngle, ksCritical(N)) << "rotation angle density is not (1 - cos theta) / pi";
    EXPECT_LT(s.ksColumn, ksCritical(N)) << "first column not uniform on the sphere";
    const Haar3dStats u = haar3dStats(unsignedQr, 302, N);
    EXPECT_TRUE(u.ksAngle > ksCritical(N) || u.ksColumn > ksCritical(N))
        << "unsigned QR passes: " << u.ksAngle << ", " << u.ksColumn;
}

TEST(CovarianceSamplerTest, HaarTraceMoments)
{
    // For Haar O on O(n), E[tr O] = 0 and E[tr(O)^k] is the number of O(n)-invariants in the k-th
    // tensor power of R^n: 1 for k = 2 and 3 for k = 4 (the perfect matchings, independent for
    // n >= 2). So Var(tr O) = 1 and Var(tr(O)^2) = 3 - 1 = 2. For SO(3) alone this is the
    // integral of (1 + 2 cos t)^k (1 - cos t) / pi over [0, pi]: 1, 0, 1, 1, 3 for k = 0..4.
    const std::size_t N = 20000;
    for (unsigned n : {2u, 3u, 4u, 6u})
    {
        const auto [m1, m2] = traceMoments(haar, 303 + n, n, N);
        EXPECT_NEAR(m1, 0.0, fourSigma(1.0, N)) << "n=" << n;
        EXPECT_NEAR(m2, 1.0, fourSigma(2.0, N)) << "n=" << n;
        // Negative control: the unsigned QR fails one of the two moment tests.
        const auto [u1, u2] = traceMoments(unsignedQr, 303 + n, n, N);
        EXPECT_TRUE(std::abs(u1) > fourSigma(1.0, N) || std::abs(u2 - 1.0) > fourSigma(2.0, N))
            << "n=" << n << ": unsigned QR moments " << u1 << ", " << u2;
    }
}

// ------------------------------------------------------------------------------------------------
// BeliefStateSampler.

TEST(BeliefStateSamplerTest, SamplesHaveMeansInBoundsAndZeroLambda)
{
    for (unsigned n : {2u, 4u, 6u})
    {
        auto space = makeSpace(n, 2);
        CovarianceSamplingOptions o;
        o.lambdaMax = VectorXd::LinSpaced(n, 0.5, 3.0);
        o.lambdaLow = VectorXd::Constant(n, 0.1);
        o.pBias = 0.25;
        space->setCovarianceSampling(o);
        space->setup();
        SeededBeliefSampler sampler(space.get(), 400 + n);
        StateHolder s(space), near(space);
        const auto &b = space->getBounds();
        const std::size_t N = 4000;
        VectorXd sumMean = VectorXd::Zero(n);
        bool ok = true;
        for (std::size_t k = 0; k < N; ++k)
        {
            setLambdaOf(s.state, n, MatrixXd::Constant(n, n, 1.0)); // must be overwritten
            sampler.sampleUniform(s.state);
            ok = ok && space->satisfiesBounds(s.state) && lambdaOf(s.state, n).isZero(0.0);
            const VectorXd ev = sortedEigenvalues(sigmaOf(s.state, n));
            ok = ok && ev[0] > 0.0 && ev[n - 1] <= o.lambdaMax.maxCoeff() * (1.0 + 1e-12);
            sumMean += meanOf(s.state, n);
        }
        EXPECT_TRUE(ok) << "n=" << n;
        // Uniform means: E = (lo + hi) / 2, Var = (hi - lo)^2 / 12 per axis.
        for (unsigned i = 0; i < n; ++i)
            EXPECT_NEAR(sumMean[i] / N, 0.5 * (b.low[i] + b.high[i]),
                        fourSigma(std::pow(b.high[i] - b.low[i], 2) / 12.0, N))
                << "axis " << i;

        // Near a state close to the lower corner: within distance per axis and inside the bounds.
        meanOf(near.state, n) = (Eigen::Map<const VectorXd>(b.low.data(), n).array() + 0.1).matrix();
        ok = true;
        for (std::size_t k = 0; k < 1000; ++k)
        {
            sampler.sampleUniformNear(s.state, near.state, 0.5);
            ok = ok && space->satisfiesBounds(s.state) && lambdaOf(s.state, n).isZero(0.0);
            ok = ok && ((meanOf(s.state, n) - meanOf(near.state, n)).cwiseAbs().array() <= 0.5).all();
            sampler.sampleGaussian(s.state, near.state, 2.0);
            ok = ok && space->satisfiesBounds(s.state) && lambdaOf(s.state, n).isZero(0.0);
        }
        EXPECT_TRUE(ok) << "n=" << n;
    }
}

TEST(BeliefStateSamplerTest, SampleCovarianceKeepsTheMean)
{
    const unsigned n = 4;
    auto space = makeSpace(n, 2);
    space->setup();
    SeededBeliefSampler sampler(space.get(), 410);
    StateHolder s(space);
    meanOf(s.state, n) << 0.1, 0.2, 0.3, 0.4;
    setLambdaOf(s.state, n, MatrixXd::Identity(n, n));
    sampler.sampleCovariance(s.state);
    EXPECT_EQ(meanOf(s.state, n), (Eigen::Vector4d() << 0.1, 0.2, 0.3, 0.4).finished());
    EXPECT_TRUE(lambdaOf(s.state, n).isZero(0.0));
    EXPECT_NE(sigmaOf(s.state, n), MatrixXd::Identity(n, n));
}

// ------------------------------------------------------------------------------------------------
// GNAT (which prunes with the triangle inequality) must agree exactly with linear search.

class NearestNeighborsBeliefTest : public ::testing::TestWithParam<std::tuple<unsigned, std::string>>
{
};

TEST_P(NearestNeighborsBeliefTest, GnatMatchesLinearSearch)
{
    const unsigned n = std::get<0>(GetParam());
    const std::string metric = std::get<1>(GetParam());
    auto space = std::make_shared<BeliefStateSpace>(n, 2, makeMetric(metric));
    ob::RealVectorBounds bounds(n);
    bounds.setLow(0.0);
    bounds.setHigh(10.0);
    space->setBounds(bounds);
    CovarianceSamplingOptions sigmaOptions, lambdaOptions;
    sigmaOptions.lambdaMax = VectorXd::Constant(n, 2.0);
    sigmaOptions.lambdaLow = VectorXd::Constant(n, 0.1);
    sigmaOptions.pBias = 0.2;
    lambdaOptions.lambdaMax = VectorXd::Constant(n, 0.5);
    lambdaOptions.lambdaLow = VectorXd::Constant(n, 0.5);
    const CovarianceSampler sigmaSampler(sigmaOptions), lambdaSampler(lambdaOptions);
    ompl::RNG rng(500 + n + (metric == "euclidean" ? 100 : 0));
    const auto randomState = [&]()
    {
        ob::State *s = space->allocState();
        for (unsigned i = 0; i < n; ++i)
            meanOf(s, n)[i] = rng.uniformReal(0.0, 10.0);
        MatrixXd P(n, n);
        sigmaSampler.sample(rng, P.data());
        setSigmaOf(s, n, P);
        lambdaSampler.sample(rng, P.data());
        setLambdaOf(s, n, P);
        return s;
    };

    std::vector<ob::State *> data;
    for (int k = 0; k < 3000; ++k)
        data.push_back(randomState());
    const auto dist = [&](ob::State *const &a, ob::State *const &b) { return space->distance(a, b); };
    ompl::NearestNeighborsGNATNoThreadSafety<ob::State *> gnat;
    ompl::NearestNeighborsLinear<ob::State *> linear;
    gnat.setDistanceFunction(dist);
    linear.setDistanceFunction(dist);
    // Add one by one (the incremental path) and then in bulk for the second half.
    for (int k = 0; k < 1500; ++k)
    {
        gnat.add(data[k]);
        linear.add(data[k]);
    }
    const std::vector<ob::State *> rest(data.begin() + 1500, data.end());
    gnat.add(rest);
    linear.add(rest);
    ASSERT_EQ(gnat.size(), 3000u);

    // Compare as sets; distances recomputed in one argument order (GNAT and linear search call
    // the distance with the arguments swapped, so their own values may differ in the last bits).
    const auto asSet = [](const std::vector<ob::State *> &v) { return std::set<ob::State *>(v.begin(), v.end()); };
    int nearestMismatch = 0, kMismatch = 0, rMismatch = 0;
    std::size_t rTotal = 0;
    for (int q = 0; q < 200; ++q)
    {
        ob::State *query = randomState();
        ob::State *g = gnat.nearest(query), *l = linear.nearest(query);
        if (g != l && space->distance(query, g) != space->distance(query, l))
            ++nearestMismatch;

        std::vector<ob::State *> gk, lk;
        gnat.nearestK(query, 10, gk);
        linear.nearestK(query, 10, lk);
        if (gk.size() != 10 || asSet(gk) != asSet(lk))
            ++kMismatch;

        // Radius halfway between the 20th and 21st true neighbour distances (no boundary ties).
        std::vector<double> all;
        all.reserve(data.size());
        for (ob::State *s : data)
            all.push_back(space->distance(query, s));
        std::nth_element(all.begin(), all.begin() + 20, all.end());
        const double d21 = all[20];
        const double d20 = *std::max_element(all.begin(), all.begin() + 20);
        const double r = 0.5 * (d20 + d21);
        std::vector<ob::State *> gr, lr;
        gnat.nearestR(query, r, gr);
        linear.nearestR(query, r, lr);
        if (gr.size() != 20 || asSet(gr) != asSet(lr))
            ++rMismatch;
        rTotal += lr.size();
        // Sorted output.
        for (std::size_t i = 1; i < gk.size(); ++i)
            EXPECT_LE(space->distance(query, gk[i - 1]), space->distance(query, gk[i]) * (1.0 + 1e-12));
        space->freeState(query);
    }
    EXPECT_EQ(nearestMismatch, 0) << "nearest() differs in " << nearestMismatch << " of 200 queries";
    EXPECT_EQ(kMismatch, 0) << "nearestK(10) differs in " << kMismatch << " of 200 queries";
    EXPECT_EQ(rMismatch, 0) << "nearestR differs in " << rMismatch << " of 200 queries";
    EXPECT_EQ(rTotal, 200u * 20u);
    for (ob::State *s : data)
        space->freeState(s);
}

INSTANTIATE_TEST_SUITE_P(NearestNeighbors, NearestNeighborsBeliefTest,
                         ::testing::Combine(::testing::Values(2u, 3u),
                                            ::testing::Values(std::string("wasserstein"), std::string("euclidean"))),
                         [](const ::testing::TestParamInfo<NearestNeighborsBeliefTest::ParamType> &info)
                         { return std::get<1>(info.param) + "_n" + std::to_string(std::get<0>(info.param)); });
} // namespace
