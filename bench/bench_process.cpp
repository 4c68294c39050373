// The process's own costs (issue 11): a warm-started flow re-solve against a cold start of the
// same flow, and the chain's overhead (everything but the three modules' solves: setup, the
// population's mapping between networks, checkpoints, the process outputs) in a whole run of
// the built-in default case. Plots off (HSGSIM_PLOTS=off): they are drawn after the run.
//   build/release/bench/bench_process --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "pipeline/case/case.hpp"
#include "pipeline/run/process.hpp"
#include "pipeline/run/run_cfd.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace fs = std::filesystem;
using namespace hsgsim::pipeline;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / fmt::format("hsgsim_bench_process_{}", name);
  fs::remove_all(p);
  return p;
}

// the default process's flow for granules of diameter d (the dry start: 0.105 mm)
Case flow_case(double d) {
  return Case::from_string(default_process_text(), "<built-in default case>", {fmt::format("material.diameter={:.17g}", d)});
}

// warm: from that checkpoint, with the windows of a warm-started flow (process.warm_windows),
// as the process runs it
FlowOutcome solve(const Case& c, const fs::path& dir, const std::string& warm) {
  RunOptions o;
  if (!warm.empty()) o.warm_windows = process_setup(Case::from_string(default_process_text(), "<built-in default case>")).warm_windows;
  o.out_dir = dir.string();
  o.quiet = true;
  o.plots = false;
  o.warm_start = warm;
  FlowOutcome out;
  o.flow_out = &out;
  if (run_cfd_case(c, o) != 0) throw std::runtime_error("the flow failed");
  return out;
}

void BM_FlowColdStart(benchmark::State& state) {
  setenv("HSGSIM_PLOTS", "off", 1);
  const Case c = flow_case(0.11e-3);
  FlowOutcome o;
  for (auto _ : state) o = solve(c, scratch("cold"), "");
  state.counters["flow_time_s"] = o.time;
  state.counters["steps"] = static_cast<double>(o.steps);
}

// the flow after the granules grew by one flow tolerance (10 %), from the last flow's state
void BM_FlowWarmStart(benchmark::State& state) {
  setenv("HSGSIM_PLOTS", "off", 1);
  const fs::path first = scratch("warm_first");
  (void)solve(flow_case(0.1e-3), first, "");
  const Case c = flow_case(0.11e-3);
  FlowOutcome o;
  for (auto _ : state) o = solve(c, scratch("warm"), (first / "checkpoint.h5").string());
  state.counters["flow_time_s"] = o.time;
  state.counters["steps"] = static_cast<double>(o.steps);
}

void BM_ProcessDefault(benchmark::State& state) {
  setenv("HSGSIM_PLOTS", "off", 1);
  const Case c = Case::from_string(default_process_text(), "<built-in default case>");
  std::map<std::string, double> t;
  for (auto _ : state) {
    const fs::path dir = scratch("default");
    fs::create_directories(dir);
    RunOptions o;
    o.out_dir = dir.string();
    o.quiet = true;
    if (run_process(c, o) != 0) throw std::runtime_error("the process failed");
    std::ifstream f(dir / "timing.csv");
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      const auto comma = line.find(',');
      t[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    }
  }
  for (const char* k : {"cfd", "compartments", "pbm", "chain", "total"}) state.counters[std::string(k) + "_s"] = t[k];
  state.counters["chain_fraction"] = t["chain"] / t["total"];
}
}  // namespace

BENCHMARK(BM_FlowColdStart)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_FlowWarmStart)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ProcessDefault)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
