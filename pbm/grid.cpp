#include "pbm/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::pbm {

Axis Axis::geometric(double min, double ratio, int n, bool from_zero) {
  if (!(min > 0.0) || !std::isfinite(min))
    throw std::invalid_argument(fmt::format("grid: min = {} kg; allowed: finite and > 0", min));
  if (!(ratio > 1.0) || !std::isfinite(ratio))
    throw std::invalid_argument(fmt::format("grid: ratio = {}; allowed: > 1", ratio));
  if (n < 1 || n > 4096)
    throw std::invalid_argument(fmt::format("grid: sections = {}; allowed: 1..4096", n));
  if (from_zero && n < 2)
    throw std::invalid_argument(fmt::format("grid: a liquid axis needs at least 2 sections (got {})", n));
  Axis a;
  a.ratio_ = ratio;
  a.from_zero_ = from_zero;
  const int ngeo = from_zero ? n - 1 : n;
  if (from_zero) a.edge_.push_back(0.0);
  for (int i = 0; i <= ngeo; ++i) a.edge_.push_back(min * std::pow(ratio, i));
  if (!std::isfinite(a.edge_.back()))
    throw std::invalid_argument(fmt::format("grid: min * ratio^sections overflows (min = {}, ratio = {}, sections = {})", min, ratio, n));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a.pivot_.push_back(from_zero && i == 0 ? 0.0 : 0.5 * (a.edge_[k] + a.edge_[k + 1]));
  }
  return a;
}

Axis Axis::none() {
  Axis a;
  a.edge_ = {0.0, 0.0};
  a.pivot_ = {0.0};
  a.tracked_ = false;
  return a;
}

double Axis::virtual_pivot() const {
  if (!tracked_) return 0.0;
  return pivot_.size() >= 2 && pivot_.back() > 0.0 ? ratio_ * pivot_.back() : 0.5 * (edge_.back() * (1.0 + ratio_));
}

int Axis::locate(double v) const {
  if (!tracked_) return 0;
  if (v >= edge_.back()) return size();
  const auto it = std::upper_bound(edge_.begin(), edge_.end(), v);
  const auto idx = static_cast<int>(it - edge_.begin()) - 1;
  return std::max(idx, 0);
}

Grid::Grid(Axis solid, Axis liquid) : solid_(std::move(solid)), liquid_(std::move(liquid)) {
  if (!solid_.tracked()) throw std::invalid_argument("grid: the solid-mass axis must be tracked");
  if (solid_.from_zero()) throw std::invalid_argument("grid: the solid-mass axis cannot start at zero");
}

namespace {
// Weights of a value v lying in section c of axis a on the two pivots around it.
void split_axis(const Axis& a, int c, double v, int idx[2], double w[2]) {
  if (!a.tracked() || a.size() == 1) {
    idx[0] = idx[1] = c;
    w[0] = 1.0;
    w[1] = 0.0;
    return;
  }
  const double xc = a.pivot(c);
  int lo, hi;
  if (v >= xc) { lo = c; hi = c + 1; } else { lo = c - 1; hi = c; }
  if (lo < 0) {  // below the first pivot (the first section's lower half): keep the mass
    idx[0] = idx[1] = 0;
    w[0] = v / xc;
    w[1] = 0.0;
    return;
  }
  const double xlo = a.pivot(lo);
  const double xhi = hi < a.size() ? a.pivot(hi) : a.virtual_pivot();
  const double lam = std::clamp((v - xlo) / (xhi - xlo), 0.0, 1.0);  // round-off guard only
  idx[0] = lo;
  idx[1] = hi;
  w[0] = 1.0 - lam;
  w[1] = lam;
}
}  // namespace

Split cell_average_split(const Grid& g, int ic, int jc, double x, double y) {
  Split s{};
  split_axis(g.solid(), ic, x, s.i, s.wi);
  if (s.wi[0] < 1.0 && s.wi[1] == 0.0) {
    // below the first solid pivot: fewer granules (x / x_0 of them) keep the solid mass, and
    // they carry all the liquid, y x_0 / x each, so that the liquid mass is kept as well
    y *= g.solid().pivot(0) / x;
    jc = g.liquid().locate(y);
    if (jc >= g.nl()) {  // that liquid lies beyond the grid: all of it goes outside
      s.j[0] = s.j[1] = g.nl();
      s.wj[0] = 1.0;
      s.wj[1] = 0.0;
      return s;
    }
  }
  split_axis(g.liquid(), jc, y, s.j, s.wj);
  return s;
}

}  // namespace hsgsim::pbm
