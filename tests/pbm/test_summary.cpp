// Size percentiles: the sectional histogram (mass uniform in ln d over each bin) has exact
// percentiles, and they move continuously as mass moves between bins; the bins are the
// pivots' own, and the reading of an exponential start matches its exact percentiles to
// the sectional uncertainty.
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "pbm/problem.hpp"
#include "pbm/summary.hpp"

using namespace hsgsim::pbm;

TEST(MassPercentile, OneBinIsUniformInLogDiameter) {
  const std::vector<SizeBin> b{{1e-3, 4e-3, 2.0}};
  EXPECT_NEAR(mass_percentile(b, 0.5), 2e-3, 1e-15);
  EXPECT_NEAR(mass_percentile(b, 0.1), 1e-3 * std::pow(4.0, 0.1), 1e-15);
  EXPECT_NEAR(mass_percentile(b, 0.9), 1e-3 * std::pow(4.0, 0.9), 1e-15);
}

TEST(MassPercentile, TwoBinsAndAPointMass) {
  // [1, 2] mm holds 1, [2, 4] mm holds 3: F(2 mm) = 1/4, d50 a third into the second bin
  const std::vector<SizeBin> b{{2e-3, 4e-3, 3.0}, {1e-3, 2e-3, 1.0}};
  EXPECT_NEAR(mass_percentile(b, 0.5), 2e-3 * std::cbrt(2.0), 1e-15);
  EXPECT_NEAR(mass_percentile(b, 0.25), 2e-3, 1e-15);
  // a zero-width bin is a point mass: every percentile inside it is its diameter
  const std::vector<SizeBin> p{{1e-3, 2e-3, 1.0}, {3e-3, 3e-3, 3.0}};
  EXPECT_DOUBLE_EQ(mass_percentile(p, 0.5), 3e-3);
  EXPECT_DOUBLE_EQ(mass_percentile(p, 0.9), 3e-3);
  EXPECT_TRUE(std::isnan(mass_percentile({}, 0.5)));
}

TEST(MassPercentile, MovesContinuouslyAsMassMovesBetweenBins) {
  // 1 % of the mass moving from [1, 2] mm to [2, 4] mm moves d50 by at most about
  // ln 2 * 1 % / (half the mass in a bin) relative: never a jump by the bin ratio
  double prev = mass_percentile({{1e-3, 2e-3, 1.0}, {2e-3, 4e-3, 0.0}}, 0.5);
  double worst = 0.0;
  for (int s = 1; s <= 100; ++s) {
    const double moved = 0.01 * s;
    const double d = mass_percentile({{1e-3, 2e-3, 1.0 - moved}, {2e-3, 4e-3, moved}}, 0.5);
    EXPECT_GE(d, prev);
    worst = std::max(worst, std::log(d / prev));
    prev = d;
  }
  EXPECT_NEAR(prev, 2e-3 * std::sqrt(2.0), 1e-15);
  EXPECT_LT(worst, 0.03);
}

// The pivot bins: centred on their pivots in ln(mass), bounded by the geometric means of
// neighbouring pivots; next to the dry section (pivot 0) by the edge between them.
TEST(PivotBin, CentredOnThePivotInLogMass) {
  const Axis a = Axis::geometric(1e-12, 2.0, 5);
  for (int i = 0; i < 5; ++i) {
    const Bin b = pivot_bin(a, i);
    EXPECT_NEAR(std::sqrt(b.lo * b.hi) / a.pivot(i), 1.0, 1e-15) << i;
    EXPECT_NEAR(b.hi / b.lo, 2.0, 1e-14) << i;
  }
  EXPECT_NEAR(pivot_bin(a, 2).hi, pivot_bin(a, 3).lo, 0.0);  // bins tile the axis
  const Axis l = Axis::geometric(1e-13, 2.0, 4, true);  // [0, 1e-13) dry, pivots 0, 1.5e-13, 3e-13, 6e-13
  EXPECT_EQ(pivot_bin(l, 0).lo, 0.0);
  EXPECT_EQ(pivot_bin(l, 0).hi, 1e-13);
  EXPECT_EQ(pivot_bin(l, 1).lo, 1e-13);
  EXPECT_NEAR(pivot_bin(l, 1).hi, std::sqrt(1.5e-13 * 3e-13), 1e-28);
  const Bin none = pivot_bin(Axis::none(), 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 0.0);
}

namespace {
// The exponential start on a grid of ratio r: its exact mass percentiles against what the
// summary reads from the sectional state. 1D: the mass fraction below x is
// 1 - (1 + x/mu) e^(-x/mu) (closed form).
std::array<double, 3> percentile_errors_1d(double ratio) {
  const double mu = 7.85e-10, N0 = 1e11;
  PbmSpec s;
  s.solid = {1e-6 * mu, ratio, static_cast<int>(std::ceil(std::log(60.0 / 1e-6) / std::log(ratio)))};
  s.initial = {InitialShape::exponential, N0, mu, 0.0};
  auto m = make_model(s);
  const auto y = initial_state(s, *m);
  const VesselSummary v = summarise(m->grid(), m->layout(), m->volume(), s.material, y.data());
  std::array<double, 3> err{};
  const double got[3] = {v.d10, v.d50, v.d90}, p[3] = {0.1, 0.5, 0.9};
  for (int k = 0; k < 3; ++k) {
    double z = 1.0;  // Newton on 1 - (1 + z) e^-z = p
    for (int it = 0; it < 60; ++it) z -= (1.0 - (1.0 + z) * std::exp(-z) - p[k]) / (z * std::exp(-z));
    err[static_cast<std::size_t>(k)] = got[k] / granule_diameter(z * mu, 0.0, s.material) - 1.0;
  }
  return err;
}

// 2D: solid and liquid independent exponentials (means mu, nu); the mass fraction below
// diameter d by quadrature over the solid mass (Simpson, 20000 intervals) of the liquid's
// closed form.
double fraction_below(double d, double mu, double nu, const KernelParams& p) {
  const double V = std::numbers::pi / 6.0 * d * d * d * (1.0 - p.porosity);
  const double xmax = V * p.solid_density;
  const int n = 20000;
  const double h = xmax / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double x = k * h, Y = std::max(0.0, (V - x / p.solid_density) * p.liquid_density), e = std::exp(-Y / nu);
    const double inner = x * (1.0 - e) + (nu - (Y + nu) * e);  // int_0^Y (x + y) e^(-y/nu)/nu dy
    sum += (k == 0 || k == n ? 1.0 : k % 2 ? 4.0 : 2.0) * inner * std::exp(-x / mu) / mu;
  }
  return sum * h / 3.0 / (mu + nu);
}
std::array<double, 3> percentile_errors_2d(double ratio) {
  const double mu = 7.85e-10, nu = 5e-11;
  PbmSpec s;
  s.solid = {1e-5 * mu, ratio, static_cast<int>(std::ceil(std::log(6e6) / std::log(ratio)))};
  s.liquid = {1e-3 * nu, ratio, static_cast<int>(std::ceil(std::log(6e4) / std::log(ratio))) + 1};
  s.initial = {InitialShape::exponential, 1e11, mu, nu};
  auto m = make_model(s);
  const auto y = initial_state(s, *m);
  const VesselSummary v = summarise(m->grid(), m->layout(), m->volume(), s.material, y.data());
  std::array<double, 3> err{};
  const double got[3] = {v.d10, v.d50, v.d90}, p[3] = {0.1, 0.5, 0.9};
  for (int k = 0; k < 3; ++k) {
    double lo = 1e-6, hi = 1e-2;
    for (int it = 0; it < 60; ++it) {
      const double mid = std::sqrt(lo * hi);
      (fraction_below(mid, mu, nu, s.material) < p[k] ? lo : hi) = mid;
    }
    err[static_cast<std::size_t>(k)] = got[k] / std::sqrt(lo * hi) - 1.0;
  }
  return err;
}
}  // namespace

// Issue 10: the d50 of the exponential start read 2.7 % low on a ratio-2 grid (0.7 % at
// 2^(1/2)) because each cell's mass was spread over its section, whose ln-centre lies below
// the pivot. Read over the pivots' own bins, the error is second order in the bin width in
// ln d, w = ln(ratio)/3: measured 0.25 w^2 (1D) and 0.62 w^2 (2D, ratio 2) at most; the
// bound 0.3 w^2 (1D) and 0.7 w^2 (2D) is the reading's sectional uncertainty.
TEST(Percentiles, ExponentialStartMatchesTheExactPercentiles1D) {
  for (double ratio : {2.0, std::sqrt(2.0)}) {
    const double w = std::log(ratio) / 3.0;
    const auto e = percentile_errors_1d(ratio);
    std::printf("1D exponential start, ratio %.4f: d10 %+.3f %%, d50 %+.3f %%, d90 %+.3f %% (bound %.3f %%)\n", ratio, 100 * e[0], 100 * e[1],
                100 * e[2], 100 * 0.3 * w * w);
    for (double v : e) EXPECT_LT(std::abs(v), 0.3 * w * w) << ratio;
  }
  EXPECT_LT(std::abs(percentile_errors_1d(2.0)[1]), 0.01);  // d50: was -2.75 %
}

TEST(Percentiles, ExponentialStartMatchesTheExactPercentiles2D) {
  for (double ratio : {2.0, std::sqrt(2.0)}) {
    const double w = std::log(ratio) / 3.0;
    const auto e = percentile_errors_2d(ratio);
    std::printf("2D exponential start, ratio %.4f: d10 %+.3f %%, d50 %+.3f %%, d90 %+.3f %% (bound %.3f %%)\n", ratio, 100 * e[0], 100 * e[1],
                100 * e[2], 100 * 0.7 * w * w);
    for (double v : e) EXPECT_LT(std::abs(v), 0.7 * w * w) << ratio;
  }
  EXPECT_LT(std::abs(percentile_errors_2d(2.0)[1]), 0.01);  // d50: was -2.4 %
  EXPECT_LT(std::abs(percentile_errors_2d(std::sqrt(2.0))[1]), 0.003);  // was -0.73 %
}

// The Sauter mean of one size is that size; of two it is sum n d^3 / sum n d^2; the envelope
// volume is the granules' (m_s / rho_s + m_l / rho_l) / (1 - porosity), with what left the grid.
TEST(Summary, SauterDiameterAndEnvelopeVolume) {
  PbmSpec s;
  s.solid = {1e-12, 2.0, 10};
  s.liquid = {1e-13, 2.0, 8};
  s.material.porosity = 0.25;
  s.initial.shape = InitialShape::monodisperse;
  s.initial.number = 1.0;
  s.initial.solid_mass = 1e-11;
  auto m = make_model(s);
  const Grid& g = m->grid();
  const Layout& L = m->layout();
  std::vector<double> y(L.size(), 0.0);
  const int c1 = g.cell(3, 2), c2 = g.cell(6, 4);
  y[L.n(c1, 0)] = 4e6;
  y[L.n(c2, 0)] = 1e6;
  y[L.out(0, kOutNumber)] = 10.0;
  y[L.out(0, kOutSolid)] = 10.0 * 1e-8;
  y[L.out(0, kOutLiquid)] = 10.0 * 1e-9;
  const std::vector<double> V{2e-3};
  const VesselSummary v = summarise(g, L, V, s.material, y.data());
  const double d1 = granule_diameter(g.xs(c1), g.yl(c1), s.material), d2 = granule_diameter(g.xs(c2), g.yl(c2), s.material);
  const double d3 = granule_diameter(1e-8, 1e-9, s.material);
  const double n1 = 4e6 * 2e-3, n2 = 1e6 * 2e-3, n3 = 10.0 * 2e-3;
  const double d32 = (n1 * d1 * d1 * d1 + n2 * d2 * d2 * d2 + n3 * d3 * d3 * d3) / (n1 * d1 * d1 + n2 * d2 * d2 + n3 * d3 * d3);
  EXPECT_NEAR(v.d32 / d32, 1.0, 1e-12);
  const double env = (n1 * (g.xs(c1) / s.material.solid_density + g.yl(c1) / s.material.liquid_density) +
                      n2 * (g.xs(c2) / s.material.solid_density + g.yl(c2) / s.material.liquid_density) +
                      n3 * (1e-8 / s.material.solid_density + 1e-9 / s.material.liquid_density)) / 0.75;
  EXPECT_NEAR(v.envelope_volume / env, 1.0, 1e-12);
  // and it is the volume of spheres of the granules' diameters
  const double spheres = std::numbers::pi / 6.0 * (n1 * d1 * d1 * d1 + n2 * d2 * d2 * d2 + n3 * d3 * d3 * d3);
  EXPECT_NEAR(v.envelope_volume / spheres, 1.0, 1e-12);
}
