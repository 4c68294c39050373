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

//! The wet granules' restitution from the viscous Stokes number (Ennis, Tardos & Pfeffer 1991,
//! Powder Technol. 65, 257): two granules approaching through a binder layer of thickness h lose
//! velocity to viscous squeeze flow down to the asperity height h_a, rebound with the dry e,
//! and lose again separating:
//!   e_wet = e_dry (1 - St*/St),  St = 8 rho a u0 / (9 mu) = 4 rho d u0 / (9 mu),
//!   St* = (1 + 1/e_dry) ln(h / h_a)   (St <= St*: the pair sticks, e_wet <= 0),
//! rho the granules' envelope density, d their diameter, mu the binder viscosity, u0 the
//! collision velocity: the mean relative speed of two granules at the last flow's Theta,
//! 4 sqrt(Theta / pi) (Maxwellian); h the liquid spread over the granule's surface,
//! h = (L/S / (1 + L/S)) rho d / (6 rho_l) (all the binder on the surface: the upper bound; with
//! pores holding part of it h is smaller). h <= h_a: no layer, e_dry. Kinetic theory needs
//! e > 0 (and is tested down to e ~ 0.46): e = f + w ln(1 + exp((e_wet - f) / w)), w = f/10, a
//! smooth floor f (e >= f; e = e_wet to w e^-(e_wet - f)/w above it; at most e_dry), with St and St* in
//! beta0_by_flow.csv: where it acts, the pairs stick, and the flow of sticking granules is
//! beyond kinetic theory.
struct StokesWetting {
  bool on = false;
  double viscosity = 1e-3;   //!< mu [Pa s]
  double asperity = 1e-6;    //!< h_a [m]
  double floor = 0.3;        //!< f [-]
  double liquid_density = 1000.0;  //!< rho_l [kg/m3]
};
struct StokesRestitution {
  double e = 0, e_wet = 0, stokes = 0, critical = 0;  //!< e used, e_wet before the floor, St, St*
};
[[nodiscard]] StokesRestitution stokes_restitution(const StokesWetting& w, double e_dry, double diameter, double density, double liquid_solid,
                                                   double theta);

struct ProcessSpec {
  std::vector<StageSpec> stages;
  double flow_tolerance = 0.1;
  double output_interval = 5.0;  //!< [s]
  bool d50 = false;              //!< the flow's diameter: d50 (else Sauter d32)
  bool warm_start = true;
  double warm_windows = 0.5;     //!< a warm-started flow's steady and average windows, as a fraction of the case's
  bool extrapolate = true;       //!< beta0 between flows: carried along the growth (else held)
  WettingColumn restitution, specularity;
  StokesWetting stokes;          //!< [process.wetting.stokes]: the restitution from the Stokes number instead of a column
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
