/// \file EdgePropagator.h
/// \brief The one edge-propagation routine of gbt's planners and of plan re-checking.
#pragma once

#include "gbt/model/BeliefPropagator.h"

#include <functional>
#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/control/SpaceInformation.h>
#include <vector>

namespace gbt::risk
{
class BeliefValidityChecker;
}

namespace gbt::planning
{
/// \brief What one step of an edge gave (EdgePropagator::replay() reports every step).
struct EdgeStep
{
    /// \brief The belief after the step (valid until the next step).
    const ompl::base::State *state{nullptr};
    /// \brief The measurement the step counts on (model::BeliefPropagator::advance()).
    model::StepReport report;
    /// \brief True if the segment of nominal means of the step meets an obstacle part.
    bool blocked{false};
    /// \brief True if the step passes the segment test, the validity checker and (with path risk)
    /// the path-wise risk budget.
    bool valid{false};
    /// \brief The validity checker's collision bound of the belief (0 if the checker is not a
    /// risk::BeliefValidityChecker).
    double collisionBound{0.0};
    /// \brief The objective's motion cost of the step.
    double cost{0.0};
};

/// \brief The result of propagating one control along an edge.
struct EdgeResult
{
    /// \brief Steps done: propagate() counts the valid steps before the first failing one,
    /// replay() every step.
    unsigned steps{0};
    /// \brief The combined motion cost of those steps (the objective's combineCosts from its
    /// identity cost; for PathLengthObjective the length of the nominal mean path).
    double cost{0.0};
    /// \brief The path-wise risk after the last step: the risk given plus the collision bound of
    /// every step (only accumulated with path risk on, or in replay()).
    double risk{0.0};
    /// \brief True if every requested step was done and valid.
    bool complete{true};
    /// \brief True if propagateToGoal() stopped early because the last step's belief satisfies
    /// the goal.
    bool reachedGoal{false};
};

/// \brief Propagates a belief along a constant control one step of dt at a time and checks every
/// step as gbt's planners require: the step (model::BeliefPropagator::advance()), the segment of
/// nominal means against the propagator's segment obstacles (thin walls), the state validity checker
/// (the chance constraint at every time step), optionally the path-wise risk budget (the sum of the
/// per-step collision bounds plus the missed-measurement charge within Delta), and the cost of the
/// step through the OMPL objective. BeliefSST, RRBT and BeliefProblem::makePlan() all use it, so no
/// planner can skip a check. Holds scratch states: one instance per thread (methods are not
/// thread-safe); the propagator's obstacles and measurements and the validity checker's chance
/// checker are read on every call, so world updates between calls are seen.
class EdgePropagator
{
public:
    /// \brief A propagator for \a si (an ompl::control::SpaceInformation), whose state propagator must be a
    /// model::BeliefPropagator; costs through \a objective (PathLengthObjective if null). With \a pathRisk, the
    /// validity checker must be a risk::BeliefValidityChecker. \throws std::invalid_argument otherwise.
    EdgePropagator(const ompl::base::SpaceInformationPtr &si, ompl::base::OptimizationObjectivePtr objective,
                   bool pathRisk = false);
    ~EdgePropagator();
    EdgePropagator(const EdgePropagator &) = delete;
    EdgePropagator &operator=(const EdgePropagator &) = delete;

    /// \brief Applies \a control for up to \a steps steps from \a from and stops before the first
    /// step that fails; \a to receives the last valid belief (\a from if none; may alias \a from).
    /// \a risk is the path-wise risk of \a from (used with path risk only).
    EdgeResult propagate(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps,
                         double risk, ompl::base::State *to);
    /// \brief As propagate(), and also stops after the first valid step whose belief satisfies
    /// \a goal (EdgeResult::reachedGoal; \a to receives that belief): an edge that passes through
    /// the goal ends there instead of leaving it again.
    EdgeResult propagateToGoal(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps,
                               double risk, const ompl::base::Goal &goal, ompl::base::State *to);
    /// \brief Applies all \a steps steps of \a control from \a from without stopping (plan
    /// re-checking) and reports each step to \a observe; \a to receives the last belief (may alias
    /// \a from). The risk is accumulated in any case.
    EdgeResult replay(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps, double risk,
                      ompl::base::State *to, const std::function<void(const EdgeStep &)> &observe);

    /// \brief The path-wise risk budget Delta (0 without a risk::BeliefValidityChecker).
    double riskBudget() const;
    /// \brief The belief propagator.
    const model::BeliefPropagator &propagator() const { return *propagator_; }

private:
    template <bool Replay, typename Observe, typename Stop>
    EdgeResult run(const ompl::base::State *from, const ompl::control::Control *control, unsigned steps, double risk,
                   ompl::base::State *to, Observe &&observe, Stop &&stop);

    const ompl::control::SpaceInformation *si_;
    const model::BeliefPropagator *propagator_;
    const risk::BeliefValidityChecker *riskChecker_;
    ompl::base::OptimizationObjectivePtr objective_;
    bool pathRisk_;
    unsigned values_; // doubles per state
    ompl::base::State *cur_;
    ompl::base::State *next_;
};
} // namespace gbt::planning
