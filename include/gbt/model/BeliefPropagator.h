/// \file BeliefPropagator.h
/// \brief Kalman filter + feedback belief propagation as an OMPL StatePropagator.
#pragma once

#include "gbt/model/LinearSystem.h"
#include "gbt/model/MeasurementModel.h"

#include <functional>
#include <memory>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>

namespace gbt::geometry
{
class CollisionWorld;
}

namespace gbt::model
{
/// \brief What one propagation step counted on (BeliefPropagator::step()).
struct StepReport
{
    /// \brief Index of the measurement region the step counts on, or -1 (no measurement).
    int region{-1};
    /// \brief MeasurementModel::missBound() of that measurement for the predicted position belief
    /// (0 without one).
    double missBound{0.0};
};

/// \brief Propagates beliefs of a LinearSystem, one step of dt at a time (docs/math.md):
///
///     x_nominal+ = A x_nominal + B u
///     Sigma-     = A Sigma A^T + Q
///     L          = Sigma- C^T (C Sigma- C^T + R(x_nominal+))^-1     (L = 0 without measurement)
///     Sigma+     = (I - L C) Sigma- (I - L C)^T + L R L^T            (Joseph form: stays SPD)
///     Lambda+    = (A - B K) Lambda (A - B K)^T + L C Sigma-
///
/// R comes from the measurement model for the predicted position belief N(x_nominal+,
/// Sigma- + F Lambda F^T), F = A - B K (at the nominal mean itself when the model's margin is 0,
/// as in the paper; see MeasurementModel for why gbt's scenes use a margin). Sigma+ and
/// Lambda+ are symmetrised after every step. Uses fixed-size Eigen kernels for n = 2, 3, 4, 6.
///
/// Missed measurements (the state's missCharge and missHere, belief::BeliefStateSpace): a step's
/// collision and goal bounds hold with missCharge_t added, the sum of the miss bounds
/// (MeasurementModel::missBound()) of the measurements counted on before step t; docs/math.md,
/// "3. Measurement accounting", proves it. advance() keeps the two numbers: missCharge_t =
/// missCharge_{t-1} + missHere_{t-1}, missHere_t = missBound_t; risk::BeliefValidityChecker and
/// risk::ChanceGoal add missCharge to their bounds.
///
/// Thin walls: with segment obstacles set (setSegmentObstacles()), propagate() also tests the
/// segment of nominal means between consecutive steps against the obstacle parts, and ends the
/// propagation on a blocked state (belief::BeliefStateSpace::markBlocked(), whose class comment
/// says why) at a step that crosses a part.
///
/// The robot's motion between the steps: positionCrossCovariance() gives the covariance of two
/// consecutive true positions, and a segment test set with setSegmentTest() (the planning layer's
/// risk bound of the segment, risk::BeliefValidityChecker::isSegmentValid()) ends a propagation the
/// same way where it refuses a step.
class BeliefPropagator : public ompl::control::StatePropagator
{
public:
    /// \brief A propagator for the belief space of \a si (a BeliefStateSpace of dimension n).
    BeliefPropagator(const ompl::control::SpaceInformationPtr &si, LinearSystem system,
                     MeasurementModelPtr measurements);
    /// \brief Applies round(duration / dt) steps (at least one) of \a control to \a state.
    void propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                   ompl::base::State *result) const override;
    /// \brief Propagation cannot be inverted.
    bool canPropagateBackward() const override { return false; }
    /// \brief Sets the obstacle parts (W frame, inflated by the robot radius) that the mean segment of
    /// each step must not meet; nullptr switches the segment test off. Call during setup only
    /// (not concurrently with propagate()). \throws std::invalid_argument on a dimension mismatch.
    void setSegmentObstacles(std::shared_ptr<const geometry::CollisionWorld> world);
    /// \brief The segment obstacles (nullptr if none).
    const std::shared_ptr<const geometry::CollisionWorld> &segmentObstacles() const { return segmentWorld_; }
    /// \brief True if the segment between the means (first d entries) of the raw states \a from and
    /// \a to meets a segment obstacle part (false without segment obstacles). Thread-safe.
    bool segmentBlocked(const double *from, const double *to) const;
    /// \brief A test of a step's motion on raw states (from, to): true if admissible.
    using SegmentTest = std::function<bool(const double *from, const double *to)>;
    /// \brief Sets the test that propagate() applies to every step after the mean-segment test (an
    /// empty function switches it off). Call during setup only (not concurrently with propagate()).
    void setSegmentTest(SegmentTest test) { segmentTest_ = std::move(test); }
    /// \brief Writes Cov(x_{k+1}, x_k) of the workspace positions (d x d, column-major, row r the
    /// later position's axis r) for a step from the raw state \a from: the true state's deviation
    /// from the nominal is x_{k+1} - xn_{k+1} = A (x_k - xn_k) - B K (xhat_k - xn_k) + w_k, and the
    /// estimate's deviation (covariance Lambda) is uncorrelated with the estimation error (Sigma),
    /// so the full cross covariance is A Sigma_k + (A - B K) Lambda_k (docs/math.md). Thread-safe.
    void positionCrossCovariance(const double *from, double *cross) const;
    /// \brief One step on raw arrays: (mean, Sigma, Lambda) in \a in, control u, written to \a out
    /// (may alias \a in); BeliefStateSpace::beliefValueCount(n) values each, layout as
    /// BeliefStateSpace::StateType (Sigma and Lambda packed). The miss accounting is neither read nor written; if \a
    /// report is set it receives the step's measurement and its miss bound.
    void step(const double *in, const double *u, double *out, StepReport *report = nullptr) const;
    /// \brief step() on whole states (BeliefStateSpace::valueCount(n) values, \a out may alias
    /// \a in), with the miss accounting carried forward (see the class comment).
    void advance(const double *in, const double *u, double *out, StepReport *report = nullptr) const;
    /// \brief The system.
    const LinearSystem &system() const { return system_; }
    /// \brief The measurement model.
    const MeasurementModelPtr &measurements() const { return measurements_; }
    /// \brief Replaces the measurement model (a world update between planning calls; not while a
    /// planner runs). \throws std::invalid_argument if a region's R is not p x p.
    void setMeasurements(MeasurementModelPtr measurements);

private:
    template <int N, int M, int P>
    void stepFixed(const double *in, const double *u, double *out, StepReport *report) const;

    LinearSystem system_;
    MeasurementModelPtr measurements_;
    std::shared_ptr<const geometry::CollisionWorld> segmentWorld_;
    SegmentTest segmentTest_;
    Eigen::MatrixXd closedLoop_; // A - B K
    unsigned n_, m_, p_, d_;
};
} // namespace gbt::model
