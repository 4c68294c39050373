#pragma once
//! \file pipeline/report/progress.hpp
//! Progress of a long run on stderr: one updating line on a terminal (simulated time, %,
//! steps, ETA), plain lines every few seconds otherwise, nothing when quiet.
#include <chrono>
#include <string>

namespace hsgsim::pipeline {

class Progress {
 public:
  Progress(std::string what, double t_end, bool quiet);
  void update(double t, long steps);
  //! The closing line: "done", or how it ended ("failed", "interrupted").
  void finish(long steps, const std::string& how = "done");

 private:
  std::string what_;
  double t_end_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace hsgsim::pipeline
