/// \file MeasurementModelTest.cpp
/// \brief Missed measurements: MeasurementModel::missBound() against Monte Carlo for every region
/// kind (2D and 3D, overlapping regions of other noise), the miss charge that
/// BeliefPropagator::advance() carries along a branch, and the counterexample to the old claim
/// that a measurement the plan did not count on never increases Sigma + Lambda; and the model refuses
/// malformed regions and noise that is not a finite symmetric positive definite matrix.
#include "gbt/model/MeasurementModel.h"
#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"
#include "support/Random.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace gbt::model
{
namespace
{
using Eigen::MatrixXd;
using Eigen::VectorXd;
using geometry::Region;

MeasurementRegion region(Region r, double noise, unsigned d)
{
    return {std::move(r), noise * MatrixXd::Identity(d, d)};
}

/// The regions of one test world: every kind, and a precise region overlapping a coarse one.
std::vector<MeasurementRegion> world(unsigned d)
{
    std::vector<MeasurementRegion> r;
    if (d == 2)
    {
        r.push_back(region(Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 6)), 0.5, 2));
        r.push_back(region(Region::polygon({{20, 0}, {30, 0}, {25, 8}}), 0.1, 2)); // convex
        r.push_back(region(Region::polygon({{40, 0}, {50, 0}, {50, 10}, {46, 10}, {46, 3}, {40, 3}}), 0.1, 2));
        r.push_back(region(Region::ball(Eigen::Vector2d(70, 5), 5.0), 0.2, 2));
        // Precise, overlapping the coarse box: inside it its noise wins.
        r.push_back(region(Region::box(Eigen::Vector2d(8, 2), Eigen::Vector2d(12, 4)), 0.01, 2));
    }
    else
    {
        r.push_back(region(Region::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 6, 4)), 0.5, 3));
        r.push_back(region(Region::ball(Eigen::Vector3d(30, 5, 5), 5.0), 0.2, 3));
        r.push_back(region(Region::box(Eigen::Vector3d(8, 2, 1), Eigen::Vector3d(12, 4, 3)), 0.01, 3));
    }
    return r;
}

/// True if the measurement at x does not come with noise R (no region, or another R wins).
bool missed(const MeasurementModel &model, const MatrixXd &R, const double *x)
{
    const MatrixXd *got = model.noiseAt(x);
    return got == nullptr || *got != R;
}
} // namespace

TEST(MeasurementModelTest, MissBoundIsSoundAgainstMonteCarlo)
{
    // Bonferroni over all cases: a sound bound lies below the lower limit only with family-wise
    // probability 1e-3.
    constexpr int kPerRegion = 40;
    constexpr std::size_t kSamples = 20000;
    for (unsigned d : {2u, 3u})
    {
        const MeasurementModel model(world(d), 2.0);
        const int cases = kPerRegion * static_cast<int>(model.regions().size());
        const double confidence = 1.0 - 1e-3 / cases;
        std::mt19937 rng(40 + d);
        std::normal_distribution<double> normal;
        int unsound = 0, informative = 0;
        for (std::size_t k = 0; k < model.regions().size(); ++k)
        {
            const MeasurementRegion &own = model.regions()[k];
            VectorXd lo, hi;
            own.region.bounds(lo, hi);
            for (int i = 0; i < kPerRegion; ++i)
            {
                VectorXd mean;
                do
                    mean = lo + (hi - lo).cwiseProduct(test::randomVector(rng, static_cast<int>(d), 0.0, 1.0));
                while (!own.region.contains(mean.data()));
                const MatrixXd P = test::randomSpd(rng, static_cast<int>(d), 0.05, 4.0);
                const double bound = model.missBound(static_cast<int>(k), mean.data(), P.data(), d);
                const MatrixXd L = Eigen::LLT<MatrixXd>(P).matrixL();
                std::size_t hits = 0;
                VectorXd z(d);
                for (std::size_t s = 0; s < kSamples; ++s)
                {
                    for (unsigned r = 0; r < d; ++r)
                        z[r] = normal(rng);
                    const VectorXd x = mean + L * z;
                    hits += missed(model, own.R, x.data()) ? 1 : 0;
                }
                const risk::MonteCarloEstimate mc = risk::clopperPearson(hits, kSamples, confidence);
                informative += mc.hits > 0 && bound < 1.0 ? 1 : 0;
                if (bound < mc.lower)
                {
                    ++unsound;
                    ADD_FAILURE() << d << "D region " << k << " mean " << mean.transpose() << ": bound " << bound
                                  << " < Monte Carlo lower limit " << mc.lower;
                }
            }
        }
        EXPECT_EQ(unsound, 0);
        EXPECT_GT(informative, cases / 4) << "the beliefs must reach the region boundaries";
    }
}

TEST(MeasurementModelTest, MissBoundOfABoxIsItsFaceTails)
{
    // One face 3 sigma away, the others far: the bound is Phi(-3) (up to the far faces' terms).
    const MeasurementModel model({region(Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100)), 0.1, 2)}, 3.0);
    const Eigen::Vector2d mean(3.0, 50.0);
    const MatrixXd P = MatrixXd::Identity(2, 2);
    EXPECT_NEAR(model.missBound(0, mean.data(), P.data(), 2), risk::normalCdf(-3.0), 1e-12);
    EXPECT_EQ(model.regionAt(mean.data(), P.data(), 2), 0); // the 3-sigma box touches the face
    const Eigen::Vector2d outside(-1.0, 50.0);
    EXPECT_EQ(model.missBound(0, outside.data(), P.data(), 2), 1.0);
    EXPECT_THROW(model.missBound(1, mean.data(), P.data(), 2), std::out_of_range);
}

TEST(MeasurementModelTest, MissBoundKeepsTailsBelowDoubleRounding)
{
    // One face 9 sigma away (tail 1.1e-19, below the rounding of 1 - Phi), the others 50 sigma or
    // more: the bound is that tail, not 0.
    const MeasurementModel model({region(Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100)), 0.1, 2)}, 3.0);
    const Eigen::Vector2d mean(9.0, 50.0);
    const MatrixXd P = MatrixXd::Identity(2, 2);
    const double tail = risk::normalCdf(-9.0);
    ASSERT_GT(tail, 0.0);
    const double bound = model.missBound(0, mean.data(), P.data(), 2);
    EXPECT_GE(bound, tail);
    EXPECT_LE(bound, 1.000001 * tail);
}

namespace
{
struct PropagatorFixture
{
    std::shared_ptr<belief::BeliefStateSpace> space;
    ompl::control::SpaceInformationPtr si;
    std::shared_ptr<BeliefPropagator> propagator;
};

PropagatorFixture makeSetup(const LinearSystem &sys, std::vector<MeasurementRegion> regions, double margin)
{
    const unsigned n = sys.stateDim(), m = sys.controlDim();
    PropagatorFixture s;
    s.space = std::make_shared<belief::BeliefStateSpace>(n, sys.workspaceDim, belief::makeMetric("wasserstein"));
    ompl::base::RealVectorBounds bounds(n);
    bounds.setLow(-1000.0);
    bounds.setHigh(1000.0);
    s.space->setBounds(bounds);
    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(s.space, m);
    ompl::base::RealVectorBounds cbounds(m);
    cbounds.setLow(-1000.0);
    cbounds.setHigh(1000.0);
    cspace->setBounds(cbounds);
    s.si = std::make_shared<ompl::control::SpaceInformation>(s.space, cspace);
    s.propagator =
        std::make_shared<BeliefPropagator>(s.si, sys, std::make_shared<MeasurementModel>(std::move(regions), margin));
    s.si->setStatePropagator(s.propagator);
    s.si->setPropagationStepSize(sys.dt);
    s.si->setStateValidityChecker([](const ompl::base::State *) { return true; });
    s.si->setup();
    return s;
}

LinearSystem singleIntegrator2d()
{
    return singleIntegrator(2, 0.1, 0.04 * MatrixXd::Identity(2, 2), 7.0 * MatrixXd::Identity(2, 2));
}
} // namespace

TEST(MeasurementModelTest, MissChargeAccumulatesAlongABranchAndIsZeroWithoutRegions)
{
    const LinearSystem sys = singleIntegrator2d();
    const unsigned n = 2, k = belief::BeliefStateSpace::beliefValueCount(n);
    for (bool withRegion : {true, false})
    {
        std::vector<MeasurementRegion> regions;
        if (withRegion)
            regions.push_back(region(Region::box(Eigen::Vector2d(10, -5), Eigen::Vector2d(30, 5)), 0.01, 2));
        const PropagatorFixture s = makeSetup(sys, regions, 3.0);
        // Through the region and out again at 1 m per step, from Sigma = 1.
        std::vector<double> x(belief::BeliefStateSpace::valueCount(n), 0.0), next(x.size());
        belief::BeliefStateSpace::setSigma(x.data(), n, Eigen::Matrix2d::Identity());
        const Eigen::Vector2d u(10.0, 0.0);
        double previousCharge = 0.0, previousHere = 0.0, total = 0.0;
        int counted = 0;
        for (int t = 1; t <= 40; ++t)
        {
            StepReport report;
            s.propagator->advance(x.data(), u.data(), next.data(), &report);
            x.swap(next);
            EXPECT_DOUBLE_EQ(x[k], previousCharge + previousHere) << "step " << t;
            EXPECT_GE(x[k], previousCharge) << "the charge never decreases";
            EXPECT_EQ(x[k + 1], report.missBound);
            if (report.region < 0)
                EXPECT_EQ(report.missBound, 0.0) << "step " << t;
            counted += report.region >= 0 ? 1 : 0;
            total += report.missBound;
            previousCharge = x[k];
            previousHere = x[k + 1];
        }
        if (withRegion)
        {
            EXPECT_GT(counted, 5);
            EXPECT_GT(x[k], 0.0);
            EXPECT_DOUBLE_EQ(x[k] + x[k + 1], total);
            // The first counted step is at the margin: about Phi(-3) on the entry face.
            EXPECT_LT(x[k], 0.01);
        }
        else
        {
            EXPECT_EQ(counted, 0);
            EXPECT_EQ(x[k], 0.0);
            EXPECT_EQ(x[k + 1], 0.0);
        }
    }
}
} // namespace gbt::model

namespace gbt::model
{
TEST(MeasurementModelTest, AnUncountedMeasurementCanRaiseALaterPositionVariance)
{
    // The claim "missing a measurement the plan did not count on never increases Sigma + Lambda"
    // is false for second-order models: double integrator, LQR weights 100 / 1, dt = 0.1, from a
    // belief with anti-correlated position and velocity. One measurement at step 1 raises the
    // position variance of step 9 from 0.2194 to 0.3420 (the Kalman gain moves the velocity
    // estimate, and the feedback then acts on it). Execution must not use it
    // (sim/CountedMeasurementsTest).
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
    Q.diagonal() << 0.001, 0.001, 0.01, 0.01;
    const LinearSystem sys =
        doubleIntegrator(2, 0.1, Q, 100.0 * Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(2, 2));
    const auto everywhere = region(Region::box(Eigen::Vector2d(-100, -100), Eigen::Vector2d(100, 100)), 0.01, 2);
    const PropagatorFixture never = makeSetup(sys, {}, 0.0), always = makeSetup(sys, {everywhere}, 0.0);
    const unsigned n = 4;
    std::vector<double> start(belief::BeliefStateSpace::valueCount(n), 0.0);
    Eigen::Matrix4d S0;
    S0 << 1, 0, -0.9, 0, 0, 1, 0, -0.9, -0.9, 0, 1, 0, 0, -0.9, 0, 1;
    belief::BeliefStateSpace::setSigma(start.data(), n, S0);
    const Eigen::Vector2d u = Eigen::Vector2d::Zero();
    auto positionVariance = [&](bool measureFirst)
    {
        std::vector<double> x = start;
        for (int t = 1; t <= 9; ++t)
            (t == 1 && measureFirst ? always : never).propagator->advance(x.data(), u.data(), x.data());
        using Space = belief::BeliefStateSpace;
        return Space::sigmaOf(x.data(), n)(0, 0) + Space::lambdaOf(x.data(), n)(0, 0);
    };
    const double without = positionVariance(false), with = positionVariance(true);
    EXPECT_NEAR(without, 0.2194, 1e-4);
    EXPECT_NEAR(with, 0.3420, 1e-4);
    EXPECT_GT(with, 1.5 * without);
}
} // namespace gbt::model

namespace gbt::model
{
namespace
{
/// The message of the std::invalid_argument that building a model of \a regions throws ("" if none).
std::string refusal(std::vector<MeasurementRegion> regions)
{
    try
    {
        MeasurementModel model(std::move(regions));
    }
    catch (const std::invalid_argument &e)
    {
        return e.what();
    }
    return "";
}

const Region kBox = Region::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10));
} // namespace

TEST(MeasurementModelTest, NegativeOrZeroNoiseIsRefused)
{
    for (const double noise : {-0.1, 0.0})
    {
        const std::string why = refusal({region(kBox, noise, 2)});
        EXPECT_NE(why.find("region 0"), std::string::npos) << why;
        EXPECT_NE(why.find("positive definite"), std::string::npos) << why;
        // A scalar noise (one measured quantity) says what it got.
        const std::string scalar = refusal({{kBox, MatrixXd::Constant(1, 1, noise)}});
        EXPECT_NE(scalar.find("must be positive"), std::string::npos) << scalar;
    }
    EXPECT_EQ(refusal({region(kBox, 0.1, 2), region(kBox, 0.2, 2)}), "");
}

TEST(MeasurementModelTest, NoiseThatIsNotSymmetricPositiveDefiniteAndFiniteIsRefused)
{
    MatrixXd indefinite(2, 2);
    indefinite << 1, 0, 0, -1;
    MatrixXd asymmetric(2, 2);
    asymmetric << 1, 0.5, 0, 1;
    MatrixXd infinite = MatrixXd::Identity(2, 2);
    infinite(1, 1) = std::numeric_limits<double>::infinity();
    MatrixXd notANumber = MatrixXd::Identity(2, 2);
    notANumber(0, 1) = notANumber(1, 0) = std::numeric_limits<double>::quiet_NaN();
    for (const MatrixXd &R :
         {indefinite, asymmetric, infinite, notANumber, MatrixXd(MatrixXd::Identity(2, 3)), MatrixXd(0, 0)})
    {
        const std::string why = refusal({region(kBox, 0.1, 2), {kBox, R}});
        EXPECT_NE(why.find("region 1: noise R"), std::string::npos) << R << "\n" << why;
        EXPECT_THROW(validateNoise(R), std::invalid_argument) << R;
    }
    EXPECT_NO_THROW(validateNoise(0.1 * MatrixXd::Identity(3, 3)));
}

TEST(MeasurementModelTest, MalformedRegionIsRefused)
{
    MeasurementRegion ball = region(Region::ball(Eigen::Vector2d(5, 5), 1), 0.1, 2);
    ball.region.radius = -1; // edited after the factory checked it
    std::string why = refusal({ball});
    EXPECT_NE(why.find("region 0"), std::string::npos) << why;
    EXPECT_NE(why.find("radius"), std::string::npos) << why;
    MeasurementRegion box = region(kBox, 0.1, 2);
    box.region.max[0] = std::numeric_limits<double>::quiet_NaN();
    why = refusal({box});
    EXPECT_NE(why.find("max[0]"), std::string::npos) << why;
}
} // namespace gbt::model
