#pragma once
//! \file cfd/solver/linear.hpp
//! The sparse linear solves of the transient two-fluid solver (swirl, in-plane momentum,
//! granular energy): BiCGSTAB preconditioned by ILU(0), from the caller's first guess (the
//! two-fluid solver's: the last steps' values, extrapolated), with a sparse LU as the counted
//! fallback.
//!
//! The matrices are rebuilt every time step on the same pattern (cfd::SparsityCache), so a
//! LinearSolver keeps, between calls, everything that depends on the pattern only: the ILU's
//! symbolic part (the diagonal positions and the list of updates of the elimination) and the
//! work vectors. A call with another pattern recomputes it. No allocation on the steady path.

#include <array>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>

#include "cfd/solver/struct_mg.hpp"

namespace hsgsim::cfd {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

//! y = A x for a compressed row-major matrix (y must not alias x).
void spmv(const RowMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd& y);

//! The incomplete LU factorisation with no fill, on the matrix's own (sorted, compressed)
//! pattern: L unit lower, U upper, L U = A on the pattern.
class Ilu0 {
 public:
  //! Factorises A (row-major, compressed, square). False when a pivot is zero or not finite
  //! (or a diagonal entry is missing); the factors are then unusable.
  bool factorize(const RowMatrix& A);
  //! x <- (L U)^{-1} x.
  void solve_in_place(Eigen::VectorXd& x) const;
  //! How many times the symbolic part was computed (a pattern change).
  [[nodiscard]] int analyses() const { return analyses_; }

 private:
  [[nodiscard]] bool same_pattern(const RowMatrix& A) const;
  void analyse(const RowMatrix& A);
  Eigen::Index n_ = -1;
  std::vector<int> outer_, inner_, diag_;
  std::vector<double> val_, inv_diag_;  // the factors (L; U, its diagonal and, scaled by 1 / its diagonal, the rest); 1 / U's diagonal
  // per lower-triangle entry p of the pattern, its updates val[at] -= val[p] val[q]:
  // the pairs (at, q) from upd_[first_[p]] to upd_[first_[p + 1]] (first_ over all nnz)
  std::vector<int> first_;
  std::vector<std::array<int, 2>> upd_;
  int analyses_ = 0;
};

class AmgSolver;

class LinearSolver {
 public:
  LinearSolver();
  ~LinearSolver();
  LinearSolver(LinearSolver&&) noexcept;
  LinearSolver& operator=(LinearSolver&&) noexcept;

  double tolerance = 1e-6;   //!< relative residual |b - A x| / |b|
  int max_iterations = 100;  //!< BiCGSTAB iterations before the LU takes over
  //! ilu: BiCGSTAB + ILU(0) (hand-written, no library); amg: BiCGSTAB + hypre's BoomerAMG
  //! (cfd/solver/amg.hpp); pfmg: BiCGSTAB + a block Gauss-Seidel sweep with one PFMG V-cycle
  //! per structured block (cfd/solver/struct_mg.hpp; needs `blocks`). For amg and pfmg,
  //! ILU-BiCGSTAB and then the LU are the fallbacks.
  enum class Method { ilu, amg, pfmg };
  Method method = Method::ilu;
  //! pfmg: the system's structured blocks, in order (ignored by the other methods).
  std::vector<GridBlock> blocks;

  //! Solves A x = b (A row-major and compressed), x the initial guess on entry. Returns false
  //! only when the direct fallback fails as well (singular or non-finite). `other` (optional, of
  //! x's size): a second first guess; the one with the smaller residual |b - A x| is taken
  //! (one product with A more; used_other() says which).
  bool solve(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, const Eigen::VectorXd* other = nullptr);
  //! Solves A x = b by the sparse LU alone (used_direct() is then true); false when it fails
  //! (singular or non-finite; x unchanged).
  bool solve_direct(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x);
  //! The last solve: BiCGSTAB iterations, and whether the sparse LU was used.
  [[nodiscard]] int iterations() const { return iterations_; }
  [[nodiscard]] bool used_direct() const { return direct_; }
  //! amg, pfmg: whether the last solve's multigrid failed and ILU-BiCGSTAB (or the LU) took
  //! over (counted in StepReport::amg_fallbacks for either).
  [[nodiscard]] bool used_fallback() const { return fallback_; }
  //! Whether the last solve started from `other` (its residual the smaller).
  [[nodiscard]] bool used_other() const { return other_; }
  [[nodiscard]] const Ilu0& preconditioner() const { return ilu_; }

 private:
  bool bicgstab(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool residual);
  void precondition(const RowMatrix& A, Eigen::VectorXd& x);
  Ilu0 ilu_;
  std::unique_ptr<AmgSolver> amg_;
  std::unique_ptr<StructBlockPreconditioner> pfmg_;
  bool use_pfmg_ = false;  // the preconditioner of the running bicgstab
  Eigen::VectorXd r_, r0_, p_, v_, y_, s_, z_, t_, guess_;
  int iterations_ = 0, mg_iterations_ = 0;  // (the latter: a failed pfmg solve's)
  bool direct_ = false, fallback_ = false, other_ = false;
};

}  // namespace hsgsim::cfd
