#include "pipeline/run/stop.hpp"

#include <atomic>
#include <cmath>
#include <csignal>

#include <fmt/format.h>

namespace hsgsim::pipeline {

namespace {
volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_wall_passed{false};
bool g_active = false;
bool g_has_limit = false;
double g_limit_s = 0.0;
std::chrono::steady_clock::time_point g_deadline;
struct sigaction g_old_int {}, g_old_term {};

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  // a second signal of this kind ends the process with the default action
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
}
}  // namespace

StopGuard::StopGuard(double max_wall_s) {
  if (g_active) return;  // nested: the outer guard's handlers and limit stay
  outer_ = true;
  g_active = true;
  g_signal = 0;
  g_wall_passed = false;
  g_has_limit = max_wall_s > 0.0 && std::isfinite(max_wall_s);
  g_limit_s = max_wall_s;
  if (g_has_limit)
    g_deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(max_wall_s));
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking call returns EINTR, so waits see the signal
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopGuard::~StopGuard() {
  if (!outer_) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_active = false;
  g_has_limit = false;
}

bool stop_requested() {
  if (g_signal != 0) return true;
  if (g_wall_passed) return true;
  if (g_has_limit && std::chrono::steady_clock::now() >= g_deadline) {
    g_wall_passed = true;
    return true;
  }
  return false;
}

StopReason stop_reason() {
  if (g_signal != 0) return StopReason::signal;
  if (g_wall_passed || (g_has_limit && std::chrono::steady_clock::now() >= g_deadline)) return StopReason::wall_limit;
  return StopReason::none;
}

int stop_signal() { return static_cast<int>(g_signal); }

std::string stop_text() {
  switch (stop_reason()) {
    case StopReason::signal:
      return g_signal == SIGTERM ? "interrupted by SIGTERM" : g_signal == SIGINT ? "interrupted by SIGINT (Ctrl-C)"
                                                                                : fmt::format("interrupted by signal {}", static_cast<int>(g_signal));
    case StopReason::wall_limit:
      return fmt::format("the wall-clock limit of {:g} s (--max-wall) was reached", g_limit_s);
    case StopReason::none:
      break;
  }
  return "not stopped";
}

void request_stop_for_testing(bool on) { g_signal = on ? SIGINT : 0; }

}  // namespace hsgsim::pipeline
