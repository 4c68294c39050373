#include "cfd/scenes/transient.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::cfd {

void TransientControl::validate() const {
  auto pos = [](const char* what, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("transient run: {} = {} s; allowed: > 0", what, v));
  };
  pos("end_time", end_time);
  pos("sample_interval", sample_interval);
  pos("steady_window", steady_window);
  if (!(steady_tolerance > 0.0 && steady_tolerance < 1.0))
    throw std::invalid_argument(fmt::format("transient run: steady_tolerance = {}; allowed: 0 < value < 1", steady_tolerance));
  if (!(average_window >= 0.0) || !std::isfinite(average_window))
    throw std::invalid_argument(fmt::format("transient run: average_window = {} s; allowed: >= 0", average_window));
  if (sample_interval < end_time / kMaxSamples)
    throw std::invalid_argument(fmt::format("transient run: sample_interval = {} s; allowed: >= end_time / {:g} = {} s (at most {:g} history rows)",
                                            sample_interval, kMaxSamples, end_time / kMaxSamples, kMaxSamples));
  if (sample_interval > steady_window / 4)
    throw std::invalid_argument(fmt::format("transient run: sample_interval = {} s; allowed: <= steady_window / 4 = {} s", sample_interval,
                                            steady_window / 4));
}

double next_on_schedule(double t, double interval) {
  double next = (std::floor(t / interval) + 1.0) * interval;
  if (next <= t) next += interval;  // t / interval rounded up to a whole number
  return next;
}

HistoryRow measure(const Grid2D& g, const TwoFluidState& s, const StepReport& r, double alpha_bed) {
  HistoryRow h;
  h.time = s.time;
  h.dt = r.dt;
  h.torque = r.torque;
  h.mean_theta = r.mean_theta;
  h.kinetic_energy = r.kinetic_energy;
  h.max_alpha = r.max_alpha;
  h.solids_volume = r.solids_volume;
  h.packing_cells = r.packing_cells;
  h.limit = r.limit;
  h.slip = s.slip;
  double m = 0.0, my = 0.0;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const double a = s.alpha[static_cast<std::size_t>(g.cell(i, j))] * g.volume(i, j);
      m += a;
      my += a * (g.yc(j) - g.y_edges().front());
    }
  h.bed_height = m > 0.0 ? 2.0 * my / m : 0.0;
  for (int j = 0; j < g.ny(); ++j)
    if (s.alpha[static_cast<std::size_t>(g.cell(g.nx() - 1, j))] > 0.5 * alpha_bed) h.wall_height = g.yc(j) - g.y_edges().front();
  return h;
}

namespace {
double window_mean(const std::vector<HistoryRow>& h, double t0, double t1, bool torque, Side side) {
  double s = 0.0;
  int k = 0;
  for (const auto& r : h)
    if (r.time > t0 && r.time <= t1) {
      s += torque ? r.torque[static_cast<std::size_t>(side)] : r.kinetic_energy;
      ++k;
    }
  return k > 0 ? s / k : std::nan("");
}

void accumulate(FieldAverages& a, const TwoFluidState& s, double dt) {
  auto add = [&](std::vector<double>& acc, const std::vector<double>& v) {
    if (acc.empty()) acc.assign(v.size(), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k) acc[k] += v[k] * dt;
  };
  add(a.alpha, s.alpha);
  add(a.theta, s.theta);
  add(a.ws, s.ws);
  add(a.p, s.p);
  add(a.shear, s.shear);
  add(a.us, s.us);
  add(a.vs, s.vs);
  add(a.flux_s, s.flux_s);
  a.duration += dt;
}
}  // namespace

TransientEnd run_transient(const TwoFluidSpec& spec, TransientProgress& p, const TransientControl& c, const TransientHooks& hooks) {
  c.validate();
  TwoFluid2D solver(spec, p.flow);
  if (p.history.empty()) {
    p.history.push_back(measure(*spec.grid, p.flow, solver.last(), p.alpha_bed));
    p.next_sample = next_on_schedule(p.flow.time, c.sample_interval);
  } else {
    // a restart: the stored schedule, or the case's if its sample_interval is now shorter
    p.next_sample = std::min(p.next_sample, next_on_schedule(p.flow.time, c.sample_interval));
  }
  // the averages are kept as time integrals while running; divided at the end
  auto finish = [&](TransientEnd e) {
    p.flow = solver.state();
    return e;
  };
  const bool averaging_done_at_start = p.steady_time >= 0.0 && p.averages.duration >= c.average_window;
  if (averaging_done_at_start && c.stop_when_steady) return TransientEnd::steady;
  while (solver.state().time < c.end_time * (1.0 - 1e-14)) {
    if (hooks.stop_requested && hooks.stop_requested()) {
      p.flow = solver.state();
      if (hooks.checkpoint) hooks.checkpoint(p);
      return TransientEnd::interrupted;
    }
    StepReport r;
    const double t_before = solver.state().time;
    try {
      r = solver.step(c.end_time);
    } catch (const TwoFluidFailure&) {
      p.flow = solver.state();
      throw;
    }
    const TwoFluidState& s = solver.state();
    if (!(s.time > t_before)) {
      p.flow = s;
      throw TwoFluidFailure(fmt::format("at t = {} s the step dt = {} s (limit {}) no longer advances the time (below its resolution); "
                                        "a larger dt_min (or dt_max) is needed",
                                        t_before, r.dt, r.limit));
    }
    p.linear_iterations += r.linear_iterations;
    p.direct_solves += r.direct_solves;
    if (p.steady_time >= 0.0 && c.average_window > 0.0) accumulate(p.averages, s, r.dt);
    if (s.time >= p.next_sample) {
      HistoryRow row = measure(*spec.grid, s, r, p.alpha_bed);
      row.linear_iterations = p.linear_iterations;
      row.direct_solves = p.direct_solves;
      p.history.push_back(row);
      p.next_sample = next_on_schedule(s.time, c.sample_interval);
      if (hooks.on_sample) {
        try {
          hooks.on_sample(row, solver);
        } catch (...) {
          p.flow = s;  // the progress stays one consistent state for the caller's checkpoint
          throw;
        }
      }
      if (p.steady_time < 0.0 && s.time >= 2.0 * c.steady_window) {
        const double W = c.steady_window, t = s.time;
        const double t1 = window_mean(p.history, t - W, t, true, c.drive), t0 = window_mean(p.history, t - 2 * W, t - W, true, c.drive);
        const double k1 = window_mean(p.history, t - W, t, false, c.drive), k0 = window_mean(p.history, t - 2 * W, t - W, false, c.drive);
        if (std::abs(t1 - t0) <= c.steady_tolerance * std::abs(t1) && std::abs(k1 - k0) <= c.steady_tolerance * std::abs(k1)) {
          p.steady_time = t;
          if (c.average_window == 0.0 && c.stop_when_steady) return finish(TransientEnd::steady);
        }
      }
    }
    if (p.steady_time >= 0.0 && c.average_window > 0.0 && p.averages.duration >= c.average_window && c.stop_when_steady)
      return finish(TransientEnd::steady);
    if (hooks.checkpoint && hooks.checkpoint_every > 0 && s.step % hooks.checkpoint_every == 0) {
      p.flow = s;
      hooks.checkpoint(p);
    }
  }
  return finish(p.steady_time >= 0.0 ? TransientEnd::steady : TransientEnd::end_time);
}

}  // namespace hsgsim::cfd
