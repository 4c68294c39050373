#include "pbm/mechanisms/growth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::pbm {

namespace {
// Koren's limiter: third-order (kappa = 1/3) upwind-biased where smooth, TVD bounded
// (0 <= phi <= 2 min(1, r)). Koren (1993), in Numerical Methods for Advection-Diffusion
// Problems, Vieweg.
double koren(double r) { return std::max(0.0, std::min({2.0 * r, (1.0 + 2.0 * r) / 3.0, 2.0})); }
}  // namespace

Growth::Growth(const Grid& grid, GrowthSpec spec)
    : grid_(grid), spec_(std::move(spec)), layout_{grid.cells(), static_cast<int>(spec_.factor.size())} {
  if (!(spec_.rate >= 0.0) || !std::isfinite(spec_.rate))
    throw std::invalid_argument(fmt::format("{}: rate = {}; allowed: finite and >= 0", name(), spec_.rate));
  if (!(spec_.end > spec_.start))
    throw std::invalid_argument(fmt::format("{}: end = {} s must be after start = {} s", name(), spec_.end, spec_.start));
  if (spec_.total != 0.0) {
    if (!(spec_.total > 0.0) || !std::isfinite(spec_.total))
      throw std::invalid_argument(fmt::format("{}: total = {} kg/s; allowed: finite and > 0", name(), spec_.total));
    if (spec_.volume.size() != spec_.factor.size())
      throw std::invalid_argument(fmt::format("{}: {} compartment volumes for {} compartments", name(), spec_.volume.size(), spec_.factor.size()));
    spec_.rate = 1.0;  // the law's shape; scale() sets the rate
  }
  axis_ = spec_.axis == GrowthAxis::solid ? &grid_.solid() : &grid_.liquid();
  if (!axis_->tracked()) throw std::invalid_argument("rewetting needs a liquid-mass grid ([pbm.grid] liquid_mass)");
  const Axis& other = spec_.axis == GrowthAxis::solid ? grid_.liquid() : grid_.solid();
  lines_ = other.size();
  const int n = axis_->size();
  for (int p = 0; p < n; ++p) {
    const bool lg = axis_->edge(p) > 0.0;
    log_.push_back(lg);
    width_.push_back(lg ? std::log(axis_->edge(p + 1) / axis_->edge(p)) : axis_->edge(p + 1) - axis_->edge(p));
  }
  g_.resize(static_cast<std::size_t>(lines_) * (n + 1));
  for (int o = 0; o < lines_; ++o)
    for (int e = 0; e <= n; ++e) {
      const double m = axis_->edge(e);
      const double xo = other.pivot(o);
      const double x = spec_.axis == GrowthAxis::solid ? m : xo;
      const double yv = spec_.axis == GrowthAxis::solid ? xo : m;
      g_[static_cast<std::size_t>(o) * (n + 1) + e] = e == 0 ? 0.0 : speed(x, yv);  // nothing enters from below
    }
}

double Growth::speed(double x, double y) const {
  switch (spec_.law) {
    case GrowthLaw::constant: return spec_.rate;
    case GrowthLaw::mass: return spec_.rate * x;
    case GrowthLaw::surface: {
      const double l = granule_diameter(x, y, spec_.material);
      return spec_.rate * std::numbers::pi * l * l;
    }
  }
  return 0.0;
}

int Growth::cell_of(int o, int p) const {
  return spec_.axis == GrowthAxis::solid ? grid_.cell(p, o) : grid_.cell(o, p);
}

std::vector<double> Growth::breakpoints() const { return window_breakpoints(spec_.start, spec_.end); }

template <class Flux>
void Growth::for_each_flux(const double* y, Flux&& flux) const {
  const int n = axis_->size();
  const int K = layout_.K;
  for (int k = 0; k < K; ++k) {
    const double f = spec_.factor[static_cast<std::size_t>(k)];
    if (f == 0.0) continue;
    for (int o = 0; o < lines_; ++o) {
      const double* g = g_.data() + static_cast<std::size_t>(o) * (n + 1);
      // density per unit coordinate of max(N, 0): no flux ever leaves an empty or negative cell
      auto q = [&](int p) { return std::max(y[layout_.n(cell_of(o, p), k)], 0.0) / width_[static_cast<std::size_t>(p)]; };
      for (int e = 1; e <= n; ++e) {  // edge e between sections e-1 (upwind) and e
        const int up = e - 1;
        double qf = q(up);
        if (e < n && up >= 1 && log_[static_cast<std::size_t>(up - 1)]) {
          const double dm = qf - q(up - 1), dp = q(e) - qf;
          if (dm * dp > 0.0) qf += 0.5 * koren(dp / dm) * dm;
        }
        // number flux [1/(m3 s)] = dm/dt * density per unit mass at the edge
        const double m = axis_->edge(e);
        const double per_mass = log_[static_cast<std::size_t>(up)] ? qf / m : qf;
        const double F = f * g[e] * per_mass;
        if (F != 0.0) flux(k, o, up, e, m, F);
      }
    }
  }
}

double Growth::scale(const double* y) const {
  if (!(spec_.total > 0.0)) return 1.0;
  const int n = axis_->size();
  const bool solid = spec_.axis == GrowthAxis::solid;
  // the mass rate of the scheme at unit scale: a flux F from section up to e moves F granules
  // from the pivot of up to that of e (to the edge m, outside, at the top)
  double rate = 0.0;
  for_each_flux(y, [&](int k, int o, int up, int e, double m, double F) {
    const int c = cell_of(o, up);
    const double from = solid ? grid_.xs(c) : grid_.yl(c);
    const double to = e < n ? (solid ? grid_.xs(cell_of(o, e)) : grid_.yl(cell_of(o, e))) : m;
    rate += spec_.volume[static_cast<std::size_t>(k)] * F * (to - from);
  });
  return rate > 0.0 ? spec_.total / rate : 0.0;
}

void Growth::add_rates(double t, const double* y, double* dydt) const {
  if (!active(t)) return;
  const int n = axis_->size();
  const bool solid = spec_.axis == GrowthAxis::solid;
  const double s = scale(y);
  if (s == 0.0) return;
  for_each_flux(y, [&](int k, int o, int up, int e, double m, double F0) {
    const double F = s * F0;
    dydt[layout_.n(cell_of(o, up), k)] -= F;
    if (e < n) {
      dydt[layout_.n(cell_of(o, e), k)] += F;
    } else {
      const int c = cell_of(o, up);
      dydt[layout_.out(k, kOutNumber)] += F;
      dydt[layout_.out(k, kOutSolid)] += F * (solid ? m : grid_.xs(c));
      dydt[layout_.out(k, kOutLiquid)] += F * (solid ? grid_.yl(c) : m);
    }
  });
}

void Growth::add_jacobian_diagonal(double t, const double* y, double* diag) const {
  if (!active(t)) return;
  const int n = axis_->size();
  const double s = scale(y);  // with a total: the factor of the current state (its own dependence on y left to GMRES)
  for (int k = 0; k < layout_.K; ++k) {
    const double f = spec_.factor[static_cast<std::size_t>(k)];
    if (f == 0.0) continue;
    for (int o = 0; o < lines_; ++o)
      for (int p = 0; p < n; ++p) {
        const double m = axis_->edge(p + 1);
        const double per = log_[static_cast<std::size_t>(p)] ? 1.0 / (m * width_[static_cast<std::size_t>(p)])
                                                             : 1.0 / width_[static_cast<std::size_t>(p)];
        diag[layout_.n(cell_of(o, p), k)] -= s * f * g_[static_cast<std::size_t>(o) * (n + 1) + p + 1] * per;
      }
  }
}

}  // namespace hsgsim::pbm
