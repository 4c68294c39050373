//! \file cfd/solver/twofluid2d_swirl.cpp
//! Stage 3 of TwoFluid2D::advance: the swirl of both phases in one sparse solve (angular
//! momentum form; implicit viscous with the wall viscosities of stage 2, drag and upwind
//! convection with the fluxes of the alpha update), the torque of each side, and the slip of a
//! torque-fitted wall (twofluid2d.hpp).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hsgsim::cfd::detail {

void solve_swirl(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const auto& B = C.B;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  const std::vector<double>& a1 = s.alpha;  // alpha^{n+1}
  TwoFluidCache& W = C.W;
  StepReport& rep = C.rep;
  const std::vector<double>&mus = W.mus, &mug = W.mug, &K = W.K;
  const double dt = C.dt, eps = C.eps, rs = C.rs, rg = C.rg;
  const bool bdf2 = C.bdf2;
  const double a0 = C.a0, a1c = C.a1c, a2 = C.a2;
  const int nx = C.nx, ny = C.ny, n = C.n;
  const std::size_t un = C.un, off = C.off;

  SwirlProblem2D &sp = W.sp, &gp = W.gp;
  sp.grid = gp.grid = &g;
  sp.mu = mus;
  // sp.mu_x, sp.mu_y: the closures stage's face viscosities (mu(I) rheologies; empty otherwise)
  gp.mu = mug;
  sp.wall_w = [&C](double x, double y) { return C.wall_w(x, y); };
  gp.wall_w = [&C](double x, double y) { return C.wall_w_gas(x, y); };
  sp.wall_mu = W.wmu_s;
  gp.wall_mu = W.wmu_g;
  SwirlOperator &os = W.os, &og = W.og;
  swirl_viscous(sp, 0, os, false);
  swirl_viscous(gp, n, og, false);
  Triplets& T = os.triplets;  // both phases, and the terms below
  T.insert(T.end(), og.triplets.begin(), og.triplets.end());
  Eigen::VectorXd& b = W.b;
  b.resize(2 * n);
  b << os.b, og.b;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = g.cell(i, j);
      const auto uc = static_cast<std::size_t>(c);
      const double lev = swirl_lever(g, i), V = g.volume(i, j);
      T.emplace_back(c, c, -lev * V * rs * (a1[uc] + eps) / dt);
      b(c) -= lev * V * rs * (o.alpha[uc] + eps) * o.ws[uc] / dt;
      T.emplace_back(n + c, n + c, -lev * V * rg * (1.0 - a1[uc]) / dt);
      b(n + c) -= lev * V * rg * (1.0 - o.alpha[uc]) * o.wg[uc] / dt;
      if (bdf2) {  // the BDF2 inertia minus the Euler one (non-conservative form at alpha^{n+1})
        const double es = lev * V * rs * (a1[uc] + eps) / dt, eg = lev * V * rg * (1.0 - a1[uc]) / dt;
        T.emplace_back(c, c, -es * (a0 - 1.0));
        b(c) += es * ((a1c + 1.0) * o.ws[uc] + a2 * o.prev_ws[uc]);
        T.emplace_back(n + c, n + c, -eg * (a0 - 1.0));
        b(n + c) += eg * ((a1c + 1.0) * o.wg[uc] + a2 * o.prev_wg[uc]);
      }
      const double kd = lev * V * K[uc];
      T.emplace_back(c, c, -kd);
      T.emplace_back(c, n + c, kd);
      T.emplace_back(n + c, n + c, -kd);
      T.emplace_back(n + c, c, kd);
    }
  // implicit upwind convection of angular momentum with the fluxes of the alpha update
  auto convect = [&](int P, int N, int iP, int iN, double Fs, double Fg) {
    const double lP = swirl_lever(g, iP), lN = swirl_lever(g, iN);
    for (int ph = 0; ph < 2; ++ph) {
      const double m = (ph == 0 ? rs * Fs : rg * Fg);
      const int o_ = ph * n;
      // both directions always emitted (one of them 0): a fixed pattern
      const double mp = std::max(m, 0.0), mm = std::max(-m, 0.0);
      T.emplace_back(o_ + P, o_ + P, -mp * lP);
      T.emplace_back(o_ + N, o_ + P, mp * lP);
      T.emplace_back(o_ + N, o_ + N, -mm * lN);
      T.emplace_back(o_ + P, o_ + N, mm * lN);
    }
  };
  const std::vector<double>&Fs = *C.flux_s, &Fg = *C.flux_g;  // the fluxes that carried alpha
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) convect(g.cell(i - 1, j), g.cell(i, j), i - 1, i, Fs[G.ux(i, j)], Fg[G.ux(i, j)]);
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) convect(g.cell(i, j - 1), g.cell(i, j), i, i, Fs[off + G.vy(i, j)], Fg[off + G.vy(i, j)]);
  // gas through an open top: angular momentum leaves with outflow (inflow carries none)
  if (B[3].kind == BoundaryKind::open)
    for (int i = 0; i < nx; ++i) {
      const double F = o.flux_g[off + G.vy(i, ny)];
      T.emplace_back(n + g.cell(i, ny - 1), n + g.cell(i, ny - 1), -rg * std::max(F, 0.0) * swirl_lever(g, i));
    }
  const RowMatrix& A = W.swirl.build(T, 2 * n);
  Eigen::VectorXd &w = W.w, &w_last = W.w_last;
  w.resize(2 * n);
  w_last.resize(2 * n);
  for (std::size_t c = 0; c < un; ++c) {
    w(static_cast<Eigen::Index>(c)) = C.guess(o.ws, o.prev_ws, c);
    w(static_cast<Eigen::Index>(un + c)) = C.guess(o.wg, o.prev_wg, c);
    w_last(static_cast<Eigen::Index>(c)) = o.ws[c];
    w_last(static_cast<Eigen::Index>(un + c)) = o.wg[c];
  }
  // pfmg: the solids' swirl by multigrid, the gas' (inertia and drag against a tiny viscosity) by its diagonal
  if (!solve_system(W.swirl_solver, A, b, w, rep, C.sp.velocity_solver, {GridBlock{0, nx, ny, true}, GridBlock{n, nx, ny, false}},
                    C.ex > 0.0 ? &w_last : nullptr))
    throw TwoFluidFailure(fmt::format("swirl: singular system at t = {} s", o.time + dt));
  for (std::size_t c = 0; c < un; ++c) {
    s.ws[c] = w(static_cast<Eigen::Index>(c));
    s.wg[c] = w(static_cast<Eigen::Index>(un + c));
  }
  rep.torque.fill(0.0);
  rep.torque_solids.fill(0.0);
  for (const auto& e : os.walls) {
    const double t = e.k_cell * w(e.cell) + e.k_wall;
    rep.torque[static_cast<std::size_t>(e.side)] += t;
    rep.torque_solids[static_cast<std::size_t>(e.side)] += t;
  }
  for (const auto& e : og.walls) rep.torque[static_cast<std::size_t>(e.side)] += e.k_cell * w(e.cell + n) + e.k_wall;
  // a torque-fitted wall: the slip follows the torque error e = (T - T_m) sign(T_m) (the wall
  // drags less as s grows, whichever way it turns), backward Euler in the torque's direct
  // dependence on the slip: at the cells' velocities the wall's part of the torque goes as
  // (1 - s), de/ds = -sign(T_m) T_wall / (1 - s) <= 0, so the slip cannot ring at any step
  // (explicit, it rang in a two-step cycle once dt |de/ds| / (|T_m| slip_response) reached 2:
  // the disc impeller at 16 x 48 with the implicit solids pressure's 1 ms steps)
  for (int side = 0; side < 4; ++side) {
    const Boundary2D& bd = B[static_cast<std::size_t>(side)];
    if (bd.kind != BoundaryKind::wall || bd.solids.kind != WallKind::torque_fitted) continue;
    const double Tm = bd.solids.measured_torque, Tw = rep.torque[static_cast<std::size_t>(side)], sign = Tm > 0.0 ? 1.0 : -1.0;
    double wall_part = 0.0;
    for (const auto& e : os.walls)
      if (static_cast<int>(e.side) == side) wall_part += e.k_wall;
    const double dedS = o.slip < 1.0 ? std::min(-sign * wall_part / (1.0 - o.slip), 0.0) : 0.0;
    const double next = o.slip + dt * sign * (Tw - Tm) / (std::abs(Tm) * C.sp.slip_response - dt * dedS);
    s.slip = std::clamp(next, 0.0, 0.999);
    rep.slip_saturated = s.slip != next;
  }
  rep.slip = s.slip;
}

}  // namespace hsgsim::cfd::detail
