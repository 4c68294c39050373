//! \file cfd/solver/twofluid2d_pressure.cpp
//! Stage 5 of TwoFluid2D::advance: the pressure correction from the mixture volume balance
//! with partial elimination of the drag (each face's 2 x 2 system gives D_s, D_g), one LDLT
//! solve (its symbolic factorisation once), the corrected velocities and the new face fluxes
//! (the solids part re-evaluated with the van Leer face value times the packing mobility)
//! (twofluid2d.hpp).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "cfd/solver/transport2d.hpp"

namespace hsgsim::cfd::detail {

namespace {

// The packing mobility: 1 below amax - band, a C1 smoothstep to 0 at amax.
double mobility(double a, double amax, double band) {
  if (a <= amax - band) return 1.0;
  if (a >= amax) return 0.0;
  const double t = (amax - a) / band;
  return t * t * (3.0 - 2.0 * t);
}

// The face value of alpha for a flux of sign `positive` through x-face (i, j) (dir 0) or
// y-face (i, j) (dir 1), times the mobility of the receiving cell.
double face_alpha(const Geo& G, const std::vector<double>& a, int dir, int i, int j, bool positive, double amax, double band) {
  auto A = [&](int ii, int jj) { return a[G.c(ii, jj)]; };
  double face;
  if (dir == 0) face = positive ? van_leer_face(A(i - 1, j), i >= 2 ? A(i - 2, j) : 0.0, A(i, j), i >= 2)
                                : van_leer_face(A(i, j), i + 1 < G.nx ? A(i + 1, j) : 0.0, A(i - 1, j), i + 1 < G.nx);
  else face = positive ? van_leer_face(A(i, j - 1), j >= 2 ? A(i, j - 2) : 0.0, A(i, j), j >= 2)
                       : van_leer_face(A(i, j), j + 1 < G.ny ? A(i, j + 1) : 0.0, A(i, j - 1), j + 1 < G.ny);
  const double down = dir == 0 ? A(positive ? i : i - 1, j) : A(i, positive ? j : j - 1);
  return face * mobility(down, amax, band);
}

}  // namespace

void CellSystem::factorize_ldlt(const SparsityCache& pattern, const StepContext& C, const char* what) {
  const RowMatrix& A = pattern.matrix();
  // one pattern: the ordering and symbolic factorisation are computed once
  if (!ldlt.analysed(A)) ldlt.analyse(A);
  if (!ldlt.factorize(A)) throw TwoFluidFailure(fmt::format("{}: singular system at t = {} s", what, C.o.time + C.dt));
}

void CellSystem::factorize(const SparsityCache& pattern, const StepContext& C, const char* what) {
  factorized_ = false;  // (until this factorisation succeeds)
  if (C.sp.pressure_solver == PressureSolver::multigrid) return;
  factorize_ldlt(pattern, C, what);
  factorized_ = true;
}

int CellSystem::solve(const SparsityCache& pattern, const Eigen::VectorXd& b, Eigen::VectorXd& x, const StepContext& C, double tolerance,
                      const char* what) {
  const RowMatrix& Ar = pattern.matrix();
  int iterations = 0;
  if (C.sp.pressure_solver == PressureSolver::multigrid) {
    if (!mg) {
      mg = std::make_unique<StructPoisson>(C.nx, C.ny);
      // a hierarchy for every solve: a solve is then a function of its matrix alone, and a run
      // restarted from a checkpoint carries on bit for bit (tested); kept for 20 solves it cost
      // within this machine's noise of that (docs/cfd.md)
      mg->reuse_limit = 1;
    }
    mg->tolerance = tolerance;
    const bool solved = mg->solve(Ar, b, x);
    iterations = mg->iterations();
    if (solved) return iterations;
    ++C.rep.direct_solves;  // counted like the other systems' fallbacks
  }
  if (!factorized_) factorize_ldlt(pattern, C, what);
  factorized_ = false;
  ldlt.solve(b, x);
  return iterations;
}

void prepare_pressure(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  const std::vector<double>& a1 = C.s.alpha;  // alpha^{n+1}
  TwoFluidCache& W = C.W;
  const std::vector<double>& K = W.K;
  const double amax = C.amax, band = C.band;
  const int nx = C.nx, ny = C.ny, n = C.n;
  const std::size_t off = C.off, nf = C.nf;
  const std::array<TwoFluidCache::Phase, 2>& ph = W.ph;

  // per face: alpha~ (the solids face fraction of the mixture flux: upwind of the last step's
  // solids velocity, so that all of this needs no predicted velocity), D_s, D_g, area, distance
  std::vector<double>&at = W.at, &Ds = W.Ds, &Dg = W.Dg, &coef = W.coef;
  for (auto* v : {&at, &Ds, &Dg, &coef}) v->assign(nf, 0.0);
  auto pea = [&](std::size_t f, int unknown, double V, double ka, double as_, double ag_, double area, double dist) {
    const double a_s = ph[0].diag(unknown), a_g = ph[1].diag(unknown), kv = ka * V;
    const double det = a_s * a_g - kv * kv;
    Ds[f] = V * (as_ * a_g + kv * ag_) / det;
    Dg[f] = V * (ag_ * a_s + kv * as_) / det;
    coef[f] = area * (at[f] * Ds[f] + (1.0 - at[f]) * Dg[f]) / dist;
  };
  const int nu_unknowns = (nx - 1) * ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const std::size_t f = G.ux(i, j), a = G.c(i - 1, j), b = G.c(i, j);
      at[f] = face_alpha(G, a1, 0, i, j, o.us[f] > 0.0, amax, band);
      pea(f, j * (nx - 1) + i - 1, G.vol_u(i, j), 0.5 * (K[a] + K[b]), 0.5 * (a1[a] + a1[b]), 1.0 - 0.5 * (a1[a] + a1[b]), g.area_x(i, j),
          g.xc(i) - g.xc(i - 1));
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t f = off + G.vy(i, j), a = G.c(i, j - 1), b = G.c(i, j);
      at[f] = face_alpha(G, a1, 1, i, j, o.vs[G.vy(i, j)] > 0.0, amax, band);
      pea(f, nu_unknowns + (j - 1) * nx + i, G.vol_v(i, j), 0.5 * (K[a] + K[b]), 0.5 * (a1[a] + a1[b]), 1.0 - 0.5 * (a1[a] + a1[b]),
          g.area_y(i, j), g.yc(j) - g.yc(j - 1));
    }
  const bool open_top = C.B[3].kind == BoundaryKind::open;
  if (open_top)
    for (int i = 0; i < nx; ++i) {
      const std::size_t f = off + G.vy(i, ny), below = off + G.vy(i, ny - 1);
      Dg[f] = ny >= 2 ? Dg[below] / (1.0 - 0.5 * (a1[G.c(i, ny - 1)] + a1[G.c(i, ny - 2)])) * 1.0 : 0.0;
      at[f] = 0.0;
      coef[f] = g.area_y(i, ny) * Dg[f] / (G.yf(ny) - g.yc(ny - 1));
    }
  // the Laplacian of p'
  SparsityCache& PC = W.pressure_pattern;
  double cmax = 0.0;
  for (double c : coef) cmax = std::max(cmax, c);
  PC.assemble(n, [&](SparsityCache& sink) {
    for (int j = 0; j < ny; ++j)
      for (int i = 1; i < nx; ++i) add_link(sink, g.cell(i - 1, j), g.cell(i, j), coef[G.ux(i, j)]);
    for (int j = 1; j < ny; ++j)
      for (int i = 0; i < nx; ++i) add_link(sink, g.cell(i, j - 1), g.cell(i, j), coef[off + G.vy(i, j)]);
    if (open_top)
      for (int i = 0; i < nx; ++i) sink.add(g.cell(i, ny - 1), g.cell(i, ny - 1), coef[off + G.vy(i, ny)]);
    else sink.add(0, 0, cmax);  // closed: p' is fixed up to a constant; pinning cell 0 leaves every other row exact
  });
  W.pressure.factorize(PC, C, "pressure correction");
}

void correct_pressure(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  const std::vector<double>& a1 = s.alpha;  // alpha^{n+1}
  TwoFluidCache& W = C.W;
  const double amax = C.amax, band = C.band;
  const int nx = C.nx, ny = C.ny, n = C.n;
  const std::size_t un = C.un, off = C.off;
  std::array<TwoFluidCache::Phase, 2>& ph = W.ph;
  const std::vector<double>&at = W.at, &Ds = W.Ds, &Dg = W.Dg;
  std::vector<double>& us = ph[0].v.u;
  std::vector<double>& vs = ph[0].v.v;
  std::vector<double>& ug = ph[1].v.u;
  std::vector<double>& vg = ph[1].v.v;
  const bool open_top = C.B[3].kind == BoundaryKind::open;
  // the predicted net volume outflow of each cell
  auto total_flux = [&](std::size_t f, double u_s, double u_g, double area) { return area * (at[f] * u_s + (1.0 - at[f]) * u_g); };
  Eigen::VectorXd& rhs = W.rhs;
  rhs.setZero(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const std::size_t f = G.ux(i, j);
      const double F = total_flux(f, us[f], ug[f], g.area_x(i, j));
      rhs(g.cell(i - 1, j)) -= F;
      rhs(g.cell(i, j)) += F;
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t f = off + G.vy(i, j);
      const double F = total_flux(f, vs[G.vy(i, j)], vg[G.vy(i, j)], g.area_y(i, j));
      rhs(g.cell(i, j - 1)) -= F;
      rhs(g.cell(i, j)) += F;
    }
  if (open_top)
    for (int i = 0; i < nx; ++i) rhs(g.cell(i, ny - 1)) -= g.area_y(i, ny) * vg[G.vy(i, ny)];
  const SparsityCache& PC = W.pressure_pattern;
  Eigen::VectorXd& pc = W.pc;
  pc.setZero(n);  // a correction: from zero
  C.rep.pressure_iterations = W.pressure.solve(PC, rhs, pc, C, C.sp.pressure_tolerance, "pressure correction");
  for (std::size_t c = 0; c < un; ++c) s.p[c] = o.p[c] + pc(static_cast<Eigen::Index>(c));
  // corrected velocities and fluxes (the total volume flux of each face is kept; the solids
  // part is re-evaluated upwind of the corrected solids velocity); a row of faces each
  C.for_rows([&](int j) {
    for (int i = 1; i < nx; ++i) {
      const std::size_t f = G.ux(i, j);
      const double Gp = (pc(g.cell(i, j)) - pc(g.cell(i - 1, j))) / (g.xc(i) - g.xc(i - 1));
      us[f] -= Ds[f] * Gp;
      ug[f] -= Dg[f] * Gp;
      const double total = total_flux(f, us[f], ug[f], g.area_x(i, j));
      s.flux_s[f] = face_alpha(G, a1, 0, i, j, us[f] > 0.0, amax, band) * us[f] * g.area_x(i, j);
      s.flux_g[f] = total - s.flux_s[f];
    }
    if (j == 0) return;  // (the y-faces of row j: between cell rows j - 1 and j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t fv = G.vy(i, j), f = off + fv;
      const double Gp = (pc(g.cell(i, j)) - pc(g.cell(i, j - 1))) / (g.yc(j) - g.yc(j - 1));
      vs[fv] -= Ds[f] * Gp;
      vg[fv] -= Dg[f] * Gp;
      const double total = total_flux(f, vs[fv], vg[fv], g.area_y(i, j));
      s.flux_s[f] = face_alpha(G, a1, 1, i, j, vs[fv] > 0.0, amax, band) * vs[fv] * g.area_y(i, j);
      s.flux_g[f] = total - s.flux_s[f];
    }
  }, StepContext::kLightLoopCells);
  if (open_top)
    for (int i = 0; i < nx; ++i) {
      const std::size_t fv = G.vy(i, ny), f = off + fv;
      vg[fv] -= Dg[f] * (0.0 - pc(g.cell(i, ny - 1))) / (G.yf(ny) - g.yc(ny - 1));
      s.flux_g[f] = g.area_y(i, ny) * vg[fv];
      s.flux_s[f] = 0.0;
    }
  s.us = us;
  s.vs = vs;
  s.ug = ug;
  s.vg = vg;
}

}  // namespace hsgsim::cfd::detail
