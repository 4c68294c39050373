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

double mass_percentile(std::vector<std::array<double, 2>> dm, double p) {
  std::sort(dm.begin(), dm.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  double total = 0.0;
  for (const auto& e : dm) total += e[1];
  if (!(total > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // cumulative mass fraction F at each pivot diameter, each pivot holding its mass at its
  // centre (F rises through half of it before the pivot): interpolate ln d linearly in F
  double cum = 0.0;
  double prev_F = 0.0, prev_d = dm.front()[0];
  for (const auto& [d, m] : dm) {
    const double F = (cum + 0.5 * m) / total;
    if (F >= p) {
      if (F == prev_F) return d;
      const double w = (p - prev_F) / (F - prev_F);
      return std::exp(std::log(prev_d) + w * (std::log(d) - std::log(prev_d)));
    }
    cum += m;
    prev_F = F;
    prev_d = d;
  }
  return dm.back()[0];
}

VesselSummary summarise(const Grid& g, const Layout& L, const std::vector<double>& volume, const KernelParams& material,
                        const double* y) {
  VesselSummary s;
  std::vector<std::array<double, 2>> dm;
  dm.reserve(static_cast<std::size_t>(g.cells()));
  for (int c = 0; c < g.cells(); ++c) {
    double n = 0.0;
    for (int k = 0; k < L.K; ++k) n += volume[static_cast<std::size_t>(k)] * y[L.n(c, k)];
    s.number += n;
    s.solid_mass += n * g.xs(c);
    s.liquid_mass += n * g.yl(c);
    if (n > 0.0) dm.push_back({granule_diameter(g.xs(c), g.yl(c), material), n * (g.xs(c) + g.yl(c))});
  }
  for (int k = 0; k < L.K; ++k) {
    const double v = volume[static_cast<std::size_t>(k)];
    s.outside_number += v * y[L.out(k, kOutNumber)];
    s.outside_solid += v * y[L.out(k, kOutSolid)];
    s.outside_liquid += v * y[L.out(k, kOutLiquid)];
  }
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
