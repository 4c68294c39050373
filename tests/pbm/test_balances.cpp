// What the population balance promises about its state: both mass balances with what left
// the grid through either axis, numbers and outside masses that stay >= 0 (to the absolute
// tolerance), a stop request between internal steps, and a run that ends when its grid is
// exhausted instead of spinning on the leftovers.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "pbm/integrator.hpp"

using namespace hsgsim;
using namespace hsgsim::pbm;
using namespace hsgsim::pbm::test;

namespace {
// Exponential granules (1e-10 kg solid, 2e-11 kg liquid) on a grid of 40 solid sections
// (up to 1.1 kg: none leaves that way) and 12 liquid ones (up to 2e-10 kg, ten times the
// mean liquid mass): what leaves, leaves through the liquid axis.
PbmSpec forty_by_twelve(int K) {
  PbmSpec s;
  s.solid = {1e-12, 2.0, 40};
  s.liquid = {1e-13, 2.0, 12};
  s.initial = {InitialShape::exponential, 1e11, 1e-10, 2e-11};
  s.aggregation = AggregationSpec{"constant", std::vector<double>(static_cast<std::size_t>(K), 1e-13)};
  s.t_end = 600.0;
  s.outputs = 7;
  if (K > 1) {
    compartments::Network n;
    n.volume.assign(static_cast<std::size_t>(K), 0.0);
    n.Q.assign(static_cast<std::size_t>(K * K), 0.0);
    for (int k = 0; k < K; ++k) {
      n.volume[static_cast<std::size_t>(k)] = 1e-4 * (1 + k % 3);
      n.Q[static_cast<std::size_t>(k * K + (k + 1) % K)] = 2e-5;  // a loop
      n.Q[static_cast<std::size_t>(k * K + (k + 3) % K)] = 1e-5;  // and short cuts
    }
    s.network = n;
  }
  return s;
}

// Vessel totals [kg, or granules]: in the grid, outside it, from the written summary.
struct Totals {
  double solid, liquid, solid_out, liquid_out;
};
Totals totals(const Model& m, const PbmSpec& s, const std::vector<double>& y) {
  const VesselSummary v = summarise(m.grid(), m.layout(), m.volume(), s.material, y.data());
  return {v.solid_mass, v.liquid_mass, v.outside_solid, v.outside_liquid};
}

double lowest_component(const std::vector<std::vector<double>>& states, std::size_t begin, std::size_t end) {
  double low = 0.0;
  for (const auto& y : states)
    for (std::size_t i = begin; i < end; ++i) low = std::min(low, y[i]);
  return low;
}
}  // namespace

// Issue 10: with 40 x 12 sections and the constant kernel, solid in the grid plus the mass
// outside drifted by 1 % because the liquid that left was counted as solid. Both balances
// hold to round-off (the invariants), far inside the solver's tolerance.
TEST(Balances, ConstantKernel40x12SolidAndLiquidWithWhatLeftThroughTheLiquidAxis) {
  const PbmSpec s = forty_by_twelve(1);
  auto m = make_model(s);
  const PbmResult r = integrate(s, *m);
  ASSERT_FALSE(r.failed) << r.failure;
  const Totals t0 = totals(*m, s, r.state.front()), t1 = totals(*m, s, r.state.back());
  std::printf("40 x 12 constant kernel: %.3g of the liquid and %.3g of the solid left the grid; balances %.2e (solid), %.2e (liquid)\n",
              t1.liquid_out / (t1.liquid + t1.liquid_out), t1.solid_out / (t1.solid + t1.solid_out),
              (t1.solid + t1.solid_out) / (t0.solid + t0.solid_out) - 1, (t1.liquid + t1.liquid_out) / (t0.liquid + t0.liquid_out) - 1);
  EXPECT_GT(t1.liquid_out, 0.1 * (t1.liquid + t1.liquid_out));  // the test has something to account for
  EXPECT_GT(t1.solid_out, 0.1 * (t1.solid + t1.solid_out));     // the solid those granules carried
  // at t = 0 the outside holds the exponential's tail beyond the last liquid edge Y (and
  // the part below the first solid edge x0 is not represented): N0 e^(-x0/mu) (Y + nu)
  // e^(-Y/nu) liquid, N0 (x0 + mu) e^(-x0/mu) e^(-Y/nu) solid
  const double mu = s.initial.solid_mass, nu = s.initial.liquid_mass, x0 = s.solid.min, Y = m->grid().liquid().edges().back();
  EXPECT_NEAR(t0.liquid_out / (s.initial.number * std::exp(-x0 / mu) * (Y + nu) * std::exp(-Y / nu)), 1.0, 1e-12);
  EXPECT_NEAR(t0.solid_out / (s.initial.number * (x0 + mu) * std::exp(-x0 / mu) * std::exp(-Y / nu)), 1.0, 1e-12);
  for (const auto& y : r.state) {
    const Totals t = totals(*m, s, y);
    EXPECT_NEAR((t.solid + t.solid_out) / (t0.solid + t0.solid_out), 1.0, 1e-3 * s.rtol);
    EXPECT_NEAR((t.liquid + t.liquid_out) / (t0.liquid + t0.liquid_out), 1.0, 1e-3 * s.rtol);
  }
  // every number within the absolute tolerance of >= 0, every outside accumulator >= 0
  EXPECT_GE(lowest_component(r.state, 0, m->layout().number_size()), -r.atol);
  EXPECT_GE(lowest_component(r.state, m->layout().number_size(), m->layout().size()), 0.0);
}

// EKE with ten compartments and exchange (13 % drift on main), plus nucleation in one of
// them: in grid + outside = initial + what nucleation added, for solid and liquid.
TEST(Balances, EkeTenCompartmentsWithExchangeAndNucleation) {
  PbmSpec s = forty_by_twelve(10);
  s.aggregation = AggregationSpec{"eke", std::vector<double>(10, 5e-12)};
  NucleationSpec nu;
  nu.rate = 1e8;
  nu.solid_mass = 4e-11;
  nu.liquid_mass = 1e-11;
  nu.factor.assign(10, 0.0);
  nu.factor[3] = 1.0;
  nu.start = 60.0;
  nu.end = 240.0;
  s.nucleation = {nu};
  auto m = make_model(s);
  const PbmResult r = integrate(s, *m);
  ASSERT_FALSE(r.failed) << r.failure;
  const Totals t0 = totals(*m, s, r.state.front()), t1 = totals(*m, s, r.state.back());
  const double added = nu.rate * (nu.end - nu.start) * s.network.volume[3];  // granules
  std::printf("EKE, 10 compartments: %.3g of the liquid and %.3g of the solid left the grid\n",
              t1.liquid_out / (t1.liquid + t1.liquid_out), t1.solid_out / (t1.solid + t1.solid_out));
  EXPECT_GT(t1.liquid_out, 0.05 * (t1.liquid + t1.liquid_out));
  EXPECT_NEAR((t1.solid + t1.solid_out) / (t0.solid + t0.solid_out + added * nu.solid_mass), 1.0, 1e-3 * s.rtol);
  EXPECT_NEAR((t1.liquid + t1.liquid_out) / (t0.liquid + t0.liquid_out + added * nu.liquid_mass), 1.0, 1e-3 * s.rtol);
  EXPECT_GE(lowest_component(r.state, 0, m->layout().number_size()), -r.atol);
  EXPECT_GE(lowest_component(r.state, m->layout().number_size(), m->layout().size()), 0.0);
}

// Issue 10: mass_outside_grid went to -1e-10 kg in runs where nothing leaves. Here nothing
// can (the tail beyond the grid is e^-(4e7)): the outside masses stay 0 to 1e-20 of the mass.
// (Main booked every Newton step's invariant correction on the outside accumulators, whose
// unit differs from the sections': -4.6e-8 kg/m3 here.)
TEST(Balances, NothingLeavesNothingIsOutside) {
  PbmSpec s = forty_by_twelve(1);
  s.solid.sections = 32;
  s.liquid.sections = 16;
  s.aggregation->scale = {1e-14};
  s.outputs = 61;
  auto m = make_model(s);
  const PbmResult r = integrate(s, *m);
  ASSERT_FALSE(r.failed) << r.failure;
  const Totals t0 = totals(*m, s, r.state.front());
  double worst = 0.0, prev = 0.0;
  for (const auto& y : r.state) {
    const Totals t = totals(*m, s, y);
    EXPECT_GE(t.solid_out, prev);  // it never decreases
    prev = t.solid_out;
    worst = std::max({worst, t.solid_out / t0.solid, t.liquid_out / t0.liquid});
  }
  std::printf("nothing leaves: largest outside mass %.3g of the mass\n", worst);
  EXPECT_LT(worst, 1e-20);
}

// Issue 10: numbers went far below zero (-333 in the default case, atol 49; -1490 here,
// atol 9.9, on main). Most of it was BDF orders 4 and 5 (IntegratorOptions::max_order, now
// 3): at order 3 this run stays above -1e-15. At order 5 the positivity projection still
// keeps every step >= -atol (of each section: the mass-capped tolerance) with number and
// mass kept, and reports what it removed; without it the same run goes to -1e3.
TEST(Positivity, StiffEkeStaysWithinTheAbsoluteTolerance) {
  PbmSpec s;
  s.solid = {1e-12, 2.0, 32};
  s.liquid = {1e-13, 2.0, 16};
  s.initial = {InitialShape::exponential, 1e11, 1e-10, 2e-11};
  s.aggregation = AggregationSpec{"eke", {1e-6}};  // 1e4 x the usual beta0
  s.t_end = 600.0;
  s.outputs = 7;
  {
    auto m = make_model(s);
    const PbmResult r = integrate(s, *m);
    ASSERT_FALSE(r.failed) << r.failure;
    const double low = lowest_component(r.state, 0, m->layout().number_size());
    std::printf("stiff EKE, BDF order <= 3: lowest output %.3g (atol %.3g), %ld corrections\n", low, r.atol, r.stats.projections);
    EXPECT_GE(low, -1e-15 * r.atol);
  }
  for (const bool projection : {true, false}) {
    auto m = make_model(s);
    const auto y0 = initial_state(s, *m);
    IntegratorOptions opt = integrator_options(s, *m, y0);
    opt.max_order = 5;
    opt.positivity_projection = projection;
    CvodeIntegrator cv(*m, 0.0, y0, opt);
    std::vector<std::vector<double>> states{y0};
    for (int o = 1; o <= 6; ++o) {
      cv.advance(100.0 * o);
      states.emplace_back(cv.state().begin(), cv.state().end());
    }
    const double atol = absolute_tolerance(s, y0, *m);
    const double low = lowest_component(states, 0, m->layout().number_size());
    const IntegratorStats st = cv.stats();
    std::printf("stiff EKE, BDF order 5, projection %d: lowest output %.3g (atol %.3g), %ld corrections, largest undershoot %.3g\n",
                projection, low, atol, st.projections, st.largest_undershoot);
    const Totals t0 = totals(*m, s, states.front()), t1 = totals(*m, s, states.back());
    EXPECT_NEAR((t1.solid + t1.solid_out) / (t0.solid + t0.solid_out), 1.0, 1e-3 * s.rtol);
    EXPECT_NEAR((t1.liquid + t1.liquid_out) / (t0.liquid + t0.liquid_out), 1.0, 1e-3 * s.rtol);
    if (!projection) {
      EXPECT_LT(low, -10.0 * atol);  // what the projection is for
      continue;
    }
    EXPECT_GE(low, -atol);
    for (std::size_t c = 0; c < m->layout().number_size(); ++c)  // each section within its own tolerance
      for (const auto& y : states) ASSERT_GE(y[c], -opt.atol[c]) << c;
    EXPECT_GE(lowest_component(states, m->layout().number_size(), m->layout().size()), 0.0);
    // what it removed is reported, and was more than the tolerance allows
    EXPECT_GT(st.projections, 0);
    ASSERT_GE(st.undershoot_index, 0);
    EXPECT_LT(st.largest_undershoot, -opt.atol[static_cast<std::size_t>(st.undershoot_index)]);
    EXPECT_GT(st.undershoot_time, 0.0);
  }
}

// The integrator hears a stop request between internal steps: it ends at the last step
// reached, before the next output time, with a state whose balances hold.
TEST(Stop, EndsBetweenStepsWithTheStateReached) {
  const PbmSpec s = forty_by_twelve(1);
  auto m = make_model(s);
  int calls = 0;
  double asked_at = -1.0;
  const PbmResult r = integrate(s, *m, {}, [&](double t) {
    asked_at = t;
    return ++calls > 40;
  });
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_TRUE(r.stopped);
  EXPECT_EQ(calls, 41);
  EXPECT_DOUBLE_EQ(r.stop_time, asked_at);
  EXPECT_GT(r.stop_time, 0.0);
  EXPECT_LT(r.stop_time, s.t_end);
  EXPECT_LE(r.stats.steps, 41);  // it stopped after the 40th step (one call per step)
  EXPECT_GE(r.stats.steps, 40);
  ASSERT_EQ(r.last_good.size(), m->layout().size());
  for (double t : r.time) EXPECT_LT(t, r.stop_time);  // only the outputs reached
  const Totals t0 = totals(*m, s, r.state.front()), t1 = totals(*m, s, r.last_good);
  EXPECT_NEAR((t1.solid + t1.solid_out) / (t0.solid + t0.solid_out), 1.0, 1e-3 * s.rtol);
  EXPECT_NEAR((t1.liquid + t1.liquid_out) / (t0.liquid + t0.liquid_out), 1.0, 1e-3 * s.rtol);
  EXPECT_GE(*std::min_element(r.last_good.begin(), r.last_good.end()), -r.atol);
  // a request before the first step ends at t = 0 with the initial state
  auto m2 = make_model(s);
  const PbmResult r0 = integrate(s, *m2, {}, [](double) { return true; });
  ASSERT_TRUE(r0.stopped);
  EXPECT_EQ(r0.stop_time, 0.0);
  EXPECT_EQ(r0.stats.steps, 0);
  EXPECT_EQ(r0.last_good, r0.state.front());
}

// The integrator itself: advance() returns false with time() the last step when stop()
// says so, and carries on from there when asked again.
TEST(Stop, AdvanceReturnsFalseAndCanContinue) {
  const PbmSpec s = forty_by_twelve(1);
  auto m = make_model(s);
  const auto y0 = initial_state(s, *m);
  IntegratorOptions opt;
  opt.atol = absolute_tolerances(s, y0, *m, 1e-10 * reference_number(s, y0, *m));
  bool stop = true;
  int calls = 0;
  opt.stop = [&](double, std::span<const double>) { return stop && ++calls > 5; };
  CvodeIntegrator cv(*m, 0.0, y0, opt);
  EXPECT_FALSE(cv.advance(600.0));
  const double t1 = cv.time();
  EXPECT_GT(t1, 0.0);
  EXPECT_LT(t1, 600.0);
  EXPECT_EQ(cv.stats().steps, 5);
  stop = false;
  EXPECT_TRUE(cv.advance(600.0));
  EXPECT_EQ(cv.time(), 600.0);
}

// A kernel that moves the mass out of the grid in microseconds: with max_outside_fraction
// the run ends as a failure the moment half the solid has left, with the state there,
// instead of integrating the leftovers for 600 s.
TEST(Exhaustion, TheRunFailsWhenHalfTheSolidHasLeftTheGrid) {
  PbmSpec s = forty_by_twelve(1);
  s.solid.sections = 20;  // up to 1e-6 kg
  s.aggregation->scale = {1e-9};
  s.max_outside_fraction = 0.5;
  auto m = make_model(s);
  const PbmResult r = integrate(s, *m);
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.failure.find("the grid is exhausted at t = "), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("of the solid mass has left it"), std::string::npos) << r.failure;
  EXPECT_LT(r.failure_time, s.t_end);
  const Totals t = totals(*m, s, r.last_good), t0 = totals(*m, s, r.state.front());
  std::printf("exhausted at t = %.4g s after %ld steps: %.4f of the solid outside\n", r.failure_time, r.stats.steps,
              t.solid_out / (t.solid + t.solid_out));
  EXPECT_GT(t.solid_out, 0.5 * (t.solid + t.solid_out));
  EXPECT_LT(t.solid_out, 0.6 * (t.solid + t.solid_out));  // it stopped soon after crossing the limit
  EXPECT_NEAR((t.solid + t.solid_out) / (t0.solid + t0.solid_out), 1.0, 1e-3 * s.rtol);
  // without the limit the same run finishes, most of it outside
  s.max_outside_fraction = 1.0;
  auto m2 = make_model(s);
  const PbmResult r2 = integrate(s, *m2);
  ASSERT_FALSE(r2.failed) << r2.failure;
  const Totals t2 = totals(*m2, s, r2.state.back());
  EXPECT_GT(t2.solid_out, 0.5 * (t2.solid + t2.solid_out));
}
