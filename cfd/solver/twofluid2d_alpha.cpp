//! \file cfd/solver/twofluid2d_alpha.cpp
//! Stage 1 of TwoFluid2D::advance: the conservative alpha_s update with the solids face fluxes
//! of the last step, explicit, or with the solids pressure implicit (twofluid2d.hpp).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hsgsim::cfd::detail {

namespace {

// The implicit solids pressure: the flux that moves alpha from n to n+1 also carries the
// change of the solids-pressure force that the change of alpha makes,
//   dF_f = -G_f (delta_hi - delta_lo),  delta = alpha^{n+1} - alpha^n,
//   G_f = A_f / dist_f * dt / rho_s * (dp_s/dalpha)_f,
// the face's solids flux response to a solids-pressure difference when only the inertia
// resists it (drag and viscosity resist too, so this is the upper bound: the stabilising
// side), linearised about alpha^n and Theta^n. Solved for delta with the explicit increment as
// the source:  V_c delta_c / dt + sum_f G_f (delta_c - delta_nb) = -net_c(F), by the pressure
// correction's solver (CellSystem: the LDLT, or PFMG-CG to 1e-8 from the explicit increment).
// For a wave of number k, sigma = k dt c, the update behaves as the explicit one with the
// acoustic number squared sigma^2 / (1 + sigma^2) < 1: stable at any step for the alpha part
// of the wave (neutral, not dissipative; the viscosity and the drag damp it). Theta's share of
// the kinetic pressure stays lagged a step, so the step keeps the kinetic pressure's limit,
// damped by the viscosity (TwoFluidSpec::kinetic_acoustic_cfl); the frictional pressure, which diverges at packing and
// sets the explicit limit in a dense bed, has none. The correction vanishes in a steady state
// (delta = 0), so steady answers are those of the explicit scheme.
// The bounds: the explicit update alpha_low is in [0, alpha_max) (the step's positivity and
// packing limits), and the correction fluxes are limited face by face (Zalesak's flux-corrected
// transport) so that no cell gains more than 0.9 of its room to alpha_max or loses more than
// 0.9 of its alpha_low (none where alpha_low or the room is below 1e-12). Conservative to
// round-off whatever the linear solve's accuracy: alpha is updated from the (limited) face
// fluxes, interior faces only.
void implicit_update(StepContext& C, const std::vector<double>& net) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  TwoFluidCache& W = C.W;
  const double dt = C.dt, amax = C.amax;
  const int nx = C.nx, ny = C.ny, n = C.n;
  const std::size_t un = C.un, off = C.off;

  std::vector<double>& slope = W.ap_slope;
  slope.resize(un);
  for (std::size_t c = 0; c < un; ++c) slope[c] = std::max(C.cl.pressure_slope(o.alpha[c] + C.eps, o.theta[c]), 0.0);
  // every interior face once, x-faces then y-faces: f(face, low cell, high cell, A / distance)
  auto interior_faces = [&](auto&& f) {
    for (int j = 0; j < ny; ++j)
      for (int i = 1; i < nx; ++i) f(G.ux(i, j), G.c(i - 1, j), G.c(i, j), g.area_x(i, j) / (g.xc(i) - g.xc(i - 1)));
    for (int j = 1; j < ny; ++j)
      for (int i = 0; i < nx; ++i) f(off + G.vy(i, j), G.c(i, j - 1), G.c(i, j), g.area_y(i, j) / (g.yc(j) - g.yc(j - 1)));
  };
  std::vector<double>& Gf = W.ap_coef;
  Gf.assign(C.nf, 0.0);
  interior_faces([&](std::size_t f, std::size_t lo, std::size_t hi, double ad) { Gf[f] = ad * dt / C.rs * 0.5 * (slope[lo] + slope[hi]); });

  Eigen::VectorXd& b = W.ap_b;
  b.resize(n);
  W.ap_pattern.assemble(n, [&](SparsityCache& sink) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = g.cell(i, j);
        sink.add(c, c, g.volume(i, j) / dt);
        b(c) = -net[static_cast<std::size_t>(c)];
      }
    interior_faces([&](std::size_t f, std::size_t lo, std::size_t hi, double) { add_link(sink, static_cast<int>(lo), static_cast<int>(hi), Gf[f]); });
  });
  Eigen::VectorXd& d = W.ap_x;
  d.resize(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) d(g.cell(i, j)) = -dt * net[G.c(i, j)] / g.volume(i, j);  // the explicit increment
  C.rep.alpha_iterations = W.ap_system.solve(W.ap_pattern, b, d, C, 1e-8, "implicit solids pressure");

  // the correction fluxes (+x, +y), their in- and outflow per cell, Zalesak's limiter
  std::vector<double>& dF = W.ap_flux;
  dF.assign(C.nf, 0.0);
  std::vector<double>&pin = W.ap_in, &pout = W.ap_out;
  pin.assign(un, 0.0);
  pout.assign(un, 0.0);
  interior_faces([&](std::size_t f, std::size_t lo, std::size_t hi, double) {
    const double flux = -Gf[f] * (d(static_cast<Eigen::Index>(hi)) - d(static_cast<Eigen::Index>(lo)));
    dF[f] = flux;
    (flux > 0.0 ? pin[hi] : pin[lo]) += std::abs(flux);
    (flux > 0.0 ? pout[lo] : pout[hi]) += std::abs(flux);
  });
  // R+ (inflow allowed), R- (outflow allowed) per cell, from the explicit update alpha_low
  std::vector<double>&rp = W.ap_in, &rm = W.ap_out;  // overwritten in place: pin, pout read first
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = G.c(i, j);
      const double V = g.volume(i, j), low = o.alpha[c] - dt * net[c] / V;
      // a cell with (almost) no solids, or (almost) packed, takes no correction out, or in: in
      // the last 1e-12 of alpha the products of the room with V / dt lose their precision
      const double qp = amax - low > 1e-12 ? 0.9 * (amax - low) * V / dt : 0.0, qm = low > 1e-12 ? 0.9 * low * V / dt : 0.0;
      rp[c] = pin[c] > qp ? qp / pin[c] : 1.0;
      rm[c] = pout[c] > qm ? qm / pout[c] : 1.0;
    }
  int limited = 0;
  interior_faces([&](std::size_t f, std::size_t lo, std::size_t hi, double) {
    const double l = dF[f] > 0.0 ? std::min(rm[lo], rp[hi]) : std::min(rp[lo], rm[hi]);
    if (l < 1.0) {
      dF[f] *= l;
      ++limited;
    }
  });
  C.rep.limited_faces = limited;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double corr = (i + 1 < nx ? dF[G.ux(i + 1, j)] : 0.0) - (i > 0 ? dF[G.ux(i, j)] : 0.0) + (j + 1 < ny ? dF[off + G.vy(i, j + 1)] : 0.0) -
                          (j > 0 ? dF[off + G.vy(i, j)] : 0.0);
      const std::size_t c = G.c(i, j);
      s.alpha[c] = o.alpha[c] - dt * (net[c] + corr) / g.volume(i, j);
    }
  // the fluxes that carried alpha, for the swirl's and Theta's conservative transport
  W.ap_fs.resize(C.nf);
  W.ap_fg.resize(C.nf);
  for (std::size_t f = 0; f < C.nf; ++f) {
    W.ap_fs[f] = o.flux_s[f] + dF[f];
    W.ap_fg[f] = o.flux_g[f] - dF[f];
  }
  C.flux_s = &W.ap_fs;
  C.flux_g = &W.ap_fg;
}

}  // namespace

void update_alpha(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  const double dt = C.dt, amax = C.amax;
  const int nx = C.nx, ny = C.ny;
  const std::size_t un = C.un, off = C.off;

  std::vector<double>& net = C.W.ap_net;  // the net solids outflow of each cell [m^3/s]
  net.resize(un);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      net[G.c(i, j)] = o.flux_s[G.ux(i + 1, j)] - o.flux_s[G.ux(i, j)] + o.flux_s[off + G.vy(i, j + 1)] - o.flux_s[off + G.vy(i, j)];
  if (C.sp.implicit_solids_pressure) {
    implicit_update(C, net);
  } else {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) s.alpha[G.c(i, j)] = o.alpha[G.c(i, j)] - dt * net[G.c(i, j)] / g.volume(i, j);
  }
  const std::vector<double>& a1 = s.alpha;  // alpha^{n+1}
  for (std::size_t c = 0; c < un; ++c)
    if (!(a1[c] >= 0.0 && a1[c] < amax) || !std::isfinite(a1[c]))
      throw TwoFluidFailure(fmt::format("cell {} (i {}, j {}): alpha_s = {} at t = {} s; allowed 0 <= alpha_s < {}", c, c % un % static_cast<std::size_t>(nx),
                                        c / static_cast<std::size_t>(nx), a1[c], o.time + dt, amax));
}

}  // namespace hsgsim::cfd::detail
