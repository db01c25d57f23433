/// \file Progress.h
/// \brief Progress of a long step (loading, repair, decomposition, preprocessing): done / total,
/// elapsed time and ETA, reported at most once per period through a sink.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace gbt::util
{
/// \brief Receives one line of progress, e.g. "decompose city.obj: 120/1000 components, 3 s,
/// ETA 22 s". Must be callable from any thread (Progress serialises its calls).
using ProgressSink = std::function<void(const std::string &line)>;

/// \brief A sink that logs through OMPL's console: OMPL_INFORM at LOG_INFO, a plain stderr line at
/// LOG_WARN (the CLI's default), nothing at LOG_ERROR or above (`-q`).
ProgressSink omplProgressSink();

/// \brief Counts the units of work of one task and reports through a sink at most once per
/// \a period seconds, plus a final line from finish() if anything was reported before.
/// advance() and set() are thread-safe (parallel workers may share one Progress).
/// Header-only so that the CGAL target can use it without linking the gbt library.
class Progress
{
public:
    /// \brief A task named \a task with \a total units (\a unit names them, e.g. "components");
    /// a null \a sink reports nothing.
    Progress(std::string task, std::size_t total, ProgressSink sink, std::string unit = "", double period = 1.0)
      : task_(std::move(task)), unit_(std::move(unit)), total_(total), sink_(std::move(sink)), period_(period),
        start_(Clock::now()), last_(start_)
    {
    }

    /// \brief \a n more units done.
    void advance(std::size_t n = 1) { report(done_.fetch_add(n) + n, false); }

    /// \brief \a done units done in all.
    void set(std::size_t done)
    {
        done_.store(done);
        report(done, false);
    }

    /// \brief Reports the final line (total and time) if any line was reported before.
    void finish() { report(done_.load(), true); }

    /// \brief Units done so far.
    std::size_t done() const { return done_.load(); }

    /// \brief Seconds since construction.
    double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

private:
    using Clock = std::chrono::steady_clock;

    void report(std::size_t done, bool final)
    {
        if (!sink_)
            return;
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(mutex_);
        if (final ? !reported_ : std::chrono::duration<double>(now - last_).count() < period_)
            return;
        if (final && finished_)
            return;
        last_ = now;
        reported_ = true;
        finished_ = final;
        const double t = std::chrono::duration<double>(now - start_).count();
        char buf[256];
        if (final)
            std::snprintf(buf, sizeof buf, "%s: %zu/%zu%s%s done in %.1f s", task_.c_str(), done, total_,
                          unit_.empty() ? "" : " ", unit_.c_str(), t);
        else if (done > 0 && done < total_)
            std::snprintf(buf, sizeof buf, "%s: %zu/%zu%s%s, %.0f s, ETA %.0f s", task_.c_str(), done, total_,
                          unit_.empty() ? "" : " ", unit_.c_str(), t,
                          t * static_cast<double>(total_ - done) / static_cast<double>(done));
        else
            std::snprintf(buf, sizeof buf, "%s: %zu/%zu%s%s, %.0f s", task_.c_str(), done, total_,
                          unit_.empty() ? "" : " ", unit_.c_str(), t);
        sink_(buf);
    }

    std::string task_;
    std::string unit_;
    std::size_t total_;
    ProgressSink sink_;
    double period_;
    Clock::time_point start_;
    Clock::time_point last_;
    std::atomic<std::size_t> done_{0};
    std::mutex mutex_;
    bool reported_{false};
    bool finished_{false};
};
} // namespace gbt::util
