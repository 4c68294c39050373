#pragma once
//! \file pipeline/run/process.hpp
//! A granulation over its process: `hsgsim run CASE` on a case with [[process.stages]].
//!
//! For each stage (dry mixing, liquid addition, wet massing, ...) the flow is solved for the
//! granules as they are: the flow's particle is the population's mean granule (Sauter d32 or
//! d50), of the granules' envelope density, with the restitution and wall specularity of
//! their liquid/solid ratio ([process.wetting]), the stage's impeller speed, and a bed of the
//! population's mass. Its compartments (in memory; written to flows/<k>-<stage>/) carry the
//! population on: the vessel's population is placed into the new compartments by their
//! share of the flow's solids (the bed is remixed when the flow changes), so each
//! compartment holds the granules of its cells' solids. Within a stage the flow is solved
//! again when one of its inputs has moved by more than process.flow_tolerance, warm-started
//! from the last flow. The first population is the case's shape ([pbm.initial] distribution,
//! solid_mass, liquid_mass) with its number from the first flow's solids: N_k = alpha_k /
//! (envelope volume of the mean granule).
//!
//! Outputs (docs/process.md): DIR/timeline.csv, beta0_by_flow.csv, pbm.h5 and summary.csv
//! (the vessel's population over the whole run, as one well-mixed volume), flows/<k>-<stage>/
//! (flow.h5, network.h5, maps), timeline.png and report.html. DIR/process_checkpoint.h5 is
//! written after every flow solve, at every stage's end, when stopped and at most every 10 s
//! of wall time otherwise; `--restart DIR` continues from it to the same numbers.

#include <string>
#include <vector>

#include "compartments/network.hpp"
#include "pbm/state.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

struct StageSpec {
  std::string name;
  double duration = 0.0;     //!< [s]
  double speed = 0.0;        //!< impeller [1/s]
  double liquid_rate = 0.0;  //!< [kg/s]
  bool nuclei = false;       //!< liquid as nuclei (else rewetting)
  std::string liquid_to = "all";
  double nucleus_solid = 0.0, nucleus_liquid = 0.0;  //!< [kg]
  bool aggregation = true, layering = true;          //!< of the mechanisms the case configures
  //! A flow snapshot (hsgsim flow.h5, or VTK of another code, as `hsgsim compartments` reads
  //! them; [compartments.fields] maps the names) that stands for the stage's flow instead of a
  //! solve: its compartments carry the population through the stage (absolute path; "": solve).
  std::string snapshot;
};

//! A flow property over the liquid/solid mass ratio: linear between rows, constant beyond.
struct WettingColumn {
  std::vector<double> ratio, value;  //!< empty: the case's constant
  [[nodiscard]] double at(double liquid_solid, double constant) const;
};

struct ProcessSpec {
  std::vector<StageSpec> stages;
  double flow_tolerance = 0.1;
  double output_interval = 5.0;  //!< [s]
  bool d50 = false;              //!< the flow's diameter: d50 (else Sauter d32)
  bool warm_start = true;
  bool extrapolate = true;       //!< beta0 between flows: carried along the growth (else held)
  WettingColumn restitution, specularity;
};

//! Reads and checks [process] (located errors): every stage key, the scene, the tables
//! the process replaces ([pbm.time], [pbm.rewetting], [pbm.nucleation], pbm.initial.number,
//! [[pbm.compartments]], [pbm.exchange] must be absent).
[[nodiscard]] ProcessSpec process_setup(const Case& c);

//! The vessel's population placed into `to` by the compartments' share of the solids volume
//! (alpha_k V_k / sum alpha V): y_from (layout `from`, compartment volumes vol_from) summed to
//! vessel totals per section (sum_k N_k V_k) and outside accumulator, then N'_k = total
//! share_k / V'_k. Keeps every section's number and every accumulator to round-off.
[[nodiscard]] std::vector<double> redistribute(const pbm::Layout& from, const std::vector<double>& vol_from, const std::vector<double>& y_from,
                                               const compartments::Network& to);

//! Exit code as run_cfd_case's; the process checks itself before any work (hsgsim check
//! calls process_setup too).
int run_process(const Case& c, const RunOptions& opt);

}  // namespace hsgsim::pipeline
