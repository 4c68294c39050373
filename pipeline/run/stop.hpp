#pragma once
//! \file pipeline/run/stop.hpp
//! When a run must stop early: SIGINT/SIGTERM (Ctrl-C, a batch system's kill) or the
//! wall-clock limit (`--max-wall`). Every long loop of a run (time steps, the population
//! balance's internal steps, Newton iterations, a plot script) asks stop_requested() and,
//! when it is true, writes its last good state and ends with exit code 130.
//!
//! A StopGuard installs the handlers for its lifetime (one at a time; nested guards keep the
//! outer one's handlers and limit). The handler only sets a flag (async-signal-safe); a
//! second signal of the same kind while the first is being handled ends the process at once
//! with the default action, so a run that does not react can always be killed with a
//! second Ctrl-C (outputs are written under temporary names, so nothing half-written is
//! left that looks finished).
#include <chrono>
#include <string>

namespace hsgsim::pipeline {

enum class StopReason { none, signal, wall_limit };

class StopGuard {
 public:
  //! max_wall_s: the run's wall-clock limit in seconds from now (<= 0 or inf: none).
  explicit StopGuard(double max_wall_s = 0.0);
  ~StopGuard();
  StopGuard(const StopGuard&) = delete;
  StopGuard& operator=(const StopGuard&) = delete;

 private:
  bool outer_ = false;
};

//! A signal arrived or the wall-clock limit has passed (cheap: call it every step).
[[nodiscard]] bool stop_requested();
[[nodiscard]] StopReason stop_reason();
//! For messages: "interrupted by SIGINT", "the wall-clock limit of 60 s (--max-wall) was reached".
[[nodiscard]] std::string stop_text();
//! The signal number received (0 if none); for the exit status of a plot child etc.
[[nodiscard]] int stop_signal();

//! For tests: behave as if a signal had arrived (or clear it).
void request_stop_for_testing(bool on);

}  // namespace hsgsim::pipeline
