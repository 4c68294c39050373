// The transient checkpoint (pipeline/io/checkpoint_h5): a round trip keeps every number bit for
// bit, and a checkpoint of the earlier format (no linear-solve counts) still reads, from 0.
#include <filesystem>

#include <gtest/gtest.h>
#include <H5Cpp.h>

#include "cfd/solver/twofluid2d.hpp"
#include "pipeline/io/checkpoint_h5.hpp"

namespace hsgsim::pipeline {
namespace {

cfd::TransientProgress progress() {
  cfd::TransientProgress p;
  p.flow.time = 0.125;
  p.flow.step = 321;
  p.flow.dt = 3.3e-4;
  p.flow.alpha = {0.1, 0.2, 0.3};
  p.flow.theta = {1e-3, 2e-3, 3e-3};
  p.next_sample = 0.13;
  p.steady_time = -1.0;
  p.alpha_bed = 0.58;
  p.linear_iterations = 1234;
  p.direct_solves = 2;
  for (int r = 0; r < 2; ++r) {
    cfd::HistoryRow h;
    h.time = 0.1 * (r + 1) / 3.0;
    h.torque = {0.0, -0.5, 0.25 + r, 0.0};
    h.packing_cells = 3 + r;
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

TEST(Checkpoint, RoundTripKeepsTheNumbersAndTheLinearSolveCounts) {
  const std::string f = path_for("round_trip");
  const cfd::TransientProgress p = progress();
  write_checkpoint_h5(f, p, "case text", "disc_impeller", 3, 1);
  const Checkpoint c = read_checkpoint_h5(f);
  EXPECT_EQ(c.scene, "disc_impeller");
  EXPECT_EQ(c.nx, 3);
  EXPECT_EQ(c.progress.flow.alpha, p.flow.alpha);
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
  const std::string f = path_for("earlier_format");
  write_checkpoint_h5(f, progress(), "case text", "disc_impeller", 3, 1);
  {  // make it the earlier format: 4 progress scalars, no count columns
    H5::H5File file(f, H5F_ACC_RDWR);
    H5::Group prog = file.openGroup("/progress");
    prog.unlink("scalars");
    const hsize_t four = 4;
    H5::DataSpace space(1, &four);
    const double v[4] = {0.13, -1.0, 0.58, 0.0};
    prog.createDataSet("scalars", H5::PredType::NATIVE_DOUBLE, space).write(v, H5::PredType::NATIVE_DOUBLE);
    H5::Group hist = file.openGroup("/history");
    hist.unlink("linear_iterations");
    hist.unlink("direct_solves");
  }
  const Checkpoint c = read_checkpoint_h5(f);
  EXPECT_EQ(c.progress.linear_iterations, 0.0);
  EXPECT_EQ(c.progress.direct_solves, 0.0);
  EXPECT_EQ(c.progress.alpha_bed, 0.58);
  ASSERT_EQ(c.progress.history.size(), 2U);
  EXPECT_EQ(c.progress.history[1].linear_iterations, 0.0);
  EXPECT_EQ(c.progress.history[1].packing_cells, 4);
  // a required column missing is still an error naming it
  {
    H5::H5File file(f, H5F_ACC_RDWR);
    file.openGroup("/history").unlink("torque_south");
  }
  try {
    (void)read_checkpoint_h5(f);
    FAIL() << "a checkpoint without torque_south was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/history/torque_south"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hsgsim::pipeline
