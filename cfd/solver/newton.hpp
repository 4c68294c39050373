#pragma once
//! \file cfd/solver/newton.hpp
//! Newton for F(x) = 0 with a sparse Jacobian (Eigen SparseLU) and a backtracking (Armijo)
//! line search on ||F||_2. It stops early when ||F|| stagnates, so that a caller's
//! continuation (cfd/scenes/couette.cpp) can take a smaller step instead. The problem
//! supplies the residual and the Jacobian (analytic or coloured finite differences).
//! (Pseudo-transient continuation was tried for the dense Couette profile and diverged;
//! natural-parameter continuation in the caller works.)

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace hsgsim::cfd {

struct NewtonOptions {
  double tolerance = 1e-9;    //!< converged when ||F||_inf <= tolerance (F is scaled to O(1))
  int max_iterations = 60;    //!< per solve (it stops earlier when it stagnates)
  double min_step = 1e-8;     //!< smallest line-search fraction before giving up
  //! Asked before every iteration: true ends the solve (NewtonResult::stopped), e.g. on
  //! Ctrl-C or a wall-clock limit; empty: never.
  std::function<bool()> stop;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  int residual_evaluations = 0;
  double residual = 0.0;      //!< ||F||_inf at the end
  bool stopped = false;       //!< NewtonOptions::stop asked it to end
  std::string message;        //!< why it stopped
  Eigen::Index worst = -1;    //!< index of the largest |F| component at the end
};

class NewtonProblem {
 public:
  virtual ~NewtonProblem() = default;
  //! F(x); returns false if x is outside the domain (the line search then shortens the step).
  virtual bool residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) = 0;
  //! Called at x before each Newton iteration: a problem may fix its residual scales here,
  //! so that F is one fixed function during the iteration's Jacobian and line search.
  virtual void begin_iteration(const Eigen::VectorXd& /*x*/) {}
  //! dF/dx at x, with F = F(x) already evaluated. Rows listed in `dense` (row index ->
  //! the full row) are left empty in J: the solver keeps them out of the sparse LU (a dense
  //! row, such as an integral constraint, fills the whole factorisation) and applies them
  //! by the Sherman-Morrison-Woodbury formula.
  virtual void jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& F, Eigen::SparseMatrix<double>& J,
                        std::vector<std::pair<Eigen::Index, Eigen::VectorXd>>& dense) = 0;
};

//! Solves in place from the initial guess x.
NewtonResult newton_solve(NewtonProblem& p, Eigen::VectorXd& x, const NewtonOptions& o = {});

}  // namespace hsgsim::cfd
