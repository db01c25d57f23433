/// \file PlanSignals.h
/// \brief SIGINT and SIGTERM while `gbt plan` plans: the first one stops the planner (the best
/// plan found so far is then written as usual), a second one terminates the process at once.
#pragma once

namespace gbt::cli
{
/// \brief While alive, SIGINT and SIGTERM only set a flag (an async-signal-safe
/// std::sig_atomic_t) that stopRequested() reads, so that the planner's termination condition
/// (planning::BeliefProblem::solve()'s stop) ends planning and the caller writes its outputs. A
/// second signal, of either kind, restores the default action and raises the signal again: the
/// process terminates at once. A signal that is ignored when the instance is made stays ignored.
/// The destructor restores the handlers that were installed before.
/// One instance at a time (the flag is process-wide).
class StopOnSignal
{
public:
    /// \brief Installs the handlers and clears the flag.
    StopOnSignal();
    /// \brief Restores the previous handlers of SIGINT and SIGTERM.
    ~StopOnSignal();
    StopOnSignal(const StopOnSignal &) = delete;
    StopOnSignal &operator=(const StopOnSignal &) = delete;

    /// \brief True once SIGINT or SIGTERM arrived.
    bool stopRequested() const;
    /// \brief The signal that arrived first ("SIGINT", "SIGTERM"), or "" if none did.
    const char *signalName() const;
};
} // namespace gbt::cli
