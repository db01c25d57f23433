#include "gbt/planning/LinearSteering.h"

#include "gbt/belief/BeliefStateSpace.h"
#include "gbt/geometry/CollisionWorld.h"
#include "gbt/model/BeliefPropagator.h"
#include "gbt/planning/PathLengthObjective.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Exception.h>

namespace gbt::planning
{
LinearSteering::LinearSteering(const ompl::control::SpaceInformation &si, const std::string &owner) : si_(&si)
{
    const auto *space = dynamic_cast<const belief::BeliefStateSpace *>(si.getStateSpace().get());
    if (space == nullptr)
        throw ompl::Exception(owner, "needs a BeliefStateSpace");
    const auto *cspace = dynamic_cast<const ompl::control::RealVectorControlSpace *>(si.getControlSpace().get());
    if (cspace == nullptr)
        throw ompl::Exception(owner, "needs a RealVectorControlSpace");
    propagator_ = dynamic_cast<const model::BeliefPropagator *>(si.getStatePropagator().get());
    if (propagator_ == nullptr)
        throw ompl::Exception(owner, "needs a gbt::model::BeliefPropagator as the state propagator");
    const model::LinearSystem &sys = propagator_->system();
    n_ = space->stateDim();
    d_ = space->workspaceDim();
    m_ = sys.controlDim();
    A_.assign(sys.A.data(), sys.A.data() + sys.A.size());
    B_.assign(sys.B.data(), sys.B.data() + sys.B.size());
    const auto &cb = cspace->getBounds();
    uLow_ = cb.low;
    uHigh_ = cb.high;
    for (unsigned j = 0; j < m_; ++j)
        if (!(uLow_[j] <= 0.0 && uHigh_[j] >= 0.0))
            throw ompl::Exception(owner, "control bounds must contain 0");
    dt_ = si.getPropagationStepSize();
    minSteps_ = std::max(1u, si.getMinControlDuration());
    maxSteps_ = std::max(minSteps_, si.getMaxControlDuration());
}

bool LinearSteering::steer(const double *from, const double *to, unsigned maxEdgeSteps,
                           std::vector<SteeredControl> &out, double &edgeLength) const
{
    const Eigen::Index n = n_, m = m_;
    const Eigen::Map<const Eigen::MatrixXd> A(A_.data(), n, n), B(B_.data(), n, m);
    const Eigen::Map<const Eigen::VectorXd> xa(from, n), xb(to, n);
    const auto &bounds = si_->getStateSpace()->as<belief::BeliefStateSpace>()->getBounds();

    // Lower bound on the horizon from the speed limits of the position axes: the control bounds
    // for a first-order system (n = d), the velocity bounds for a second-order one.
    double tmin = 0.0;
    for (unsigned i = 0; i < d_; ++i)
    {
        double vmax = 0.0;
        if (n_ == d_)
            for (unsigned j = 0; j < m_; ++j)
                vmax += std::abs(B(i, j)) * std::max(-uLow_[j], uHigh_[j]) / dt_;
        else if (n_ >= 2 * d_)
            vmax = std::max(-bounds.low[d_ + i], bounds.high[d_ + i]);
        if (vmax > 0.0)
            tmin = std::max(tmin, std::abs(to[i] - from[i]) / vmax);
    }
    const unsigned kMin = (n_ + m_ - 1) / m_;
    const unsigned N = std::max(kMin * minSteps_, static_cast<unsigned>(std::max(1.0, std::ceil(tmin / dt_ - 1e-9))));

    Eigen::MatrixXd G(n, 0), W(n, n);
    Eigen::VectorXd x(n), xNext(n);
    std::vector<unsigned> seg;
    std::vector<SteeredControl> controls;
    // The powers A^t (n x n) and A^t B (n x m), t = 0, 1, ..., as far as a horizon has needed them:
    // computed once per call instead of once per horizon tried (the doubling and the bisection try
    // several), by the same products in the same order, so every horizon's G and A^N are the ones a
    // horizon's own loop would compute.
    thread_local std::vector<double> powers, powersB;
    unsigned computed = 0; // A^t B known for t < computed, A^t for t <= computed
    powers.resize(static_cast<std::size_t>(n * n));
    Eigen::Map<Eigen::MatrixXd>(powers.data(), n, n).setIdentity();
    const auto power = [&](unsigned t) { return Eigen::Map<const Eigen::MatrixXd>(powers.data() + t * n * n, n, n); };
    const auto powerB = [&](unsigned t) { return Eigen::Map<const Eigen::MatrixXd>(powersB.data() + t * n * m, n, m); };
    const auto computePowers = [&](unsigned N)
    {
        if (N <= computed)
            return;
        powers.resize(static_cast<std::size_t>((N + 1) * n * n));
        powersB.resize(static_cast<std::size_t>(N * n * m));
        for (; computed < N; ++computed)
        {
            const Eigen::Map<const Eigen::MatrixXd> P(powers.data() + computed * n * n, n, n);
            Eigen::Map<Eigen::MatrixXd>(powersB.data() + computed * n * m, n, m).noalias() = P * B;
            Eigen::Map<Eigen::MatrixXd>(powers.data() + (computed + 1) * n * n, n, n).noalias() = P * A;
        }
    };
    // The minimum-energy controls of horizon N; false if they break the control bounds or do not
    // reach the target.
    auto solveHorizon = [&](unsigned N)
    {
        const unsigned K = std::max(kMin, (N + maxSteps_ - 1) / maxSteps_);
        if (K * minSteps_ > N)
            return false;
        seg.assign(K, N / K);
        for (unsigned k = 0; k < N % K; ++k)
            ++seg[k];
        // G_k = sum over the steps j of segment k of A^(N-1-j) B, summed from j = N - 1 down.
        computePowers(N);
        G.setZero(n, K * m);
        unsigned k = K - 1, left = seg[k];
        for (unsigned t = 0; t < N; ++t) // t = N - 1 - j
        {
            if (left == 0)
                left = seg[--k];
            G.middleCols(k * m, m) += powerB(t);
            --left;
        }
        const Eigen::VectorXd r = xb - power(N) * xa;
        // Minimum energy sum_k s_k |u_k|^2 subject to sum_k G_k u_k = r: u_k = G_k^T y / s_k with
        // (sum_k G_k G_k^T / s_k) y = r.
        W.setZero();
        for (unsigned q = 0; q < K; ++q)
            W.noalias() += G.middleCols(q * m, m) * G.middleCols(q * m, m).transpose() / seg[q];
        const Eigen::VectorXd y = W.ldlt().solve(r);
        if (!((W * y - r).norm() <= 1e-9 * (1.0 + r.norm())))
            return false;
        controls.resize(K);
        for (unsigned q = 0; q < K; ++q)
        {
            controls[q].u = G.middleCols(q * m, m).transpose() * y / seg[q];
            controls[q].steps = seg[q];
            for (unsigned j = 0; j < m_; ++j)
            {
                double &u = controls[q].u[j];
                const double slack = 1e-9 * (1.0 + std::max(-uLow_[j], uHigh_[j]));
                if (u < uLow_[j] - slack || u > uHigh_[j] + slack)
                    return false;
                u = std::clamp(u, uLow_[j], uHigh_[j]);
            }
        }
        // Every step's mean within the bounds (a velocity bound of a second-order system is met
        // by a longer horizon).
        x = xa;
        for (std::size_t q = 0; q < controls.size(); ++q)
            for (unsigned s = 0; s < controls[q].steps; ++s)
            {
                xNext.noalias() = A * x;
                xNext.noalias() += B * controls[q].u;
                for (unsigned i = 0; i < n_; ++i)
                    if (xNext[i] < bounds.low[i] || xNext[i] > bounds.high[i])
                        return false;
                x.swap(xNext);
            }
        return true;
    };
    // Smallest feasible horizon: doubling from the lower bound, then bisection.
    unsigned lo = 0, hi = N;
    while (hi <= maxEdgeSteps && !solveHorizon(hi))
    {
        lo = hi;
        hi *= 2;
    }
    if (hi > maxEdgeSteps)
    {
        if (lo >= maxEdgeSteps || !solveHorizon(maxEdgeSteps))
            return false;
        hi = maxEdgeSteps;
    }
    if (lo > 0)
    {
        while (hi - lo > 1)
        {
            const unsigned mid = lo + (hi - lo) / 2;
            (solveHorizon(mid) ? hi : lo) = mid;
        }
        solveHorizon(hi);
    }
    // The smallest feasible horizon decides: a mean path that meets an obstacle part makes the edge
    // fail (steering is local; for the single integrator every horizon gives the same line). The
    // parts are the propagator's segment obstacles, fetched on every call (a world update replaces
    // them): a belief's mean follows the nominal mean, and a mean step that meets a part ends every
    // propagation along the edge (BeliefPropagator::propagate), so no belief can follow such an edge.
    const std::shared_ptr<const geometry::CollisionWorld> world = propagator_->segmentObstacles();
    double length = 0.0;
    x = xa;
    for (const SteeredControl &c : controls)
        for (unsigned s = 0; s < c.steps; ++s)
        {
            xNext.noalias() = A * x;
            xNext.noalias() += B * c.u;
            length += meanStepLength(x.data(), xNext.data(), d_);
            if (world && world->segmentHits(x.data(), xNext.data()))
                return false;
            x.swap(xNext);
        }
    out = std::move(controls);
    edgeLength = length;
    return true;
}
} // namespace gbt::planning
