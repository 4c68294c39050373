// Other programs are started with an argument vector, never a shell (pipeline/report/plots.hpp).
#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/report/plots.hpp"

using namespace hsgsim::pipeline;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hsgsim_child_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Child, ArgumentsAreDataNotShellCode) {
  const fs::path d = fresh_dir("args");
  const std::string evil = (d / "a'b; touch PWNED; echo $(id) `id` \"q\"").string();
  const ChildResult r = run_child({"/usr/bin/touch", evil}, 10.0);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(fs::exists(evil));  // exactly that file name, quotes and all
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) n += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(n, 1u);
  fs::remove_all(d);
}

TEST(Child, ExitStatusAndAMissingProgram) {
  const ChildResult f = run_child({"/bin/false"}, 10.0);
  ASSERT_TRUE(f.started);
  EXPECT_TRUE(f.exited);
  EXPECT_EQ(f.status, 1);
  const ChildResult m = run_child({"/nonexistent/python3", "x"}, 10.0);
  EXPECT_FALSE(m.started && m.exited && m.status == 0);
}

TEST(Child, AChildPastItsLimitIsKilled) {
  const auto t0 = std::chrono::steady_clock::now();
  const ChildResult r = run_child({"/bin/sleep", "30"}, 0.3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.started);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.exited);
  EXPECT_LT(s, 20.0);  // not the child's 30 s (a bound on correctness, not a timing claim)
}

TEST(Child, PlotScriptsAreFoundBesideTheSources) {
  EXPECT_FALSE(find_script("plot_psd.py").empty());
  EXPECT_TRUE(find_script("no_such_script.py").empty());
}
