#pragma once
//! \file pipeline/run/run_pbm.hpp
//! The population-balance job as a recipe: load_case -> pbm_setup -> make_model ->
//! integrate -> write_outputs -> plot.
#include <string>

#include "pipeline/case/case.hpp"
#include "pipeline/run/pbm_case.hpp"

namespace hsgsim::pipeline {

struct FlowOutcome;  // pipeline/run/run_cfd.hpp

struct RunOptions {
  std::string out_dir;
  bool quiet = false, verbose = false;
  std::string restart_dir;  //!< cfd transient scenes: continue from DIR/checkpoint.h5
  std::string command = "cfd";  //!< the subcommand that runs (for messages: "continue with hsgsim <command> ... --restart")
  double max_wall_s = 0.0;  //!< --max-wall: the run's wall-clock limit [s] (0: none); see run/stop.hpp
  //! A process (run/process.hpp): the transient flow starts from the state in this
  //! checkpoint.h5 (same scene and grid; another material or speed allowed), its clock at 0.
  std::string warm_start;
  //! A warm start that takes the state (the scaled bed stays below packing): the steady-state
  //! test's steady_window and average_window times this (process.warm_windows); a cold start
  //! (no warm_start, or one refused) keeps the case's windows.
  double warm_windows = 1.0;
  FlowOutcome* flow_out = nullptr;  //!< filled by a transient flow that completes (a process goes on in memory)
  bool plots = true;  //!< false: the flow and compartments draw no PNGs (a process draws its flows' maps at once)
};

//! The population balance's default case (cases/granulation_3zone.toml, compiled in).
const std::string& default_case_text();
//! The built-in default of `hsgsim run` without a case: the granulation over its stages in the
//! disc-impeller granulator, flow included (cases/disc_impeller_process.toml, compiled in).
const std::string& default_process_text();
//! pbm_setup plus the physics modules' own checks (grids, mechanisms), as InputError.
PbmSetup pbm_setup_checked(const Case& c, const compartments::Network* network = nullptr);
//! Runs and writes DIR/pbm.h5, DIR/summary.csv, DIR/psd.png; returns the exit code
//! (0, or 3 after a numerical failure, with DIR/pbm.failed.h5 holding the last good state).
//! `network`: the chain's compartments, in memory (pbm_setup).
int run_pbm_case(const Case& c, const RunOptions& opt, const compartments::Network* network = nullptr);

}  // namespace hsgsim::pipeline
