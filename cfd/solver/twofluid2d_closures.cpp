//! \file cfd/solver/twofluid2d_closures.cpp
//! Stage 2 of TwoFluid2D::advance: the closures at the cells (at alpha^{n+1} + alpha_floor and
//! the last step's Theta and shear rate), the drag coefficient, and per wall face the swirl
//! wall viscosities (the Johnson-Jackson series law of cfd/models/wall/wall.hpp) and the
//! fraction mu_w / mu that the strain rates and the in-plane corners use (twofluid2d.hpp).
//!
//! With a mu(I) rheology the solids' swirl viscosity is also evaluated at the faces. mu(I)'s
//! mu = mu(I) p / shear depends on the shear rate, and in a shear band a few cells wide the cell's
//! rate (central differences over two cells) is not the face's: the 2D annular Couette cell's
//! torque was 43 / 32 / 22 % off the 1D solver's at 20 / 40 / 80 cells. At a face the swirl's own
//! component is taken from the two cells beside it (the stress's own difference), the other
//! components from the cells' mean:
//!
//!   shear_f^2 = max(mean(shear_a^2 - q_a, shear_c^2 - q_c), 0) + q_f
//!   q = (r d omega/dr)^2 on r-faces (axisymmetric; Cartesian (dw/dx)^2), (dw/dz)^2 on z-faces,
//!
//! and mu_f = mu(alpha_f, Theta_f, shear_f) at the faces' mean alpha and Theta (the 1D solver's
//! face stress); on a no-slip or torque-fitted wall face q_w is the difference to the wall's
//! value over the half cell. Kinetic theory's viscosity does not depend on the shear rate (its
//! friction part does, but the default runs keep the harmonic mean of the cells).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <cmath>

namespace hsgsim::cfd::detail {

namespace {
void face_viscosities(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const Closures& cl = C.cl;
  const auto& B = C.B;
  const TwoFluidState& o = C.o;
  const std::vector<double>& a1 = C.s.alpha;
  const double eps = C.eps;
  const int nx = C.nx, ny = C.ny;
  TwoFluidCache& W = C.W;
  auto R = [&](double r) { return G.axi ? r : 1.0; };
  auto om = [&](int i, int j) { return G.axi ? o.ws[G.c(i, j)] / g.xc(i) : o.ws[G.c(i, j)]; };
  auto om_wall = [&](double x, double y) { return G.axi ? (x > 0.0 ? C.wall_w(x, y) / x : 0.0) : C.wall_w(x, y); };
  W.qx.resize(C.un);
  W.qy.resize(C.un);
  // the cells' swirl components as the energy stage's shear rate has them
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const StepContext::SwirlDerivatives d = C.swirl_derivatives(o.ws, i, j);
      const double dr = R(g.xc(i)) * d.radial;
      W.qx[G.c(i, j)] = dr * dr;
      W.qy[G.c(i, j)] = d.axial * d.axial;
    }
  auto rest = [&](std::size_t c, const std::vector<double>& q) { return std::max(o.shear[c] * o.shear[c] - q[c], 0.0); };
  auto mu_at = [&](double a, double t, double shear2) { return cl.at(a + eps, t, std::sqrt(shear2)).mu(); };
  std::vector<double>&mu_x = W.sp.mu_x, &mu_y = W.sp.mu_y;  // straight into the swirl problem
  mu_x.assign(G.nxf(), 1.0);
  mu_y.assign(G.nyf(), 1.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const std::size_t a = G.c(i - 1, j), c = G.c(i, j);
      const double d = R(G.xf(i)) * (om(i, j) - om(i - 1, j)) / (g.xc(i) - g.xc(i - 1));
      mu_x[G.ux(i, j)] = mu_at(0.5 * (a1[a] + a1[c]), 0.5 * (o.theta[a] + o.theta[c]), 0.5 * (rest(a, W.qx) + rest(c, W.qx)) + d * d);
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t a = G.c(i, j - 1), c = G.c(i, j);
      const double d = (o.ws[c] - o.ws[a]) / (g.yc(j) - g.yc(j - 1));
      mu_y[G.vy(i, j)] = mu_at(0.5 * (a1[a] + a1[c]), 0.5 * (o.theta[a] + o.theta[c]), 0.5 * (rest(a, W.qy) + rest(c, W.qy)) + d * d);
    }
  // no-slip and torque-fitted walls: the difference to the wall over the half cell
  for (int side = 0; side < 4; ++side) {
    const Boundary2D& b = B[static_cast<std::size_t>(side)];
    if (b.kind != BoundaryKind::wall || (b.solids.kind != WallKind::no_slip && b.solids.kind != WallKind::torque_fitted)) continue;
    const int len = side < 2 ? ny : nx;
    for (int k = 0; k < len; ++k) {
      const Geo::WallFace wf = G.wall_face(side, k);
      const std::size_t c = G.c(wf.i, wf.j);
      const double d = side < 2 ? R(wf.x) * (om(wf.i, wf.j) - om_wall(wf.x, wf.y)) / wf.half : (o.ws[c] - C.wall_w(wf.x, wf.y)) / wf.half;
      W.wmu_s[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)] =
          mu_at(a1[c], o.theta[c], rest(c, side < 2 ? W.qx : W.qy) + d * d);
    }
  }
}
}  // namespace

void evaluate_closures(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const Closures& cl = C.cl;
  const Material& mat = C.mat;
  const Gas& gas = C.gas;
  const auto& B = C.B;
  const TwoFluidState& o = C.o;
  const std::vector<double>& a1 = C.s.alpha;  // alpha^{n+1}
  const double amax = C.amax, eps = C.eps, rs = C.rs;
  const bool alpha_form = C.alpha_form;
  const int nx = C.nx, ny = C.ny;
  const std::size_t un = C.un;
  TwoFluidCache& W = C.W;

  std::vector<LocalState>& L = W.L;
  std::vector<double>&K = W.K, &mus = W.mus, &lam = W.lam, &ps = W.ps, &mug = W.mug;
  for (auto* v : {&K, &mus, &lam, &ps, &mug}) v->resize(un);
  if (alpha_form) W.pprime.resize(un);
  L.resize(un);
  C.for_rows([&](int j) {  // (each cell's own values)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = G.c(i, j);
      L[c] = cl.at(a1[c] + eps, o.theta[c], o.shear[c]);
      mus[c] = L[c].mu();
      lam[c] = L[c].bulk_viscosity;
      ps[c] = L[c].pressure();
      if (alpha_form) W.pprime[c] = cl.pressure_slope(a1[c] + eps, o.theta[c]);  // as the acoustic limit takes it
      mug[c] = gas.viscosity * (1.0 - a1[c]);
      const auto ug_c = cell_velocity(g, o.ug, o.vg, i, j), us_c = cell_velocity(g, o.us, o.vs, i, j);
      const double du = ug_c[0] - us_c[0], dv = ug_c[1] - us_c[1], dw = o.wg[c] - o.ws[c];
      K[c] = cl.drag().coefficient(a1[c] + eps, std::sqrt(du * du + dv * dv + dw * dw), mat, gas);
    }
  });

  // wall data per side: the swirl wall viscosities (solids: per face from the wall law; gas: no slip or free)
  std::array<std::vector<double>, 4>&wmu_s = W.wmu_s, &wmu_g = W.wmu_g;
  std::array<std::vector<double>, 4>& wfrac_s = W.wfrac_s;  // mu_wall / mu of the solids per face (for the strain rates)
  for (int side = 0; side < 4; ++side) {
    const Boundary2D& b = B[static_cast<std::size_t>(side)];
    if (b.kind == BoundaryKind::axis) continue;
    const int len = side < 2 ? ny : nx;
    auto& vs_ = wmu_s[static_cast<std::size_t>(side)];
    auto& vg_ = wmu_g[static_cast<std::size_t>(side)];
    auto& fr = wfrac_s[static_cast<std::size_t>(side)];
    vs_.resize(static_cast<std::size_t>(len));
    vg_.resize(static_cast<std::size_t>(len));
    fr.resize(static_cast<std::size_t>(len));
    for (int k = 0; k < len; ++k) {
      const Geo::WallFace wf = G.wall_face(side, k);
      const std::size_t c = G.c(wf.i, wf.j);
      double mw = mus[c];
      if (b.kind == BoundaryKind::open || b.solids.kind == WallKind::free_slip) mw = 0.0;
      else if (b.solids.kind == WallKind::johnson_jackson)
        mw = jj_series_viscosity(mus[c], jj_shear_coefficient(b.solids.specularity, a1[c] + eps, rs, L[c].g0, o.theta[c], amax), wf.half);
      vs_[static_cast<std::size_t>(k)] = mw;
      fr[static_cast<std::size_t>(k)] = mw / mus[c];
      vg_[static_cast<std::size_t>(k)] = (b.kind == BoundaryKind::open || b.gas_free_slip) ? 0.0 : mug[c];
    }
  }
  W.sp.mu_x.clear();
  W.sp.mu_y.clear();
  if (cl.choice().rheology != "kinetic") face_viscosities(C);
}

}  // namespace hsgsim::cfd::detail
