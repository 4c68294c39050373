#pragma once
//! \file pipeline/run/run_cfd.hpp
//! The granular-flow job: cfd_setup -> the scene's solve -> outputs (flow.h5, flow.vtu,
//! history.csv, and for Couette profiles.csv and profiles.png). Layout in docs/outputs.md.
#include "cfd/field.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

//! What a transient flow produced (RunOptions::flow_out), for a process that goes on in memory.
struct FlowOutcome {
  cfd::FlowField field;  //!< flow.h5's field: the time average after the steady state, else the last state
  double torque = 0.0;   //!< the driving wall's torque, mean of the last steady_window [N m]
  bool steady = false;   //!< the steady state was detected (else the end time was reached)
  double time = 0.0;     //!< flow time reached [s]
  long steps = 0;
  double wall_s = 0.0;
  double mean_theta = 0.0;  //!< solids-weighted, last history row [m2/s2]
};

//! Returns the exit code: 0, or 3 after a numerical failure (flow.failed.h5 and
//! profiles.failed.csv hold the last state, the message names cell, field and residual), or
//! 130 when a signal or the wall-clock limit stopped it (pipeline/run/stop.hpp; a steady scene
//! then writes nothing). A steady Couette result near the packing limit, where the friction
//! law diverges, carries a warning (stderr, and flow.h5's status).
int run_cfd_case(const Case& c, const RunOptions& opt);

}  // namespace hsgsim::pipeline
