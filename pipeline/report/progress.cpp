#include "pipeline/report/progress.hpp"

#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>

namespace hsgsim::pipeline {

Progress::Progress(std::string what, double t_end, bool quiet)
    : what_(std::move(what)), t_end_(t_end), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(double t, long steps) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double el = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!tty_ && since < 5.0) return;
  last_ = now;
  const double f = t_end_ > 0 ? t / t_end_ : 1.0;
  const double eta = f > 0 ? el * (1 - f) / f : 0.0;
  const std::string line = fmt::format("{}: t = {:.4g} s ({:5.1f} %), {} steps, ETA {:.1f} s", what_, t, 100 * f, steps, eta);
  if (tty_) std::fprintf(stderr, "\r%s\033[K", line.c_str());
  else std::fprintf(stderr, "%s\n", line.c_str());
}

void Progress::finish(long steps, const std::string& how) {
  if (quiet_) return;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s: %s, %ld steps in %.2f s\n", what_.c_str(), how.c_str(), steps, el);
}

}  // namespace hsgsim::pipeline
