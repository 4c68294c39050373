#pragma once
//! \file pipeline/io/checkpoint_h5.hpp
//! The checkpoint of a transient scene (DIR/checkpoint.h5): the solver state, the history so
//! far, the steady-state detection and the time averages - everything cfd::run_transient
//! needs to continue to the same result - and the case it belongs to. Doubles are stored as
//! written (bit for bit).
#include <string>

#include "cfd/scenes/transient.hpp"

namespace hsgsim::pipeline {

//! Root: datasets `case` (the case file's text) and `case_effective` (the case as it ran: the
//! file with its --set overrides applied, as TOML; a restart compares its physics keys with
//! the case's), attributes `scene` and `grid` ("nx x ny").
void write_checkpoint_h5(const std::string& path, const cfd::TransientProgress& p, const std::string& case_text,
                         const std::string& case_effective, const std::string& scene, int nx, int ny);

struct Checkpoint {
  cfd::TransientProgress progress;
  std::string case_text;       //!< the case file's text
  std::string case_effective;  //!< the case with its --set overrides; empty in a checkpoint of the earlier format
  std::string scene;
  int nx = 0, ny = 0;
};

//! Reads and checks a checkpoint. Throws InputError (pipeline/case/case.hpp) naming the file and
//! the dataset, and the cell or row where a value is wrong: a file that is missing, not HDF5 or
//! truncated; a missing or unreadable dataset or attribute; an array whose length does not fit
//! the grid of its `grid` attribute; a value that is not finite or out of its range (alpha_s in
//! [0, 1), Theta > 0, time >= 0, step a whole number >= 0, dt >= 0, the slip fraction in
//! [0, 1), history times in [0, time] and ascending, ...). Checkpoints of the earlier formats
//! (no linear-solve counts; the case text as an attribute; no case_effective) still read.
[[nodiscard]] Checkpoint read_checkpoint_h5(const std::string& path);

//! alpha_s of the state (and of its last step's, prev_alpha) below the run's packing limit alpha_max:
//! InputError naming the file, the dataset, the cell and the value otherwise.
void check_checkpoint_packing(const Checkpoint& k, const std::string& path, double alpha_max);

}  // namespace hsgsim::pipeline
