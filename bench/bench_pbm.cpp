// Population-balance benchmarks (Google Benchmark; run by hand: build/release/bench/bench_pbm).
//  - the aggregation right-hand side, 32 x 16 sections x 10 compartments: the optimised CAT
//    (pair -> target tables, compartments innermost) against the naive double loop;
//  - end to end: 10 compartments, 32 x 16 sections, EKE + layering + exchange, 600 s.
#include <random>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "pbm/mechanisms/aggregation.hpp"
#include "pbm/problem.hpp"

using namespace hsgsim;
using namespace hsgsim::pbm;

namespace {
constexpr int K = 10;
Grid grid() { return Grid(Axis::geometric(1e-12, 2.0, 32), Axis::geometric(1e-13, 2.0, 16, true)); }
std::vector<double> state(const Layout& L) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> y(L.size(), 0.0);
  for (std::size_t i = 0; i < L.number_size(); ++i) y[i] = 1e9 * u(gen);
  return y;
}
std::vector<double> scales() {
  std::vector<double> s;
  for (int k = 0; k < K; ++k) s.push_back(1e-12 * (1 + k));
  return s;
}

void BM_AggregationOptimised(benchmark::State& st) {
  const Grid g = grid();
  const auto kernel = make_kernel("eke", KernelParams{});
  const Aggregation agg(g, *kernel, scales());
  const Layout L{g.cells(), K};
  const auto y = state(L);
  std::vector<double> d(L.size());
  for (auto _ : st) {
    std::fill(d.begin(), d.end(), 0.0);
    agg.add_rates(0.0, y.data(), d.data());
    benchmark::DoNotOptimize(d.data());
  }
  // same result as the reference to 1e-12 (checked once, outside the timing)
  std::vector<double> ref(L.size(), 0.0);
  aggregation_rates_reference(g, *kernel, scales(), y.data(), ref.data());
  double scale = 0, err = 0;
  for (std::size_t i = 0; i < d.size(); ++i) { scale = std::max(scale, std::abs(ref[i])); err = std::max(err, std::abs(d[i] - ref[i])); }
  st.counters["max_rel_diff_vs_naive"] = err / scale;
  if (err > 1e-12 * scale) st.SkipWithError("optimised and naive aggregation differ by more than 1e-12");
}
BENCHMARK(BM_AggregationOptimised)->Unit(benchmark::kMillisecond);

void BM_AggregationNaive(benchmark::State& st) {
  const Grid g = grid();
  const auto kernel = make_kernel("eke", KernelParams{});
  const Layout L{g.cells(), K};
  const auto y = state(L);
  std::vector<double> d(L.size());
  for (auto _ : st) {
    std::fill(d.begin(), d.end(), 0.0);
    aggregation_rates_reference(g, *kernel, scales(), y.data(), d.data());
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_AggregationNaive)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EndToEnd10Compartments(benchmark::State& st) {
  PbmSpec s;
  s.solid = {1e-11, 2.0, 32};
  s.liquid = {4e-12, 2.0, 16};
  s.initial = {InitialShape::exponential, 5e11, 7.85e-10, 5e-11};
  std::vector<double> b0;
  for (int k = 0; k < K; ++k) b0.push_back(5e-12 * (1 + 0.3 * k));
  s.aggregation = AggregationSpec{"eke", b0};
  GrowthSpec lay;
  lay.law = GrowthLaw::mass;
  lay.rate = 2e-4;
  lay.factor.assign(K, 1.0);
  s.growth = {lay};
  compartments::Network n;
  n.volume.assign(K, 1e-4);
  n.Q.assign(K * K, 0.0);
  for (int k = 0; k < K; ++k) {
    n.Q[static_cast<std::size_t>(k * K + (k + 1) % K)] = 2e-5;
    n.Q[static_cast<std::size_t>(((k + 1) % K) * K + k)] = 2e-5;
  }
  s.network = n;
  s.t_end = 600.0;
  s.outputs = 61;
  for (auto _ : st) {
    auto m = make_model(s);
    const auto r = integrate(s, *m);
    if (r.failed) st.SkipWithError(r.failure.c_str());
    st.counters["steps"] = static_cast<double>(r.stats.steps);
    st.counters["rhs"] = static_cast<double>(r.stats.rhs_evals + r.stats.lin_rhs_evals);
  }
}
BENCHMARK(BM_EndToEnd10Compartments)->Unit(benchmark::kMillisecond)->Iterations(3);
}  // namespace

BENCHMARK_MAIN();
