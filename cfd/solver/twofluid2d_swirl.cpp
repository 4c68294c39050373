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
  SwirlFaces &fs = W.fs, &fg = W.fg;
  swirl_faces(sp, fs);
  swirl_faces(gp, fg);
  // Row by row (the solids' rows, then the gas'), each row's entries in the order of its
  // columns, each once; each entry sums its terms in the order of the terms: the viscous faces
  // west, east, the walls west, east, the faces south, north, the walls south, north; the
  // inertia (and BDF2's), the drag; the convection west, east, south, north; the gas' outflow
  // through an open top. The implicit upwind convection of angular momentum has the fluxes of
  // the alpha update: a face between cells P < N with mass flux m (rho F) puts max(m, 0) l_P on
  // N's row at P and takes it from P's diagonal, max(-m, 0) l_N on P's row at N and takes it
  // from N's diagonal (l the lever arm; both directions always emitted, one of them 0, so that
  // the pattern does not depend on the flux signs).
  const std::vector<double>&Fs = *C.flux_s, &Fg = *C.flux_g;  // the fluxes that carried alpha
  const bool open_top = B[3].kind == BoundaryKind::open;
  Eigen::VectorXd& b = W.b;
  b.resize(2 * n);
  const RowMatrix& A = W.swirl.assemble(2 * n, [&](SparsityCache& sink) {
    for (int ph = 0; ph < 2; ++ph) {
      const bool gas = ph == 1;
      const SwirlFaces& f = gas ? fg : fs;
      const std::vector<double>& F = gas ? Fg : Fs;
      const std::vector<double>&w0 = gas ? o.wg : o.ws, &w_prev = gas ? o.prev_wg : o.prev_ws;
      const double rho = gas ? rg : rs;
      const int o_ = ph * n;  // this phase's rows and columns
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int c = g.cell(i, j);
          const auto uc = static_cast<std::size_t>(c);
          const double lev = swirl_lever(g, i), V = g.volume(i, j);
          const std::size_t rw = static_cast<std::size_t>(j * (nx + 1) + i), zs = static_cast<std::size_t>(j * nx + i);
          const bool west = i > 0, east = i + 1 < nx, south = j > 0, north = j + 1 < ny;
          // the mass fluxes through the faces (along +r, +z)
          const double mw = west ? rho * F[G.ux(i, j)] : 0.0, me = east ? rho * F[G.ux(i + 1, j)] : 0.0;
          const double ms = south ? rho * F[off + G.vy(i, j)] : 0.0, mn = north ? rho * F[off + G.vy(i, j + 1)] : 0.0;
          double d = 0.0;  // the diagonal
          if (west) d += -f.to_outer[rw];
          if (east) d += -f.to_inner[rw + 1];
          if (i == 0 && !f.wall[0].empty()) d += f.wall[0][static_cast<std::size_t>(j)];
          if (i == nx - 1) d += f.wall[1][static_cast<std::size_t>(j)];
          if (south) d += -f.z[zs];
          if (north) d += -f.z[zs + static_cast<std::size_t>(nx)];
          if (j == 0) d += f.wall[2][static_cast<std::size_t>(i)];
          if (j == ny - 1) d += f.wall[3][static_cast<std::size_t>(i)];
          const double frac1 = gas ? 1.0 - a1[uc] : a1[uc] + eps, frac0 = gas ? 1.0 - o.alpha[uc] : o.alpha[uc] + eps;
          d += -lev * V * rho * frac1 / dt;
          double bc = f.b(c) - lev * V * rho * frac0 * w0[uc] / dt;
          if (bdf2) {  // the BDF2 inertia minus the Euler one (non-conservative form at alpha^{n+1})
            const double e = lev * V * rho * frac1 / dt;
            d += -e * (a0 - 1.0);
            bc += e * ((a1c + 1.0) * w0[uc] + a2 * w_prev[uc]);
          }
          const double kd = lev * V * K[uc];
          d += -kd;
          if (west) d += -std::max(-mw, 0.0) * lev;
          if (east) d += -std::max(me, 0.0) * lev;
          if (south) d += -std::max(-ms, 0.0) * lev;
          if (north) d += -std::max(mn, 0.0) * lev;
          if (gas && open_top && j == ny - 1) d += -rg * std::max(o.flux_g[off + G.vy(i, ny)], 0.0) * lev;
          b(o_ + c) = bc;
          const int row = o_ + c;
          if (gas) sink.add(row, c, kd);  // the drag
          if (south) sink.add(row, o_ + c - nx, f.z[zs] + std::max(ms, 0.0) * lev);
          if (west) sink.add(row, o_ + c - 1, f.to_inner[rw] + std::max(mw, 0.0) * swirl_lever(g, i - 1));
          sink.add(row, row, d);
          if (east) sink.add(row, o_ + c + 1, f.to_outer[rw + 1] + std::max(-me, 0.0) * swirl_lever(g, i + 1));
          if (north) sink.add(row, o_ + c + nx, f.z[zs + static_cast<std::size_t>(nx)] + std::max(-mn, 0.0) * lev);
          if (!gas) sink.add(row, n + c, kd);  // the drag
        }
    }
  });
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
  for (const auto& e : fs.walls) {
    const double t = e.k_cell * w(e.cell) + e.k_wall;
    rep.torque[static_cast<std::size_t>(e.side)] += t;
    rep.torque_solids[static_cast<std::size_t>(e.side)] += t;
  }
  for (const auto& e : fg.walls) rep.torque[static_cast<std::size_t>(e.side)] += e.k_cell * w(e.cell + n) + e.k_wall;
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
    for (const auto& e : fs.walls)
      if (static_cast<int>(e.side) == side) wall_part += e.k_wall;
    const double dedS = o.slip < 1.0 ? std::min(-sign * wall_part / (1.0 - o.slip), 0.0) : 0.0;
    const double next = o.slip + dt * sign * (Tw - Tm) / (std::abs(Tm) * C.sp.slip_response - dt * dedS);
    s.slip = std::clamp(next, 0.0, 0.999);
    rep.slip_saturated = s.slip != next;
  }
  rep.slip = s.slip;
}

}  // namespace hsgsim::cfd::detail
