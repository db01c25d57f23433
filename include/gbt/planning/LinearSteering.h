/// \file LinearSteering.h
/// \brief Steering of the nominal mean of a belief problem's linear system between two means: the
/// edges of RRBT and the shortcuts of belief-SST.
#pragma once

#include <Eigen/Core>
#include <ompl/control/SpaceInformation.h>

#include <string>
#include <vector>

namespace gbt::model
{
class BeliefPropagator;
}

namespace gbt::planning
{
/// \brief One control of a steered trajectory: nominal control u (control space frame, m values)
/// applied for a number of propagation steps.
struct SteeredControl
{
    /// \brief Nominal control u (m values).
    Eigen::VectorXd u;
    /// \brief Number of propagation steps (of dt) it is applied for.
    unsigned steps{0};
};

/// \brief Controls that take the nominal mean x_nominal+ = A x_nominal + B u of the problem's
/// model::BeliefPropagator from one mean to another. Reads the system, the control bounds, dt and
/// the control durations once (at construction); the propagator's segment obstacles on every call.
/// steer() is const and thread-safe.
class LinearSteering
{
public:
    /// \brief Steering on the control space information \a si (a BeliefStateSpace, a
    /// RealVectorControlSpace whose bounds contain 0 and a model::BeliefPropagator).
    /// \throws ompl::Exception (named \a owner) otherwise.
    LinearSteering(const ompl::control::SpaceInformation &si, const std::string &owner);

    /// \brief The horizon N is the smallest one found (from a lower bound given by the speed
    /// limits; doubling, then bisection, up to \a maxEdgeSteps) for which the fixed-horizon
    /// minimum-energy solution of the discrete system with K = max(ceil(N / steps_max), ceil(n / m))
    /// piecewise-constant controls (segment lengths as equal as possible, energy sum_k s_k |u_k|^2)
    /// reaches \a to within the control bounds with every step's mean in the bounds. For the
    /// single integrator this is the straight line at the largest speed the per-axis bounds allow.
    /// Trajectories whose nominal mean path (the segment of some step) meets a segment obstacle
    /// part of the propagator (BeliefPropagator::segmentObstacles()) are rejected: no belief can
    /// follow them. On success \a controls holds the controls and \a length the workspace length
    /// of the nominal mean path; returns false if no horizon up to \a maxEdgeSteps works.
    bool steer(const double *from, const double *to, unsigned maxEdgeSteps, std::vector<SteeredControl> &controls,
               double &length) const;

private:
    const ompl::control::SpaceInformation *si_;
    const model::BeliefPropagator *propagator_{nullptr};
    unsigned n_{0}, m_{0}, d_{0};
    std::vector<double> A_, B_; // nominal dynamics, column-major (n x n, n x m)
    std::vector<double> uLow_, uHigh_;
    double dt_{0.1};
    unsigned minSteps_{1}, maxSteps_{1};
};
} // namespace gbt::planning
