#include "gbt/model/BeliefPropagator.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/geometry/CollisionWorld.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <stdexcept>

namespace gbt::model
{
BeliefPropagator::BeliefPropagator(const ompl::control::SpaceInformationPtr &si, LinearSystem system,
                                   MeasurementModelPtr measurements)
  : ompl::control::StatePropagator(si), system_(std::move(system)), measurements_(std::move(measurements))
{
    system_.validate();
    if (!measurements_)
        measurements_ = std::make_shared<MeasurementModel>();
    n_ = system_.stateDim();
    m_ = system_.controlDim();
    p_ = system_.measurementDim();
    d_ = system_.workspaceDim;
    if (n_ > belief::kMaxStateDim || p_ > belief::kMaxStateDim || m_ > belief::kMaxStateDim)
        throw std::invalid_argument("BeliefPropagator: dimensions above " + std::to_string(belief::kMaxStateDim));
    setMeasurements(measurements_);
    closedLoop_ = system_.A - system_.B * system_.K;
}

void BeliefPropagator::setMeasurements(MeasurementModelPtr measurements)
{
    if (!measurements)
        measurements = std::make_shared<MeasurementModel>();
    for (const auto &r : measurements->regions())
        if (r.R.rows() != p_ || r.R.cols() != p_)
            throw std::invalid_argument("BeliefPropagator: measurement noise must be " + std::to_string(p_) + "x" +
                                        std::to_string(p_));
    measurements_ = std::move(measurements);
}

template <int N, int M, int P>
void BeliefPropagator::stepFixed(const double *in, const double *u, double *out, StepReport *report) const
{
    constexpr int kMax = static_cast<int>(belief::kMaxStateDim);
    constexpr int MN = N == Eigen::Dynamic ? kMax : N;
    constexpr int MP = P == Eigen::Dynamic ? kMax : P;
    using VecN = Eigen::Matrix<double, N, 1, 0, MN, 1>;
    using MatNN = Eigen::Matrix<double, N, N, 0, MN, MN>;
    using MatPN = Eigen::Matrix<double, P, N, 0, MP, MN>;
    using MatNP = Eigen::Matrix<double, N, P, 0, MN, MP>;
    using MatPP = Eigen::Matrix<double, P, P, 0, MP, MP>;
    using CMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>>;
    const Eigen::Index n = n_, m = m_, p = p_;

    const Eigen::Map<const Eigen::Matrix<double, N, N>> A(system_.A.data(), n, n);
    const Eigen::Map<const Eigen::Matrix<double, N, M>> B(system_.B.data(), n, m);
    const Eigen::Map<const Eigen::Matrix<double, P, N>> C(system_.C.data(), p, n);
    const Eigen::Map<const Eigen::Matrix<double, N, N>> Q(system_.Q.data(), n, n);
    const Eigen::Map<const Eigen::Matrix<double, N, N>> F(closedLoop_.data(), n, n);
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> x(in, n);
    const Eigen::Map<const Eigen::Matrix<double, M, 1>> uv(u, m);
    // Sigma and Lambda arrive packed (BeliefStateSpace layout): unpacked into full column-major copies.
    double sigmaFull[MN * MN], lambdaFull[MN * MN];
    belief::unpackSymmetric(in + belief::BeliefStateSpace::sigmaOffset(n_),
                            Eigen::Map<Eigen::Matrix<double, N, N>>(sigmaFull, n, n));
    belief::unpackSymmetric(in + belief::BeliefStateSpace::lambdaOffset(n_),
                            Eigen::Map<Eigen::Matrix<double, N, N>>(lambdaFull, n, n));
    const Eigen::Map<const Eigen::Matrix<double, N, N>> sigma(sigmaFull, n, n);
    const Eigen::Map<const Eigen::Matrix<double, N, N>> lambda(lambdaFull, n, n);

    const VecN xNext = A * x + B * uv;
    MatNN sigmaPrior = A * sigma * A.transpose() + Q;
    MatNN lambdaNext = F * lambda * F.transpose();
    MatNN sigmaNext;

    // The measurement at x_k: the predicted position belief is N(x_nominal+, Sigma- + F Lambda F^T).
    double Ppos[9];
    for (unsigned c = 0; c < d_; ++c)
        for (unsigned r = 0; r < d_; ++r)
            Ppos[r + c * d_] = sigmaPrior(r, c) + lambdaNext(r, c);
    const int region = measurements_->regionAt(xNext.data(), Ppos, d_);
    if (report != nullptr)
    {
        report->region = region;
        report->missBound = region < 0 ? 0.0 : measurements_->missBound(region, xNext.data(), Ppos, d_);
    }
    if (region < 0)
    {
        sigmaNext = sigmaPrior;
    }
    else
    {
        const CMap Rd(measurements_->regions()[static_cast<std::size_t>(region)].R.data(), p, p);
        const MatPP R = Rd;
        const MatPN CS = C * sigmaPrior; // C Sigma-
        const MatPP S = CS * C.transpose() + R;
        MatNP L; // Sigma- C^T S^-1 (Sigma- symmetric); S is SPD since R is
        if constexpr (P != Eigen::Dynamic && P <= 3)
            L = (S.inverse() * CS).transpose(); // Eigen's closed-form inverse for fixed p <= 3
        else
            L = Eigen::LLT<MatPP>(S).solve(CS).transpose();
        const MatNN IminusLC = MatNN::Identity(n, n) - L * C;
        sigmaNext = IminusLC * sigmaPrior * IminusLC.transpose() + L * R * L.transpose();
        lambdaNext += L * CS;
    }

    Eigen::Map<Eigen::Matrix<double, N, 1>>(out, n) = xNext;
    // Packed as their symmetric parts (M + M^T) / 2, which removes the round-off asymmetry.
    belief::packSymmetric(sigmaNext, out + belief::BeliefStateSpace::sigmaOffset(n_));
    belief::packSymmetric(lambdaNext, out + belief::BeliefStateSpace::lambdaOffset(n_));
}

void BeliefPropagator::step(const double *in, const double *u, double *out, StepReport *report) const
{
    if (n_ == 2 && m_ == 2 && p_ == 2)
        stepFixed<2, 2, 2>(in, u, out, report);
    else if (n_ == 3 && m_ == 3 && p_ == 3)
        stepFixed<3, 3, 3>(in, u, out, report);
    else if (n_ == 4 && m_ == 2 && p_ == 2)
        stepFixed<4, 2, 2>(in, u, out, report);
    else if (n_ == 6 && m_ == 3 && p_ == 3)
        stepFixed<6, 3, 3>(in, u, out, report);
    else
        stepFixed<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(in, u, out, report);
}

void BeliefPropagator::advance(const double *in, const double *u, double *out, StepReport *report) const
{
    const unsigned k = belief::BeliefStateSpace::beliefValueCount(n_);
    const double charge = in[k] + in[k + 1]; // read before out (which may alias in) is written
    StepReport local;
    StepReport &r = report != nullptr ? *report : local;
    step(in, u, out, &r);
    out[k] = std::min(1.0, charge);
    out[k + 1] = r.missBound;
}

void BeliefPropagator::setSegmentObstacles(std::shared_ptr<const geometry::CollisionWorld> world)
{
    if (world && world->dimension() != d_)
        throw std::invalid_argument("BeliefPropagator: segment obstacles of dimension " +
                                    std::to_string(world->dimension()) + " for a workspace of dimension " +
                                    std::to_string(d_));
    segmentWorld_ = std::move(world);
}

bool BeliefPropagator::segmentBlocked(const double *from, const double *to) const
{
    return segmentWorld_ && segmentWorld_->segmentHits(from, to);
}

void BeliefPropagator::positionCrossCovariance(const double *from, double *cross) const
{
    const unsigned n = n_;
    const double *S = from + belief::BeliefStateSpace::sigmaOffset(n);
    const double *L = from + belief::BeliefStateSpace::lambdaOffset(n);
    for (unsigned c = 0; c < d_; ++c)
        for (unsigned r = 0; r < d_; ++r)
        {
            double v = 0.0;
            for (unsigned k = 0; k < n; ++k)
            {
                const unsigned i = belief::packedSymmetricIndex(k, c);
                v += system_.A(r, k) * S[i] + closedLoop_(r, k) * L[i];
            }
            cross[r + c * d_] = v;
        }
}

void BeliefPropagator::propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                                 ompl::base::State *result) const
{
    const auto *from = state->as<belief::BeliefStateSpace::StateType>();
    auto *to = result->as<belief::BeliefStateSpace::StateType>();
    const double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    const long steps = std::max(1L, std::lround(duration / system_.dt));
    const unsigned values = belief::BeliefStateSpace::valueCount(n_);
    double previous[belief::BeliefStateSpace::valueCount(belief::kMaxStateDim)];
    for (long k = 0; k < steps; ++k)
    {
        const double *in = k == 0 ? from->values : to->values;
        if (segmentWorld_ || segmentTest_)
            std::copy(in, in + values, previous);
        advance(in, u, to->values);
        if ((segmentWorld_ && segmentWorld_->segmentHits(previous, to->values)) ||
            (segmentTest_ && !segmentTest_(previous, to->values)))
        {
            belief::BeliefStateSpace::markBlocked(to->values, n_);
            return;
        }
    }
}
} // namespace gbt::model
