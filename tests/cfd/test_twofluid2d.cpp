// The transient two-fluid solver: the 2D Couette cell (annular: the swirl carries the flow;
// plane: the out-of-plane velocity) marched to its steady state against the 1D steady
// solver; a closed box of settling beads keeps its solids volume to round-off with
// 0 <= alpha < alpha_max at every step.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "beads.hpp"
#include "cfd/scenes/couette.hpp"
#include "cfd/solver/twofluid2d.hpp"

using namespace hsgsim::cfd;

namespace {
Closures closures(const std::string& temperature = "transport") {
  Material m;
  m.diameter = 1.8e-3;
  m.density = 2500;
  m.restitution = 0.9;
  ModelChoice c;
  c.temperature = temperature;
  c.friction_params.shear_floor = 0.3;
  return Closures(m, c);
}

// the 2D Couette cell: the west wall moves (rotates at omega, or slides at omega R1 out of
// plane), top and bottom free slip, the gas made negligible (the 1D solver has none)
TwoFluidSpec couette_cell(const Grid2D& g, const Closures& cl, double omega, double R1) {
  TwoFluidSpec sp;
  sp.grid = &g;
  sp.closures = &cl;
  sp.gas.density = 1e-6;
  sp.gas.viscosity = 1e-11;
  sp.boundary[0].angular_speed = omega;
  sp.boundary[0].speed = omega * R1;
  for (int s : {2, 3}) {
    sp.boundary[static_cast<std::size_t>(s)].solids.kind = WallKind::free_slip;
    sp.boundary[static_cast<std::size_t>(s)].gas_free_slip = true;
  }
  return sp;
}

// runs until the torque changes by less than tol per 0.1 s; returns the final report
StepReport march_to_steady(TwoFluid2D& solver, double t_max, double tol, Side side) {
  double last = 0.0, t_check = 0.1;
  StepReport r;
  while (solver.state().time < t_max) {
    r = solver.step(t_max);
    if (r.time >= t_check) {
      const double tq = r.torque[static_cast<std::size_t>(side)];
      if (std::abs(tq - last) <= tol * std::abs(tq)) break;
      last = tq;
      t_check += 0.1;
    }
  }
  return r;
}
// The 2D cell of `cl` against the 1D steady solver: marched from rest to a torque change below
// `tol` per 0.1 s (at most t_max), the torque and the worst relative alpha and Theta and the
// swirl (relative to the wall speed) over the cells, and the solids volume change.
struct Couette2DComparison {
  double t = 0, torque_2d = 0, torque_1d = 0, d_alpha = 0, d_theta = 0, d_swirl = 0, d_volume = 0;
};
Couette2DComparison compare_with_1d(const Closures& cl, CouetteGeometry geom, double t_max, double tol, double abar = 0.3, int nr = 20,
                                    bool implicit_solids_pressure = false) {
  const bool annular = geom == CouetteGeometry::annular;
  const double R1 = 0.05, R2 = 0.07, omega = 120.0 * 2.0 * std::numbers::pi / 60.0;
  CouetteSpec cs;
  cs.geometry = geom;
  cs.inner_radius = R1;
  cs.outer_radius = R2;
  cs.gap = R2 - R1;
  cs.speed = annular ? omega : omega * R1;
  cs.mean_alpha = abar;
  cs.cells = nr;
  const CouetteResult ref = solve_couette(cs, cl);
  const double H = 0.01;
  const Grid2D g(annular ? Geometry2D::axisymmetric : Geometry2D::cartesian, annular ? graded_edges(R1, R2, nr) : graded_edges(0.0, R2 - R1, nr),
                 graded_edges(0.0, H, 2));
  TwoFluidSpec sp = couette_cell(g, cl, omega, R1);
  sp.implicit_solids_pressure = implicit_solids_pressure;
  TwoFluid2D solver(sp, TwoFluid2D::at_rest(sp, std::vector<double>(static_cast<std::size_t>(g.cells()), abar), 1e-3));
  const double V0 = solver.last().solids_volume;
  const StepReport r = march_to_steady(solver, t_max, tol, Side::west);
  Couette2DComparison x;
  x.t = r.time;
  x.torque_1d = annular ? ref.torque * H : ref.torque;  // per metre of height (annular) -> this cell; plane: Pa
  x.torque_2d = annular ? r.torque[0] : r.torque[0] / (H * g.depth());
  x.d_volume = r.solids_volume / V0 - 1;
  const auto& s = solver.state();
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < nr; ++i) {
      const auto c = static_cast<std::size_t>(g.cell(i, j)), k = static_cast<std::size_t>(i);
      x.d_alpha = std::max(x.d_alpha, std::abs(s.alpha[c] / ref.profile.alpha[k] - 1.0));
      x.d_theta = std::max(x.d_theta, std::abs(s.theta[c] / ref.profile.theta[k] - 1.0));
      x.d_swirl = std::max(x.d_swirl, std::abs(s.ws[c] - ref.profile.u[k]) / (omega * R1));
    }
  return x;
}
}  // namespace

class Couette2D : public ::testing::TestWithParam<CouetteGeometry> {};

// The gas is made negligible (the 1D solver has none): its drag would damp Theta by
// -3 K Theta, 2 % near the outer wall at this alpha with air.
TEST_P(Couette2D, ReachesTheSteadyOneDimensionalProfileWithinOnePercent) {
  const Couette2DComparison x = compare_with_1d(closures(), GetParam(), 10.0, 1e-4);
  std::printf("%s: t %.2f s, torque %.6g (1D %.6g), worst alpha %.2e, Theta %.2e, w %.2e, solids volume change %.1e\n",
              GetParam() == CouetteGeometry::annular ? "annular" : "plane", x.t, x.torque_2d, x.torque_1d, x.d_alpha, x.d_theta, x.d_swirl, x.d_volume);
  EXPECT_NEAR(x.torque_2d / x.torque_1d, 1.0, 0.01);
  EXPECT_NEAR(x.d_volume, 0.0, 1e-12);
  EXPECT_LT(x.d_alpha, 0.01);
  EXPECT_LT(x.d_theta, 0.01);
  EXPECT_LT(x.d_swirl, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Geometries, Couette2D, ::testing::Values(CouetteGeometry::annular, CouetteGeometry::plane));

// The implicit solids pressure changes how alpha gets to its steady state, not the state: the
// dense annular cell (mean alpha 0.5, frictional near the outer wall) reaches the explicit
// run's steady state (torque within 0.1 %; the worst deviations from the 1D profile within
// 0.1 % of each other). At this alpha both are 1.2 % below the 1D torque with Theta 2.3 % off
// next to the wall (the wall cell's Theta production, docs/cfd.md), so the 1D comparison is
// asserted at that level here and at 1 % at alpha 0.3 (Couette2D above).
TEST(Couette2D, ImplicitSolidsPressureReachesTheSameProfile) {
  const Couette2DComparison e = compare_with_1d(closures(), CouetteGeometry::annular, 10.0, 1e-4, 0.5, 20, false);
  const Couette2DComparison x = compare_with_1d(closures(), CouetteGeometry::annular, 10.0, 1e-4, 0.5, 20, true);
  std::printf("annular, mean alpha 0.5: torque explicit %.6g, implicit %.6g (1D %.6g); worst alpha %.2e / %.2e, Theta %.2e / %.2e, w %.2e / %.2e; volume %.1e\n",
              e.torque_2d, x.torque_2d, x.torque_1d, e.d_alpha, x.d_alpha, e.d_theta, x.d_theta, e.d_swirl, x.d_swirl, x.d_volume);
  EXPECT_NEAR(x.torque_2d / e.torque_2d, 1.0, 1e-3);
  EXPECT_NEAR(x.d_alpha, e.d_alpha, 1e-3);
  EXPECT_NEAR(x.d_theta, e.d_theta, 1e-3);
  EXPECT_NEAR(x.d_swirl, e.d_swirl, 1e-3);
  EXPECT_NEAR(x.torque_2d / x.torque_1d, 1.0, 0.015);
  EXPECT_LT(x.d_alpha, 0.01);
  EXPECT_LT(x.d_theta, 0.03);
  EXPECT_NEAR(x.d_volume, 0.0, 1e-12);
}

namespace {
// A closed box (walls all round, no slip) under gravity.
TwoFluidSpec closed_box(const Grid2D& g, const Closures& cl) {
  TwoFluidSpec sp;
  sp.grid = &g;
  sp.closures = &cl;
  sp.gravity = 9.81;
  return sp;
}
}  // namespace

// Beads poured as a loose layer into a closed box fall, pack and come to rest: the solids
// volume is kept to round-off and 0 <= alpha < alpha_max after every step, with the solids
// pressure explicit and implicit (whose flux limiter acts at the layer's edges and keeps the
// bounds; its steps are not limited by the solids-pressure wave).
class ClosedBox : public ::testing::TestWithParam<bool> {};
TEST_P(ClosedBox, KeepsTheSolidsVolumeAndAlphaBounded) {
  const Closures cl = closures();
  const double amax = cl.material().packing_limit;
  const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, 0.02, 8), graded_edges(0.0, 0.04, 16), 0.01);
  TwoFluidSpec sp = closed_box(g, cl);
  sp.implicit_solids_pressure = GetParam();
  std::vector<double> a(static_cast<std::size_t>(g.cells()), 0.0);
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i)
      if (g.yc(j) > 0.01 && g.yc(j) < 0.03) a[static_cast<std::size_t>(g.cell(i, j))] = i < 4 ? 0.55 : 0.45;
  TwoFluid2D solver(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
  const double V0 = solver.last().solids_volume;
  double worst = 0.0, amx = 0.0, amin = 1.0;
  int steps = 0, acoustic = 0, limited = 0;
  while (solver.state().time < 0.15) {
    const StepReport r = solver.step(0.15);
    acoustic += r.limit.rfind("acoustic", 0) == 0;  // acoustic, acoustic_kinetic
    limited += r.limited_faces;
    worst = std::max(worst, std::abs(r.solids_volume / V0 - 1));
    for (double x : solver.state().alpha) {
      amx = std::max(amx, x);
      amin = std::min(amin, x);
    }
    ++steps;
  }
  std::printf("closed box (%s solids pressure): %d steps (%d limited by the acoustic wave), worst solids volume change %.2e, alpha in [%.3g, %.5f], mean Theta %.3g\n",
              GetParam() ? "implicit" : "explicit", steps, acoustic, worst, amin, amx, solver.last().mean_theta);
  std::printf("  faces whose correction flux the bounds limited: %d\n", limited);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GE(amin, 0.0);
  EXPECT_LT(amx, amax);
  EXPECT_GT(amx, 0.56);  // the falling layer packs beyond its initial 0.55
  if (GetParam()) {
    EXPECT_EQ(acoustic, 0);
    EXPECT_GT(limited, 0);  // the falling layer's edges: the limiter acts (measured 10425 faces over the run), and the bounds hold
  }
}
INSTANTIATE_TEST_SUITE_P(SolidsPressure, ClosedBox, ::testing::Values(false, true), [](const auto& i) { return i.param ? "implicit" : "explicit"; });

// The implicit solids pressure steps beyond the explicit scheme's acoustic limit without the
// solids-pressure wave growing: a closed box without gravity, alpha = mean + 0.01 cos(pi x / L)
// (the box's lowest mode) + a grid-scale checkerboard of +-0.002 (the fastest wave, the one an
// explicit step beyond its limit amplifies first), c^2 = (dp_s/dalpha) / rho_s at the start.
//  - frictional: a dense bed (alpha 0.56, the frictional pressure's wave): every step at
//    20 h / c (the explicit limit is 0.5 h / c). (The explicit update is stable there too: the
//    frictional viscosity makes the bed creep rather than ring; what it is not is in the
//    sheared dense bed of the disc impeller at 32 x 96 cells: docs/cfd.md.)
//  - kinetic: a near-elastic granular gas (alpha 0.35, e 0.9999, cells of 10 d), where the step
//    keeps the kinetic pressure's limit damped by the viscosity (kinetic_acoustic_cfl; the
//    explicit one is 0.5 h / c): the mean step at least 0.9 h / c (measured 1.25). Without the
//    correction the steps of that limit amplify the checkerboard 19x and the lowest mode 1.6x
//    within 100 steps (checked by hand).
// Neither mode's amplitude ever grows, the solids volume is kept, alpha stays bounded. (The
// correction is neutral, not dissipative: it brings every wave's effective acoustic number
// below 1; what damps the waves here is the viscosity and the drag.)
struct WaveCase {
  const char* name;
  double alpha, theta, restitution, cell, factor, least_step;  // mean alpha, Theta [m2/s2], e, cell size [m], dt_max and the least mean step [h / c]
};
class SolidsPressureWave : public ::testing::TestWithParam<WaveCase> {};
TEST_P(SolidsPressureWave, ImplicitStepsBeyondTheExplicitLimitWithoutGrowth) {
  const WaveCase w = GetParam();
  Material mat;
  mat.diameter = 1.8e-3;
  mat.density = 2500;
  mat.restitution = w.restitution;
  ModelChoice mc;
  mc.temperature = "transport";
  mc.friction_params.shear_floor = 0.3;
  const Closures cl(mat, mc);
  const int nx = 20;
  const double L = nx * w.cell;
  const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, L, nx), graded_edges(0.0, 2 * w.cell, 2), 0.01);
  TwoFluidSpec sp = closed_box(g, cl);
  sp.gravity = 0.0;
  sp.implicit_solids_pressure = true;
  std::vector<double> a(static_cast<std::size_t>(g.cells()));
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < nx; ++i)
      a[static_cast<std::size_t>(g.cell(i, j))] = w.alpha + 0.01 * std::cos(std::numbers::pi * g.xc(i) / L) + (i % 2 == 0 ? 0.002 : -0.002);
  const double theta0 = w.theta;
  double c2 = 0.0;
  for (double x : a) c2 = std::max(c2, cl.pressure_slope(x, theta0) / cl.material().density);
  const double limit = (L / nx) / std::sqrt(c2);  // h / c: the explicit scheme's step is half of it
  const double dt = w.factor * limit;
  sp.dt_initial = sp.dt_max = dt;
  sp.dt_min = dt / 1000;
  // every wall and both phases move out of plane at w0: the out-of-plane velocity must stay w0
  // everywhere (Galilean invariance), which the swirl's conservative transport keeps only if it
  // convects with the fluxes that carried alpha, correction included
  const double w0 = 0.5;
  for (auto& b : sp.boundary) b.speed = w0;
  TwoFluidState s0 = TwoFluid2D::at_rest(sp, a, theta0);
  s0.ws.assign(s0.ws.size(), w0);
  s0.wg.assign(s0.wg.size(), w0);
  TwoFluid2D solver(sp, s0);
  // the modes' amplitudes along the bottom row: the box's lowest cosine and the grid's
  // checkerboard (the fastest wave, the one an explicit step beyond its limit amplifies first)
  auto modes = [&] {
    const auto& s = solver.state().alpha;
    double low = 0.0, grid = 0.0, nl = 0.0;
    for (int i = 0; i < nx; ++i) {
      const double x = s[static_cast<std::size_t>(g.cell(i, 0))] - w.alpha, c = std::cos(std::numbers::pi * g.xc(i) / L);
      low += x * c;
      nl += c * c;
      grid += x * (i % 2 == 0 ? 1.0 : -1.0);
    }
    return std::array<double, 2>{low / nl, grid / nx};
  };
  const auto m0 = modes();
  const double V0 = solver.last().solids_volume;
  std::array<double, 2> largest{};
  int full_steps = 0, limited = 0;
  double mean_dt = 0.0, w_off = 0.0;
  for (int k = 0; k < 100; ++k) {
    const StepReport r = solver.step(1e9);
    full_steps += r.dt == dt;
    limited += r.limited_faces;
    mean_dt += r.dt / 100;
    for (std::size_t c = 0; c < solver.state().ws.size(); ++c)
      w_off = std::max({w_off, std::abs(solver.state().ws[c] / w0 - 1.0), std::abs(solver.state().wg[c] / w0 - 1.0)});
    const auto m = modes();
    for (int q = 0; q < 2; ++q) largest[static_cast<std::size_t>(q)] = std::max(largest[static_cast<std::size_t>(q)], std::abs(m[static_cast<std::size_t>(q)]));
    EXPECT_NEAR(r.solids_volume / V0, 1.0, 1e-12);
  }
  const auto m1 = modes();
  std::printf("%s: dt_max %.3g s (%.3g h / c), %d of 100 steps at it, mean step %.3g h / c: lowest mode %.4g -> %.4g (largest %.4g), grid mode %.4g -> %.3g (largest %.4g)\n",
              w.name, dt, w.factor, full_steps, mean_dt / limit, m0[0], m1[0], largest[0], m0[1], m1[1], largest[1]);
  std::printf("  out-of-plane velocity off w0 by %.2e at most; %d faces flux-limited\n", w_off, limited);
  EXPECT_LT(w_off, 1e-9);
  EXPECT_GE(mean_dt / limit, w.least_step);
  EXPECT_LE(largest[0], std::abs(m0[0]) * (1 + 1e-6));
  EXPECT_LE(largest[1], std::abs(m0[1]) * (1 + 1e-6));
}
INSTANTIATE_TEST_SUITE_P(Beds, SolidsPressureWave,
                         ::testing::Values(WaveCase{"frictional", 0.56, 1e-4, 0.9, 1e-3, 20.0, 19.99}, WaveCase{"kinetic", 0.35, 1e-2, 0.9999, 0.018, 2.0, 0.9}),
                         [](const auto& i) { return std::string(i.param.name); });

// A copy of a solver mid-run carries on exactly as the original: its own work arrays and
// patterns, built afresh, give the same numbers as the warm ones.
TEST(TwoFluid2D, ACopyCarriesOnIdentically) {
  const Closures cl = closures();
  const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, 0.02, 6), graded_edges(0.0, 0.04, 10), 0.01);
  const TwoFluidSpec sp = closed_box(g, cl);
  std::vector<double> a(static_cast<std::size_t>(g.cells()), 0.0);
  for (int j = 3; j < 7; ++j)
    for (int i = 0; i < g.nx(); ++i) a[static_cast<std::size_t>(g.cell(i, j))] = 0.5;
  TwoFluid2D one(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
  for (int k = 0; k < 20; ++k) (void)one.step(1.0);
  TwoFluid2D two(one);
  for (int k = 0; k < 20; ++k) (void)one.step(1.0);
  for (int k = 0; k < 20; ++k) (void)two.step(1.0);
  EXPECT_EQ(two.state().time, one.state().time);
  EXPECT_EQ(two.state().alpha, one.state().alpha);
  EXPECT_EQ(two.state().theta, one.state().theta);
  EXPECT_EQ(two.state().vs, one.state().vs);
  EXPECT_EQ(two.state().p, one.state().p);
}

// The spin-up of the annular cell from rest with fixed steps converges at first order in time
// with backward Euler, and with BDF2 for the momentum inertia too: the closures lagged by a
// step, the explicit alpha update and the segregated coupling are first order, so BDF2 alone
// does not raise the order (measured 1.00 and 1.07; docs/cfd.md).
TEST(TwoFluid2D, TimeOrderOfTheSpinUp) {
  const Closures cl = closures();
  const double omega = 120.0 * 2.0 * std::numbers::pi / 60.0, t_end = 0.032;
  const Grid2D g(Geometry2D::axisymmetric, graded_edges(0.05, 0.07, 20), graded_edges(0.0, 0.01, 2));
  auto run = [&](double dt, bool bdf2) {
    TwoFluidSpec sp = couette_cell(g, cl, omega, 0.05);
    sp.dt_initial = sp.dt_max = dt;
    sp.dt_min = dt / 10;
    sp.cfl = 0.5;
    sp.acoustic_cfl = 1.0;
    sp.bdf2 = bdf2;
    TwoFluid2D solver(sp, TwoFluid2D::at_rest(sp, std::vector<double>(static_cast<std::size_t>(g.cells()), 0.3), 1e-3));
    StepReport r;
    while (solver.state().time < t_end * (1 - 1e-12)) {
      r = solver.step(t_end);
      EXPECT_TRUE(r.limit == "dt_max" || r.limit == "dt_initial" || r.limit == "end" || r.limit == "growth") << r.limit;
    }
    return solver.state().ws[3];  // 3.5 mm from the moving wall
  };
  const double ref = run(1e-5, true);
  for (bool bdf2 : {false, true}) {
    const double e1 = std::abs(run(8e-4, bdf2) - ref), e2 = std::abs(run(4e-4, bdf2) - ref), e3 = std::abs(run(2e-4, bdf2) - ref);
    std::printf("%s: errors %.3e %.3e %.3e, observed order %.2f %.2f\n", bdf2 ? "BDF2" : "Euler", e1, e2, e3, std::log2(e1 / e2), std::log2(e2 / e3));
    EXPECT_NEAR(std::log2(e2 / e3), 1.0, 0.15) << (bdf2 ? "BDF2" : "Euler");
    EXPECT_LT(e3, 0.02 * std::abs(ref));  // within 2 % at the finest step
  }
}

// The solids-pressure force in its two forms: a closed box without gravity, alpha uniform
// (0.4) and Theta varying across it (hot at the west wall). The full form -grad p_s pushes
// the solids down the Theta gradient; OpenFOAM's form -(dp_s/dalpha) grad alpha exerts no force
// on a uniform alpha, so the solids stay at rest to round-off.
TEST(TwoFluid2D, SolidsPressureGradientForms) {
  double moved[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    Material m;
    m.diameter = 1.8e-3;
    m.density = 2500;
    ModelChoice c;
    c.temperature = "transport";
    c.friction = "none";
    c.friction_params.shear_floor = 0.3;
    c.solids_pressure_gradient = k == 0 ? "full" : "alpha";
    const Closures cl(m, c);
    const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, 0.02, 8), graded_edges(0.0, 0.02, 4), 0.01);
    TwoFluidSpec sp = closed_box(g, cl);
    sp.gravity = 0.0;
    TwoFluidState s0 = TwoFluid2D::at_rest(sp, std::vector<double>(static_cast<std::size_t>(g.cells()), 0.4), 1e-3);
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) s0.theta[static_cast<std::size_t>(g.cell(i, j))] = 1e-3 * (1.0 + 2.0 * (g.nx() - 1 - i) / (g.nx() - 1.0));
    TwoFluid2D solver(sp, s0);
    (void)solver.step(1e-4);
    for (double u : solver.state().us) moved[k] = std::max(moved[k], std::abs(u));
  }
  std::printf("largest solids velocity after one step: full %.3g m/s, alpha form %.3g m/s\n", moved[0], moved[1]);
  EXPECT_GT(moved[0], 1e-6);
  EXPECT_LT(moved[1], 1e-12);
}

// The revised Enskog theory's density-gradient heat flux q_mu = -mu_kappa grad(alpha) (thesis
// Eq. 7.8) in the Theta equation (garzo-dufty models; the other conductivities have none).
namespace {
Closures garzo_dufty_closures(double e, const std::string& friction = "schaeffer") {
  Material m;
  m.diameter = 1.8e-3;
  m.density = 2500;
  m.restitution = e;
  ModelChoice c;
  c.temperature = "transport";
  c.viscosity = c.conductivity = c.bulk_viscosity = c.dissipation = "garzo-dufty";
  c.friction = friction;
  c.friction_params.shear_floor = 0.3;
  return Closures(m, c);
}
}  // namespace

// A closed box without gravity, Theta uniform, alpha varying in both directions, e = 0.7:
// after one step, each cell's energy change (3/2) rho_s (alpha + alpha_floor) V dTheta/dt
// minus every other term of the discrete balance (conduction with the new Theta, production
// and -p div u of the new velocities, dissipation and drag as linearised) equals the
// discrete -div(q_mu) computed here: c = rho_s d Theta^(3/2) M per cell, c_f the mean of the
// two cells, grad(ln(alpha + alpha_floor)) across the centres; a net outflow S < 0 enters as
// S Theta_new / Theta_old (Patankar). alpha from 0.002 to 0.4 (geometric in x), so that
// grad(ln alpha) is large where alpha is small. The agreement is bounded by the linear solve
// (BiCGSTAB to a relative residual of 1e-6 of the right side), not by the term.
TEST(TwoFluid2D, DensityGradientHeatFluxIsTheDiscreteDivergence) {
  const Closures cl = garzo_dufty_closures(0.7, "none");
  const Material& mat = cl.material();
  const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, 0.02, 8), graded_edges(0.0, 0.01, 4), 0.01);
  TwoFluidSpec sp = closed_box(g, cl);
  sp.gravity = 0.0;
  sp.gas.density = 1e-6;
  sp.gas.viscosity = 1e-11;
  const double dt = 2e-3, theta0 = 1e-3, eps = sp.alpha_floor;
  sp.dt_initial = sp.dt_max = dt;
  const auto un = static_cast<std::size_t>(g.cells());
  std::vector<double> a(un);
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) a[static_cast<std::size_t>(g.cell(i, j))] = 0.002 * std::pow(200.0, i / (g.nx() - 1.0)) * (1.0 + 0.1 * j * (i % 3));
  TwoFluid2D solver(sp, TwoFluid2D::at_rest(sp, a, theta0));
  const StepReport r = solver.step(dt);
  ASSERT_EQ(r.dt, dt);
  const TwoFluidState& s = solver.state();
  ASSERT_EQ(s.alpha, a);  // no fluxes at rest: alpha^{n+1} = alpha^n

  // the term, independently
  std::vector<double> cc(un), S(un, 0.0);
  for (std::size_t c = 0; c < un; ++c) {
    const double af = a[c] + eps;
    const LocalState L = cl.at(af, theta0, 0.0);
    const double M = cl.conductivity().reduced_mu_kappa(af, L.g0, cl.radial().derivative(af), mat.restitution);
    const double mu_kappa = mat.density * mat.diameter * std::pow(theta0, 1.5) * M / af;  // [W/m]
    cc[c] = mu_kappa * af;  // the coefficient of grad(ln alpha)
  }
  auto flux = [&](int P, int N, double area, double dist) {  // -q_mu . n_P A: the inflow into P
    const auto p = static_cast<std::size_t>(P), q = static_cast<std::size_t>(N);
    const double F = 0.5 * (cc[p] + cc[q]) * (std::log(a[q] + eps) - std::log(a[p] + eps)) / dist * area;
    S[p] += F;
    S[q] -= F;
  };
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 1; i < g.nx(); ++i) flux(g.cell(i - 1, j), g.cell(i, j), g.area_x(i, j), g.xc(i) - g.xc(i - 1));
  for (int j = 1; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) flux(g.cell(i, j - 1), g.cell(i, j), g.area_y(i, j), g.yc(j) - g.yc(j - 1));

  // the rest of the balance, from the new state
  std::vector<double> other(un, 0.0);  // every other term's net inflow [W]
  auto conduction = [&](int P, int N, double area, double dist) {
    const auto p = static_cast<std::size_t>(P), q = static_cast<std::size_t>(N);
    const double kf = 0.5 * (cl.at(a[p] + eps, theta0, 0.0).conductivity + cl.at(a[q] + eps, theta0, 0.0).conductivity) * area / dist;
    other[p] += kf * (s.theta[q] - s.theta[p]);
    other[q] -= kf * (s.theta[q] - s.theta[p]);
  };
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 1; i < g.nx(); ++i) conduction(g.cell(i - 1, j), g.cell(i, j), g.area_x(i, j), g.xc(i) - g.xc(i - 1));
  for (int j = 1; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) conduction(g.cell(i, j - 1), g.cell(i, j), g.area_y(i, j), g.yc(j) - g.yc(j - 1));
  double smax = 0.0, emax = 0.0, worst = 0.0;
  int positive = 0;
  for (const double x : S) smax = std::max(smax, std::abs(x));
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const auto c = static_cast<std::size_t>(g.cell(i, j));
      const double V = g.volume(i, j), af = a[c] + eps, t1 = s.theta[c];
      const LocalState L = cl.at(af, theta0, 0.0);
      const double K = cl.drag().coefficient(af, 0.0, mat, sp.gas);
      const auto xu = static_cast<std::size_t>(j * (g.nx() + 1) + i), yv = static_cast<std::size_t>(j * g.nx() + i);
      const double tr = (s.us[xu + 1] - s.us[xu]) / g.dx(i) + (s.vs[yv + static_cast<std::size_t>(g.nx())] - s.vs[yv]) / g.dy(j);
      const double dev = 0.5 * s.shear[c] * s.shear[c];
      double rest = other[c] + V * (2.0 * L.mu_kt() * dev + L.bulk_viscosity * tr * tr);
      rest -= V * L.dissipation * (1.5 * t1 / theta0 - 0.5) + 3.0 * K * V * t1;
      rest -= V * L.p_kinetic * tr * (tr > 0.0 ? t1 / theta0 : 1.0);
      const double change = 1.5 * mat.density * af * V * (t1 - theta0) / dt;
      const double mu_term = S[c] > 0.0 ? S[c] : S[c] * t1 / theta0;
      positive += S[c] > 0.0;
      emax = std::max(emax, std::abs(change));
      worst = std::max(worst, std::abs(change - rest - mu_term));
    }
  std::printf("mu_kappa heat flux: max |div q_mu| %.4g W, max |energy change| %.4g W, worst balance error %.3g W (%.2e of the term); %d of %zu cells gain\n",
              smax, emax, worst, worst / smax, positive, un);
  EXPECT_GT(smax, 0.05 * emax);  // the term matters in this balance
  // bounded by the energy solve's relative residual (1e-6 of the right side, mostly the
  // transient term): measured 3.2e-5 of the term, 2.3e-6 of the energy change; the linear
  // form 0.5 (mu_kappa_P + mu_kappa_N) (alpha_N - alpha_P) instead of grad(ln alpha) would be
  // off by O(1) in the dilute cells of this geometric alpha profile
  EXPECT_LT(worst, 1e-4 * smax);
  EXPECT_LT(worst, 1e-5 * emax);
  EXPECT_GT(positive, 0);
  EXPECT_LT(positive, static_cast<int>(un));
  for (const double t : s.theta) EXPECT_GT(t, 0.0);
}

// The 2D Couette cell with the Garzo-Dufty models (e = 0.9, the mu_kappa heat flux on)
// reaches the 1D steady profile (whose energy flux has the mu_kappa term too) as the
// default models do: torque, alpha, Theta and the swirl within 1 %. The plane cell's
// antisymmetric Theta mode relaxes slowly (1.4 % off at the default stop, t = 9 s, with or
// without the mu_kappa term): marched to a torque change below 1e-6 per 0.1 s.
class Couette2DGarzoDufty : public ::testing::TestWithParam<CouetteGeometry> {};

TEST_P(Couette2DGarzoDufty, ReachesTheSteadyOneDimensionalProfileWithinOnePercent) {
  const Couette2DComparison x = compare_with_1d(garzo_dufty_closures(0.9), GetParam(), 20.0, 1e-6);  // the plane cell relaxes slowly
  std::printf("garzo-dufty %s: t %.2f s, torque %.6g (1D %.6g), worst alpha %.2e, Theta %.2e, w %.2e\n",
              GetParam() == CouetteGeometry::annular ? "annular" : "plane", x.t, x.torque_2d, x.torque_1d, x.d_alpha, x.d_theta, x.d_swirl);
  EXPECT_NEAR(x.torque_2d / x.torque_1d, 1.0, 0.01);
  EXPECT_LT(x.d_alpha, 0.01);
  EXPECT_LT(x.d_theta, 0.01);
  EXPECT_LT(x.d_swirl, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Geometries, Couette2DGarzoDufty, ::testing::Values(CouetteGeometry::annular, CouetteGeometry::plane));

// Every dense-flow model in the 2D cell against the 1D steady solver (issue 12: "the Couette
// cell, plane and annular, 1D and 2D, for every model"): the viscosity-divergence models, RET
// with paper VII's viscosity-divergence g0, mu(I), the mu(I) + kinetic blend (in alpha, the
// form with a monotone stress) and the thesis' combination (the blend with RET and the
// viscosity-divergence g0), the blends at mean alpha 0.45 where mu(I) carries the outer bed.
// The same 1 % as for the default models. Meshes: 40 cells where the 20-cell mesh is off by
// more than 1 % in Theta (measured: ret-vd annular 1.17e-2 at 20 cells, 3.0e-3 at 40: the
// steeper g0 steepens the Theta profile). Not in the table, and
// why (docs/validation.md):
// - mu(I) alone in the annular cell: the 2D converges to the 1D profile at first order (torque
//   gap 25 / 14 / 6.6 % at 20 / 40 / 80 cells, MuIAnnularTwoDimensionalApproachesTheProfile);
// - the blend in the plane cell at mean alpha 0.45: the 2D march settles in another, non-uniform
//   steady state (alpha up to 22 % off the uniform 1D profile, torque 13.5 against 9.24 Pa at
//   20 and 40 cells alike), the uniform one the 1D Newton solve finds not being the one the
//   transient selects.
struct DenseModel {
  const char* name;
  void (*set)(ModelChoice&);
  CouetteGeometry geometry;
  double mean_alpha = 0.3;
  int cells = 20;
};
void ret_vd(ModelChoice& c) {
  c.viscosity = c.conductivity = c.bulk_viscosity = c.dissipation = "garzo-dufty";
  c.radial = "viscosity-divergence";
}
void blend_in_alpha(ModelChoice& c) {
  c.rheology = "mu-i+kinetic";
  c.rheology_params.blend_in_alpha = true;
}
constexpr auto kAnnular = CouetteGeometry::annular, kPlane = CouetteGeometry::plane;
const DenseModel kDenseModels[] = {
    {"bocquet_annular", [](ModelChoice& c) { c.viscosity = "bocquet"; }, kAnnular},
    {"bocquet_plane", [](ModelChoice& c) { c.viscosity = "bocquet"; }, kPlane},
    {"khain_meerson_annular", [](ModelChoice& c) { c.viscosity = "khain-meerson"; }, kAnnular},
    {"khain_meerson_plane", [](ModelChoice& c) { c.viscosity = "khain-meerson"; }, kPlane},
    {"ret_vd_g0_annular", ret_vd, kAnnular, 0.3, 40},
    {"ret_vd_g0_plane", ret_vd, kPlane},
    {"mu_i_plane", [](ModelChoice& c) { c.rheology = "mu-i"; }, kPlane},
    {"mu_i_kinetic_alpha_annular", blend_in_alpha, kAnnular, 0.45, 40},
    {"mu_i_ret_vd_g0_annular", [](ModelChoice& c) { blend_in_alpha(c), ret_vd(c); }, kAnnular, 0.45, 40},
    {"mu_i_ret_vd_g0_plane", [](ModelChoice& c) { blend_in_alpha(c), ret_vd(c); }, kPlane, 0.45},
};
Closures dense_closures(void (*set)(ModelChoice&)) { return test::glass_beads(set); }
class Couette2DEveryModel : public ::testing::TestWithParam<DenseModel> {};

TEST_P(Couette2DEveryModel, ReachesTheSteadyOneDimensionalProfileWithinOnePercent) {
  const DenseModel& model = GetParam();
  // steady: a torque change below 1e-7 per 0.1 s (at 1e-6 the mu(I) plane cell stopped at
  // 16.2 s with Theta 1.02 % off, still relaxing; from 1e-7 on, 19.0 s and 0.77 %, the same to
  // three digits at 1e-8, as every model's deviations), within at most 30 s
  const Couette2DComparison x = compare_with_1d(dense_closures(model.set), model.geometry, 30.0, 1e-7, model.mean_alpha, model.cells);
  std::printf("%s: t %.2f s, torque %.6g (1D %.6g), worst alpha %.2e, Theta %.2e, w %.2e, solids volume change %.1e\n", model.name, x.t,
              x.torque_2d, x.torque_1d, x.d_alpha, x.d_theta, x.d_swirl, x.d_volume);
  EXPECT_NEAR(x.torque_2d / x.torque_1d, 1.0, 0.01);
  EXPECT_NEAR(x.d_volume, 0.0, 1e-12);
  EXPECT_LT(x.d_alpha, 0.01);
  EXPECT_LT(x.d_theta, 0.01);
  EXPECT_LT(x.d_swirl, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Models, Couette2DEveryModel, ::testing::ValuesIn(kDenseModels),
                         [](const auto& info) { return std::string(info.param.name); });

// mu(I) alone in the annular cell: the shear is confined to a band at the moving wall a few
// cells wide. The 2D solver evaluates mu(I)'s viscosity at the swirl's faces with the face's
// own shear rate, as the 1D solver does (twofluid2d_closures.cpp; with the cells' central
// differences and the harmonic mean the gaps were 43 / 32 / 22 %); what still differs is the
// Theta production of the cell at the moving wall (the 2D's rate there is the secant over
// 1.5 cells, the 1D's the mean of its two faces), and Theta sets p and so mu(I) p: Theta is
// 25 % off at 20 cells. Measured torque gaps 25 / 14 / 6.6 % at 20 / 40 / 80 cells (the 1D
// torque itself moves 7 % and 3 %), observed order 0.8-1.1. Asserted: each doubling shrinks
// the gap by at least 40 %, and the gap at 80 cells is below 8 %.
TEST(Couette2D, MuIAnnularTwoDimensionalApproachesTheProfile) {
  const Closures cl = dense_closures([](ModelChoice& c) { c.rheology = "mu-i"; });
  double last = 1.0;
  for (int n : {20, 40, 80}) {
    const Couette2DComparison x = compare_with_1d(cl, CouetteGeometry::annular, 20.0, 1e-6, 0.3, n);
    const double gap = std::abs(x.torque_2d / x.torque_1d - 1.0);
    std::printf("mu(I) annular, %d cells: torque %.6g (1D %.6g), gap %.3f\n", n, x.torque_2d, x.torque_1d, gap);
    EXPECT_LT(gap, 0.6 * last) << n;
    EXPECT_NEAR(x.d_volume, 0.0, 1e-12);
    last = gap;
  }
  EXPECT_LT(last, 0.08);
}
