#pragma once
//! \file pbm/integrator.hpp
//! RAII wrapper of SUNDIALS CVODE for an OdeProblem: BDF, Newton iteration with a
//! left-preconditioned GMRES linear solver (the problem's preconditioner), vector
//! absolute tolerances, positivity (a projection after every step, or CVODE's inequality
//! constraints). It owns the SUNContext, vectors, linear solver and CVODE memory.
//!
//! It takes one internal step at a time (CV_ONE_STEP), so that an optional stop() callback
//! is asked between any two of them, with CVODE's stop time at every breakpoint. A state
//! at an output time between two steps is CVODE's interpolant, kept >= 0 by the same
//! projection as the steps.
//!
//! Its extern "C" callbacks never let an exception escape: an exception in the problem is
//! stored, CVODE is told the failure is unrecoverable (-1), and advance() rethrows it as
//! SolverError; a non-finite right-hand side is recoverable (1: CVODE cuts the step). Call order after SUNDIALS' cvRoberts example.

#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pbm/ode_problem.hpp"

namespace hsgsim::pbm {

struct IntegratorOptions {
  double rtol = 1e-6;
  std::vector<double> atol;   //!< per component, size of the problem
  long max_steps = 200000;    //!< internal steps per advance()
  int krylov_dim = 20;        //!< GMRES subspace size
  //! Largest BDF order (CVodeSetMaxOrd). 3, not CVODE's 5: BDF 4 and 5 are stable only in
  //! a narrow wedge around the negative real axis, and the aggregation Jacobian of a fast
  //! kernel has eigenvalues well off it (the distribution travels up the grid), so at order
  //! 5 a stiff sum-kernel run crawled at 1e-9 s steps (10000 steps, 120 s, not finished)
  //! where order 3 takes 900 steps; the default case costs 11 % more right-hand sides.
  int max_order = 3;
  double max_step = 0.0;      //!< 0: no limit [s]
  //! CVODE's inequality constraints y >= 0 (OdeProblem::nonnegative). CVODE meets them by
  //! setting a small violation to +0.1 of its error weight, which moves the invariants.
  bool nonnegative = false;
  //! The positivity projection (CVodeSetProjFn; used when nonnegative is false): after
  //! every step attempt, components that must stay >= 0 and came out below
  //! -undershoot_allowed are set to 0 and the problem's invariants are restored by scaling the positive components
  //! (x_j *= 1 + sum_i lambda_i w_ij): the step's result is >= 0 and keeps number and
  //! mass to round-off; the error test still judges the unprojected step. A correction too
  //! large to be absorbed is a recoverable failure (CVODE retries with a smaller step).
  bool positivity_projection = true;
  //! Per component (empty: 0 for all): how far below 0 the projection lets a component
  //! go before it acts, e.g. its absolute tolerance (an error CVODE accepts anyway);
  //! zeroing every undershoot instead keeps the positive half of the noise of components
  //! near 0 and so biases them upwards.
  std::vector<double> undershoot_allowed;
  //! Per component (empty: 1 for all): the scale of the invariant corrections, of the
  //! linear solver's (x_j += (|x_j| + |b_j|) m_j sum_i lambda_i w_ij) and of the positivity
  //! projection's (x_j += |x_j| m_j sum_i lambda_i w_ij); m_j = 1 / (the mass a unit of
  //! component j carries) corrects a mass invariant by the same fraction everywhere.
  std::vector<double> invariant_metric;
  //! GMRES tolerance factor (CVodeSetEpsLin; CVODE's default 0.05). The linear residual is
  //! the only thing that moves a linear invariant (mass, number) in an inexact Newton
  //! step, so a small factor keeps the invariants to near round-off.
  double eps_lin = 0.0;
  //! Asked before every internal step with the time and state of the last step reached
  //! (the initial state before the first): true ends advance() early there.
  std::function<bool(double, std::span<const double>)> stop;
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, lin_rhs_evals = 0, lin_iters = 0, prec_setups = 0, prec_solves = 0;
  long err_test_fails = 0, nonlin_conv_fails = 0, lin_conv_fails = 0;
  //! Positivity projection: step attempts whose result had a negative component, and the
  //! most negative value it removed (<= 0; 0 when none), its component and time.
  long projections = 0;
  double largest_undershoot = 0.0;
  long undershoot_index = -1;
  double undershoot_time = std::numeric_limits<double>::quiet_NaN();
};

//! A numerical failure of the time integration (CLI exit code 3).
class SolverError : public std::runtime_error {
 public:
  SolverError(const std::string& what, double t) : std::runtime_error(what), t_(t) {}
  [[nodiscard]] double time() const { return t_; }

 private:
  double t_;
};

class CvodeIntegrator {
 public:
  CvodeIntegrator(OdeProblem& problem, double t0, std::span<const double> y0, const IntegratorOptions& opt);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  //! Integrates to tout (> time()), stopping and restarting exactly at the problem's
  //! breakpoints, at most max_steps internal steps. Returns true at tout (time() = tout,
  //! state() the state there); false when the stop callback asked to end (time() and
  //! state(): the last step reached). Throws SolverError with CVODE's flag name and message
  //! on failure; then time() and state() hold the last successfully reached state.
  bool advance(double tout);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] std::span<const double> state() const;
  [[nodiscard]] IntegratorStats stats() const;

  struct Impl;  // CVODE objects and callbacks (integrator.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  double t_;
};

}  // namespace hsgsim::pbm
