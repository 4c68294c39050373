#pragma once
//! \file pipeline/report/plots.hpp
//! PNG plots by the scripts in scripts/ with Debian's /usr/bin/python3 (matplotlib, h5py):
//! `script input... output.tmp.png...`, each output renamed when the script succeeded, so a
//! failed plot leaves no PNG that looks finished. A missing Python is a warning, not an error:
//! the data files are written first.
//!
//! The interpreter is started with an argument vector (posix_spawn), never through a shell:
//! paths are data, whatever characters they hold. The child runs in its own process group,
//! so a Ctrl-C at the terminal reaches hsgsim alone: the plot of a finished run is completed
//! (hsgsim then reports the signal), not lost. A plot that takes longer than its limit is
//! killed and reported.
#include <string>
#include <vector>

namespace hsgsim::pipeline {

//! The folder of the plotting scripts: $HSGSIM_SCRIPTS_DIR if set, else
//! <executable>/../share/hsgsim/scripts (an installed hsgsim), else the source tree's
//! scripts/ folder compiled in (a build tree). Empty when none holds `script`.
[[nodiscard]] std::string find_script(const std::string& script);

//! Returns whether every output was written; prints one warning otherwise (unless quiet).
//! HSGSIM_PLOTS=off in the environment skips every plot, silently (batch runs, tests).
bool run_plot(const std::string& script, const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
              bool quiet);

struct ChildResult {
  bool started = false;   //!< the program could be started
  bool exited = false;    //!< it exited by itself (not killed by a signal or the limit)
  int status = -1;        //!< its exit status when exited
  bool timed_out = false; //!< killed after timeout_s
  std::string error;      //!< why it could not be started
};

//! Starts `argv[0]` (an absolute path) with `argv` and no shell, stdin from /dev/null, stdout
//! and stderr to the file `log` (created or truncated; "" : /dev/null), in its own process
//! group with default signal dispositions, with hsgsim's environment (less an MPI launcher's job
//! identity, OMPI_COMM_WORLD_*, OMPI_MCA_orte_*/ess*/pmix*, PMIX_*, PMI_* ...: a child is a job of its own) plus `env` ("NAME=value",
//! replacing a variable of that name). Returns its pid, or -1 with `error` set.
[[nodiscard]] int start_child(const std::vector<std::string>& argv, const std::string& log, std::string& error,
                              const std::vector<std::string>& env = {});

//! Runs `argv[0]` (an absolute path) with `argv` and no shell, stdin/stdout/stderr to
//! /dev/null, in its own process group; waits for it (SIGINT/SIGTERM to hsgsim do not stop
//! the wait, the guard of run/stop.hpp records them) and kills its group after timeout_s.
[[nodiscard]] ChildResult run_child(const std::vector<std::string>& argv, double timeout_s);

}  // namespace hsgsim::pipeline
