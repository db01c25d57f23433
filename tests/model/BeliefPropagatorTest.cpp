/// \file BeliefPropagatorTest.cpp
/// \brief Tests of Kalman + feedback belief propagation against the equations of docs/math.md section 2
/// written out with dynamic Eigen matrices, for every fixed-size kernel and the dynamic fallback,
/// plus long-run properties (contraction, Riccati fixed point, SPD over 10000 steps), multi-step
/// propagate(), where R is evaluated, and overlapping measurement regions.
#include "gbt/model/BeliefPropagator.h"
#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/model/MeasurementModel.h"

#include <gtest/gtest.h>

#include "support/Random.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
namespace ob = ompl::base;
namespace oc = ompl::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using gbt::belief::BeliefStateSpace;
using gbt::geometry::Region;
using gbt::model::BeliefPropagator;
using gbt::model::LinearSystem;
using gbt::model::MeasurementModel;
using gbt::model::MeasurementRegion;

/// \brief The space information, propagator and spaces assembled as in BeliefProblem.cpp.
struct PropagatorSetup
{
    std::shared_ptr<BeliefStateSpace> space;
    oc::SpaceInformationPtr si;
    std::shared_ptr<BeliefPropagator> propagator;
};

PropagatorSetup makeSetup(const LinearSystem &sys, std::vector<MeasurementRegion> regions = {})
{
    const unsigned n = sys.stateDim(), m = sys.controlDim();
    PropagatorSetup s;
    s.space = std::make_shared<BeliefStateSpace>(n, sys.workspaceDim, gbt::belief::makeMetric("wasserstein"));
    ob::RealVectorBounds bounds(n);
    bounds.setLow(-1000.0);
    bounds.setHigh(1000.0);
    s.space->setBounds(bounds);
    auto cspace = std::make_shared<oc::RealVectorControlSpace>(s.space, m);
    ob::RealVectorBounds cbounds(m);
    cbounds.setLow(-1000.0);
    cbounds.setHigh(1000.0);
    cspace->setBounds(cbounds);
    s.si = std::make_shared<oc::SpaceInformation>(s.space, cspace);
    s.propagator =
        std::make_shared<BeliefPropagator>(s.si, sys, std::make_shared<MeasurementModel>(std::move(regions)));
    s.si->setStatePropagator(s.propagator);
    s.si->setPropagationStepSize(sys.dt);
    s.si->setMinMaxControlDuration(1, 50);
    s.si->setStateValidityChecker([](const ob::State *) { return true; });
    s.si->setup();
    return s;
}

/// \brief A belief in plain Eigen types.
struct Belief
{
    VectorXd x;
    MatrixXd S, L;
};

/// \brief Packs a belief into the BeliefStateSpace layout (mean, Sigma, Lambda; the covariances packed).
std::vector<double> pack(const Belief &b)
{
    const auto n = static_cast<unsigned>(b.x.size());
    std::vector<double> v(BeliefStateSpace::beliefValueCount(n));
    Eigen::Map<VectorXd>(v.data(), n) = b.x;
    BeliefStateSpace::setSigma(v.data(), n, b.S);
    BeliefStateSpace::setLambda(v.data(), n, b.L);
    return v;
}

Belief unpack(const std::vector<double> &v, unsigned n)
{
    return Belief{Eigen::Map<const VectorXd>(v.data(), n), BeliefStateSpace::sigmaOf(v.data(), n),
                  BeliefStateSpace::lambdaOf(v.data(), n)};
}

/// \brief The equations of docs/math.md section 2, written out directly (no Joseph form, no symmetrisation):
///     Sigma- = A Sigma A^T + Q
///     L      = Sigma- C^T (C Sigma- C^T + R)^-1        (L = 0 where R == nullptr)
///     Sigma+ = (I - L C) Sigma-
///     Lambda+ = (A - B K) Lambda (A - B K)^T + L C Sigma-
///     x+     = A x + B u
Belief referenceStep(const LinearSystem &sys, const Belief &b, const VectorXd &u, const MatrixXd *R)
{
    const MatrixXd &A = sys.A, &B = sys.B, &C = sys.C, &Q = sys.Q, &K = sys.K;
    const Eigen::Index n = A.rows();
    Belief r;
    r.x = A * b.x + B * u;
    const MatrixXd Sm = A * b.S * A.transpose() + Q;
    const MatrixXd F = A - B * K;
    if (R == nullptr)
    {
        r.S = Sm;
        r.L = F * b.L * F.transpose();
    }
    else
    {
        const MatrixXd gain = Sm * C.transpose() * (C * Sm * C.transpose() + *R).inverse();
        r.S = (MatrixXd::Identity(n, n) - gain * C) * Sm;
        r.L = F * b.L * F.transpose() + gain * C * Sm;
    }
    return r;
}

/// \brief max |a - b| / max |b| (relative error in the max norm).
double relativeError(const MatrixXd &a, const MatrixXd &b)
{
    return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

MatrixXd randomSpd(std::mt19937 &gen, unsigned n, double lo, double hi)
{
    return gbt::test::randomSpdUniform(gen, n, lo, hi);
}

/// \brief A vector with U(lo, hi) entries (std::mt19937, unlike Eigen's Random() which uses rand()).
VectorXd randomVector(std::mt19937 &gen, Eigen::Index n, double lo, double hi)
{
    std::uniform_real_distribution<double> u(lo, hi);
    VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i)
        v[i] = u(gen);
    return v;
}

MeasurementRegion boxRegion(const VectorXd &lo, const VectorXd &hi, const MatrixXd &R)
{
    return MeasurementRegion{Region::box(lo, hi), R};
}

/// \brief True if M is symmetric and Cholesky succeeds (numerically positive definite).
bool isSpd(const MatrixXd &M)
{
    if (!M.allFinite() || M != M.transpose())
        return false;
    return Eigen::LLT<MatrixXd>(M).info() == Eigen::Success &&
           Eigen::SelfAdjointEigenSolver<MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0.0;
}

/// \brief The systems of the tests, one per step kernel.
LinearSystem singleIntegrator2d(double k = 7.0)
{
    return gbt::model::singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), k * MatrixXd::Identity(2, 2));
}

LinearSystem singleIntegrator3d()
{
    MatrixXd Q(3, 3);
    Q << 0.04, 0.01, 0.0, 0.01, 0.05, -0.005, 0.0, -0.005, 0.03;
    MatrixXd K(3, 3);
    K << 6.0, 0.5, 0.0, 0.5, 5.0, 0.2, 0.0, 0.2, 4.0;
    return gbt::model::singleIntegrator(3, 0.1, Q, K);
}

LinearSystem doubleIntegrator(unsigned d, std::mt19937 &gen)
{
    const MatrixXd Q = randomSpd(gen, 2 * d, 0.001, 0.01);
    MatrixXd W = MatrixXd::Identity(2 * d, 2 * d);
    W.bottomRightCorner(d, d) *= 0.5;
    return gbt::model::doubleIntegrator(d, 0.1, Q, W, 0.1 * MatrixXd::Identity(d, d));
}

/// \brief A generic 3-state linear system with one input and one output (the dynamic kernel).
LinearSystem linear3x1x1()
{
    LinearSystem s;
    s.model = "linear";
    s.dt = 0.1;
    s.workspaceDim = 2;
    s.A.resize(3, 3);
    s.A << 1.0, 0.1, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 0.95;
    s.B.resize(3, 1);
    s.B << 0.0, 0.005, 0.1;
    s.C.resize(1, 3);
    s.C << 1.0, 0.5, 0.0;
    s.Q.resize(3, 3);
    s.Q << 0.01, 0.002, 0.0, 0.002, 0.02, 0.001, 0.0, 0.001, 0.005;
    s.K = gbt::model::dlqr(s.A, s.B, MatrixXd::Identity(3, 3), MatrixXd::Identity(1, 1));
    return s;
}

/// \brief A case for the hand-computed comparison: system, a measurement noise R (p x p) and
/// region containing the new mean, start belief and control.
struct StepCase
{
    std::string name;
    LinearSystem sys;
    MatrixXd R;
};

std::vector<StepCase> stepCases()
{
    std::mt19937 gen(601);
    std::vector<StepCase> cases;
    MatrixXd R2(2, 2);
    R2 << 0.01, 0.003, 0.003, 0.02;
    cases.push_back({"single_integrator_2d", singleIntegrator2d(), R2});
    MatrixXd R3(3, 3);
    R3 << 0.02, 0.004, -0.002, 0.004, 0.01, 0.001, -0.002, 0.001, 0.03;
    cases.push_back({"single_integrator_3d", singleIntegrator3d(), R3});
    cases.push_back({"double_integrator_2d", doubleIntegrator(2, gen), R2});
    cases.push_back({"double_integrator_3d", doubleIntegrator(3, gen), R3});
    cases.push_back({"linear_3x1x1", linear3x1x1(), MatrixXd::Constant(1, 1, 0.05)});
    return cases;
}

// ------------------------------------------------------------------------------------------------

TEST(BeliefPropagatorTest, StepMatchesHandComputedUpdate)
{
    std::mt19937 gen(602);
    for (const StepCase &c : stepCases())
    {
        ASSERT_NO_THROW(c.sys.validate()) << c.name;
        const unsigned n = c.sys.stateDim(), m = c.sys.controlDim(), d = c.sys.workspaceDim;
        // The region covers positions [0, 100]^d; a second, far region must not matter.
        std::vector<MeasurementRegion> regions{
            boxRegion(VectorXd::Zero(d), VectorXd::Constant(d, 100.0), c.R),
            boxRegion(VectorXd::Constant(d, 500.0), VectorXd::Constant(d, 600.0), 1e-6 * c.R)};
        const PropagatorSetup s = makeSetup(c.sys, regions);
        for (int trial = 0; trial < 20; ++trial)
        {
            Belief b{randomVector(gen, n, 49.0, 51.0), randomSpd(gen, n, 0.05, 2.0), randomSpd(gen, n, 0.01, 0.5)};
            const VectorXd u = randomVector(gen, m, -1.0, 1.0);
            for (bool measured : {true, false})
            {
                if (!measured)
                    b.x.head(d).setConstant(300.0); // outside both regions
                const Belief ref = referenceStep(c.sys, b, u, measured ? &c.R : nullptr);
                const std::vector<double> in = pack(b);
                std::vector<double> out(in.size());
                s.propagator->step(in.data(), u.data(), out.data());
                const Belief got = unpack(out, n);
                // Joseph form vs (I - LC) Sigma-, and symmetrisation: equal in exact arithmetic; in
                // floating point they differ by a few eps times the condition numbers involved
                // (below 1e2 here), far below 1e-12.
                EXPECT_LT(relativeError(got.x, ref.x), 1e-14) << c.name;
                EXPECT_LT(relativeError(got.S, ref.S), 1e-12) << c.name << " measured " << measured;
                EXPECT_LT(relativeError(got.L, ref.L), 1e-12) << c.name << " measured " << measured;
                // Aliased in/out gives the same.
                std::vector<double> inout = in;
                s.propagator->step(inout.data(), u.data(), inout.data());
                EXPECT_EQ(inout, out) << c.name;
            }
        }
    }
}

TEST(BeliefPropagatorTest, SingleIntegratorHandValues)
{
    // Sigma = I, Lambda = 0.5 I, q = 0.04, r = 0.01, k dt = 0.7, x = (10, 10), u = (3, -2):
    //   Sigma- = 1.04 I, L = 1.04 / 1.05 I, Sigma+ = (1 - 1.04/1.05) 1.04 I = 0.0104 / 1.05 I,
    //   Lambda+ = 0.3^2 0.5 I + (1.04/1.05) 1.04 I = (0.045 + 1.0816 / 1.05) I, x+ = (10.3, 9.8).
    const LinearSystem sys = singleIntegrator2d();
    const PropagatorSetup s =
        makeSetup(sys, {boxRegion(VectorXd::Zero(2), VectorXd::Constant(2, 50.0), 0.01 * MatrixXd::Identity(2, 2))});
    const Belief b{(Eigen::Vector2d() << 10.0, 10.0).finished(), MatrixXd::Identity(2, 2),
                   0.5 * MatrixXd::Identity(2, 2)};
    const Eigen::Vector2d u(3.0, -2.0);
    const std::vector<double> in = pack(b);
    std::vector<double> out(in.size());
    s.propagator->step(in.data(), u.data(), out.data());
    const Belief got = unpack(out, 2);
    EXPECT_NEAR(got.x[0], 10.3, 1e-14);
    EXPECT_NEAR(got.x[1], 9.8, 1e-14);
    const double sigma = 0.0104 / 1.05, lambda = 0.045 + 1.0816 / 1.05;
    EXPECT_LT(relativeError(got.S, sigma * MatrixXd::Identity(2, 2)), 1e-13);
    EXPECT_LT(relativeError(got.L, lambda * MatrixXd::Identity(2, 2)), 1e-14);
}

TEST(BeliefPropagatorTest, WithoutMeasurementLambdaContractsAndSigmaGrowsByQ)
{
    std::mt19937 gen(603);
    for (double k : {2.0, 7.0, 15.0}) // k dt = 0.2, 0.7, 1.5 (an oscillating but stable loop)
    {
        const LinearSystem sys = singleIntegrator2d(k);
        const PropagatorSetup s = makeSetup(sys); // no regions at all
        Belief b{Eigen::Vector2d(1.0, 2.0), randomSpd(gen, 2, 0.1, 1.0), randomSpd(gen, 2, 0.1, 1.0)};
        const double f2 = (1.0 - k * sys.dt) * (1.0 - k * sys.dt);
        std::vector<double> v = pack(b);
        const Eigen::Vector2d u(0.5, -0.5);
        for (int step = 1; step <= 50; ++step)
        {
            const Belief before = unpack(v, 2);
            s.propagator->step(v.data(), u.data(), v.data());
            const Belief after = unpack(v, 2);
            // A - BK = (1 - k dt) I exactly: Lambda+ = (1 - k dt)^2 Lambda, and tr too.
            EXPECT_NEAR(after.L.trace(), f2 * before.L.trace(), 1e-14 * before.L.trace()) << "k=" << k;
            EXPECT_LT(relativeError(after.L, f2 * before.L), 1e-14);
            // A = I: Sigma+ = Sigma + Q.
            EXPECT_LT(relativeError(after.S, before.S + sys.Q), 1e-15);
            EXPECT_LT((after.x - before.x - sys.dt * u).cwiseAbs().maxCoeff(), 1e-14);
        }
        const Belief end = unpack(v, 2);
        EXPECT_NEAR(end.L.trace(), std::pow(f2, 50) * b.L.trace(), 1e-12 * std::pow(f2, 50) * b.L.trace());
        EXPECT_LT(relativeError(end.S, b.S + 50.0 * sys.Q), 1e-14);
    }
}

TEST(BeliefPropagatorTest, InsideRegionSigmaShrinksToRiccatiFixedPoint)
{
    // Single integrator, Q = q I, R = r I: per axis the posterior fixed point solves
    // s = (s + q) r / (s + q + r), i.e. s^2 + q s - q r = 0, s = (-q + sqrt(q^2 + 4 q r)) / 2,
    // and Lambda's fixed point is l = (1 - k dt)^2 l + g (s + q) with g = (s + q) / (s + q + r),
    // l = g (s + q) / (1 - (1 - k dt)^2).
    const double q = 0.04, r = 0.01, k = 7.0, dt = 0.1;
    const LinearSystem sys = singleIntegrator2d(k);
    const PropagatorSetup s = makeSetup(
        sys, {boxRegion(VectorXd::Constant(2, -100.0), VectorXd::Constant(2, 100.0), r * MatrixXd::Identity(2, 2))});
    std::mt19937 gen(604);
    Belief b{Eigen::Vector2d(0.0, 0.0), randomSpd(gen, 2, 2.0, 5.0), MatrixXd::Zero(2, 2)};
    std::vector<double> v = pack(b);
    const Eigen::Vector2d u(0.0, 0.0);
    double previous = b.S.trace();
    for (int step = 0; step < 200; ++step)
    {
        s.propagator->step(v.data(), u.data(), v.data());
        const double tr = unpack(v, 2).S.trace();
        // The Riccati map is monotone: from above the fixed point the sequence decreases.
        EXPECT_LE(tr, previous * (1.0 + 1e-15)) << "step " << step;
        previous = tr;
    }
    const double sStar = (-q + std::sqrt(q * q + 4.0 * q * r)) / 2.0;
    const double g = (sStar + q) / (sStar + q + r);
    const double f2 = (1.0 - k * dt) * (1.0 - k * dt);
    const double lStar = g * (sStar + q) / (1.0 - f2);
    const Belief end = unpack(v, 2);
    EXPECT_LT(relativeError(end.S, sStar * MatrixXd::Identity(2, 2)), 1e-12);
    EXPECT_LT(relativeError(end.L, lStar * MatrixXd::Identity(2, 2)), 1e-12);
}

TEST(BeliefPropagatorTest, InsideRegionDoubleIntegratorConvergesToFilterRiccatiSolution)
{
    std::mt19937 gen(605);
    for (unsigned d : {2u, 3u})
    {
        const LinearSystem sys = doubleIntegrator(d, gen);
        const MatrixXd R = randomSpd(gen, d, 0.005, 0.02);
        const PropagatorSetup s =
            makeSetup(sys, {boxRegion(VectorXd::Constant(d, -1e3), VectorXd::Constant(d, 1e3), R)});
        const unsigned n = 2 * d;
        Belief b{VectorXd::Zero(n), randomSpd(gen, n, 1.0, 3.0), randomSpd(gen, n, 0.1, 0.3)};
        std::vector<double> v = pack(b);
        const VectorXd u = VectorXd::Zero(d);
        for (int step = 0; step < 3000; ++step)
            s.propagator->step(v.data(), u.data(), v.data());
        const Belief end = unpack(v, n);
        EXPECT_LT(end.S.trace(), b.S.trace());
        // Fixed point of the filter Riccati recursion: Sigma = (I - L C)(A Sigma A^T + Q).
        const Belief next = referenceStep(sys, end, u, &R);
        EXPECT_LT(relativeError(next.S, end.S), 1e-10) << "d=" << d;
        EXPECT_LT(relativeError(next.L, end.L), 1e-10) << "d=" << d;
    }
}

TEST(BeliefPropagatorTest, StaysSymmetricPositiveDefiniteOver10000Steps)
{
    std::mt19937 gen(606);
    for (const StepCase &c : stepCases())
    {
        const unsigned n = c.sys.stateDim(), m = c.sys.controlDim(), d = c.sys.workspaceDim;
        const PropagatorSetup s = makeSetup(c.sys, {boxRegion(VectorXd::Zero(d), VectorXd::Constant(d, 10.0), c.R)});
        Belief b{VectorXd::Constant(n, 5.0), randomSpd(gen, n, 0.1, 1.0), randomSpd(gen, n, 0.01, 0.1)};
        std::vector<double> v = pack(b);
        const VectorXd u = randomVector(gen, m, -0.1, 0.1);
        int bad = 0, firstBad = -1;
        for (int step = 0; step < 10000; ++step)
        {
            // Alternate every step for the first half, then in blocks of 50 steps in and out, by
            // placing the mean so that the new mean lands inside or outside the region.
            const bool inside = step < 5000 ? (step % 2 == 0) : ((step / 50) % 2 == 0);
            // (Positions and velocities are reset to 5 each step, the first position to 50 when
            // outside, so that the new mean lands inside [0, 10]^d or outside it.)
            std::fill(v.begin(), v.begin() + n, 5.0);
            if (!inside)
                v[0] = 50.0;
            s.propagator->step(v.data(), u.data(), v.data());
            const Belief x = unpack(v, n);
            const double lambdaMin =
                Eigen::SelfAdjointEigenSolver<MatrixXd>(x.L, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
            const bool ok = isSpd(x.S) && isSpd(x.S + x.L) && x.L == x.L.transpose() && x.L.allFinite() &&
                            lambdaMin >= -1e-12 * x.L.cwiseAbs().maxCoeff();
            if (!ok && bad++ == 0)
                firstBad = step;
        }
        EXPECT_EQ(bad, 0) << c.name << ": first non-SPD result at step " << firstBad;
    }
}

TEST(BeliefPropagatorTest, PropagateEqualsRepeatedSteps)
{
    std::mt19937 gen(607);
    for (const StepCase &c : stepCases())
    {
        const unsigned n = c.sys.stateDim(), m = c.sys.controlDim(), d = c.sys.workspaceDim;
        const PropagatorSetup s = makeSetup(c.sys, {boxRegion(VectorXd::Zero(d), VectorXd::Constant(d, 1.0), c.R)});
        ob::State *start = s.si->allocState(), *result = s.si->allocState();
        oc::Control *control = s.si->allocControl();
        auto *sv = start->as<BeliefStateSpace::StateType>();
        // The mean starts inside the region and drifts out during the longer propagations.
        const Belief b{VectorXd::Constant(n, 0.5), randomSpd(gen, n, 0.1, 1.0), randomSpd(gen, n, 0.01, 0.1)};
        const std::vector<double> packed = pack(b);
        std::copy(packed.begin(), packed.end(), sv->values);
        double *u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
        for (unsigned i = 0; i < m; ++i)
            u[i] = 0.3 + 0.1 * i;
        // (duration, expected number of steps): round(duration / dt), at least one.
        for (const auto &[duration, steps] : std::vector<std::pair<double, int>>{
                 {0.1, 1}, {0.5, 5}, {0.7, 7}, {1.7, 17}, {0.24, 2}, {0.26, 3}, {0.03, 1}, {0.0, 1}})
        {
            s.propagator->propagate(start, control, duration, result);
            std::vector<double> v = packed, w(packed.size());
            for (int k = 0; k < steps; ++k)
            {
                s.propagator->step(v.data(), u, w.data());
                v.swap(w);
            }
            const auto *rv = result->as<BeliefStateSpace::StateType>();
            EXPECT_TRUE(std::equal(v.begin(), v.end(), rv->values))
                << c.name << " duration " << duration << " != " << steps << " steps";
        }
        // The start state is not modified.
        EXPECT_TRUE(std::equal(packed.begin(), packed.end(), sv->values));
        // The SpaceInformation's propagation (as the planners call it) agrees too.
        const unsigned steps = s.si->propagateWhileValid(start, control, 4, result);
        EXPECT_EQ(steps, 4u);
        std::vector<double> v = packed;
        for (int k = 0; k < 4; ++k)
            s.propagator->step(v.data(), u, v.data());
        EXPECT_TRUE(std::equal(v.begin(), v.end(), result->as<BeliefStateSpace::StateType>()->values)) << c.name;
        s.si->freeState(start);
        s.si->freeState(result);
        s.si->freeControl(control);
        EXPECT_FALSE(s.propagator->canPropagateBackward());
    }
}

TEST(BeliefPropagatorTest, NoiseIsTakenAtTheNewMean)
{
    const LinearSystem sys = singleIntegrator2d();
    const MatrixXd R = 0.01 * MatrixXd::Identity(2, 2);
    const PropagatorSetup s = makeSetup(sys, {boxRegion(VectorXd::Zero(2), VectorXd::Ones(2), R)});
    std::mt19937 gen(608);
    const MatrixXd S = randomSpd(gen, 2, 0.5, 1.0), L = randomSpd(gen, 2, 0.1, 0.2);
    // Outside -> inside: x = (-0.5, 0.5), u = (10, 0), dt = 0.1: x+ = (0.5, 0.5) is measured.
    {
        const Belief b{Eigen::Vector2d(-0.5, 0.5), S, L};
        const Eigen::Vector2d u(10.0, 0.0);
        std::vector<double> in = pack(b), out(in.size());
        s.propagator->step(in.data(), u.data(), out.data());
        const Belief got = unpack(out, 2), ref = referenceStep(sys, b, u, &R);
        EXPECT_LT(relativeError(got.S, ref.S), 1e-12);
        EXPECT_LT(relativeError(got.L, ref.L), 1e-12);
        EXPECT_LT(got.S.trace(), (S + sys.Q).trace()) << "measured";
    }
    // Inside -> outside: x = (0.5, 0.5), u = (10, 0): x+ = (1.5, 0.5) is not measured.
    {
        const Belief b{Eigen::Vector2d(0.5, 0.5), S, L};
        const Eigen::Vector2d u(10.0, 0.0);
        std::vector<double> in = pack(b), out(in.size());
        s.propagator->step(in.data(), u.data(), out.data());
        const Belief got = unpack(out, 2), ref = referenceStep(sys, b, u, nullptr);
        EXPECT_LT(relativeError(got.S, ref.S), 1e-15);
        EXPECT_LT(relativeError(got.L, ref.L), 1e-15);
    }
    // The region is closed: landing exactly on its boundary is measured.
    {
        const Belief b{Eigen::Vector2d(0.0, 1.0), S, L};
        const Eigen::Vector2d u(0.0, 0.0);
        std::vector<double> in = pack(b), out(in.size());
        s.propagator->step(in.data(), u.data(), out.data());
        EXPECT_LT(relativeError(unpack(out, 2).S, referenceStep(sys, b, u, &R).S), 1e-12);
    }
}

TEST(BeliefPropagatorTest, OverlappingRegionsUseSmallestTraceNoise)
{
    const LinearSystem sys = singleIntegrator2d();
    const MatrixXd coarse = 0.5 * MatrixXd::Identity(2, 2); // trace 1
    MatrixXd fine(2, 2);
    fine << 0.01, 0.004, 0.004, 0.02; // trace 0.03, but not smaller entrywise than everything
    MatrixXd middle(2, 2);
    middle << 0.2, 0.0, 0.0, 0.001; // trace 0.201, smallest (2,2) entry
    const auto A = boxRegion(VectorXd::Zero(2), VectorXd::Constant(2, 10.0), coarse);
    const auto B = boxRegion(VectorXd::Constant(2, 5.0), VectorXd::Constant(2, 15.0), fine);
    const auto M = boxRegion(VectorXd::Constant(2, 6.0), VectorXd::Constant(2, 8.0), middle);
    std::mt19937 gen(609);
    const MatrixXd S = randomSpd(gen, 2, 0.5, 1.0), L = randomSpd(gen, 2, 0.1, 0.2);
    const Eigen::Vector2d u(0.0, 0.0);
    for (const auto &regions : std::vector<std::vector<MeasurementRegion>>{{A, B, M}, {B, A, M}, {M, B, A}, {M, A, B}})
    {
        const PropagatorSetup s = makeSetup(sys, regions);
        const MeasurementModel &model = *s.propagator->measurements();
        // (position, expected R): only A; A and B; all three; only B; none.
        const std::vector<std::pair<Eigen::Vector2d, const MatrixXd *>> probes{{Eigen::Vector2d(2.0, 2.0), &coarse},
                                                                               {Eigen::Vector2d(9.0, 9.0), &fine},
                                                                               {Eigen::Vector2d(7.0, 7.0), &fine},
                                                                               {Eigen::Vector2d(12.0, 12.0), &fine},
                                                                               {Eigen::Vector2d(20.0, 1.0), nullptr}};
        for (const auto &[x, expected] : probes)
        {
            const MatrixXd *got = model.noiseAt(x.data());
            if (expected == nullptr)
            {
                EXPECT_EQ(got, nullptr);
            }
            else
            {
                ASSERT_NE(got, nullptr);
                EXPECT_EQ(*got, *expected) << "at " << x.transpose();
            }
            const Belief b{x, S, L};
            std::vector<double> in = pack(b), out(in.size());
            s.propagator->step(in.data(), u.data(), out.data());
            EXPECT_LT(relativeError(unpack(out, 2).S, referenceStep(sys, b, u, expected).S), 1e-12)
                << "at " << x.transpose();
        }
    }
}

TEST(BeliefPropagatorTest, ConstructorValidates)
{
    const LinearSystem sys = singleIntegrator2d();
    // R of the wrong shape for p = 2.
    EXPECT_THROW(makeSetup(sys, {boxRegion(VectorXd::Zero(2), VectorXd::Ones(2), MatrixXd::Identity(3, 3))}),
                 std::invalid_argument);
    // An invalid system (unstable gain, k dt = 2.5).
    LinearSystem unstable = singleIntegrator2d(25.0);
    EXPECT_THROW(makeSetup(unstable), std::invalid_argument);
    // No measurement model: never measured.
    const PropagatorSetup base = makeSetup(sys);
    const BeliefPropagator p(base.si, sys, nullptr);
    ASSERT_NE(p.measurements(), nullptr);
    const double x[2] = {0.0, 0.0};
    EXPECT_EQ(p.measurements()->noiseAt(x), nullptr);
}
} // namespace
