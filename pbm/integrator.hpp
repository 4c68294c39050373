#pragma once
//! \file pbm/integrator.hpp
//! RAII wrapper of SUNDIALS CVODE for an OdeProblem: BDF, Newton iteration with a
//! left-preconditioned GMRES linear solver (the problem's preconditioner), vector
//! absolute tolerances, y >= 0 constraints. It owns the SUNContext, vectors, linear solver
//! and CVODE memory. Its extern "C" callbacks never let an exception escape: an exception
//! in the problem is stored, CVODE is told the failure is unrecoverable (-1), and advance()
//! rethrows it as SolverError; a non-finite right-hand side is recoverable (1: CVODE cuts
//! the step). Call order after SUNDIALS' cvRoberts example.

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
  double max_step = 0.0;      //!< 0: no limit [s]
  bool nonnegative = false;   //!< CVODE inequality constraints y >= 0 (OdeProblem::nonnegative)
  //! GMRES tolerance factor (CVodeSetEpsLin; CVODE's default 0.05). The linear residual is
  //! the only thing that moves a linear invariant (mass, number) in an inexact Newton
  //! step, so a small factor keeps the invariants to near round-off.
  double eps_lin = 0.0;
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, lin_rhs_evals = 0, lin_iters = 0, prec_setups = 0, prec_solves = 0;
  long err_test_fails = 0, nonlin_conv_fails = 0, lin_conv_fails = 0;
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
  //! breakpoints. Throws SolverError with CVODE's flag name and message on failure; then
  //! time() and state() hold the last successfully reached state.
  void advance(double tout);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] std::span<const double> state() const;
  [[nodiscard]] IntegratorStats stats() const;

  struct Impl;  // CVODE objects and callbacks (integrator.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  double t_;
};

}  // namespace hsgsim::pbm
