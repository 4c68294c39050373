#pragma once
//! \file cfd/scenes/transient.hpp
//! The run of a transient scene (2D Couette, disc impeller): steps the two-fluid solver to an
//! end time, samples a history, detects a statistically steady state and averages the fields
//! over a window after it; everything it needs to continue is one TransientProgress, which
//! the caller checkpoints (a restart from a checkpoint gives the same history as a run that
//! was not interrupted: the steps are deterministic and nothing else is carried).
//!
//! Steady state: at each sample, the means of the torque on the driving side and of the
//! solids kinetic energy over the last window [t - W, t] and the window before it differ by
//! less than `steady_tolerance` (relative). Then the fields are averaged over
//! `average_window` seconds (the run stops there when stop_when_steady).

#include <functional>
#include <string>
#include <vector>

#include "cfd/field.hpp"
#include "cfd/solver/twofluid2d.hpp"

namespace hsgsim::cfd {

struct TransientControl {
  double end_time = 2.0;          //!< [s]
  double sample_interval = 1e-3;  //!< history rows [s], at k sample_interval; >= end_time / kMaxSamples
  double steady_window = 0.1;     //!< W [s]
  double steady_tolerance = 0.01; //!< [-]
  double average_window = 0.1;    //!< [s]; 0: no averaging
  bool stop_when_steady = true;
  Side drive = Side::south;       //!< the driving wall (its torque is the steady-state signal)

  //! The most history rows a run may ask for (end_time / sample_interval): a smaller interval
  //! would not be a finer history (one row per step at most) but a run that never ends.
  static constexpr double kMaxSamples = 1e6;

  void validate() const;  //!< std::invalid_argument naming the value
};

//! The first point k interval (k a whole number) after t: the schedule of samples and
//! snapshots, O(1) and the same however the run was cut into restarts.
[[nodiscard]] double next_on_schedule(double t, double interval);

struct HistoryRow {
  double time = 0, dt = 0;
  std::array<double, 4> torque{};  //!< on the flow from each side [N m]
  double mean_theta = 0, kinetic_energy = 0, max_alpha = 0, solids_volume = 0;
  double bed_height = 0;   //!< 2 x the height of the solids centroid [m] (a uniform bed: its height)
  double wall_height = 0;  //!< the highest cell centre of the last column with alpha > alpha_bed/2 [m]
  int packing_cells = 0;
  double slip = 0;  //!< slip fraction of a torque-fitted wall
  //! Since the run began (a restart carries on counting): BiCGSTAB iterations, and linear
  //! solves where BiCGSTAB failed and the sparse LU took over (StepReport's counts summed).
  double linear_iterations = 0, direct_solves = 0;
  std::string limit;
};

//! Time integrals of the fields over the averaging window (means: divide by duration).
struct FieldAverages {
  double duration = 0.0;  //!< [s] accumulated
  std::vector<double> alpha, theta, ws, p, shear, us, vs, flux_s;
};

struct TransientProgress {
  TwoFluidState flow;
  std::vector<HistoryRow> history;
  double next_sample = 0.0;
  double steady_time = -1.0;  //!< when the steady state was detected (< 0: not yet)
  FieldAverages averages;
  double alpha_bed = 0.5;     //!< the initial bed fraction (for wall_height)
  double linear_iterations = 0, direct_solves = 0;  //!< running totals (HistoryRow)
};

struct TransientHooks {
  std::function<void(const HistoryRow&, const TwoFluid2D&)> on_sample;  //!< progress, snapshots
  std::function<bool()> stop_requested;                  //!< SIGINT / SIGTERM / a wall-clock limit: asked before every step
  std::function<void(const TransientProgress&)> checkpoint;
  long checkpoint_every = 0;                              //!< steps; 0: none
};

enum class TransientEnd { steady, end_time, interrupted };

//! Runs from `p` (updated in place); throws TwoFluidFailure with `p` the last good state (also
//! when a step no longer advances the time: dt below the resolution of t).
TransientEnd run_transient(const TwoFluidSpec& spec, TransientProgress& p, const TransientControl& c, const TransientHooks& hooks);

//! The history row of a state (what run_transient samples).
[[nodiscard]] HistoryRow measure(const Grid2D& g, const TwoFluidState& s, const StepReport& r, double alpha_bed);

}  // namespace hsgsim::cfd
