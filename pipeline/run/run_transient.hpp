#pragma once
//! \file pipeline/run/run_transient.hpp
//! `hsgsim cfd` for the transient scenes (disc_impeller; couette with model = "transient"):
//! runs cfd::run_transient with progress, checkpoints (DIR/checkpoint.h5 every N steps, at the
//! end, on SIGINT/SIGTERM and at the wall-clock limit: pipeline/run/stop.hpp), `--restart DIR`
//! (the checkpoint checked, and its case compared with this one's physics keys:
//! physics_differences), and writes DIR/flow.h5 (the time average after the steady state, else
//! the last state), flow.vtu, flow_series.pvd with snapshots/ (at the first sample at or after
//! each k snapshot_interval from t = 0, k = 0 the initial state: the same series however the run
//! was cut into restarts), history.csv, fields.csv, maps.png and (disc_impeller)
//! surface_velocity.csv.
#include "pipeline/case/case.hpp"
#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

//! Exit code: 0, 3 after a numerical failure (DIR/flow.failed.h5 and the checkpoint hold the
//! last good state), 130 when stopped by a signal or the wall-clock limit (the checkpoint
//! continues it). A bad checkpoint or one of another case is an InputError (exit 2).
int run_transient_case(const Case& c, CfdSetup& setup, const RunOptions& opt);

}  // namespace hsgsim::pipeline
