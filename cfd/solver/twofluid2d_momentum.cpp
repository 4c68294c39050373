//! \file cfd/solver/twofluid2d_momentum.cpp
//! Stage 4 of TwoFluid2D::advance: the in-plane momentum predictor of each phase
//! (cfd::assemble_momentum: full stress, hoop stress, the centrifugal force of the new swirl;
//! implicit viscous and own drag, explicit upwind convection, the solids pressure gradient in
//! either form and the gas pressure of the last step) (twofluid2d.hpp). In two parts, so that
//! the assembly (everything but the centrifugal force, which needs stage 3's swirl) can run
//! beside the swirl's solve: assemble_momentum_phase, then solve_momentum_phase adds the
//! centrifugal force to the right side and solves.
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <functional>

#include <fmt/format.h>

namespace hsgsim::cfd::detail {

void prepare_momentum(StepContext& C) { C.W.zeros.assign(C.un, 0.0); }

void assemble_momentum_phase(StepContext& C, int k) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const auto& B = C.B;
  const TwoFluidState& o = C.o;
  const std::vector<double>& a1 = C.s.alpha;  // alpha^{n+1}
  TwoFluidCache& W = C.W;
  const std::vector<double>&mus = W.mus, &mug = W.mug, &lam = W.lam, &ps = W.ps, &K = W.K;
  const std::array<std::vector<double>, 4>& wfrac_s = W.wfrac_s;
  const double dt = C.dt, eps = C.eps, rs = C.rs, rg = C.rg;
  const bool bdf2 = C.bdf2, alpha_form = C.alpha_form;
  const double a0 = C.a0, a1c = C.a1c, a2 = C.a2;
  const int nx = C.nx, ny = C.ny;

  auto shear_factor = [&](int side, bool gas_phase) {
    const Boundary2D& b = B[static_cast<std::size_t>(side)];
    if (b.kind != BoundaryKind::wall) return 0.0;
    if (gas_phase) return b.gas_free_slip ? 0.0 : 1.0;
    return b.solids.kind == WallKind::free_slip ? 0.0 : 1.0;
  };
  const bool gas_phase = k == 1;
  const double rho = gas_phase ? rg : rs;
  const auto& u0 = gas_phase ? o.ug : o.us;
  const auto& v0 = gas_phase ? o.vg : o.vs;
  const auto& u_other = gas_phase ? o.us : o.ug;
  const auto& v_other = gas_phase ? o.vs : o.vg;
  const auto& u_prev = gas_phase ? o.prev_ug : o.prev_us;
  const auto& v_prev = gas_phase ? o.prev_vg : o.prev_vs;
  auto frac = [&](std::size_t c) { return gas_phase ? 1.0 - a1[c] : a1[c] + eps; };
  auto frac_p = [&](std::size_t c) { return gas_phase ? 1.0 - a1[c] : a1[c]; };  // the pressure force
  TwoFluidCache::Phase& P = W.ph[static_cast<std::size_t>(k)];
  MomentumProblem2D& mp = P.mp;
  mp.grid = &g;
  mp.mu = gas_phase ? mug : mus;
  mp.lambda = gas_phase ? W.zeros : lam;
  mp.p = gas_phase || alpha_form ? W.zeros : ps;  // alpha form: the force is added per face below
  mp.centrifugal.clear();                         // added to the right side by solve_momentum_phase
  auto zero = [](double, double) { return 0.0; };
  mp.source_x = zero;
  mp.source_y = zero;
  mp.wall_u = zero;
  if (gas_phase) {
    // the gas velocity through an open top (Dirichlet for the predictor); kept in mp for
    // solve_momentum_phase, so it holds the step's context, not this function's locals
    mp.wall_v = [&C](double x, double y) {
      const Geo& Gc = C.G;
      if (C.B[3].kind != BoundaryKind::open || y != Gc.yf(Gc.ny)) return 0.0;
      const auto& e = C.g.x_edges();
      const auto it = std::upper_bound(e.begin(), e.end(), x);
      const int i = std::clamp(static_cast<int>(it - e.begin()) - 1, 0, Gc.nx - 1);
      return C.o.vg[Gc.vy(i, Gc.ny)];
    };
  } else {
    mp.wall_v = zero;
  }
  for (int side = 0; side < 4; ++side) {
    mp.wall_shear[static_cast<std::size_t>(side)] = shear_factor(side, gas_phase);
    const Boundary2D& bd = B[static_cast<std::size_t>(side)];
    if (gas_phase || bd.kind != BoundaryKind::wall || bd.solids.kind != WallKind::johnson_jackson) continue;
    // Johnson-Jackson: each corner the mean of its wall faces' mu_w / mu
    const auto& fr = wfrac_s[static_cast<std::size_t>(side)];
    const std::size_t len = fr.size();
    auto& at_ = mp.wall_shear_at[static_cast<std::size_t>(side)];
    at_.resize(len + 1);
    for (std::size_t q = 0; q <= len; ++q) at_[q] = q == 0 ? fr[0] : q == len ? fr[len - 1] : 0.5 * (fr[q - 1] + fr[q]);
  }
  mp.diag_u.assign(G.nxf(), 0.0);
  mp.force_u.assign(G.nxf(), 0.0);
  mp.diag_v.assign(G.nyf(), 0.0);
  mp.force_v.assign(G.nyf(), 0.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const std::size_t f = G.ux(i, j), a = G.c(i - 1, j), b = G.c(i, j);
      const double V = G.vol_u(i, j), af = 0.5 * (frac(a) + frac(b)), kf = 0.5 * (K[a] + K[b]);
      const double u = u0[f];
      // upwind advective derivatives
      const double dudx = u > 0.0 ? (u - u0[G.ux(i - 1, j)]) / (G.xf(i) - G.xf(i - 1)) : (u0[G.ux(i + 1, j)] - u) / (G.xf(i + 1) - G.xf(i));
      const double vbar = 0.25 * (v0[G.vy(i - 1, j)] + v0[G.vy(i, j)] + v0[G.vy(i - 1, j + 1)] + v0[G.vy(i, j + 1)]);
      double dudy = 0.0;
      if (vbar > 0.0 && j > 0) dudy = (u - u0[G.ux(i, j - 1)]) / (g.yc(j) - g.yc(j - 1));
      else if (vbar < 0.0 && j + 1 < ny) dudy = (u0[G.ux(i, j + 1)] - u) / (g.yc(j + 1) - g.yc(j));
      const double inertia_u = bdf2 ? (-a1c * u - a2 * u_prev[f]) / dt : u / dt;
      mp.diag_u[f] = V * (rho * af * a0 / dt + kf);
      mp.force_u[f] = V * (rho * af * (inertia_u - u * dudx - vbar * dudy) + kf * u_other[f] -
                           0.5 * (frac_p(a) + frac_p(b)) * (o.p[b] - o.p[a]) / (g.xc(i) - g.xc(i - 1)));
      if (alpha_form && !gas_phase)
        mp.force_u[f] -= V * 0.5 * (W.pprime[a] + W.pprime[b]) * (a1[b] - a1[a]) / (g.xc(i) - g.xc(i - 1));
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t f = G.vy(i, j), a = G.c(i, j - 1), b = G.c(i, j);
      const double V = G.vol_v(i, j), af = 0.5 * (frac(a) + frac(b)), kf = 0.5 * (K[a] + K[b]);
      const double v = v0[f];
      const double dvdy = v > 0.0 ? (v - v0[G.vy(i, j - 1)]) / (G.yf(j) - G.yf(j - 1)) : (v0[G.vy(i, j + 1)] - v) / (G.yf(j + 1) - G.yf(j));
      const double ubar = 0.25 * (u0[G.ux(i, j - 1)] + u0[G.ux(i + 1, j - 1)] + u0[G.ux(i, j)] + u0[G.ux(i + 1, j)]);
      double dvdx = 0.0;
      if (ubar > 0.0 && i > 0) dvdx = (v - v0[G.vy(i - 1, j)]) / (g.xc(i) - g.xc(i - 1));
      else if (ubar < 0.0 && i + 1 < nx) dvdx = (v0[G.vy(i + 1, j)] - v) / (g.xc(i + 1) - g.xc(i));
      const double ap = 0.5 * (frac_p(a) + frac_p(b));
      const double inertia_v = bdf2 ? (-a1c * v - a2 * v_prev[f]) / dt : v / dt;
      mp.diag_v[f] = V * (rho * af * a0 / dt + kf);
      mp.force_v[f] = V * (rho * af * (inertia_v - ubar * dvdx - v * dvdy - C.sp.gravity) + kf * v_other[f] -
                           ap * (o.p[b] - o.p[a]) / (g.yc(j) - g.yc(j - 1)));
      if (alpha_form && !gas_phase)
        mp.force_v[f] -= V * 0.5 * (W.pprime[a] + W.pprime[b]) * (a1[b] - a1[a]) / (g.yc(j) - g.yc(j - 1));
    }
  P.diag = -assemble_momentum(mp, W.momentum[static_cast<std::size_t>(k)], P.b).diagonal();  // the pressure correction's D_k
}

void solve_momentum_phase(StepContext& C, int k, StepReport& rep) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  const TwoFluidState& s = C.s;
  TwoFluidCache& W = C.W;
  const int nx = C.nx, ny = C.ny;
  const bool gas_phase = k == 1;
  TwoFluidCache::Phase& P = W.ph[static_cast<std::size_t>(k)];
  // the centrifugal force of the new swirl, rho alpha w^2 / r at the cells
  if (G.axi) {
    const std::vector<double>& a1 = s.alpha;
    const std::vector<double>& w = gas_phase ? s.wg : s.ws;
    const double rho = gas_phase ? C.rg : C.rs;
    P.cen.resize(C.un);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = G.c(i, j);
        P.cen[c] = rho * (gas_phase ? 1.0 - a1[c] : a1[c] + C.eps) * w[c] * w[c] / g.xc(i);
      }
    add_centrifugal(g, P.cen, P.b);
  }
  const RowMatrix& A = W.momentum[static_cast<std::size_t>(k)].matrix();
  const auto& u0 = gas_phase ? o.ug : o.us;
  const auto& v0 = gas_phase ? o.vg : o.vs;
  const auto& u1 = gas_phase ? o.prev_ug : o.prev_us;
  const auto& v1 = gas_phase ? o.prev_vg : o.prev_vs;
  P.x.resize(P.b.size());
  P.x_last.resize(P.b.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const int row = j * (nx - 1) + i - 1;
      P.x(row) = C.guess(u0, u1, G.ux(i, j));
      P.x_last(row) = u0[G.ux(i, j)];
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int row = (nx - 1) * ny + (j - 1) * nx + i;
      P.x(row) = C.guess(v0, v1, G.vy(i, j));
      P.x_last(row) = v0[G.vy(i, j)];
    }
  // pfmg: the solids' u and v faces by multigrid, in turn; the gas' system (inertia and
  // drag against a tiny viscosity: one or two ILU iterations) by ILU
  std::vector<GridBlock> blocks;
  if (!gas_phase) blocks = {GridBlock{0, nx - 1, ny, true}, GridBlock{(nx - 1) * ny, nx, ny - 1, true}};
  if (!solve_system(W.momentum_solver[static_cast<std::size_t>(k)], A, P.b, P.x, rep, C.sp.velocity_solver, blocks, C.ex > 0.0 ? &P.x_last : nullptr))
    throw TwoFluidFailure(fmt::format("{} momentum: singular system at t = {} s", gas_phase ? "gas" : "solids", o.time + C.dt));
  momentum_velocities(P.mp, P.x, P.v);
}

}  // namespace hsgsim::cfd::detail
