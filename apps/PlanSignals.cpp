// SIGINT and SIGTERM during gbt plan: stop the planner through a flag, terminate on a second signal.
#include "PlanSignals.h"

#include <csignal>
#include <stdexcept>
#include <string>

namespace gbt::cli
{
namespace
{
/// The first signal that arrived (0: none). The handler does nothing but the async-signal-safe
/// steps POSIX allows: write this flag, or sigaction() and raise().
volatile std::sig_atomic_t received = 0;
struct sigaction previousInt, previousTerm;

extern "C" void onStopSignal(int signal)
{
    if (received != 0)
    {
        struct sigaction fallback = {};
        fallback.sa_handler = SIG_DFL;
        sigemptyset(&fallback.sa_mask);
        sigaction(signal, &fallback, nullptr);
        raise(signal); // delivered when the handler returns: the default action ends the process
        return;
    }
    received = signal;
}

/// Catches \a signal unless it is ignored (a background job of a non-interactive shell ignores
/// SIGINT, and keeps doing so); \a previous receives the disposition to restore.
void install(int signal, struct sigaction *previous)
{
    if (sigaction(signal, nullptr, previous) != 0)
        throw std::runtime_error("cannot read the handler of signal " + std::to_string(signal));
    if (previous->sa_handler == SIG_IGN)
        return;
    struct sigaction action = {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART; // writes and reads in progress go on
    if (sigaction(signal, &action, nullptr) != 0)
        throw std::runtime_error("cannot install the handler of signal " + std::to_string(signal));
}
} // namespace

StopOnSignal::StopOnSignal()
{
    received = 0;
    install(SIGINT, &previousInt);
    install(SIGTERM, &previousTerm);
}

StopOnSignal::~StopOnSignal()
{
    sigaction(SIGINT, &previousInt, nullptr);
    sigaction(SIGTERM, &previousTerm, nullptr);
}

bool StopOnSignal::stopRequested() const
{
    return received != 0;
}

const char *StopOnSignal::signalName() const
{
    switch (received)
    {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    default:
        return "";
    }
}
} // namespace gbt::cli
