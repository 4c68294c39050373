//! \file cfd/solver/twofluid2d_checks.cpp
//! Stage 7 of TwoFluid2D::advance: the new state checked (Theta > 0 and finite, w_s, p and
//! the fluxes finite: TwoFluidFailure naming the cell or face), the time, the last step's
//! fields (for BDF2 and the first guesses) and the step's report (twofluid2d.hpp).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hsgsim::cfd::detail {

void check_and_report(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  StepReport& rep = C.rep;
  const std::vector<double>&us = s.us, &vs = s.vs;
  const double dt = C.dt, amax = C.amax, band = C.band, rs = C.rs;
  const int nx = C.nx, ny = C.ny;
  const std::size_t nf = C.nf;

  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = G.c(i, j);
      auto bad = [&](const char* field, double v, const char* allowed) {
        throw TwoFluidFailure(fmt::format("cell {} (i {}, j {}; x {:.4g} m, y {:.4g} m): {} = {} at t = {:.6g} s; allowed: {}", c, i, j, g.xc(i),
                                          g.yc(j), field, v, o.time + dt, allowed));
      };
      if (!(s.theta[c] > 0.0) || !std::isfinite(s.theta[c])) bad("Theta", s.theta[c], "finite and > 0");
      if (!std::isfinite(s.ws[c])) bad("w_s", s.ws[c], "finite");
      if (!std::isfinite(s.p[c])) bad("p", s.p[c], "finite");
    }
  for (std::size_t f = 0; f < nf; ++f)
    if (!std::isfinite(s.flux_s[f]) || !std::isfinite(s.flux_g[f]))
      throw TwoFluidFailure(fmt::format("face {}: a non-finite flux at t = {:.6g} s", f, o.time + dt));
  s.time = o.time + dt;
  s.step = o.step + 1;
  s.dt = dt;
  if (C.sp.bdf2 || C.sp.extrapolate_guess) {
    s.prev_alpha = o.alpha;
    s.prev_ws = o.ws;
    s.prev_wg = o.wg;
    s.prev_us = o.us;
    s.prev_ug = o.ug;
    s.prev_vs = o.vs;
    s.prev_vg = o.vg;
  } else {
    // neither uses them: none kept (a state handed on from a run that kept them would otherwise
    // carry a stale x^{n-1} to a later BDF2 run)
    for (auto* v : {&s.prev_alpha, &s.prev_ws, &s.prev_wg, &s.prev_us, &s.prev_ug, &s.prev_vs, &s.prev_vg}) v->clear();
  }
  rep.dt = dt;
  rep.time = s.time;
  double vsum = 0.0, vol = 0.0, th = 0.0, ke = 0.0, amx = 0.0;
  int band_cells = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = G.c(i, j);
      const double V = g.volume(i, j), a = s.alpha[c];
      vsum += a * V;
      vol += V;
      th += a * V * s.theta[c];
      const auto u = cell_velocity(g, us, vs, i, j);
      ke += 0.5 * rs * a * V * (u[0] * u[0] + u[1] * u[1] + s.ws[c] * s.ws[c]);
      amx = std::max(amx, a);
      if (a > amax - band) ++band_cells;
    }
  rep.solids_volume = vsum;
  rep.mean_alpha = vsum / vol;
  rep.mean_theta = vsum > 0.0 ? th / vsum : 0.0;
  rep.kinetic_energy = ke;
  rep.max_alpha = amx;
  rep.packing_cells = band_cells;
}

}  // namespace hsgsim::cfd::detail
