// Compartments: the cell graph, zone recovery by each method, contiguity, flows and their
// reconciliation, and bad snapshots.
#include <cmath>
#include <limits>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "compartments/build.hpp"
#include "synthetic.hpp"

using namespace hsgsim::compartments;
using namespace hsgsim::compartments::test;

namespace {
// three vertical strips of beta0 (1e-12 | 1e-11 | 1e-10 m2.5/s), alpha 0.2 below y = 0.25 m
// and 0.5 above: six zones on a 1 m x 0.5 m grid of 60 x 30 cells
double zb(double x, double) { return x < 0.3 ? 1e-12 : x < 0.65 ? 1e-11 : 1e-10; }
double za(double, double y) { return y < 0.25 ? 0.2 : 0.5; }
int zone(double x, double y) { return (x < 0.3 ? 0 : x < 0.65 ? 1 : 2) * 2 + (y < 0.25 ? 0 : 1); }
std::vector<int> zones(const hsgsim::cfd::FlowField& f) {
  std::vector<int> z;
  for (const auto& c : f.cell_centre) z.push_back(zone(c[0], c[1]));
  return z;
}
// threshold bins in beta0 alone (edges given), one alpha bin
BuildOptions beta0_bins_only(std::vector<double> edges) {
  BuildOptions o;
  o.partition.beta0_edges = std::move(edges);
  o.partition.alpha_edges = {};
  o.partition.alpha_bins = 1;
  return o;
}
BuildOptions threshold_with_edges() {
  BuildOptions o;
  o.partition.method = "threshold";
  o.partition.beta0_edges = {3e-12, 3e-11};
  o.partition.alpha_edges = {0.35};
  return o;
}
}  // namespace

TEST(CellGraph, StructuredGridDegreesAndConnectivity) {
  const auto f = grid(4, 3, 0.1, za, zb);
  const CellGraph g = CellGraph::from_faces(12, f.owner, f.neighbour);
  EXPECT_EQ(g.offset.back(), 2 * (3 * 3 + 4 * 2));  // interior faces, each stored twice
  EXPECT_EQ(g.offset[1] - g.offset[0], 2);          // a corner cell
  EXPECT_EQ(g.offset[6] - g.offset[5], 4);          // an inner cell
  EXPECT_EQ(g.connected_components(), 1);
}

TEST(Threshold, RecoversKnownZonesExactly) {
  const auto f = grid(60, 30, 1.0 / 60, za, zb);
  const CellFields cf = prepare_fields(f, {});
  const BuildResult r = build_network(f, cf, threshold_with_edges());
  EXPECT_EQ(r.network.size(), 6);
  EXPECT_TRUE(same_partition(r.network.cell_compartment, zones(f)));
  // the means are the zone values
  for (int k = 0; k < 6; ++k) {
    const double b = r.network.beta0[static_cast<std::size_t>(k)];
    EXPECT_TRUE(std::abs(b / 1e-12 - 1) < 1e-12 || std::abs(b / 1e-11 - 1) < 1e-12 || std::abs(b / 1e-10 - 1) < 1e-12) << b;
    EXPECT_LT(r.report[static_cast<std::size_t>(k)].beta0_spread, 1e-6);  // one value: no spread (round-off of the moments)
  }
  // quantile edges find the same zones when the zones' volumes match the quantiles
  BuildOptions q;
  q.partition.beta0_bins = 3;
  q.partition.alpha_bins = 2;
  const auto f3 = grid(60, 30, 1.0 / 60, za, [](double x, double) { return x < 1.0 / 3 ? 1e-12 : x < 2.0 / 3 ? 1e-11 : 1e-10; });
  const BuildResult rq = build_network(f3, prepare_fields(f3, {}), q);
  EXPECT_EQ(rq.network.size(), 6);
}

TEST(Threshold, CompartmentsAreContiguousAndSmallPiecesMerge) {
  // the same beta0 on the left and right strips: two compartments, not one
  auto f = grid(60, 30, 1.0 / 60, [](double, double) { return 0.3; }, [](double x, double) { return x < 0.3 || x > 0.7 ? 1e-12 : 1e-10; });
  const BuildOptions o = beta0_bins_only({1e-11});
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  EXPECT_EQ(r.network.size(), 3);
  // a 2-cell speck of high beta0 inside the left strip is merged into it (below 1 % of the volume)
  f.scalars["beta0"][static_cast<std::size_t>(10 * 60 + 5)] = 1e-10;
  f.scalars["beta0"][static_cast<std::size_t>(10 * 60 + 6)] = 1e-10;
  const BuildResult rs = build_network(f, prepare_fields(f, {}), o);
  EXPECT_EQ(rs.network.size(), 3);
}

TEST(Metis, RecoversZonesToAStatedTolerance) {
  // three strips of beta0 with equal volumes: METIS with K = 3 and similarity weights
  const auto f = grid(60, 30, 1.0 / 60, [](double, double) { return 0.3; },
                      [](double x, double) { return x < 1.0 / 3 ? 1e-12 : x < 2.0 / 3 ? 1e-11 : 1e-10; });
  BuildOptions o;
  o.partition.method = "metis";
  o.partition.parts = 3;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  ASSERT_EQ(r.network.size(), 3);
  // fraction of cells whose compartment's majority strip is their own strip
  std::vector<std::array<int, 3>> count(3, {0, 0, 0});
  for (std::size_t i = 0; i < f.cells(); ++i) {
    const double x = f.cell_centre[i][0];
    ++count[static_cast<std::size_t>(r.network.cell_compartment[i])][x < 1.0 / 3 ? 0 : x < 2.0 / 3 ? 1 : 2];
  }
  int right = 0;
  for (const auto& c : count) right += std::max({c[0], c[1], c[2]});
  const double frac = static_cast<double>(right) / static_cast<double>(f.cells());
  std::printf("metis: %.4f of the cells in their zone's compartment\n", frac);
  EXPECT_GT(frac, 0.97);
}

TEST(Auto, ChoosesKByTheSpreadAndMergesFastExchange) {
  // two zones, a decade apart, each with a +-0.05 decade ripple: K = 2
  const auto ripple = [](double x, double y) { return std::pow(10.0, (x < 0.5 ? -12.0 : -11.0) + 0.05 * std::sin(20 * x + 13 * y)); };
  const auto f = grid(40, 20, 1.0 / 40, [](double, double) { return 0.3; }, ripple);
  BuildOptions o;
  o.partition.method = "auto";
  o.partition.spread_tolerance = 0.15;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  EXPECT_EQ(r.network.size(), 2);
  for (const auto& c : r.report) EXPECT_LT(c.beta0_spread, 0.15);
  // a strong circulation (exchange far faster than aggregation) merges them into one
  const std::function<double(double, double)> psi = [](double x, double y) {
    return 1e3 * std::sin(std::numbers::pi * x) * std::sin(2 * std::numbers::pi * y);
  };
  const auto fast = grid(40, 20, 1.0 / 40, [](double, double) { return 0.3; }, ripple, &psi);
  const BuildResult rf = build_network(fast, prepare_fields(fast, {}), o);
  EXPECT_EQ(rf.network.size(), 1);
}

TEST(Flows, QIsThePositivePartOfTheFaceFluxes) {
  // uniform flow +x of 0.01 m3/s per face column through two compartments: Q[0][1] = sum
  const std::function<double(double, double)> psi = [](double, double y) { return 0.01 * y; };  // phi_x = 0.01 dy
  auto f = grid(10, 5, 0.1, [](double, double) { return 0.3; }, [](double x, double) { return x < 0.5 ? 1e-12 : 1e-10; }, &psi);
  BuildOptions o;
  o.partition.beta0_edges = {1e-11};
  o.partition.alpha_bins = 1;
  o.reconcile = false;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  ASSERT_EQ(r.network.size(), 2);
  const int left = r.network.cell_compartment[0];
  EXPECT_NEAR(r.network.flow(left, 1 - left), 0.01 * 0.5, 1e-15);
  EXPECT_EQ(r.network.flow(1 - left, left), 0.0);
}

TEST(Reconcile, BalancesEveryCompartmentAndLeavesADivergenceFreeFieldAlone) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const int K = 8;
  std::vector<double> Q(K * K, 0.0);
  for (int k = 0; k < K; ++k) {  // a ring both ways plus chords, perturbed
    Q[static_cast<std::size_t>(k * K + (k + 1) % K)] = 1e-4 * u(gen);
    Q[static_cast<std::size_t>(((k + 1) % K) * K + k)] = 1e-4 * u(gen);
    Q[static_cast<std::size_t>(k * K + (k + 3) % K)] = 3e-5 * u(gen);
  }
  const Reconciled r = reconcile(Q, K);
  std::printf("reconcile: imbalance %.3e -> %.3e, max change %.3f, %d flows at zero\n", r.imbalance_before, r.imbalance_after,
              r.change, r.clamped);
  EXPECT_GT(r.imbalance_before, 0.05);
  EXPECT_LT(r.imbalance_after, 1e-12);
  for (double q : r.Q) EXPECT_GE(q, 0.0);
  // a divergence-free field (stream function): no change
  // psi = 0 on the walls of the 1 m x 0.5 m box: no flux through them
  const std::function<double(double, double)> psi = [](double x, double y) {
    return 1e-3 * std::sin(std::numbers::pi * x) * std::sin(2 * std::numbers::pi * y) * (1.0 + 0.5 * std::sin(3 * x));
  };
  auto f = grid(60, 30, 1.0 / 60, za, zb, &psi);
  BuildOptions o = threshold_with_edges();
  const BuildResult b = build_network(f, prepare_fields(f, {}), o);
  std::printf("divergence-free field: imbalance before %.3e, after %.3e, max change %.3e\n", b.imbalance_before, b.imbalance_after, b.max_change);
  EXPECT_LT(b.imbalance_before, 1e-13);
  EXPECT_LT(b.max_change, 1e-12);
  EXPECT_LT(b.imbalance_after, 1e-12);
}

TEST(Fields, DerivesBeta0AndFluxesAndRejectsBadSnapshots) {
  auto f = grid(6, 4, 0.1, za, zb);
  f.scalars.erase("beta0");
  Derivation d;
  d.packing_limit = 0.63;
  d.density = 2500;
  d.diameter = 1e-3;
  const CellFields c = prepare_fields(f, d);
  const double mn = 2500 * std::numbers::pi * 1e-9 / 6;
  const double g0 = 1 / (1 - std::cbrt(0.2 / 0.63));
  EXPECT_NEAR(c.beta0[0], g0 * std::sqrt(3 * mn * 0.01 / 2500), 1e-18);
  // fluxes from U_s when phi_s is absent: uniform U = (1, 0, 0) m/s, alpha_f 0.2: 0.2 * 1 * 0.1
  auto fu = grid(6, 4, 0.1, [](double, double) { return 0.2; }, zb);
  fu.phi_s.clear();
  fu.vectors["U_s"].assign(fu.cells(), {1.0, 0.0, 0.0});
  const CellFields cu = prepare_fields(fu, d);
  EXPECT_NEAR(cu.phi[1], 0.2 * 0.1, 1e-15);  // face 1: the first interior x-face
  // a finite velocity whose flux overflows (|U| 1e308 times alpha and the area) is named
  auto fo = fu;
  fo.vectors["U_s"].assign(fo.cells(), {1e308, 0.0, 0.0});
  fo.cell_volume.assign(fo.cells(), 1e3);
  for (double& a : fo.face_area) a = 1e3;
  try {
    (void)prepare_fields(fo, d);
    ADD_FAILURE() << "accepted an overflowing face flux";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the face flux from U_s is not finite on face"), std::string::npos) << e.what();
  }
  auto expect_error = [&](hsgsim::cfd::FlowField g, const std::string& part) {
    try {
      (void)build_network(g, prepare_fields(g, d), {});
      ADD_FAILURE() << "accepted a snapshot with " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto bad = grid(6, 4, 0.1, za, zb);
  bad.scalars.erase("alpha_s");
  expect_error(bad, "alpha_s is missing");
  bad = grid(6, 4, 0.1, za, zb);
  bad.scalars["alpha_s"][5] = std::nan("");
  expect_error(bad, "alpha_s = nan in cell 5");
  bad = grid(6, 4, 0.1, za, zb);
  bad.scalars["alpha_s"][3] = -0.1;
  expect_error(bad, "alpha_s = -0.1 in cell 3");
  bad.scalars["alpha_s"][3] = 1.2;
  expect_error(bad, "alpha_s = 1.2 in cell 3");
  bad = grid(6, 4, 0.1, za, zb);
  bad.scalars.erase("beta0");
  bad.scalars.erase("Theta");
  expect_error(bad, "beta0 and Theta are both missing");
  // a disconnected mesh: drop the interior faces of one column
  bad = grid(6, 4, 0.1, za, zb);
  for (std::size_t k = 0; k < bad.faces(); ++k)
    if (bad.neighbour[k] >= 0 && bad.face_normal[k][0] == 1.0 && std::abs(bad.face_centre[k][0] - 0.3) < 1e-12) bad.neighbour[k] = -1;
  expect_error(bad, "disconnected");
}

// Regression (review): merging one pair must not drop the other pairs' candidacy. A chain of
// six cells, log10 beta0 = -20, -15, -14.99, -10, -9.95, -5: with a 0.1-decade tolerance the
// two close pairs merge and the rest stay: K = 4.
TEST(Auto, EveryPairWithinTheToleranceMerges) {
  const double lb[6] = {-20, -15, -14.99, -10, -9.95, -5};
  auto f = grid(6, 1, 0.1, [](double, double) { return 0.3; }, [](double, double) { return 1.0; });
  for (int i = 0; i < 6; ++i) f.scalars["beta0"][static_cast<std::size_t>(i)] = std::pow(10.0, lb[i]);
  BuildOptions o;
  o.partition.method = "auto";
  o.partition.spread_tolerance = 0.1;
  o.partition.min_volume_fraction = 0.0;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  EXPECT_EQ(r.network.size(), 4);
}

// Thousands of compartments (noisy beta0, no merging) still reconcile: the sparse Laplacian
// solve (a dense one took 25 s and 650 MB here).
TEST(Reconcile, ThousandsOfCompartments) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::function<double(double, double)> psi = [](double x, double y) {
    return 1e-3 * std::sin(std::numbers::pi * x) * std::sin(2 * std::numbers::pi * y) * (1 + 0.3 * x);
  };
  auto f = grid(90, 45, 1.0 / 90, [](double, double) { return 0.3; }, [](double, double) { return 1e-11; }, &psi);
  for (double& b : f.scalars["beta0"]) b = std::pow(10.0, -12.0 + 2.0 * u(gen));
  // a perturbation that makes the flows unbalanced, as an interpolated snapshot's are
  for (double& p : f.phi_s) p *= 1.0 + 0.2 * (u(gen) - 0.5);
  BuildOptions o;
  o.partition.beta0_bins = 3;
  o.partition.alpha_bins = 1;
  o.partition.min_volume_fraction = 0.0;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  std::printf("%d compartments: imbalance %.3e -> %.3e, %d flows at zero\n", r.network.size(), r.imbalance_before, r.imbalance_after,
              r.clamped_flows);
  EXPECT_GT(r.network.size(), 1000);
  EXPECT_GT(r.imbalance_before, 1e-3);
  EXPECT_LT(r.imbalance_after, 1e-12);
}

// The dispersive exchange of self-diffusion between two cells: Q = alpha D A / dx both ways,
// D = d sqrt(pi Theta) / (8 (1 + e) alpha g0) (Savage & Dai 1993), g0 of Eq. 8.6.
TEST(Flows, DispersiveExchangeIsTheSelfDiffusionFormula) {
  auto f = grid(2, 1, 0.1, [](double, double) { return 0.3; }, [](double x, double) { return x < 0.1 ? 1e-12 : 1e-10; });
  BuildOptions o;
  o.partition.beta0_edges = {1e-11};
  o.partition.alpha_bins = 1;
  o.partition.min_volume_fraction = 0.0;
  o.dispersion.enabled = true;
  o.dispersion.diameter = 1e-3;
  o.dispersion.restitution = 0.9;
  o.dispersion.packing_limit = 0.63;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  ASSERT_EQ(r.network.size(), 2);
  const double g0 = 1.0 / (1.0 - std::cbrt(0.3 / 0.63));
  const double D = 1e-3 * std::sqrt(std::numbers::pi * 0.01) / (8.0 * 1.9 * 0.3 * g0);
  const double q = 0.3 * D * 0.1 / 0.1;  // face area h (1 m deep), centres h apart
  EXPECT_NEAR(r.network.flow(0, 1) / q, 1.0, 1e-12);
  EXPECT_NEAR(r.network.flow(1, 0) / q, 1.0, 1e-12);
}

// A time series: alpha averaged, beta0 and Theta solids-weighted, face fluxes averaged.
TEST(Fields, TimeAverageOfSnapshots) {
  const std::function<double(double, double)> psi = [](double x, double y) { return 1e-3 * x * y; };
  const auto a = grid(3, 2, 0.1, [](double, double) { return 0.2; }, [](double, double) { return 1e-12; }, &psi);
  const auto b = grid(3, 2, 0.1, [](double, double) { return 0.4; }, [](double, double) { return 3e-12; });
  const CellFields m = average({prepare_fields(a, {}), prepare_fields(b, {})});
  const CellFields fa = prepare_fields(a, {});
  EXPECT_NEAR(m.alpha[2], 0.3, 1e-15);
  EXPECT_NEAR(m.beta0[2], (0.2 * 1e-12 + 0.4 * 3e-12) / 0.6, 1e-27);
  EXPECT_NEAR(m.theta[2], 0.01, 1e-15);
  for (std::size_t k = 0; k < m.phi.size(); ++k) EXPECT_NEAR(m.phi[k], 0.5 * fa.phi[k], 1e-18);
  EXPECT_THROW((void)average({fa, prepare_fields(grid(2, 2, 0.1, za, zb), {})}), std::invalid_argument);
}

// The region above a bed holds no solids: its compartment has alpha_s = beta0 = 0, Theta 0
// (there are no particles to have one; NaN stays for "the snapshot has no Theta") and
// Da = 0 (no aggregation), finite, while the bed's compartment keeps its means (and, with no
// flux out of it in this snapshot, an infinite residence time and Da).
TEST(Build, ACompartmentWithoutSolidsHasFiniteZeroMeans) {
  const auto f = grid(20, 20, 0.05, [](double, double y) { return y < 0.5 ? 0.5 : 0.0; }, [](double, double y) { return y < 0.5 ? 1e-11 : 0.0; });
  const BuildOptions o = beta0_bins_only({1e-20});
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  ASSERT_EQ(r.network.size(), 2);
  int empty = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& c = r.report[k];
    EXPECT_TRUE(std::isfinite(c.theta)) << k;
    if (c.alpha == 0.0) {
      ++empty;
      EXPECT_EQ(c.theta, 0.0);
      EXPECT_EQ(c.damkohler, 0.0);
      EXPECT_EQ(c.beta0, 0.0);
    } else {
      EXPECT_NEAR(c.theta / 0.01, 1.0, 1e-12);
      EXPECT_NEAR(c.beta0 / 1e-11, 1.0, 1e-12);
      EXPECT_EQ(c.damkohler, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_EQ(empty, 1);
}

// beta0_rate: one compartment of cells with different alpha and beta0 aggregates (beta0 N^2,
// N ~ alpha) as fast as its cells together: beta0_rate = sum beta0 alpha^2 V / (alpha_mean^2 V);
// in a compartment of one alpha it is the solids-weighted beta0.
TEST(Network, RateEquivalentBeta0) {
  auto alpha = [](double x, double) { return x < 0.5 ? 0.5 : 0.05; };
  auto beta0 = [](double x, double) { return x < 0.5 ? 1e-11 : 4e-11; };
  const auto f = grid(10, 4, 0.1, alpha, beta0);
  BuildOptions o;
  o.partition.beta0_bins = 1;
  o.partition.alpha_bins = 1;
  const BuildResult r = build_network(f, prepare_fields(f, {}), o);
  ASSERT_EQ(r.network.size(), 1);
  const double am = 0.5 * (0.5 + 0.05);
  const double rate = 0.5 * (1e-11 * 0.25 + 4e-11 * 0.0025) / (am * am);
  const double weighted = (0.5 * 1e-11 + 0.05 * 4e-11) / (0.5 + 0.05);
  EXPECT_NEAR(r.network.beta0_rate[0] / rate, 1.0, 1e-12);
  EXPECT_NEAR(r.network.beta0[0] / weighted, 1.0, 1e-12);
  EXPECT_NEAR(r.network.beta0_rate[0] / r.network.beta0[0], 1.3506494, 1e-6);  // the solids-weighted mean is 26 % slow here
  const auto g = grid(10, 4, 0.1, [](double, double) { return 0.3; }, beta0);
  const BuildResult u = build_network(g, prepare_fields(g, {}), o);
  EXPECT_NEAR(u.network.beta0_rate[0] / u.network.beta0[0], 1.0, 1e-12);
}
