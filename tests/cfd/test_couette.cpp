// Steady Couette flow: exact limits, conservation, mesh convergence, wall conditions,
// resolution dependence (paper III), extremes and bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "cfd/field.hpp"
#include "cfd/scenes/couette.hpp"
#include "cfd/scenes/uniform.hpp"

using namespace hsgsim::cfd;

namespace {
Material beads() {
  Material m;
  m.diameter = 1.8e-3;
  m.density = 2500;
  m.restitution = 0.9;
  return m;
}
Closures closures(const std::string& temperature = "transport", const std::string& friction = "schaeffer",
                  const Material& m = beads()) {
  ModelChoice c;
  c.temperature = temperature;
  c.friction = friction;
  c.friction_params.shear_floor = 0.3;
  return Closures(m, c);
}
CouetteSpec annular(double mean_alpha, int cells) {
  CouetteSpec s;
  s.inner_radius = 0.05;
  s.outer_radius = 0.07;
  s.speed = 120.0 * 2.0 * std::numbers::pi / 60.0;
  s.mean_alpha = mean_alpha;
  s.cells = cells;
  return s;
}
// The Savage & Sayed annulus of cases/couette_savage_sayed.toml: R1 = 100 mm rotating at
// 60 rpm, R2 = 125 mm, 1.8 mm beads with a 28 deg friction angle.
CouetteSpec savage_sayed_cell(int cells) {
  CouetteSpec s;
  s.inner_radius = 0.100;
  s.outer_radius = 0.125;
  s.speed = 60.0 * 2.0 * std::numbers::pi / 60.0;
  s.cells = cells;
  return s;
}
Material savage_sayed_beads() {
  Material m = beads();
  m.friction_angle = 28.0 * std::numbers::pi / 180.0;
  return m;
}
// The torque per unit height is 2 pi r^2 |tau| on every face (tau r^2 = const, annular)
void expect_torque_on_every_face(const CouetteResult& r) {
  const auto& P = r.profile;
  for (std::size_t f = 0; f < P.x_face.size(); ++f)
    EXPECT_NEAR(std::abs(P.tau_face[f]) * P.x_face[f] * P.x_face[f] * 2.0 * std::numbers::pi / r.torque, 1.0, 1e-6) << f;
}
double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return (*hi - *lo) / std::max(std::abs(*hi), std::abs(*lo));
}
}  // namespace

TEST(Couette, PlaneNoSlipIsUniformSimpleShear) {
  for (const char* temp : {"algebraic", "transport"}) {
    const Closures cl = closures(temp);
    CouetteSpec s;
    s.geometry = CouetteGeometry::plane;
    s.gap = 0.02;
    s.speed = 1.0;
    s.mean_alpha = 0.55;
    s.cells = 50;
    const CouetteResult r = solve_couette(s, cl);
    const LocalState ref = simple_shear({0.55, 1.0 / 0.02}, cl);
    for (std::size_t i = 0; i < r.profile.x.size(); ++i) {
      EXPECT_NEAR(r.profile.alpha[i], 0.55, 1e-10);
      EXPECT_NEAR(r.profile.theta[i] / ref.theta, 1.0, 1e-8) << temp;
    }
    EXPECT_NEAR(std::abs(r.torque) / std::abs(ref.tau()), 1.0, 1e-8) << temp;
  }
}

TEST(Couette, AnnularTauR2IsConstantAndTheMeanAlphaIsAsAsked) {
  const Closures cl = closures("transport", "none");
  const CouetteResult r = solve_couette(annular(0.3, 200), cl);
  const double s = spread(r.profile.flux_face);
  std::printf("annular, mean alpha 0.3: r^2 tau spread %.2e over %zu faces, torque %.5g N m/m, %d Newton iterations\n", s,
              r.profile.flux_face.size(), r.torque, r.newton.iterations);
  EXPECT_LT(s, 1e-9);
  EXPECT_NEAR(r.mean_alpha, 0.3, 1e-10);
  // the centrifugal load drives the solids outwards
  EXPECT_GT(r.profile.alpha.back(), 2.0 * r.profile.alpha.front());
  for (double a : r.profile.alpha) EXPECT_LT(a, 0.63);
}

TEST(Couette, DenseFrictionalProfileConverges) {
  const Closures cl = closures("transport", "schaeffer");
  const CouetteResult r = solve_couette(annular(0.5, 100), cl);
  std::printf("annular, mean alpha 0.5 with friction: torque %.5g N m/m, max mu_fr %.3g Pa s, %d continuation steps, %d Newton iterations\n",
              r.torque, *std::max_element(r.profile.mu_friction.begin(), r.profile.mu_friction.end()), r.continuation_steps,
              r.newton.iterations);
  EXPECT_LT(spread(r.profile.flux_face), 1e-9);
  EXPECT_NEAR(r.mean_alpha, 0.5, 1e-10);
  EXPECT_GT(*std::max_element(r.profile.mu_friction.begin(), r.profile.mu_friction.end()), 1.0);
}

TEST(Couette, MeshConvergenceOfTheTorque) {
  const Closures cl = closures("transport", "none");
  std::vector<double> T;
  for (int n : {25, 50, 100, 200}) T.push_back(solve_couette(annular(0.3, n), cl).torque);
  const double p1 = std::log2(std::abs(T[0] - T[1]) / std::abs(T[1] - T[2]));
  const double p2 = std::log2(std::abs(T[1] - T[2]) / std::abs(T[2] - T[3]));
  const double extrapolated = T[3] + (T[3] - T[2]) / (std::pow(2.0, p2) - 1.0);
  std::printf("torque on 25/50/100/200 cells: %.7g %.7g %.7g %.7g; observed order %.2f %.2f; Richardson %.7g (200 cells off by %.2e)\n",
              T[0], T[1], T[2], T[3], p1, p2, extrapolated, std::abs(T[3] / extrapolated - 1.0));
  EXPECT_GT(p2, 1.8);
  EXPECT_LT(std::abs(T[3] / extrapolated - 1.0), 1e-3);
}

TEST(Couette, ThinAnnulusIsPlaneCouette) {
  const Closures cl = closures("transport", "none");
  const double R = 2.0, h = 0.01, U = 1.0;
  CouetteSpec a;
  a.inner_radius = R;
  a.outer_radius = R + h;
  a.speed = U / R;
  a.mean_alpha = 0.3;
  a.cells = 60;
  CouetteSpec p = a;
  p.geometry = CouetteGeometry::plane;
  p.gap = h;
  p.speed = U;
  const CouetteResult ra = solve_couette(a, cl), rp = solve_couette(p, cl);
  const double tau_annular = ra.torque / (2.0 * std::numbers::pi * R * R);
  const double diff = std::abs(tau_annular / rp.torque - 1.0);
  std::printf("thin annulus h/R = %.3g: wall stress %.6g Pa against plane %.6g Pa (%.2e)\n", h / R, tau_annular, rp.torque, diff);
  EXPECT_LT(diff, 2.0 * h / R);
}

TEST(Couette, WallConditions) {
  const Closures cl = closures("transport", "none");
  CouetteSpec s = annular(0.3, 80);
  const CouetteResult noslip = solve_couette(s, cl);
  s.moving.kind = s.fixed.kind = WallKind::johnson_jackson;
  s.moving.specularity = s.fixed.specularity = 0.1;
  const CouetteResult jj = solve_couette(s, cl);
  std::printf("no-slip torque %.5g, Johnson-Jackson (phi' = 0.1) %.5g, slip at the moving wall %.4g m/s\n", noslip.torque,
              jj.torque, jj.slip_moving);
  EXPECT_LT(jj.slip_moving, 0.0);  // the material lags the moving wall
  EXPECT_LT(jj.torque, noslip.torque);
  EXPECT_LT(spread(jj.profile.flux_face), 1e-9);
  // the slip velocity obeys the Johnson-Jackson law: tau_w = c u_slip at the moving wall
  const double c = jj_shear_coefficient(0.1, jj.profile.alpha.front(), 2500.0, jj.profile.g0.front(), jj.profile.theta.front(), 0.63);
  EXPECT_NEAR(jj.wall_stress_moving / (c * jj.slip_moving), 1.0, 1e-9);
  // torque-fitted: the slip fraction that reproduces a measured torque (half the no-slip one)
  s = annular(0.3, 80);
  s.moving.kind = WallKind::torque_fitted;
  s.moving.measured_torque = 0.5 * noslip.torque;
  const CouetteResult tf = solve_couette(s, cl);
  std::printf("torque-fitted: slip fraction %.4f gives torque %.6g (asked %.6g)\n", tf.slip_fraction, tf.torque, s.moving.measured_torque);
  EXPECT_NEAR(tf.torque / s.moving.measured_torque, 1.0, 1e-9);
  EXPECT_GT(tf.slip_fraction, 0.0);
  EXPECT_LT(tf.slip_fraction, 1.0);
}

TEST(Couette, BadInputIsRejected) {
  const Closures cl = closures();
  auto rejects = [&](CouetteSpec s, const std::string& what) {
    try {
      (void)solve_couette(s, cl);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  CouetteSpec s = annular(0.63, 20);
  rejects(s, "mean_alpha");
  s = annular(0.5, 20);
  s.inner_radius = 0.08;
  rejects(s, "outer_radius");
  s = annular(0.5, 20);
  s.fixed.kind = WallKind::torque_fitted;
  rejects(s, "torque-fitted");
  s = annular(0.5, 2);
  rejects(s, "cells");
  s = annular(0.5, 20);
  s.fixed.kind = WallKind::free_slip;  // no shear anywhere: no steady sheared state
  rejects(s, "free-slip");
}

// Paper III: KTGF + friction keeps changing with the cell size down to the particle size.
// In a 20 mm gap of 1.8 mm beads (11 diameters), the torque of the dense frictional profile
// rises with refinement, as the thesis found for the solids viscosity, and is still several
// per cent short at cells of one particle diameter.
TEST(Couette, ResolutionDependenceDownToTheParticleSize) {
  const Closures cl = closures("transport", "schaeffer");
  const double gap = 0.02, d = 1.8e-3;
  auto torque = [&](int cells) { return solve_couette(annular(0.5, cells), cl).torque; };
  const double fine = torque(176);  // cells of d/16
  std::vector<std::pair<double, double>> rows;  // cell size / d, relative error
  double prev = 0.0;
  for (int cells : {6, 11, 22, 44}) {
    const double T = torque(cells);
    rows.push_back({gap / cells / d, T / fine - 1.0});
    std::printf("cell = %.2f d: torque %.5g N m/m, %+.2f %% from the d/16 mesh\n", gap / cells / d, T, 100.0 * (T / fine - 1.0));
    EXPECT_GT(T, prev);  // monotone rise with refinement
    prev = T;
  }
  EXPECT_LT(rows[1].second, -0.01);           // one particle diameter: still > 1 % low
  EXPECT_GT(rows[3].second, -0.01);           // a quarter diameter: within 1 %
  EXPECT_LT(std::abs(rows[3].second), std::abs(rows[2].second));
}

// Extremes: finite profiles with alpha < alpha_max, or a CouetteFailure naming cell, field
// and residual.
TEST(Couette, ExtremesGiveFiniteProfilesOrADiagnostic) {
  struct Case { double e, mean_alpha, wall_speed; };
  const Case cases[] = {{0.46, 0.3, 1.0}, {0.99, 0.3, 1.0}, {0.9, 0.05, 1.0}, {0.9, 0.55, 1.0},
                        {0.9, 0.62, 1.0}, {0.9, 0.3, 0.01}, {0.9, 0.3, 10.0}};
  int converged = 0;
  for (const Case& c : cases) {
    Material m = beads();
    m.restitution = c.e;
    const Closures cl = closures("transport", "schaeffer", m);
    CouetteSpec s = annular(c.mean_alpha, 40);
    s.speed = c.wall_speed / s.inner_radius;
    try {
      const CouetteResult r = solve_couette(s, cl);
      ++converged;
      for (std::size_t i = 0; i < r.profile.x.size(); ++i) {
        ASSERT_TRUE(std::isfinite(r.profile.alpha[i]) && std::isfinite(r.profile.u[i]) && std::isfinite(r.profile.theta[i]));
        ASSERT_LT(r.profile.alpha[i], 0.63);
        ASSERT_GT(r.profile.theta[i], 0.0);
      }
      std::printf("e %.2f, mean alpha %.2f, wall %.2f m/s: torque %.4g N m/m, alpha %.4f .. %.4f, %d continuation steps\n", c.e,
                  c.mean_alpha, c.wall_speed, r.torque, *std::min_element(r.profile.alpha.begin(), r.profile.alpha.end()),
                  *std::max_element(r.profile.alpha.begin(), r.profile.alpha.end()), r.continuation_steps);
    } catch (const CouetteFailure& f) {
      const std::string w = f.what();
      std::printf("e %.2f, mean alpha %.2f, wall %.2f m/s: %s\n", c.e, c.mean_alpha, c.wall_speed, w.c_str());
      EXPECT_NE(w.find("cell"), std::string::npos);
      EXPECT_NE(w.find("residual"), std::string::npos);
    }
  }
  EXPECT_GE(converged, 5);
}

// Without friction (every alpha below the onset) the equations have no rate scale: the
// torque scales with the wall speed squared (Bagnold) and the alpha profile not at all.
TEST(Couette, RapidFlowTorqueScalesWithTheSpeedSquared) {
  const Closures cl = closures("transport", "schaeffer");
  CouetteSpec s = annular(0.3, 60);
  s.speed = 0.1 / s.inner_radius;
  const CouetteResult slow = solve_couette(s, cl);
  s.speed = 10.0 / s.inner_radius;
  const CouetteResult fast = solve_couette(s, cl);
  ASSERT_LT(*std::max_element(fast.profile.alpha.begin(), fast.profile.alpha.end()), 0.5);  // below the friction onset
  EXPECT_NEAR(fast.torque / slow.torque / 1e4, 1.0, 1e-8);
  for (std::size_t i = 0; i < fast.profile.alpha.size(); ++i) EXPECT_NEAR(fast.profile.alpha[i], slow.profile.alpha[i], 1e-9);
}

// The other closure: the normal stress at the stationary wall instead of the mean alpha.
// Solving with the wall stress of a mean-alpha solution returns that mean alpha.
TEST(Couette, NormalStressClosureReproducesTheMeanAlphaSolution) {
  const Closures cl = closures("transport", "schaeffer");
  CouetteSpec s = annular(0.45, 60);
  const CouetteResult by_alpha = solve_couette(s, cl);
  CouetteSpec t = s;
  t.normal_stress = by_alpha.profile.p.back();  // the closure row uses the stationary wall's cell
  const CouetteResult by_load = solve_couette(t, cl);
  std::printf("normal stress %.6g Pa -> mean alpha %.8f (asked 0.45 before), torque %.6g vs %.6g\n", *t.normal_stress,
              by_load.mean_alpha, by_load.torque, by_alpha.torque);
  EXPECT_NEAR(by_load.mean_alpha, 0.45, 1e-7);
  EXPECT_NEAR(by_load.torque / by_alpha.torque, 1.0, 1e-6);
}

TEST(Couette, AStopRequestEndsTheSolveBetweenNewtonIterations) {
  // NewtonOptions::stop (Ctrl-C, --max-wall) is asked before every iteration of every
  // Newton solve of the strategy (direct, grid sequencing, continuation)
  const Closures cl = closures();
  CouetteSpec s = annular(0.5, 40);
  int asked = 0;
  s.newton.stop = [&] { return ++asked > 3; };
  try {
    (void)solve_couette(s, cl);
    FAIL() << "the solve ignored the stop request";
  } catch (const CouetteFailure& f) {
    EXPECT_NE(std::string(f.what()).find("stopped on request"), std::string::npos) << f.what();
  }
  EXPECT_EQ(asked, 4);  // asked once more after it first said stop, by the iteration it ended
  s.newton.stop = [] { return false; };
  const CouetteResult r = solve_couette(s, cl);  // a stop that never asks changes nothing
  EXPECT_TRUE(r.newton.converged);
}

// Annular Couette with mu(I) (cfd-oracles.md): tau r^2 is constant, so the shear stress falls
// below the yield stress mu_s p outside r_c = sqrt(T' / (2 pi p mu_s)) (T' the torque per unit
// height) and the shear is confined inside r_c: the 1.8 mm beads of the Savage & Sayed case
// under a 200 Pa normal load, inner cylinder at 60 rpm, Theta by transport. Outside r_c the
// regularised plug creeps at a few shear floors; inside, the shear is far above them.
TEST(Couette, MuIShearIsConfinedInsideTheYieldRadius) {
  ModelChoice c;
  c.temperature = "transport";
  c.friction = "schaeffer";
  c.rheology = "mu-i";
  const double floor = 1e-2;  // Newton's continuation in the floor stalls near 4e-3 1/s
  c.friction_params.shear_floor = floor;
  const Closures cl(savage_sayed_beads(), c);
  CouetteSpec s = savage_sayed_cell(200);
  s.normal_stress = 200.0;
  const CouetteResult r = solve_couette(s, cl);
  const auto& P = r.profile;
  const double mu_s = MuIParams{}.mu_s, dr = (s.outer_radius - s.inner_radius) / s.cells;
  expect_torque_on_every_face(r);  // tau r^2 = T' / (2 pi)
  // the yield radius from the torque and the pressure where the stress ratio crosses mu_s
  std::size_t k = 0;
  while (k + 1 < P.x.size() && std::abs(P.tau[k]) / P.p[k] > mu_s) ++k;
  ASSERT_GT(k, 10u);
  ASSERT_LT(k + 10, P.x.size());
  const double rc = std::sqrt(r.torque / (2.0 * std::numbers::pi * P.p[k] * mu_s));
  std::printf("mu(I) annular Couette: torque %.6g N m/m, p(r_c) %.6g Pa, r_c = %.6g m (crossing at cell %zu, r = %.6g m)\n", r.torque, P.p[k],
              rc, k, P.x[k]);
  EXPECT_NEAR(rc, P.x[k], 1.5 * dr);
  const double wall_speed = s.speed * s.inner_radius;
  for (std::size_t i = 0; i < P.x.size(); ++i) {
    if (P.x[i] < rc - 3 * dr) EXPECT_GT(std::abs(P.shear[i]), 30.0 * floor) << "r = " << P.x[i];
    if (P.x[i] > rc + 3 * dr) {
      EXPECT_LT(std::abs(P.shear[i]), 20.0 * floor) << "r = " << P.x[i];  // creep of the regularised plug
      EXPECT_LT(std::abs(P.u[i]), 2e-3 * wall_speed) << "r = " << P.x[i];
    }
  }
}

// The continuum monitor (cfd/field.hpp): lambda = d / (6 sqrt(2) alpha g0) and Kn = lambda / gap
// per cell, and the summary counts the cells and the solids above Kn = 0.1. A dilute annulus
// (mean alpha 0.05, 1.8 mm beads, 20 mm gap): lambda is about 3.9 mm, Kn about 0.2.
TEST(ContinuumMonitor, MeanFreePathAndKnudsenPerCell) {
  const Closures cl = closures("transport", "none");
  const CouetteSpec s = annular(0.05, 40);
  const CouetteResult r = solve_couette(s, cl);
  const FlowField f = couette_flow_field(s, r, cl);
  const double gap = s.outer_radius - s.inner_radius, d = cl.material().diameter;
  const auto& lam = f.scalars.at("mean_free_path");
  const auto& kn = f.scalars.at("knudsen");
  std::size_t rarefied = 0;
  double solids = 0.0, rare_solids = 0.0;
  for (std::size_t i = 0; i < f.cells(); ++i) {
    const double a = r.profile.alpha[i], g0 = r.profile.g0[i];
    EXPECT_NEAR(lam[i], d / (6.0 * std::sqrt(2.0) * a * g0), 1e-12 * lam[i]);
    EXPECT_NEAR(kn[i], lam[i] / gap, 1e-15);
    solids += a * f.cell_volume[i];
    if (kn[i] > kKnudsenLimit) ++rarefied, rare_solids += a * f.cell_volume[i];
  }
  const ContinuumSummary m = continuum_summary(f, gap);
  EXPECT_GT(rarefied, 0u);
  EXPECT_EQ(m.rarefied_cells, rarefied);
  EXPECT_NEAR(m.rarefied_solids, rare_solids / solids, 1e-12);
  EXPECT_EQ(m.ill_posed_cells, 0u);  // kinetic rheology: no mu(I) cells
  EXPECT_EQ(f.scalars.count("mu_i_ill_posed"), 0u);
  EXPECT_NE(f.attributes.at("continuum_monitor").find(fmt::format("{} of 40 cells", rarefied)), std::string::npos);
  double largest = 0.0;
  for (std::size_t i = 0; i < f.cells(); ++i) largest = std::max(largest, lam[i]);
  EXPECT_EQ(m.max_mean_free_path, largest);  // every cell holds solids here
  // an empty cell (lambda 1e300 m: no collisions) is not the summary's largest mean free path
  FlowField e = f;
  e.scalars.at("alpha_s")[0] = 0.0;
  e.scalars.at("mean_free_path")[0] = 1e300;
  double rest = 0.0;
  for (std::size_t i = 1; i < e.cells(); ++i) rest = std::max(rest, lam[i]);
  const ContinuumSummary me = continuum_summary(e, gap);
  EXPECT_EQ(me.max_mean_free_path, rest);
  EXPECT_NE(me.text().find(fmt::format("alpha_s >= {:g}: {:.3g} m", kMonitorSolids, rest)), std::string::npos) << me.text();
}

// The mu(I) + kinetic blend in alpha (RheologyParams::blend_in_alpha): the stress stays
// monotone in the shear rate, so the steady annular cell converges where the blend in I has
// no profile; tau r^2 is conserved and the cell holds both regimes (w near 1 in the sheared
// layer at the inner wall, near 0 in the dense plug).
TEST(Couette, MuIKineticBlendInAlphaConverges) {
  ModelChoice c;
  c.temperature = "transport";
  c.rheology = "mu-i+kinetic";
  c.rheology_params.blend_in_alpha = true;
  c.friction_params.shear_floor = 0.25;
  const Closures cl(savage_sayed_beads(), c);
  CouetteSpec s = savage_sayed_cell(100);
  s.mean_alpha = 0.5;
  const CouetteResult r = solve_couette(s, cl);
  const auto& P = r.profile;
  expect_torque_on_every_face(r);
  EXPECT_NEAR(r.mean_alpha, 0.5, 1e-9);
  const auto [wlo, whi] = std::minmax_element(P.kinetic_weight.begin(), P.kinetic_weight.end());
  EXPECT_LT(*wlo, 0.1);
  EXPECT_GT(*whi, 0.9);
  std::printf("alpha blend: torque %.6g N m/m, w in [%.3g, %.3g]\n", r.torque, *wlo, *whi);
}
