// The population balance through the pipeline: the compiled-in default case and its stiff
// variants from case text, and `hsgsim pbm`'s outputs after an interruption and when the
// grid is exhausted.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <H5Cpp.h>

#include "pbm/summary.hpp"
#include "pipeline/io/h5.hpp"
#include "pipeline/run/run_pbm.hpp"
#include "pipeline/run/stop.hpp"

using namespace hsgsim;
using namespace hsgsim::pipeline;

namespace {
double lowest_number(const pbm::Model& m, const pbm::PbmResult& r) {
  double low = 0.0;
  for (const auto& y : r.state) low = std::min(low, pbm::lowest_number(m.grid(), m.layout(), y.data()).value);
  return low;
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("hsgsim_test_pbm_pipeline_" + name);
  std::filesystem::remove_all(d);
  return d;
}

std::string root_status(const std::filesystem::path& file) {
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::Attribute a = f.openAttribute("status");
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

std::string first_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string s;
  std::getline(in, s);
  return s;
}

// A small two-dimensional case whose granules leave through the liquid axis: both
// balances can be read from the outputs.
const char* kLiquidLeaves = R"(
[material]
density = "1500 kg/m3"
liquid_density = "1000 kg/m3"
[pbm.grid]
solid_mass  = { min = "1e-12 kg", ratio = 2.0, sections = 40 }
liquid_mass = { min = "1e-13 kg", ratio = 2.0, sections = 12 }
[pbm.initial]
distribution = "exponential"
number = "1e11 1/m3"
solid_mass = "1e-10 kg"
liquid_mass = "2e-11 kg"
[pbm.time]
end = "10 min"
outputs = 7
[pbm.aggregation]
kernel = "constant"
rate = "1e-13 m3/s"
)";
}  // namespace

// Issue 10: the lowest section reached -333 in the default case (atol 49).
TEST(DefaultCase, NumbersStayWithinTheAbsoluteTolerance) {
  const Case c = Case::from_string(default_case_text(), "<built-in default case>");
  const PbmSetup setup = pbm_setup_checked(c);
  auto m = pbm::make_model(setup.spec);
  const pbm::PbmResult r = pbm::integrate(setup.spec, *m);
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_EQ(r.time.size(), 61u);
  const double low = lowest_number(*m, r);
  std::printf("default case: lowest section number %.3g (atol %.3g), %ld steps, %ld projections\n", low, r.atol, r.stats.steps,
              r.stats.projections);
  EXPECT_GE(low, -r.atol);
  for (const auto& y : r.state)
    for (std::size_t i = 0; i < m->layout().number_size(); ++i) ASSERT_GE(y[i], -r.tolerances[i]) << i;
  for (const auto& y : r.state)
    for (std::size_t i = m->layout().number_size(); i < m->layout().size(); ++i) ASSERT_GE(y[i], 0.0) << i;
}

// Issue 10: -2501 with the constant kernel at 1e-3 m3/s (at t = 30 s on main). The run to
// 5 s, without the pipeline's limit on the mass that has left the grid (which ends this
// run at 2 ms, 50 % outside).
TEST(DefaultCase, StiffConstantKernelStaysWithinTheAbsoluteTolerance) {
  const Case c = Case::from_string(default_case_text(), "<built-in default case>",
                                   {"pbm.aggregation.kernel=\"constant\"", "pbm.aggregation.rate=\"1e-3 m3/s\"", "pbm.time.end=\"5 s\"",
                                    "pbm.time.outputs=11"});
  PbmSetup setup = pbm_setup_checked(c);
  EXPECT_EQ(setup.spec.max_outside_fraction, 0.5);
  setup.spec.max_outside_fraction = 1.0;
  auto m = pbm::make_model(setup.spec);
  const pbm::PbmResult r = pbm::integrate(setup.spec, *m);
  ASSERT_FALSE(r.failed) << r.failure;
  const double low = lowest_number(*m, r);
  std::printf("stiff constant kernel: lowest section number %.3g (atol %.3g), %ld steps\n", low, r.atol, r.stats.steps);
  EXPECT_GE(low, -r.atol);
  for (const auto& y : r.state)
    for (std::size_t i = 0; i < m->layout().number_size(); ++i) ASSERT_GE(y[i], -r.tolerances[i]) << i;
}

// Issue 10: /summary/mass_outside_grid held solid + liquid, so solid in the grid plus it
// drifted by the liquid that left. Now the solid and the liquid outside are written apart,
// and both balances close in pbm.h5 and in summary.csv.
TEST(PbmOutputs, BothBalancesCloseInPbmH5AndSummaryCsv) {
  const auto dir = fresh_dir("balances");
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  ASSERT_EQ(run_pbm_case(Case::from_string(kLiquidLeaves, "liquid_leaves.toml"), opt), 0);
  H5::H5File f((dir / "pbm.h5").string(), H5F_ACC_RDONLY);
  const H5::Group sum = f.openGroup("summary");
  const auto ms = h5::read(sum, "total_solid_mass"), ml = h5::read(sum, "total_liquid_mass");
  const auto so = h5::read(sum, "mass_outside_grid"), lo = h5::read(sum, "liquid_outside_grid");
  ASSERT_EQ(ms.size(), 7u);
  ASSERT_EQ(lo.size(), 7u);
  EXPECT_GT(lo.back(), 0.1 * (ml.back() + lo.back()));  // a tenth of the liquid has left
  for (std::size_t o = 0; o < ms.size(); ++o) {
    EXPECT_NEAR((ms[o] + so[o]) / (ms[0] + so[0]), 1.0, 1e-9) << o;
    EXPECT_NEAR((ml[o] + lo[o]) / (ml[0] + lo[0]), 1.0, 1e-9) << o;
  }
  EXPECT_EQ(first_line(dir / "summary.csv"),
            "time_s,d10_m,d50_m,d90_m,total_number_1,total_solid_mass_kg,total_liquid_mass_kg,mass_outside_grid_kg,liquid_outside_grid_kg");
  // the last row: solid in grid + outside, liquid likewise, to the 9 digits written
  std::ifstream in(dir / "summary.csv");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  double v[9];
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8]), 9);
  EXPECT_EQ(v[0], 600.0);
  EXPECT_NEAR((v[5] + v[7]) / (ms[0] + so[0]), 1.0, 1e-8);
  EXPECT_NEAR((v[6] + v[8]) / (ml[0] + lo[0]), 1.0, 1e-8);
  // the positivity record
  const H5::Group solver = f.openGroup("solver");
  EXPECT_GE(h5::read(solver, "min_number")[0], -h5::read(solver, "atol")[0]);
  EXPECT_EQ(h5::read(solver, "atol_sections").size(), 40u * 12u);
  std::filesystem::remove_all(dir);
}

// Ctrl-C or --max-wall during `hsgsim pbm`: the integration ends at the next internal step,
// pbm.h5 holds the outputs reached and the last state with status "interrupted: ...",
// summary.csv is written, and the exit code is 130.
TEST(PbmOutputs, AnInterruptedRunWritesWhatItReachedAndReturns130) {
  const auto dir = fresh_dir("interrupted");
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  request_stop_for_testing(true);
  const int rc = run_pbm_case(Case::from_string(kLiquidLeaves, "liquid_leaves.toml"), opt);
  const std::string why = stop_text();
  request_stop_for_testing(false);
  EXPECT_EQ(rc, 130);
  ASSERT_TRUE(std::filesystem::exists(dir / "pbm.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pbm.failed.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "psd.png"));
  EXPECT_EQ(root_status(dir / "pbm.h5"), "interrupted: " + why + " at t = 0 s");
  H5::H5File f((dir / "pbm.h5").string(), H5F_ACC_RDONLY);
  EXPECT_EQ(h5::read(f.openGroup("/"), "time"), std::vector<double>{0.0});  // stopped before the first step
  std::filesystem::remove_all(dir);
}

// Issue 10: the stiff sum kernel (1e3 m3/(kg s)) did not finish in 120 s and wrote nothing.
// All of the mass leaves the 24-section grid within 20 us; the run fails there (exit 3) with
// the last state in pbm.failed.h5 and a message naming the cause. (Liquid grid cut to 12
// sections to keep the test short.)
TEST(PbmOutputs, AStiffSumKernelEndsWhenTheGridIsExhausted) {
  const auto dir = fresh_dir("sum_kernel");
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  const Case c = Case::from_string(default_case_text(), "<built-in default case>",
                                   {"pbm.aggregation.kernel=\"sum\"", "pbm.aggregation.rate=\"1e3 m3/(kg s)\"",
                                    "pbm.grid.liquid_mass.sections=12"});
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(run_pbm_case(c, opt), 3);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(std::filesystem::exists(dir / "pbm.failed.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pbm.h5"));
  const std::string status = root_status(dir / "pbm.failed.h5");
  EXPECT_EQ(status.rfind("failed: the grid is exhausted at t = ", 0), 0u) << status;
  H5::H5File f((dir / "pbm.failed.h5").string(), H5F_ACC_RDONLY);
  const auto t = h5::read(f.openGroup("/"), "time");
  const H5::Group sum = f.openGroup("summary");
  const double in = h5::read(sum, "total_solid_mass").back(), out = h5::read(sum, "mass_outside_grid").back();
  std::printf("sum kernel: exhausted at t = %.3g s, %.3f of the solid outside, %ld steps, %.1f s\n", t.back(), out / (in + out),
              static_cast<long>(h5::read(f.openGroup("solver"), "steps")[0]), wall);
  EXPECT_LT(t.back(), 1e-4);
  EXPECT_GT(out, 0.5 * (in + out));
  EXPECT_LT(out, 0.55 * (in + out));
  EXPECT_LT(h5::read(f.openGroup("solver"), "steps")[0], 5000.0);
  std::filesystem::remove_all(dir);
}
