#pragma once
//! \file pipeline/run/batch.hpp
//! Runs of hsgsim itself as child processes, for `hsgsim sweep` and `hsgsim study`: each case
//! started with an argument vector (never a shell), stdout and stderr into DIR/log.txt, N at a
//! time, its wall time and peak memory measured (wait4); SIGINT/SIGTERM or --max-wall (run/
//! stop.hpp): no new case starts and the running ones get SIGTERM (they write their last good
//! state). And what a finished case's output directory says (status.toml, history.csv,
//! flow.h5, summary.csv).
#include <functional>
#include <string>
#include <vector>

namespace hsgsim::pipeline {

struct BatchCase {
  std::vector<std::string> args;  //!< after the executable: subcommand, case, options
  std::string dir;                //!< its --out (created here, log.txt inside)
  std::vector<std::string> env;   //!< "NAME=value" added to (or replacing in) hsgsim's environment
};

struct BatchResult {
  bool ran = false;          //!< started (false: not started because of a stop, or spawn failed)
  double wall_s = 0.0;       //!< [s]
  double peak_rss_mb = 0.0;  //!< the child's peak resident set [MB]
};

//! The path of the running hsgsim (/proc/self/exe); InputError when it cannot be found.
[[nodiscard]] std::string self_executable();

//! Runs `cases` `jobs` at a time; `done(i, result)` is called as each finishes (for progress).
//! Each child gets OMP_NUM_THREADS = cores / (children at a time), at least 1, unless hsgsim's
//! environment or the case's `env` sets it (a two-fluid step's threads).
std::vector<BatchResult> run_batch(const std::vector<BatchCase>& cases, int jobs,
                                   const std::function<void(std::size_t, const BatchResult&)>& done = {});

//! What a case's output directory holds; empty strings where it has no such part.
struct CaseOutputs {
  std::string status = "failed";  //!< complete | failed (exit N) | interrupted
  std::string message;
  std::string torque, mean_alpha, mean_theta;  //!< the last row of history.csv
  std::string mean_beta0;                      //!< sum(alpha V beta0) / sum(alpha V) of flow.h5
  std::string d50_end;                         //!< the last row of summary.csv
  std::string surface_velocity, bagnold_surface_velocity;  //!< inclined plane (history.csv)
};
[[nodiscard]] CaseOutputs read_case_outputs(const std::string& dir);
//! The status and message alone (status.toml), for progress lines.
[[nodiscard]] CaseOutputs read_case_status(const std::string& dir);

//! A CSV field: quoted when it holds a comma, a quote or a line break.
[[nodiscard]] std::string csv_field(const std::string& s);

}  // namespace hsgsim::pipeline
