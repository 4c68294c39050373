#pragma once
//! \file cfd/solver/twofluid2d.hpp
//! The transient two-fluid (gas + solids) solver on a structured 2D grid, Cartesian or
//! axisymmetric (r, z) with swirl (issue 4). Staggered: the in-plane velocities u, v of each
//! phase at the x- and y-faces, alpha_s, Theta, the swirl w of each phase and the shared gas
//! pressure p at the cells. One time step (first order, segregated, non-iterative), one stage a
//! file (cfd/solver/twofluid2d_<stage>.cpp, declared in the private twofluid2d_stages.hpp;
//! this list is their table of contents):
//!
//!  1. alpha_s (twofluid2d_alpha.cpp): finite-volume update with the solids face fluxes of the last step,
//!     F_s = alpha~_f u_s A (alpha~_f the van Leer MUSCL upwind value, times the packing
//!     mobility below), explicit, or with the solids pressure implicit (the fluxes' change
//!     with the new alpha, one symmetric solve, flux-limited to the bounds).
//!     Conservative: a closed domain keeps the solids volume to round-off.
//!  2. closures (twofluid2d_closures.cpp) at (alpha_s, Theta, shear) of the cells (cfd::Closures,
//!     the same as the 1D scenes), the drag, and the wall viscosities of each wall face.
//!  3. swirl (twofluid2d_swirl.cpp): both phases in one sparse solve, angular momentum form (so the Coriolis term is
//!     exact), implicit viscous (cfd::swirl_faces), implicit drag, implicit upwind convection;
//!     the torque of each side and the slip of a torque-fitted wall.
//!  4. in-plane momentum predictor (twofluid2d_momentum.cpp) of each phase (cfd::assemble_momentum: full stress tensor,
//!     hoop stress, centrifugal term from the new swirl), implicit viscous and own drag,
//!     explicit convection, the solids pressure gradient and the gas pressure of the last step.
//!  5. pressure correction (twofluid2d_pressure.cpp) from the mixture volume balance, sum over faces of
//!     (F_s + F_g) = 0, with partial elimination of the drag (the 2 x 2 face systems of
//!     Spalding's PEA give each phase's response to the pressure correction), the mixture
//!     flux's solids face fraction upwind of the last step's solids velocity (so the matrix
//!     needs only the predictor's diagonals: built and factorised beside its solve); one
//!     symmetric sparse solve; velocities and fluxes corrected.
//!  6. Theta (twofluid2d_energy.cpp), after the strain rates: transport (implicit, upwind convection, conduction, production by the kinetic
//!     and collisional stresses, -p div u, collisional dissipation and the drag's -3 K Theta,
//!     Johnson-Jackson wall flux) as an M-matrix with a positive right side, so Theta > 0
//!     always; or local equilibrium (algebraic). With a conductivity that has it (garzo-dufty),
//!     the density-gradient heat flux q_mu = -mu_kappa grad(alpha) (thesis Eq. 7.8) as
//!     -c grad(ln(alpha + alpha_floor)), c = rho_s d Theta^(3/2) M at the cells (mu_kappa alpha),
//!     c_f the mean of the two cells as kappa_f, explicit in alpha and Theta; a cell's net
//!     inflow S enters the right side where S > 0 and the diagonal as -S / Theta_old where
//!     S < 0 (Patankar's linearisation), so the M-matrix property and Theta > 0 are kept.
//!  7. checks (twofluid2d_checks.cpp): Theta > 0 and finite, w_s, p and the fluxes finite
//!     (else TwoFluidFailure), and the step's report.
//!
//! Time: backward Euler for the implicit parts, or (bdf2) variable-step BDF2 for the inertia of
//! the momentum equations.
//! Time step: adaptive, the smallest of the convective limit (cfl V / sum of outgoing u A),
//! the solids-pressure (acoustic) limit dx / c with c^2 = (dp_s/dalpha)/rho_s (where the solids
//! pressure is implicit: of its kinetic part only), positivity and the packing bound below, growth at most dt_growth per
//! step, and dt_max.
//!
//! Packing: alpha_s < alpha_max everywhere, always, by a smooth mobility m(alpha_down) of the
//! flux into a cell (1 below alpha_max - packing_band, falling as a C1 ramp to 0 at
//! alpha_max) and the step limit dt <= 0.9 (alpha_max - alpha) / (d alpha/dt) in every filling
//! cell; cells in the band are counted and reported (StepReport::packing_cells).
//! Dilute cells: the closures, inertia and energy coefficients see alpha_s + alpha_floor
//! (default 1e-6, documented shift; alpha_s itself is not changed).
//!
//! Walls per side (cfd::Side): no-slip, free-slip or Johnson-Jackson for the solids (per face,
//! the JJ slip law in series with the half cell, mu_w = mu / (1 + mu / (c d/2)), for the swirl
//! and, at the corners, for the in-plane tangential velocity), gas no-slip or free-slip; a
//! wall may rotate about the axis (w = Omega r) or move out of plane (Cartesian); the axis
//! (r = 0) has no faces; an open side (the top) has gas pressure 0 outside and lets gas through
//! but no solids (a lid for the solids, free slip for both).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cfd/mesh/grid2d.hpp"
#include "cfd/models/closures.hpp"
#include "cfd/models/wall/wall.hpp"
#include "cfd/solver/linear.hpp"

namespace hsgsim::cfd {

namespace detail {
struct TwoFluidCache;  // cfd/solver/twofluid2d_stages.hpp
}

enum class BoundaryKind { wall, axis, open };
enum class PressureSolver { direct, multigrid };

//! The in-plane velocity at the centre of cell (i, j) from the staggered face arrays (u at
//! the x-faces, index j (nx + 1) + i; v at the y-faces, index j nx + i): the means of the
//! cell's two faces.
[[nodiscard]] inline std::array<double, 2> cell_velocity(const Grid2D& g, const std::vector<double>& u, const std::vector<double>& v, int i,
                                                         int j) {
  const auto xu = static_cast<std::size_t>(j * (g.nx() + 1) + i), yv = static_cast<std::size_t>(j * g.nx() + i);
  return {0.5 * (u[xu] + u[xu + 1]), 0.5 * (v[yv] + v[yv + static_cast<std::size_t>(g.nx())])};
}

struct Boundary2D {
  BoundaryKind kind = BoundaryKind::wall;
  //! no-slip, free-slip, johnson-jackson, or torque-fitted (a moving wall only: no slip to
  //! (1 - s) times its speed, s driven so that its torque on the flow approaches
  //! solids.measured_torque [N m; Cartesian: N])
  Wall solids;
  bool gas_free_slip = false;  //!< gas: free slip, else no slip
  double angular_speed = 0.0;  //!< axisymmetric: rotation about the axis, w = Omega r [rad/s]
  double speed = 0.0;          //!< Cartesian: out-of-plane wall velocity [m/s]
};

struct TwoFluidSpec {
  const Grid2D* grid = nullptr;
  const Closures* closures = nullptr;
  Gas gas;
  std::array<Boundary2D, 4> boundary;  //!< Side order: west, east, south, north
  double gravity = 0.0;        //!< acceleration along -y [m/s^2]
  double cfl = 0.4;            //!< convective limit, <= 0.5 (bounded transport)
  double acoustic_cfl = 0.5;   //!< solids-pressure limit (explicit solids pressure)
  //! implicit solids pressure: the factor on the limit of the kinetic pressure's wave (Theta's
  //! share of the pressure is lagged a step), dt <= f (tau + sqrt(tau^2 + (2 h / (pi c))^2)),
  //! c^2 = (dp_kinetic/dalpha) / rho_s, tau = nu / c^2, nu = (4/3 mu_kt + lambda) / (rho_s alpha):
  //! 0.64 h / c without viscosity (measured stable to h / c and not at 1.5 h / c in a near-elastic
  //! granular gas with cells of 10 d, where the explicit scheme needs 0.5 h / c), 2 nu / c^2 where
  //! the viscosity damps the grid-scale wave (fine cells, dense beds)
  double kinetic_acoustic_cfl = 1.0;
  double dt_initial = 1e-5, dt_max = 1e-3, dt_min = 1e-10;  //!< [s]
  double dt_growth = 1.2;      //!< largest ratio of successive steps
  double alpha_floor = 1e-6;   //!< [-]
  double packing_band = 0.01;  //!< mobility ramp width below alpha_max [-]
  //! BDF2 (variable step) for the inertia of the swirl and the in-plane momentum; alpha
  //! (explicit) and Theta (backward Euler, so that Theta > 0 stays guaranteed) stay first order.
  bool bdf2 = false;
  //! The first guess of the swirl's and the in-plane momentum's solves: the last two steps'
  //! values extrapolated linearly in time, x^n + (dt / dt_prev) (x^n - x^{n-1}), rather than
  //! x^n; each solve takes that or x^n, whichever has the smaller residual (one product with the
  //! matrix more: near a steady state the last two steps differ mostly by their solves' own
  //! error, which extrapolating would carry on). The same answers to the solvers' tolerance
  //! from a guess an order of dt closer in a transient, so fewer BiCGSTAB iterations
  //! (docs/cfd.md); it keeps the last step's fields in the state (prev_*, which the checkpoint
  //! carries). false: x^n (kept for comparison).
  bool extrapolate_guess = true;
  //! The pressure correction's linear solver: direct (cfd::SparseLdlt, METIS-ordered, symbolic part once) or
  //! multigrid (hypre's PFMG-preconditioned CG, cfd/solver/struct_poisson.hpp; needs a build
  //! with hypre), to a relative residual of pressure_tolerance.
  PressureSolver pressure_solver = PressureSolver::direct;
  double pressure_tolerance = 1e-10;
  //! The swirl, in-plane momentum and granular-energy systems: ilu (BiCGSTAB + ILU(0)) or amg
  //! (BiCGSTAB + hypre's BoomerAMG, cfd/solver/amg.hpp; needs a build with hypre), each with
  //! the sparse LU as the counted fallback.
  LinearSolver::Method velocity_solver = LinearSolver::Method::ilu;
  //! Their relative residual |b - A x| / |b| (Theta's where it retries: 1e-4 of it).
  double linear_tolerance = 1e-6;
  //! The solids pressure in the alpha update: explicit (the step limited by the solids-pressure
  //! wave, dt <= acoustic_cfl h / c), or implicit (the flux that moves alpha carries the
  //! change of the solids-pressure force that the change of alpha makes, linearised, one
  //! symmetric solve a step, flux-limited so that alpha stays in [0, alpha_max); the step
  //! limited by the kinetic part's wave only, kinetic_acoustic_cfl h / c_kin, not by the
  //! frictional pressure's, which diverges at packing; the same steady states;
  //! twofluid2d_alpha.cpp).
  bool implicit_solids_pressure = false;
  //! torque-fitted wall: ds/dt = (T - T_measured) sign(T_measured) / (|T_measured| slip_response),
  //! backward Euler in the wall's share of T (which falls as 1 - s), s in [0, 0.999]
  //! (where it stops at a bound the measured torque is out of reach: StepReport::slip_saturated)
  double slip_response = 0.05;  //!< [s]
  //! Threads of a step: 0 as many as OpenMP allows (OMP_NUM_THREADS; the cores), 1 one; more
  //! than 2 count as 2. A step has work for two: stages 3-5's pieces as a task graph (the
  //! swirl's solve, each phase's momentum assembly and solve, the pressure matrix and its
  //! factorisation; hypre's calls stay on the calling thread) and the closures' cell loop.
  //! Each piece writes its own arrays and the work is the same as in turn, so the answers do
  //! not depend on the threads, bit for bit (tested).
  int threads = 0;

  //! Throws std::invalid_argument naming the quantity, its value and the allowed range.
  void validate() const;
};

//! Everything a restart needs (the checkpoint is this struct).
struct TwoFluidState {
  double time = 0.0;    //!< [s]
  long step = 0;
  double dt = 0.0;      //!< the last step [s] (0 before the first)
  double slip = 0.0;    //!< slip fraction s of a torque-fitted wall
  std::vector<double> alpha, theta, ws, wg, p, shear;  //!< per cell; shear rate [1/s] for the closures
  std::vector<double> us, ug;  //!< x-faces, (nx + 1) ny, index j (nx + 1) + i [m/s]
  std::vector<double> vs, vg;  //!< y-faces, nx (ny + 1), index j nx + i [m/s]
  //! Volumetric phase fluxes [m^3/s], x-faces then y-faces, for the next alpha update.
  std::vector<double> flux_s, flux_g;
  //! The values one step back, for BDF2 and the extrapolated first guesses (empty before the
  //! second step, or with neither).
  std::vector<double> prev_alpha, prev_ws, prev_wg, prev_us, prev_ug, prev_vs, prev_vg;
};

//! One step's figures.
struct StepReport {
  double dt = 0.0, time = 0.0;
  std::array<double, 4> torque{};  //!< torque of each side on the flow, solids + gas [N m] (Cartesian: force [N])
  std::array<double, 4> torque_solids{};
  double solids_volume = 0.0;      //!< [m^3]
  double mean_alpha = 0.0;         //!< solids volume / domain volume
  double mean_theta = 0.0;         //!< solids-volume-weighted [m^2/s^2]
  double kinetic_energy = 0.0;     //!< solids, [J]
  double max_alpha = 0.0;
  int packing_cells = 0;           //!< cells in the mobility band
  double slip = 0.0;               //!< torque-fitted wall: s after the step
  bool slip_saturated = false;     //!< s held at 0 or 0.999
  int direct_solves = 0;           //!< linear solves where BiCGSTAB + ILU(0) failed and a sparse LU took over
  int amg_fallbacks = 0;           //!< velocity_solver = amg: solves where AMG failed and ILU-BiCGSTAB took over
  int linear_iterations = 0;       //!< BiCGSTAB iterations of the step's solves (swirl, momentum of both phases, Theta)
  int pressure_iterations = 0;     //!< multigrid-CG iterations of the pressure correction (0: direct)
  int alpha_iterations = 0;        //!< implicit solids pressure: multigrid-CG iterations of its solve (0: direct)
  int limited_faces = 0;           //!< implicit solids pressure: faces whose correction flux the bounds limited
  std::string limit;               //!< what limited dt: cfl, cfl_gas, acoustic, acoustic_kinetic, packing, positivity, growth, dt_max
};

//! A step that failed (non-finite field, or dt below dt_min): the cell, field and time
//! (CLI exit code 3); the state before the step stays valid.
class TwoFluidFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TwoFluid2D {
 public:
  //! Validates the spec and the state's sizes and ranges (std::invalid_argument).
  TwoFluid2D(const TwoFluidSpec& spec, TwoFluidState initial);
  //! A copy has the spec and state, and its own (empty) work arrays.
  TwoFluid2D(const TwoFluid2D& o);
  TwoFluid2D& operator=(const TwoFluid2D& o);
  TwoFluid2D(TwoFluid2D&&) noexcept;
  TwoFluid2D& operator=(TwoFluid2D&&) noexcept;
  ~TwoFluid2D();

  //! Advances one adaptive step, at most to t_stop; throws TwoFluidFailure (state unchanged).
  StepReport step(double t_stop);
  [[nodiscard]] const TwoFluidState& state() const { return s_; }
  [[nodiscard]] const TwoFluidSpec& spec() const { return spec_; }
  //! The report of the current state (torques of the last step).
  [[nodiscard]] const StepReport& last() const { return last_; }
  //! The threads a step runs on: 1 or 2 (TwoFluidSpec::threads; 1 in a build without OpenMP).
  [[nodiscard]] int threads() const;

  //! Face values (x-faces then y-faces, as TwoFluidState::flux_s) in the face order of
  //! Grid2D::flow_field() (the axis faces left out).
  [[nodiscard]] static std::vector<double> in_flow_field_order(const Grid2D& g, const std::vector<double>& faces);

  //! A state at rest: alpha per cell, Theta uniform, gas pressure hydrostatic (gravity).
  [[nodiscard]] static TwoFluidState at_rest(const TwoFluidSpec& spec, std::vector<double> alpha, double theta);

 private:
  void advance(double dt, TwoFluidState& next, StepReport& rep) const;
  //! The step, what limits it, and the cell where (-1 for a global limit).
  double choose_step(double t_stop, std::string& limit, int& cell) const;
  TwoFluidSpec spec_;
  TwoFluidState s_;
  StepReport last_;
  std::unique_ptr<detail::TwoFluidCache> cache_;  // patterns, symbolic factorisations and work arrays reused from step to step
};

}  // namespace hsgsim::cfd
