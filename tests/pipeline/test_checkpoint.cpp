// The transient checkpoint (pipeline/io/checkpoint_h5): a round trip keeps every number bit for
// bit; a checkpoint of the earlier format (no linear-solve counts, no case_effective) still
// reads; and every damaged checkpoint - an array too short for its grid, NaN or negative
// alpha, a NaN time, a missing dataset, a truncated or foreign file - is an InputError naming
// the file and the dataset (and the cell), never an internal error.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <H5Cpp.h>

#include "cfd/solver/twofluid2d.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/io/checkpoint_h5.hpp"

namespace hsgsim::pipeline {
namespace {

// A complete state of a 3 x 1 grid: 3 cells, 4 x-faces, 6 y-faces.
cfd::TransientProgress progress() {
  cfd::TransientProgress p;
  p.flow.time = 0.125;
  p.flow.step = 321;
  p.flow.dt = 3.3e-4;
  p.flow.alpha = {0.1, 0.2, 0.3};
  p.flow.theta = {1e-3, 2e-3, 3e-3};
  for (auto* v : {&p.flow.ws, &p.flow.wg, &p.flow.p, &p.flow.shear}) v->assign(3, 0.5);
  for (auto* v : {&p.flow.us, &p.flow.ug}) v->assign(4, -0.25);
  for (auto* v : {&p.flow.vs, &p.flow.vg}) v->assign(6, 0.125);
  for (auto* v : {&p.flow.flux_s, &p.flow.flux_g}) v->assign(10, 1e-7);
  p.next_sample = 0.13;
  p.steady_time = -1.0;
  p.alpha_bed = 0.58;
  p.linear_iterations = 1234;
  p.direct_solves = 2;
  for (int r = 0; r < 2; ++r) {
    cfd::HistoryRow h;
    h.time = 0.1 * (r + 1) / 3.0;
    h.torque = {0.0, -0.5, 0.25 + r, 0.0};
    h.packing_cells = 3 - r;
    h.linear_iterations = 600.0 * (r + 1);
    h.direct_solves = r;
    h.limit = r == 0 ? "cfl" : "acoustic";
    p.history.push_back(h);
  }
  return p;
}

std::string path_for(const char* test) {
  const auto d = std::filesystem::temp_directory_path() / (std::string("hsgsim_checkpoint_") + test);
  std::filesystem::create_directories(d);
  return (d / "checkpoint.h5").string();
}

std::string written(const char* test, const cfd::TransientProgress& p = progress()) {
  const std::string f = path_for(test);
  write_checkpoint_h5(f, p, "case text", "[cfd]\nscene = \"disc_impeller\"\n", "disc_impeller", 3, 1);
  return f;
}

// Replaces dataset `name` (a path) by `v`.
void replace(const std::string& f, const std::string& group, const std::string& name, const std::vector<double>& v) {
  H5::H5File file(f, H5F_ACC_RDWR);
  H5::Group g = file.openGroup(group);
  g.unlink(name);
  const hsize_t n = v.size();
  H5::DataSpace space(1, &n);
  H5::DataSet d = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (n) d.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

// The message of the InputError read_checkpoint_h5 throws ("" if none).
std::string read_error(const std::string& f) {
  try {
    (void)read_checkpoint_h5(f);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_has(const std::string& m, const std::string& part) { EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m; }

TEST(Checkpoint, RoundTripKeepsTheNumbersAndTheLinearSolveCounts) {
  const cfd::TransientProgress p = progress();
  const Checkpoint c = read_checkpoint_h5(written("round_trip", p));
  EXPECT_EQ(c.scene, "disc_impeller");
  EXPECT_EQ(c.nx, 3);
  EXPECT_EQ(c.case_text, "case text");
  EXPECT_EQ(c.case_effective, "[cfd]\nscene = \"disc_impeller\"\n");
  EXPECT_EQ(c.progress.flow.alpha, p.flow.alpha);
  EXPECT_EQ(c.progress.flow.flux_g, p.flow.flux_g);
  EXPECT_EQ(c.progress.flow.step, 321);
  EXPECT_EQ(c.progress.linear_iterations, 1234.0);
  EXPECT_EQ(c.progress.direct_solves, 2.0);
  ASSERT_EQ(c.progress.history.size(), 2U);
  EXPECT_EQ(c.progress.history[1].time, p.history[1].time);
  EXPECT_EQ(c.progress.history[1].torque, p.history[1].torque);
  EXPECT_EQ(c.progress.history[1].linear_iterations, 1200.0);
  EXPECT_EQ(c.progress.history[1].direct_solves, 1.0);
  EXPECT_EQ(c.progress.history[1].limit, "acoustic");
}

TEST(Checkpoint, TheEarlierFormatWithoutLinearSolveCountsStillReads) {
  const std::string f = written("earlier_format");
  {  // make it the earlier format: 4 progress scalars, no count columns, no case_effective
    replace(f, "/progress", "scalars", {0.13, -1.0, 0.58, 0.0});
    H5::H5File file(f, H5F_ACC_RDWR);
    H5::Group hist = file.openGroup("/history");
    hist.unlink("linear_iterations");
    hist.unlink("direct_solves");
    file.openGroup("/").unlink("case_effective");
  }
  const Checkpoint c = read_checkpoint_h5(f);
  EXPECT_EQ(c.progress.linear_iterations, 0.0);
  EXPECT_EQ(c.progress.direct_solves, 0.0);
  EXPECT_EQ(c.progress.alpha_bed, 0.58);
  EXPECT_EQ(c.case_effective, "");
  EXPECT_EQ(c.case_text, "case text");
  ASSERT_EQ(c.progress.history.size(), 2U);
  EXPECT_EQ(c.progress.history[1].linear_iterations, 0.0);
  EXPECT_EQ(c.progress.history[1].packing_cells, 2);
  // a required column missing is still an error naming it
  {
    H5::H5File file(f, H5F_ACC_RDWR);
    file.openGroup("/history").unlink("torque_south");
  }
  const std::string m = read_error(f);
  expect_has(m, f + ": /history/torque_south: missing");
}

TEST(Checkpoint, ArraysMustFitTheGrid) {
  const std::string f = written("short");
  replace(f, "/flow", "alpha", {0.1, 0.2});
  expect_has(read_error(f), f + ": /flow/alpha: has 2 values; the grid 3 x 1 needs 3 (one per cell)");
  replace(f, "/flow", "alpha", {0.1, 0.2, 0.3});
  replace(f, "/flow", "us", {0.0, 0.0, 0.0});
  expect_has(read_error(f), "/flow/us: has 3 values; the grid 3 x 1 needs 4 (one per x-face");
  replace(f, "/flow", "us", {0.0, 0.0, 0.0, 0.0});
  // the last step's fields: all or none
  replace(f, "/flow", "prev_alpha", {0.1, 0.2, 0.3});
  expect_has(read_error(f), "/flow/prev_*: the last step's fields are there only in part");
  replace(f, "/flow", "prev_alpha", {0.1, 0.2});
  expect_has(read_error(f), "/flow/prev_alpha: has 2 values; the grid 3 x 1 needs 3 (one per cell) or none");
  replace(f, "/flow", "prev_alpha", {});
  // the averages: all or none, and none while the duration is 0
  replace(f, "/progress", "avg_alpha", {0.0, 0.0, 0.0});
  expect_has(read_error(f), "/progress/avg_*: the time averages are there only in part");
  replace(f, "/progress", "avg_alpha", {0.0, 0.0});
  expect_has(read_error(f), "/progress/avg_alpha: has 2 values; the grid 3 x 1 needs 3 (one per cell) or none");
  replace(f, "/progress", "avg_alpha", {});
  EXPECT_EQ(read_error(f), "");
  replace(f, "/history", "time", {0.01});
  expect_has(read_error(f), "/history/time: has 1 rows, /history/packing_cells 2");
}

TEST(Checkpoint, ValuesMustBeFiniteAndInRange) {
  const std::string f = written("values");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  replace(f, "/flow", "alpha", {0.1, nan, 0.3});
  expect_has(read_error(f), f + ": /flow/alpha: cell 1 is nan; allowed: finite");
  replace(f, "/flow", "alpha", {-0.1, 0.2, 0.3});
  expect_has(read_error(f), "/flow/alpha: alpha_s = -0.1 in cell 0; allowed: 0 <= alpha_s < 1");
  replace(f, "/flow", "alpha", {0.1, 0.2, 0.3});
  replace(f, "/flow", "theta", {1e-3, 0.0, 1e-3});
  expect_has(read_error(f), "/flow/theta: Theta = 0 m2/s2 in cell 1; allowed: > 0");
  replace(f, "/flow", "theta", {1e-3, 1e-3, 1e-3});
  replace(f, "/flow", "ug", {0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0});
  expect_has(read_error(f), "/flow/ug: cell 1 is inf");
  replace(f, "/flow", "ug", {0.0, 0.0, 0.0, 0.0});
  // the scalars: time, step, dt, slip
  replace(f, "/flow", "scalars", {nan, 321, 3.3e-4, 0.0});
  expect_has(read_error(f), "/flow/scalars: time = nan; allowed: finite, >= 0 s");
  replace(f, "/flow", "scalars", {-1.0, 321, 3.3e-4, 0.0});
  expect_has(read_error(f), "/flow/scalars: time = -1; allowed: finite, >= 0 s");
  replace(f, "/flow", "scalars", {0.125, 2.5, 3.3e-4, 0.0});
  expect_has(read_error(f), "/flow/scalars: step = 2.5; allowed: a whole number");
  replace(f, "/flow", "scalars", {0.125, -3, 3.3e-4, 0.0});
  expect_has(read_error(f), "step = -3");
  replace(f, "/flow", "scalars", {0.125, 321, 3.3e-4, 1.0});
  expect_has(read_error(f), "slip = 1; allowed: 0 <= slip < 1");
  replace(f, "/flow", "scalars", {0.125, 321, 3.3e-4});
  expect_has(read_error(f), "/flow/scalars: has 3 values; allowed: 4 (time, step, dt, slip)");
  replace(f, "/flow", "scalars", {0.125, 321, 3.3e-4, 0.0});
  // progress and history
  replace(f, "/progress", "scalars", {0.13, 0.5, 0.58, 0.0, 1234, 2});
  expect_has(read_error(f), "/progress/scalars: steady_time = 0.5; allowed: < 0 (not yet steady) or <= the state's time 0.125 s");
  replace(f, "/progress", "scalars", {nan, -1.0, 0.58, 0.0, 1234, 2});
  expect_has(read_error(f), "next_sample = nan");
  replace(f, "/progress", "scalars", {0.13, -1.0, 0.58, 0.0, 1234, 2});
  replace(f, "/history", "time", {0.05, 0.2});
  expect_has(read_error(f), "/history/time: row 1 is 0.2 s; allowed: 0 .. the state's time 0.125 s");
  replace(f, "/history", "time", {0.05, 0.04});
  expect_has(read_error(f), "/history/time: row 1 (0.04 s) is before row 0 (0.05 s)");
  replace(f, "/history", "time", {0.05, 0.1});
  replace(f, "/history", "packing_cells", {1, 7});
  expect_has(read_error(f), "/history/packing_cells: row 1 is 7; allowed: a whole number of cells, 0 .. 3");
  replace(f, "/history", "packing_cells", {1, 2});
  EXPECT_EQ(read_error(f), "");
  // the packing limit of the run that continues it
  const Checkpoint k = read_checkpoint_h5(f);
  check_checkpoint_packing(k, f, 0.63);
  try {
    check_checkpoint_packing(k, f, 0.25);
    FAIL() << "alpha 0.3 accepted below alpha_max 0.25";
  } catch (const InputError& e) {
    expect_has(e.what(), f + ": /flow/alpha: alpha_s = 0.3 in cell 2; allowed: below the case's packing limit alpha_max = 0.25");
  }
}

TEST(Checkpoint, TheGridAndTheLimitNamesAreChecked) {
  const std::string f = written("grid");
  {
    H5::H5File file(f, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    root.removeAttr("grid");
    const std::string v = "0 x 1";
    const H5::StrType t(H5::PredType::C_S1, v.size());
    root.createAttribute("grid", t, H5::DataSpace(H5S_SCALAR)).write(t, v);
  }
  expect_has(read_error(f), f + ": attribute grid: \"0 x 1\"; allowed: \"nx x ny\" with 1 <= nx, ny <= 100000");
  // a limit name goes into history.csv unquoted: no commas or line breaks
  const std::string g = written("limits");
  {
    H5::H5File file(g, H5F_ACC_RDWR);
    H5::Group hist = file.openGroup("/history");
    hist.unlink("limit");
    const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
    const hsize_t n = 2;
    const char* v[2] = {"cfl", "a,b\nc"};
    hist.createDataSet("limit", t, H5::DataSpace(1, &n)).write(v, t);
  }
  expect_has(read_error(g), "/history/limit: row 1 is \"a,b\nc\"; allowed: a limit name");
}

TEST(Checkpoint, ATruncatedOrForeignFileNamesTheFile) {
  const std::string f = written("truncated");
  const auto size = std::filesystem::file_size(f);
  std::filesystem::resize_file(f, size / 2);
  const std::string m = read_error(f);
  expect_has(m, f + ": ");
  expect_has(m, "not an hsgsim checkpoint, or truncated");
  {
    std::ofstream(f, std::ios::trunc) << "alpha = 0.5\n";
  }
  expect_has(read_error(f), f + ": the file: cannot read it");
  std::filesystem::remove(f);
  expect_has(read_error(f), f + ": no such checkpoint");
  // a missing dataset and a missing group
  const std::string g = written("missing");
  {
    H5::H5File file(g, H5F_ACC_RDWR);
    file.openGroup("/flow").unlink("theta");
  }
  expect_has(read_error(g), g + ": /flow/theta: missing");
  const std::string h = written("missing_group");
  {
    H5::H5File file(h, H5F_ACC_RDWR);
    file.openGroup("/").unlink("progress");
  }
  expect_has(read_error(h), h + ": /progress: cannot read it");
}

TEST(Checkpoint, AStringAttributeNeverWrittenOrOfSeveralStringsIsAnError) {
  // found by fuzzing (tests/fuzz/regressions/checkpoint/): H5Cpp's read into a std::string
  // crashed on both (strlen of NULL; several pointers written into one)
  const H5::StrType vlen(H5::PredType::C_S1, H5T_VARIABLE);
  const std::string f = written("vlen_null");
  {
    H5::H5File file(f, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    root.removeAttr("scene");
    (void)root.createAttribute("scene", vlen, H5::DataSpace(H5S_SCALAR));  // created, never written
  }
  expect_has(read_error(f), f + ": attribute scene: a string that was never written");
  const std::string g = written("vlen_two");
  {
    H5::H5File file(g, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    root.removeAttr("grid");
    const hsize_t n = 2;
    const char* v[2] = {"3 x 1", "3 x 1"};
    root.createAttribute("grid", vlen, H5::DataSpace(1, &n)).write(vlen, v);
  }
  expect_has(read_error(g), g + ": attribute grid: not a single string");
  const std::string h = written("number");
  {
    H5::H5File file(h, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    root.removeAttr("scene");
    const double x = 1.0;
    root.createAttribute("scene", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_DOUBLE, &x);
  }
  expect_has(read_error(h), h + ": attribute scene: not a string attribute");
  // the same for the /case dataset (read by h5::read_text): the message names the file too
  const std::string k = written("case_null");
  {
    H5::H5File file(k, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    root.unlink("case");
    (void)root.createDataSet("case", vlen, H5::DataSpace(H5S_SCALAR));
  }
  expect_has(read_error(k), k + ": case: a string that was never written");
}

}  // namespace
}  // namespace hsgsim::pipeline
