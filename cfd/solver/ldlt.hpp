#pragma once
//! \file cfd/solver/ldlt.hpp
//! The sparse LDL^T factorisation of a symmetric matrix factorised every time step on one
//! pattern (the pressure correction, the implicit solids pressure): METIS' nested-dissection
//! ordering (through Eigen's MetisOrdering), then the up-looking algorithm (row k of L is a
//! sparse triangular solve with the rows above it, in the order of the elimination tree; Davis,
//! "Direct Methods for Sparse Linear Systems", SIAM 2006, ch. 4).
//!
//! Eigen's SimplicialLDLT does the same, and this class replaces it only for speed (measured,
//! docs/cfd.md): everything that depends on the pattern alone is computed once by analyse() -
//! the ordering, the elimination tree, each row's pattern in topological order, where each entry
//! of L goes, and where each entry of the ordered matrix comes from in the caller's value array
//! - so that factorize() is the numerical loop alone (Eigen recomputes the row patterns and
//! permutes the matrix at every factorisation), and it multiplies by 1 / D where Eigen divides.

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace hsgsim::cfd {

class SparseLdlt {
 public:
  //! The pattern of A (square, compressed, at least one row, its pattern symmetric: row- and
  //! column-major arrays then agree). The values must be symmetric too: the factorisation reads
  //! the upper triangle of the ordered matrix, which in A's own numbering is entries of both.
  void analyse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A);
  //! Whether analyse() saw A's pattern (the same sizes and index arrays).
  [[nodiscard]] bool analysed(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) const;
  //! Factorises the matrix of the analysed pattern with A's values. False when a pivot is zero
  //! or not finite (the factors are then unusable).
  bool factorize(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A);
  //! x = A^{-1} b with the last factorisation (x may be b; b of the analysed size, or
  //! std::invalid_argument). Not for two threads at once: it works in the object's own vector.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  //! The entries of L below its diagonal (the fill: its memory and work).
  [[nodiscard]] std::size_t fill() const { return li_.size(); }

 private:
  int n_ = 0;
  std::vector<int> outer_, inner_;  // the analysed pattern (for analysed())
  std::vector<int> perm_;           // the ordered position of each unknown
  // the ordered matrix's upper triangle by columns: column k's entries (row <= k) from
  // col_begin_[k] to col_begin_[k + 1]: their rows and their places in the caller's values
  std::vector<int> col_begin_, col_row_, col_src_;
  // each row k of L: the columns i of its entries in topological order (row_begin_[k] ..
  // row_begin_[k + 1]) and where each goes in L's column arrays
  std::vector<int> row_begin_, row_col_, row_slot_;
  std::vector<int> lp_, li_;                 // L by columns, without its unit diagonal
  std::vector<double> lx_, inv_d_;           // L's values, 1 / D
  mutable std::vector<double> y_;            // factorize's work row, solve's ordered vector
};

}  // namespace hsgsim::cfd
