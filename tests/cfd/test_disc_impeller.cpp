// The disc-impeller granulator at 800 rpm on a coarse mesh: a statistically steady state
// with a finite torque, the solids volume kept, alpha bounded; a run interrupted and
// restarted from its checkpoint gives the same torque history.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>

#include <gtest/gtest.h>

#include "cfd/scenes/disc_impeller.hpp"
#include "coarse_disc.hpp"
#include "cfd/scenes/transient.hpp"

using namespace hsgsim::cfd;

namespace {
Closures closures() { return test::disc_closures(); }
DiscImpellerSpec coarse(double rpm) { return test::coarse_disc(rpm); }
TransientControl control(double steady_tolerance, double average_window) {
  TransientControl c;
  c.end_time = 3.0;
  c.sample_interval = 2e-3;
  c.steady_window = 0.1;
  c.steady_tolerance = steady_tolerance;
  c.average_window = average_window;
  return c;
}
TransientProgress from_rest(const DiscImpellerSetup& d) {
  TransientProgress p;
  p.flow = d.initial;
  p.alpha_bed = 0.58;
  return p;
}
}  // namespace

TEST(DiscImpeller, ReachesAStatisticallySteadyStateAt800Rpm) {
  const Closures cl = closures();
  DiscImpellerSetup d = make_disc_impeller(coarse(800), cl, Gas{});
  TransientProgress p = from_rest(d);
  const TransientControl c = control(0.01, 0.05);
  TransientHooks h;
  double t_print = 0.0;
  h.on_sample = [&](const HistoryRow& r, const TwoFluid2D&) {
    if (r.time >= t_print) {
      std::printf("t %.3f dt %.2e (%s) torque plate %.4g wall %.4g N m, KE %.3g J, Theta %.3g, bed %.4f wall %.4f maxa %.4f\n", r.time, r.dt,
                  r.limit.c_str(), r.torque[2], r.torque[1], r.kinetic_energy, r.mean_theta, r.bed_height, r.wall_height, r.max_alpha);
      t_print += 0.05;
    }
  };
  const TransientEnd e = run_transient(d.flow, p, c, h);
  std::printf("end %d at t %.3f (steady since %.3f), %ld steps\n", static_cast<int>(e), p.flow.time, p.steady_time, p.flow.step);
  EXPECT_EQ(e, TransientEnd::steady);
  // at a steady state the plate's torque leaves through the wall (and the open top: none):
  // angular momentum balance over the last window, to the fluctuation level
  double plate = 0.0, wall = 0.0;
  int k = 0;
  for (const auto& r : p.history)
    if (r.time > p.flow.time - 0.1) {
      plate += r.torque[2];
      wall += r.torque[1] + r.torque[3];
      ++k;
    }
  plate /= k;
  wall /= k;
  std::printf("window means: plate %.5g N m, wall %.5g N m\n", plate, wall);
  EXPECT_GT(plate, 0.0);
  EXPECT_NEAR(wall / plate, -1.0, 0.05);
  EXPECT_NEAR(p.history.back().solids_volume / p.history.front().solids_volume, 1.0, 1e-12);
  EXPECT_LT(p.history.back().max_alpha, cl.material().packing_limit);
}

// The implicit solids pressure lifts the acoustic limit of the step and leaves the steady
// state as it was: the same mean plate torque (within 1 %), bed height (within 1 %) and mean
// Theta (within 2 %) over the last steady window, no sample limited by the solids-pressure wave
// (where the explicit run has them; not by the kinetic part's damped limit either), fewer
// steps, the solids volume kept.
TEST(DiscImpeller, ImplicitSolidsPressureGivesTheSameSteadyStateInFewerSteps) {
  const Closures cl = closures();
  struct Result {
    double torque = 0, bed = 0, theta = 0;
    long steps = 0;
    int acoustic = 0;
  };
  auto run = [&](bool implicit) {
    DiscImpellerSetup d = make_disc_impeller(coarse(800), cl, Gas{});
    d.flow.implicit_solids_pressure = implicit;
    TransientProgress p = from_rest(d);
    Result x;
    TransientHooks h;
    h.on_sample = [&](const HistoryRow& r, const TwoFluid2D&) { x.acoustic += r.limit.rfind("acoustic", 0) == 0; };  // acoustic, acoustic_kinetic
    EXPECT_EQ(run_transient(d.flow, p, control(0.01, 0.05), h), TransientEnd::steady);
    int k = 0;
    for (const auto& r : p.history)
      if (r.time > p.flow.time - 0.1) {
        x.torque += r.torque[2];
        x.bed += r.bed_height;
        x.theta += r.mean_theta;
        ++k;
      }
    x.torque /= k;
    x.bed /= k;
    x.theta /= k;
    x.steps = p.flow.step;
    EXPECT_NEAR(p.history.back().solids_volume / p.history.front().solids_volume, 1.0, 1e-12);
    return x;
  };
  const Result e = run(false), i = run(true);
  std::printf("explicit: %ld steps (%d samples acoustic-limited), torque %.5g N m, bed %.5g m, Theta %.4g; implicit: %ld steps (%d), %.5g, %.5g, %.4g\n",
              e.steps, e.acoustic, e.torque, e.bed, e.theta, i.steps, i.acoustic, i.torque, i.bed, i.theta);
  EXPECT_NEAR(i.torque / e.torque, 1.0, 0.01);
  EXPECT_NEAR(i.bed / e.bed, 1.0, 0.01);
  EXPECT_NEAR(i.theta / e.theta, 1.0, 0.02);
  EXPECT_GT(e.acoustic, 0);
  EXPECT_EQ(i.acoustic, 0);
  // at this coarse mesh the convective limit binds most steps already (8 % fewer measured;
  // 1.8x at 16 x 48, 3.7x at 32 x 96: docs/cfd.md)
  EXPECT_LT(static_cast<double>(i.steps), 0.95 * static_cast<double>(e.steps));
}

// The swirl's and the momentum's solves start from the last two steps' values extrapolated in
// time (TwoFluidSpec::extrapolate_guess): fewer BiCGSTAB iterations (0.86x measured here, 0.74x
// at 8k cells in bench_cfd), and a flow as close to the solves' exact one as without. The
// spin-up's first 0.05 s from rest at 800 rpm (109 steps of up to dt_max), against a run with
// the linear systems solved to 1e-11.
TEST(DiscImpeller, ExtrapolatedFirstGuessesCutIterationsAndKeepTheAccuracy) {
  const Closures cl = closures();
  struct Run {
    TwoFluidState state;
    long iterations = 0, steps = 0;
  };
  auto run = [&](bool extrapolate, double tolerance) {
    DiscImpellerSetup d = make_disc_impeller(coarse(800), cl, Gas{});
    d.flow.extrapolate_guess = extrapolate;
    d.flow.linear_tolerance = tolerance;
    TwoFluid2D flow(d.flow, d.initial);
    Run r;
    while (flow.state().time < 0.05) {
      r.iterations += flow.step(0.05).linear_iterations;
      ++r.steps;
    }
    r.state = flow.state();
    return r;
  };
  const Run exact = run(false, 1e-11), plain = run(false, 1e-6), ex = run(true, 1e-6);
  EXPECT_TRUE(plain.state.prev_ws.empty());  // no BDF2, no extrapolation: no last step's fields
  EXPECT_EQ(ex.state.prev_ws.size(), ex.state.ws.size());
  // the largest difference from the exact solves' run, over the largest value
  auto error = [&](const Run& r, auto field) {
    const std::vector<double>&a = r.state.*field, &b = exact.state.*field;
    double d = 0.0, m = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      d = std::max(d, std::abs(a[k] - b[k]));
      m = std::max(m, std::abs(b[k]));
    }
    return d / m;
  };
  for (auto field : {&TwoFluidState::ws, &TwoFluidState::us, &TwoFluidState::vs, &TwoFluidState::alpha, &TwoFluidState::theta}) {
    const double e_plain = error(plain, field), e_ex = error(ex, field);
    std::printf("error against the exact solves: %.2e without, %.2e extrapolated\n", e_plain, e_ex);
    EXPECT_LT(e_ex, 2.0 * e_plain + 1e-6);
    EXPECT_LT(e_ex, 3e-3);
  }
  std::printf("steps %ld / %ld / %ld; BiCGSTAB iterations %ld exact, %ld without, %ld extrapolated\n", exact.steps, plain.steps, ex.steps,
              exact.iterations, plain.iterations, ex.iterations);
  EXPECT_LT(static_cast<double>(ex.iterations), 0.95 * static_cast<double>(plain.iterations));
}

// (both forms of the solids pressure: the implicit one's step limit and correction are functions
// of the state alone, so a restart needs nothing the checkpoint does not hold)
class DiscImpellerRestart : public ::testing::TestWithParam<bool> {};
TEST_P(DiscImpellerRestart, FromACheckpointGivesTheSameTorqueHistory) {
  const Closures cl = closures();
  DiscImpellerSetup d = make_disc_impeller(coarse(800), cl, Gas{});
  d.flow.implicit_solids_pressure = GetParam();
  TransientControl c;
  c.end_time = 0.08;
  c.sample_interval = 1e-3;
  c.steady_window = 0.05;
  TransientProgress whole;
  whole.flow = d.initial;
  (void)run_transient(d.flow, whole, c, {});
  // interrupted after 40 steps; the checkpoint is what it hands over
  TransientProgress first, saved;
  first.flow = d.initial;
  TransientHooks h;
  h.stop_requested = [&] { return first.flow.step >= 40; };
  h.checkpoint = [&](const TransientProgress& p) { saved = p; };
  h.checkpoint_every = 1;
  EXPECT_EQ(run_transient(d.flow, first, c, h), TransientEnd::interrupted);
  EXPECT_EQ(saved.flow.step, 40);
  (void)run_transient(d.flow, saved, c, {});
  ASSERT_EQ(saved.history.size(), whole.history.size());
  for (std::size_t k = 0; k < whole.history.size(); ++k) {
    EXPECT_EQ(saved.history[k].time, whole.history[k].time);
    EXPECT_EQ(saved.history[k].torque[2], whole.history[k].torque[2]) << "row " << k;
  }
}
INSTANTIATE_TEST_SUITE_P(SolidsPressure, DiscImpellerRestart, ::testing::Values(false, true), [](const auto& i) { return i.param ? "implicit" : "explicit"; });

// The torque-fitted plate (the thesis' answer to an unknown plate friction, papers I, II): the
// slip s settles where the plate torque is the measured one; at the steady state the torque
// matches it within 1 %, 0 < s < 1, and the flow is calmer than with a no-slip plate.
TEST(DiscImpeller, TorqueFittedPlateMatchesTheMeasuredTorque) {
  const Closures cl = closures();
  DiscImpellerSpec s = coarse(800);
  s.plate.kind = WallKind::torque_fitted;
  s.plate.measured_torque = 0.006;  // [N m], below the 0.0142 N m of the Johnson-Jackson plate
  DiscImpellerSetup d = make_disc_impeller(s, cl, Gas{});
  TransientProgress p = from_rest(d);
  EXPECT_EQ(run_transient(d.flow, p, control(0.005, 0.0), {}), TransientEnd::steady);
  double tq = 0.0, slip = 0.0;
  int k = 0;
  for (const auto& r : p.history)
    if (r.time > p.flow.time - 0.1) {
      tq += r.torque[2];
      slip += r.slip;
      ++k;
    }
  tq /= k;
  slip /= k;
  std::printf("torque-fitted plate: t %.3f s, torque %.5g N m (measured 0.006), slip %.4f\n", p.flow.time, tq, slip);
  EXPECT_NEAR(tq / 0.006, 1.0, 0.01);
  EXPECT_GT(slip, 0.0);
  EXPECT_LT(slip, 0.999);
}

// Extremes of the thesis' Table 9.1 and beyond: restitution 0.46 / 0.99, a bed at 0.62
// (alpha_max 0.63), 100 and 3000 rpm, d = 0.855 / 1.855 mm. Each of these runs today to the
// end time (0.05 s from rest, 89 .. 175 steps) with finite fields and 0 <= alpha < alpha_max,
// and must go on doing so: a throw is a failure of the test. One case is made to fail (a
// demanded dt_min of 1 ms, above the packing-limited step of the dense bed): it must fail by
// a TwoFluidFailure naming the limit, the cell and the time, with the last good state kept.
struct Extreme {
  const char* name;
  double restitution, bed_alpha, rpm, diameter;
  double dt_min = 1e-10;            // [s]; dt_initial is at least this
  const char* failure = nullptr;    // the expected failure's message fragment; null: it runs to the end
  const char* rheology = "kinetic";  // cfd.models.rheology
  const char* pressure = "full";     // cfd.models.solids_pressure_gradient
};
void PrintTo(const Extreme& x, std::ostream* os) { *os << x.name; }  // for the test names' GetParam()
class DiscExtremes : public ::testing::TestWithParam<Extreme> {};

TEST_P(DiscExtremes, FiniteBoundedFieldsOrANamedFailure) {
  const Extreme x = GetParam();
  Material m;
  m.restitution = x.restitution;
  m.diameter = x.diameter;
  ModelChoice mc;
  mc.temperature = "transport";
  mc.friction_params.shear_floor = 1.0;
  mc.rheology = x.rheology;
  mc.solids_pressure_gradient = x.pressure;
  const Closures cl(m, mc);
  DiscImpellerSpec s = coarse(x.rpm);
  s.cells_r = 8;
  s.cells_z = 16;
  s.bed_alpha = x.bed_alpha;
  DiscImpellerSetup d = make_disc_impeller(s, cl, Gas{});
  d.flow.dt_min = x.dt_min;
  d.flow.dt_initial = std::max(d.flow.dt_initial, x.dt_min);
  TransientProgress p;
  p.flow = d.initial;
  p.alpha_bed = x.bed_alpha;
  TransientControl c;
  c.end_time = 0.05;
  c.sample_interval = 1e-3;
  c.steady_window = 0.02;
  if (x.failure) {
    try {
      (void)run_transient(d.flow, p, c, {});
      FAIL() << x.name << ": ran to t = " << p.flow.time << " s, expected a failure with '" << x.failure << "'";
    } catch (const TwoFluidFailure& f) {
      const std::string w = f.what();
      std::printf("%s: failed as expected: %s\n", x.name, w.c_str());
      EXPECT_NE(w.find(x.failure), std::string::npos) << w;
      EXPECT_NE(w.find("cell"), std::string::npos) << w;
      EXPECT_NE(w.find("t = "), std::string::npos) << w;
    }
    EXPECT_LT(p.flow.time, c.end_time);  // the last good state, before the end
  } else {
    TransientEnd end = TransientEnd::interrupted;
    try {
      end = run_transient(d.flow, p, c, {});
    } catch (const TwoFluidFailure& f) {
      FAIL() << x.name << ": this case runs to the end today, but failed: " << f.what();
    }
    EXPECT_NE(end, TransientEnd::interrupted);
    EXPECT_NEAR(p.flow.time, c.end_time, 1e-12) << x.name;
    EXPECT_GE(p.flow.step, 50) << x.name;
    EXPECT_GE(p.history.size(), 50U) << x.name;  // a row every ms
  }
  double amax = 0.0, amin = 1.0;
  for (std::size_t k = 0; k < p.flow.alpha.size(); ++k) {
    amax = std::max(amax, p.flow.alpha[k]);
    amin = std::min(amin, p.flow.alpha[k]);
    ASSERT_TRUE(std::isfinite(p.flow.theta[k]) && p.flow.theta[k] > 0.0) << x.name << " cell " << k;
    ASSERT_TRUE(std::isfinite(p.flow.ws[k]) && std::isfinite(p.flow.p[k])) << x.name << " cell " << k;
  }
  ASSERT_FALSE(p.history.empty());
  const auto& h = p.history.back();
  std::printf("%s: t %.3f s, %ld steps, torque %.4g N m, alpha in [%.3g, %.4f], mean Theta %.3g, packing cells %d\n", x.name, p.flow.time,
              p.flow.step, h.torque[2], amin, amax, h.mean_theta, h.packing_cells);
  EXPECT_GE(amin, 0.0);
  EXPECT_LT(amax, m.packing_limit);
  EXPECT_NEAR(h.solids_volume / p.history.front().solids_volume, 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Table91, DiscExtremes,
                         ::testing::Values(Extreme{"e_0.46", 0.46, 0.58, 800, 1.3e-3}, Extreme{"e_0.99", 0.99, 0.58, 800, 1.3e-3},
                                           Extreme{"bed_alpha_0.62", 0.9, 0.62, 800, 1.3e-3}, Extreme{"rpm_100", 0.9, 0.58, 100, 1.3e-3},
                                           Extreme{"rpm_3000", 0.9, 0.58, 3000, 1.3e-3}, Extreme{"d_0.855mm", 0.9, 0.58, 800, 0.855e-3},
                                           Extreme{"d_1.855mm", 0.9, 0.58, 800, 1.855e-3},
                                           Extreme{"dt_min_1ms", 0.9, 0.58, 800, 1.3e-3, 1e-3, "below dt_min"},
                                           // the dense-flow models at the extremes (issue 12): alpha -> alpha_max,
                                           // I -> 0 (100 rpm, quasi-static), rapid (3000 rpm), e = 0.46
                                           Extreme{"blend_e_0.46", 0.46, 0.58, 800, 1.3e-3, 1e-10, nullptr, "mu-i+kinetic"},
                                           Extreme{"blend_bed_alpha_0.62", 0.9, 0.62, 800, 1.3e-3, 1e-10, nullptr, "mu-i+kinetic"},
                                           Extreme{"blend_rpm_100", 0.9, 0.58, 100, 1.3e-3, 1e-10, nullptr, "mu-i+kinetic"},
                                           Extreme{"blend_rpm_3000", 0.9, 0.58, 3000, 1.3e-3, 1e-10, nullptr, "mu-i+kinetic"},
                                           Extreme{"mu_i_rpm_800", 0.9, 0.58, 800, 1.3e-3, 1e-10, nullptr, "mu-i"},
                                           Extreme{"alpha_form_rpm_3000", 0.9, 0.58, 3000, 1.3e-3, 1e-10, nullptr, "kinetic", "alpha"},
                                           Extreme{"alpha_form_bed_alpha_0.62", 0.9, 0.62, 800, 1.3e-3, 1e-10, nullptr, "kinetic", "alpha"}),
                         [](const ::testing::TestParamInfo<Extreme>& i) {
                           std::string n = i.param.name;
                           for (char& ch : n)
                             if (ch == '.') ch = '_';
                           return n;
                         });

// The sampling schedule: the first k interval after t, O(1) however far t is, always after t;
// and an interval that would ask for more than a million history rows is refused.
TEST(Transient, ScheduleIsOnePointAfterTheTimeAndBounded) {
  EXPECT_DOUBLE_EQ(next_on_schedule(0.0, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(next_on_schedule(0.0499, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(next_on_schedule(0.05, 0.05), 0.1);
  EXPECT_DOUBLE_EQ(next_on_schedule(1234.5678, 0.25), 1234.75);
  for (const double t : {0.1, 0.3, 1.0 / 3.0, 7.0, 1e6})
    for (const double iv : {1e-3, 0.1, 1.0 / 7.0}) {
      const double n = next_on_schedule(t, iv);
      EXPECT_GT(n, t) << t << " " << iv;
      EXPECT_LE(n, t + iv * (1.0 + 1e-9)) << t << " " << iv;
    }
  TransientControl c;
  c.end_time = 2.0;
  c.sample_interval = 1e-300;
  try {
    c.validate();
    FAIL() << "sample_interval 1e-300 s accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample_interval = 1e-300 s; allowed: >= end_time / 1e+06 = 2e-06 s"), std::string::npos) << e.what();
  }
  c.sample_interval = 2e-6;
  EXPECT_NO_THROW(c.validate());
}

// The measured quantities of a bed at rest, exactly known: a 15 mm bed on 1.875 mm cells has
// bed height (2 x the solids centroid) 15 mm, its top cell centre at 14.0625 mm is the wall
// height and the surface, and every velocity is zero.
TEST(DiscImpeller, BedAtRestMeasuresItsOwnHeight) {
  const Closures cl = closures();
  DiscImpellerSpec s = coarse(800);
  s.vessel_height = 0.06;
  s.cells_z = 32;
  s.bed_height = 0.015;
  const DiscImpellerSetup d = make_disc_impeller(s, cl, Gas{});
  const TwoFluid2D solver(d.flow, d.initial);
  const HistoryRow h = measure(*d.grid, d.initial, solver.last(), s.bed_alpha);
  EXPECT_NEAR(h.bed_height, 0.015, 1e-15);
  EXPECT_NEAR(h.wall_height, 0.0140625, 1e-15);
  const double R = 0.5 * s.vessel_diameter;
  EXPECT_NEAR(h.solids_volume / (s.bed_alpha * std::numbers::pi * R * R * 0.015), 1.0, 1e-14);
  const auto pts = surface_velocity(*d.grid, d.initial, 0.5 * s.bed_alpha);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(s.cells_r));
  for (const auto& p : pts) {
    EXPECT_NEAR(p.z, 0.0140625, 1e-15);
    EXPECT_EQ(p.u_r, 0.0);
    EXPECT_EQ(p.u_z, 0.0);
    EXPECT_EQ(p.u_theta, 0.0);
  }
}
