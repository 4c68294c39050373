#include "pbm/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsgsim::pbm {

double moment(const Grid& g, const Layout& L, const double* y, int comp, int k, int l) {
  double s = 0.0;
  for (int c = 0; c < g.cells(); ++c) {
    const double n = y[L.n(c, comp)];
    if (n == 0.0) continue;
    s += n * (k ? std::pow(g.xs(c), k) : 1.0) * (l ? std::pow(g.yl(c), l) : 1.0);
  }
  return s;
}

Lowest lowest_number(const Grid& g, const Layout& L, const double* y) {
  Lowest low;
  bool first = true;
  for (int c = 0; c < L.cells; ++c)
    for (int k = 0; k < L.K; ++k) {
      const double v = y[L.n(c, k)];
      if (first || v < low.value) {
        low = {v, k, c / g.nl(), c % g.nl()};
        first = false;
      }
    }
  return low;
}

Component component_of(const Grid& g, const Layout& L, std::size_t index) {
  Component c;
  if (index < L.number_size()) {
    const auto cell = static_cast<int>(index / static_cast<std::size_t>(L.K));
    c.compartment = static_cast<int>(index % static_cast<std::size_t>(L.K));
    c.solid_section = cell / g.nl();
    c.liquid_section = cell % g.nl();
  } else if (index < L.size()) {
    const std::size_t o = index - L.number_size();
    c.compartment = static_cast<int>(o / 3);
    c.outside = static_cast<int>(o % 3);
  }
  return c;
}

Bin pivot_bin(const Axis& a, int i) {
  if (!a.tracked()) return {};
  const int n = a.size();
  const double x = a.pivot(i), half = std::sqrt(a.ratio());
  auto between = [&](int lo) {  // the bound between pivots lo and lo + 1
    const double p = a.pivot(lo), q = a.pivot(lo + 1);
    return p > 0.0 ? std::sqrt(p * q) : a.edge(lo + 1);
  };
  Bin b;
  b.lo = i > 0 ? between(i - 1) : (x > 0.0 ? x / half : 0.0);
  b.hi = i + 1 < n ? between(i) : x * half;
  return b;
}

double mass_percentile(const std::vector<SizeBin>& bins, double p) {
  // F(u), u = ln d, is piecewise linear: each bin adds slope m / (u_hi - u_lo) on its
  // interval (a zero-width bin adds a jump). Sweep the interval ends in order.
  struct Event { double u, slope, jump; };
  std::vector<Event> ev;
  ev.reserve(2 * bins.size());
  double total = 0.0;
  for (const auto& b : bins) {
    if (!(b.mass > 0.0)) continue;
    total += b.mass;
    const double lo = std::log(b.d_lo), hi = std::log(b.d_hi);
    if (hi > lo) {
      ev.push_back({lo, b.mass / (hi - lo), 0.0});
      ev.push_back({hi, -b.mass / (hi - lo), 0.0});
    } else {
      ev.push_back({lo, 0.0, b.mass});
    }
  }
  if (!(total > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  std::sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) { return a.u < b.u; });
  const double target = p * total;
  double F = 0.0, slope = 0.0, u = ev.front().u;
  for (const Event& e : ev) {
    const double Fe = F + slope * (e.u - u);  // F just below e.u
    if (Fe >= target) return std::exp(u + (slope > 0.0 ? (target - F) / slope : 0.0));
    F = Fe + e.jump;
    u = e.u;
    if (F >= target) return std::exp(u);
    slope += e.slope;
  }
  return std::exp(u);
}

VesselSummary summarise(const Grid& g, const Layout& L, const std::vector<double>& volume, const KernelParams& material,
                        const double* y) {
  VesselSummary s;
  double d2 = 0.0, d3 = 0.0;  // sum n d^2, sum n d^3
  std::vector<SizeBin> dm;
  dm.reserve(static_cast<std::size_t>(g.cells()));
  for (int c = 0; c < g.cells(); ++c) {
    double n = 0.0;
    for (int k = 0; k < L.K; ++k) n += volume[static_cast<std::size_t>(k)] * y[L.n(c, k)];
    s.number += n;
    s.solid_mass += n * g.xs(c);
    s.liquid_mass += n * g.yl(c);
    if (n > 0.0) {
      const double d = granule_diameter(g.xs(c), g.yl(c), material);
      d2 += n * d * d;
      d3 += n * d * d * d;
      const int i = c / g.nl(), j = c % g.nl();
      const Bin bx = pivot_bin(g.solid(), i), by = pivot_bin(g.liquid(), j);
      dm.push_back({granule_diameter(bx.lo, by.lo, material), granule_diameter(bx.hi, by.hi, material), n * (g.xs(c) + g.yl(c))});
    }
  }
  for (int k = 0; k < L.K; ++k) {
    const double v = volume[static_cast<std::size_t>(k)];
    s.outside_number += v * y[L.out(k, kOutNumber)];
    s.outside_solid += v * y[L.out(k, kOutSolid)];
    s.outside_liquid += v * y[L.out(k, kOutLiquid)];
  }
  if (s.outside_number > 0.0) {
    const double d = granule_diameter(s.outside_solid / s.outside_number, s.outside_liquid / s.outside_number, material);
    d2 += s.outside_number * d * d;
    d3 += s.outside_number * d * d * d;
  }
  s.d32 = d2 > 0.0 ? d3 / d2 : std::numeric_limits<double>::quiet_NaN();
  s.envelope_volume = ((s.solid_mass + s.outside_solid) / material.solid_density + (s.liquid_mass + s.outside_liquid) / material.liquid_density) /
                      (1.0 - material.porosity);
  if (dm.empty()) {
    s.d10 = s.d50 = s.d90 = std::numeric_limits<double>::quiet_NaN();
  } else {
    s.d10 = mass_percentile(dm, 0.1);
    s.d50 = mass_percentile(dm, 0.5);
    s.d90 = mass_percentile(dm, 0.9);
  }
  return s;
}

}  // namespace hsgsim::pbm
