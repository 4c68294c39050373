#pragma once
//! \file pipeline/run/cfd_case.hpp
//! Maps a validated case onto the cfd structs (SI), with located errors: material, gas, the
//! model choice and the scene's spec.
#include <memory>
#include <string>
#include <vector>

#include "cfd/models/closures.hpp"
#include "cfd/scenes/couette.hpp"
#include "cfd/scenes/inclined_plane.hpp"
#include "cfd/scenes/disc_impeller.hpp"
#include "cfd/scenes/transient.hpp"
#include "cfd/scenes/uniform.hpp"
#include "pipeline/case/case.hpp"

namespace hsgsim::pipeline {

struct CfdSetup {
  std::string scene;
  cfd::Material material;
  cfd::Gas gas;
  cfd::ModelChoice models;
  cfd::CouetteSpec couette;
  cfd::CoolingSpec cooling;
  cfd::ShearSpec shear;
  cfd::InclinedPlaneSpec incline;
  //! The transient scenes (disc_impeller; couette with model = "transient")
  bool transient = false;
  cfd::DiscImpellerSpec disc;
  cfd::TransientControl control;
  double cfl = 0.4, dt_max = 1e-3, dt_initial = 1e-5, dt_min = 1e-10, theta0 = 1e-4;  //!< [-], [s], [s], [s], [m2/s2]
  long checkpoint_every = 2000;
  bool bdf2 = false;
  cfd::PressureSolver pressure_solver = cfd::PressureSolver::direct;
  double pressure_tolerance = 1e-10;
  double linear_tolerance = 1e-6;  //!< the velocity and Theta systems' relative residual
  cfd::LinearSolver::Method velocity_solver = cfd::LinearSolver::Method::ilu;
  //! "auto" (the default of both): the multigrid pressure and the block PFMG from kAutoCells
  //! cells on (with hypre), the direct pressure and ILU below (resolve_solvers)
  bool pressure_solver_auto = false, velocity_solver_auto = false;
  static constexpr int kAutoCells = 8192;
  bool implicit_solids_pressure = false;  //!< cfd.transient.solids_pressure = "implicit"
  double snapshot_interval = 0.05;  //!< [s]
  int cells_z = 2;                  //!< couette transient: cells along the axis
  double psi = 1.0, mean_mass = 0.0;  //!< cfd.beta0.efficiency, cfd.beta0.mean_mass (0: one particle)
  bool shear_floor_default = true;  //!< cfd.friction.shear_floor not given: 1 % of the scene's shear rate
  std::unique_ptr<cfd::Closures> closures;  //!< built and validated
};

//! The solvers of a transient scene of `cells` cells: the set ones, or for "auto" the measured
//! cheaper pair (docs/cfd.md): multigrid + pfmg from CfdSetup::kAutoCells cells in a build with
//! hypre, direct + ilu otherwise.
void resolve_solvers(const CfdSetup& s, int cells, cfd::PressureSolver& pressure, cfd::LinearSolver::Method& velocity);

//! Reads and checks everything the scene needs; the physics modules' own range checks
//! come back as InputError naming the case file. Before any work it also checks what the
//! keys derive (the particle mass, beta0, the closures' stresses, dissipation and drag at the
//! scene's reference state, the domain's volume): a finite-but-absurd value that makes one
//! of them non-finite (material.diameter = "1e300 m") is an InputError at the key that causes
//! it, with what is allowed.
[[nodiscard]] CfdSetup cfd_setup(const Case& c);

//! The scenes of the name table (cfd_case.cpp), in its order: cfd.scene's choices.
[[nodiscard]] std::vector<std::string> scene_names();

//! The keys that define the flow a transient run computes, for checking a restart: the
//! material (but material.liquid_density and material.porosity, which only the population
//! balance reads), the gas, models, friction, walls and mesh, the scene and its own table,
//! and cfd.transient's cfl, dt_max, dt_initial, dt_min, scheme, theta0, steady_window and
//! steady_tolerance. Not compared (a restart may change them): cfd.transient.end,
//! sample_interval, snapshot_interval, checkpoint_every, stop and average_window (when
//! the run stops, what it records and averages, not the flow), cfd.beta0 (a field derived
//! from the flow at the end), cfd.solver and cfd.time (other solvers), the tables of the other
//! scenes, and everything outside material and cfd (compartments, pbm, outputs).
[[nodiscard]] bool physics_key(const std::string& path, const std::string& scene);

//! The physics keys (physics_key) whose values differ between the case a checkpoint was
//! written by and the case now: "key: <checkpoint value> in the checkpoint, <value> in the
//! case" each, values as written (a key not given: its default). Numbers are compared in SI
//! to 1e-12 relative, so "120 rpm" and "12.566370614359172 1/s" are the same speed.
[[nodiscard]] std::vector<std::string> physics_differences(const Case& checkpoint_case, const Case& now, const std::string& scene);

}  // namespace hsgsim::pipeline
