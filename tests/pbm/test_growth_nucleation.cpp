// Layering, rewetting and nucleation against analytic solutions.
#include <cstdio>

#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace hsgsim::pbm;
using namespace hsgsim::pbm::test;

namespace {
GrowthSpec mass_growth(double sigma) {
  GrowthSpec g;
  g.axis = GrowthAxis::solid;
  g.law = GrowthLaw::mass;
  g.rate = sigma;
  g.factor = {1.0};
  return g;
}
}  // namespace

// dm/dt = sigma m on a ratio-2 grid: sigma t = 4 ln 2 moves the distribution by 4 sections.
TEST(Layering, MassProportionalGrowthShiftsTheDistribution) {
  PbmSpec s;
  s.solid = {1e-13, std::pow(2.0, 0.25), 120};
  s.initial.shape = InitialShape::lognormal;
  s.initial.number = 1e12;
  s.initial.solid_mass = 1e-11;
  s.initial.sigma_g = 2.0;
  const double sigma = 0.01;
  s.growth = {mass_growth(sigma)};
  s.t_end = 4 * std::log(2.0) / sigma;  // 16 sections of ratio 2^(1/4)
  s.rtol = 1e-8;
  std::unique_ptr<Model> m;
  const auto y0 = initial_state(s, *make_model(s));
  const auto y = run_final(s, &m);
  const auto& g = m->grid();
  const auto& L = m->layout();
  EXPECT_NEAR(moment(g, L, y.data(), 0, 0, 0) / moment(g, L, y0.data(), 0, 0, 0), 1.0, 1e-12);  // number kept
  const double m1_err = rel(moment(g, L, y.data(), 0, 1, 0), moment(g, L, y0.data(), 0, 1, 0) * std::exp(sigma * s.t_end));
  // shifted profile: N_i(t) = N_{i-16}(0); compare in the bulk
  double l1 = 0, norm = 0;
  for (int i = 16; i < g.ns(); ++i) {
    l1 += std::abs(y[L.n(i, 0)] - y0[L.n(i - 16, 0)]);
    norm += y0[L.n(i - 16, 0)];
  }
  std::printf("layering shift by 16 sections: M10 error %.3e, L1 profile error %.3e\n", m1_err, l1 / norm);
  EXPECT_LT(m1_err, 0.01);
  EXPECT_LT(l1 / norm, 0.05);
}

// Surface growth dm/dt = G0 m^(2/3): every granule follows m^(1/3) = m0^(1/3) + G0 t/3.
TEST(Layering, SurfaceGrowthMovesTheMedianAsTheCharacteristic) {
  PbmSpec s;
  s.solid = {1e-13, std::pow(2.0, 0.25), 120};
  s.initial.shape = InitialShape::lognormal;
  s.initial.number = 1e12;
  s.initial.solid_mass = 1e-11;
  s.initial.sigma_g = 1.6;
  GrowthSpec gs;
  gs.law = GrowthLaw::surface;
  gs.rate = 1e-4;  // kg/(m2 s)
  gs.factor = {1.0};
  s.growth = {gs};
  s.t_end = 100.0;
  s.rtol = 1e-8;
  std::unique_ptr<Model> m;
  const auto y = run_final(s, &m);
  // median by number: m0 = 1e-11 -> (m0^(1/3) + G0 t / 3)^3, G0 = k pi (6/(pi rho))^(2/3)
  const double G0 = gs.rate * std::numbers::pi * std::pow(6.0 / (std::numbers::pi * s.material.solid_density), 2.0 / 3.0);
  const double med = std::pow(std::cbrt(1e-11) + G0 * s.t_end / 3.0, 3.0);
  const auto& g = m->grid();
  double total = 0, cum = 0, found = 0;
  for (int i = 0; i < g.ns(); ++i) total += y[m->layout().n(i, 0)];
  for (int i = 0; i < g.ns(); ++i) {
    const double n = y[m->layout().n(i, 0)];
    if (cum + n >= 0.5 * total) {
      const double f = (0.5 * total - cum) / n;
      found = g.solid().edge(i) * std::pow(g.solid().edge(i + 1) / g.solid().edge(i), f);
      break;
    }
    cum += n;
  }
  std::printf("surface growth: number median %.4e kg, characteristic %.4e kg (x%.2f)\n", found, med, med / 1e-11);
  EXPECT_GT(med / 1e-11, 3.0);  // the test moves the distribution substantially
  EXPECT_LT(rel(found, med), 0.02);
}

// Nucleation B0 + constant kernel: N(t) = a tanh(a beta t / 2 + atanh(N0/a)), a = sqrt(2 B0/beta).
TEST(Nucleation, WithConstantKernelFollowsTanh) {
  PbmSpec s;
  s.solid = {1e-13, 2.0, 40};
  s.liquid = {1e-14, 2.0, 30};
  s.initial = {InitialShape::exponential, 1e11, 1e-11, 2e-12};
  const double beta = 1e-12, B0 = 1e10;
  s.aggregation = AggregationSpec{"constant", {beta}};
  NucleationSpec nu;
  nu.rate = B0;
  nu.solid_mass = 1e-12;
  nu.liquid_mass = 3e-13;
  nu.factor = {1.0};
  s.nucleation = {nu};
  s.t_end = 30.0;
  std::unique_ptr<Model> m;
  const auto y0 = initial_state(s, *make_model(s));
  const auto y = run_final(s, &m);
  const double a = std::sqrt(2 * B0 / beta);
  const double expect = a * std::tanh(a * beta * s.t_end / 2 + std::atanh(1e11 / a));
  const double n = moment(m->grid(), m->layout(), y.data(), 0, 0, 0);
  std::printf("nucleation + constant kernel: N = %.5e, tanh solution %.5e\n", n, expect);
  EXPECT_LT(rel(n, expect), 0.005);
  // mass-exact: M10 rises by B0 x_n t, M01 by B0 y_n t (aggregation keeps both)
  EXPECT_NEAR(total_solid(*m, y) - total_solid(*m, y0), B0 * nu.solid_mass * s.t_end, 1e-12 * total_solid(*m, y));
  EXPECT_NEAR(total_liquid(*m, y) - total_liquid(*m, y0), B0 * nu.liquid_mass * s.t_end, 1e-12 * total_liquid(*m, y));
}

// Growth sigma m + constant-kernel aggregation: M0 as pure aggregation, M10 = M10(0) e^(sigma t).
TEST(Combined, GrowthAndAggregationFollowTheCombinedSolution) {
  PbmSpec s;
  s.solid = {1e-14, std::sqrt(2.0), 90};
  s.initial.shape = InitialShape::exponential;
  s.initial.number = 1e12;
  s.initial.solid_mass = 1e-11;
  const double beta = 1e-12, sigma = 0.02;
  s.aggregation = AggregationSpec{"constant", {beta}};
  s.growth = {mass_growth(sigma)};
  s.t_end = 5.0 / (beta * 1e12);  // tau = 5
  s.rtol = 1e-8;
  std::unique_ptr<Model> m;
  const auto y0 = initial_state(s, *make_model(s));
  const auto y = run_final(s, &m);
  const auto& g = m->grid();
  const auto& L = m->layout();
  const double e0 = rel(moment(g, L, y.data(), 0, 0, 0), 2e12 / 7.0);
  const double e1 = rel(moment(g, L, y.data(), 0, 1, 0), moment(g, L, y0.data(), 0, 1, 0) * std::exp(sigma * s.t_end));
  std::printf("growth + aggregation: M0 error %.3e, M10 error %.3e\n", e0, e1);
  EXPECT_LT(e0, 0.01);
  EXPECT_LT(e1, 0.01);
}

// Rewetting: constant liquid uptake G moves dry granules' liquid mass to G t.
TEST(Rewetting, ConstantUptakeConservesNumberAndAddsLiquid) {
  PbmSpec s;
  s.solid = {1e-13, 2.0, 20};
  s.liquid = {1e-14, std::sqrt(2.0), 50};
  s.initial.shape = InitialShape::monodisperse;
  s.initial.number = 1e12;
  s.initial.solid_mass = 1.5e-12;
  s.initial.liquid_mass = 0.0;
  GrowthSpec r;
  r.axis = GrowthAxis::liquid;
  r.law = GrowthLaw::constant;
  r.rate = 1e-14;  // kg/s per granule
  r.factor = {1.0};
  s.growth = {r};
  s.t_end = 50.0;
  s.rtol = 1e-8;
  std::unique_ptr<Model> m;
  const auto y = run_final(s, &m);
  const auto& g = m->grid();
  const auto& L = m->layout();
  EXPECT_NEAR(moment(g, L, y.data(), 0, 0, 0) / 1e12, 1.0, 1e-12);
  // mean liquid mass per granule = G t (first-order upwind out of the dry section: to 3 %)
  const double mean_l = moment(g, L, y.data(), 0, 0, 1) / moment(g, L, y.data(), 0, 0, 0);
  std::printf("rewetting: mean liquid %.4e kg, exact %.4e kg\n", mean_l, r.rate * s.t_end);
  EXPECT_LT(rel(mean_l, r.rate * s.t_end), 0.03);
  // solid untouched
  EXPECT_NEAR(moment(g, L, y.data(), 0, 1, 0) / (1e12 * 1.5e-12), 1.0, 1e-12);
}

// A spray (GrowthSpec::total): exactly `total` kg/s of liquid arrive over two compartments of
// different volume, while aggregation shrinks the surface that shares it out; number and
// solid mass are kept.
TEST(Rewetting, SprayAddsItsMassFlowExactlyWhileTheSurfaceShrinks) {
  PbmSpec s;
  s.solid = {1e-13, 2.0, 25};
  s.liquid = {1e-14, 2.0, 30};
  s.initial.shape = InitialShape::monodisperse;
  s.initial.number = 1e12;
  s.initial.solid_mass = 1.5e-12;
  s.network = hsgsim::compartments::Network::single(2e-3);
  s.network.name = {"a", "b"};
  s.network.volume = {2e-3, 5e-3};
  s.network.alpha_s = s.network.beta0 = s.network.theta = {NAN, NAN};
  s.network.Q = {0.0, 1e-5, 1e-5, 0.0};
  s.aggregation = AggregationSpec{"constant", {2e-13, 2e-13}};
  GrowthSpec r;
  r.axis = GrowthAxis::liquid;
  r.law = GrowthLaw::surface;
  r.total = 1e-6;  // kg/s
  r.factor = {1.0, 0.0};  // sprayed onto compartment a only
  r.volume = s.network.volume;
  r.material = s.material;
  s.growth = {r};
  s.t_end = 20.0;
  s.outputs = 5;
  s.rtol = 1e-8;
  std::unique_ptr<Model> m;
  auto mm = make_model(s);
  const PbmResult res = integrate(s, *mm);
  ASSERT_FALSE(res.failed) << res.failure;
  const auto& y0 = res.state.front();
  const auto& y = res.state.back();
  double liquid = 0.0, solid = 0.0, solid0 = 0.0, n0 = 0.0, n = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double V = s.network.volume[static_cast<std::size_t>(k)];
    liquid += V * total_liquid(*mm, y, k);
    solid += V * total_solid(*mm, y, k);
    solid0 += V * total_solid(*mm, y0, k);
  }
  const double shrink = moment(mm->grid(), mm->layout(), y.data(), 0, 0, 0) / moment(mm->grid(), mm->layout(), y0.data(), 0, 0, 0);
  std::printf("spray: liquid %.9e kg (exact %.9e), number in a fell to %.3f of its start\n", liquid, r.total * s.t_end, shrink);
  EXPECT_LT(rel(liquid, r.total * s.t_end), 1e-6);
  EXPECT_LT(rel(solid, solid0), 1e-10);
  EXPECT_LT(shrink, 0.7);  // aggregation did shrink the population (and its surface) meanwhile
  (void)n0;
  (void)n;
}

// A later stage continues a population: integrating 0 -> T/2 and then T/2 -> T from the state
// reached (PbmSpec::t_start, y0) gives the one-piece result to within the tolerances.
TEST(Continuation, TwoSegmentsFromTheStateReachedMatchOne) {
  PbmSpec s = exponential_1d(1e12, 1e-12, 1e-14, 2.0, 30);
  s.aggregation = AggregationSpec{"constant", {2e-13}};
  s.t_end = 10.0;
  s.outputs = 3;
  auto m = make_model(s);
  const PbmResult whole = integrate(s, *m);
  ASSERT_FALSE(whole.failed);
  PbmSpec a = s;
  a.t_end = 5.0;
  auto ma = make_model(a);
  const PbmResult first = integrate(a, *ma);
  PbmSpec b = s;
  b.t_start = 5.0;
  b.y0 = first.state.back();
  auto mb = make_model(b);
  const PbmResult second = integrate(b, *mb);
  ASSERT_FALSE(second.failed);
  ASSERT_DOUBLE_EQ(second.time.front(), 5.0);
  ASSERT_DOUBLE_EQ(second.time.back(), 10.0);
  const double n_whole = moment(m->grid(), m->layout(), whole.state.back().data(), 0, 0, 0);
  const double n_two = moment(mb->grid(), mb->layout(), second.state.back().data(), 0, 0, 0);
  const double n0 = moment(m->grid(), m->layout(), whole.state.front().data(), 0, 0, 0);
  // the constant kernel: N(t) = N0 / (1 + beta N0 t / 2)
  const double exact = n0 / (1.0 + 2e-13 * n0 * 10.0 / 2.0);
  std::printf("continuation: N %.9e (one piece) %.9e (two) exact %.9e\n", n_whole, n_two, exact);
  EXPECT_LT(rel(n_two, n_whole), 1e-5);
  EXPECT_LT(rel(n_two, exact), 1e-3);
  // a start state of the wrong size, or a start at or after the end, is refused
  PbmSpec bad = b;
  bad.y0.pop_back();
  auto mbad = make_model(bad);
  EXPECT_THROW((void)integrate(bad, *mbad), std::invalid_argument);
  bad = b;
  bad.t_start = 10.0;
  EXPECT_THROW((void)integrate(bad, *mbad), std::invalid_argument);
}
