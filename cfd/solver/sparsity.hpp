#pragma once
//! \file cfd/solver/sparsity.hpp
//! Sparse matrices rebuilt every time step on the same pattern: the first build sorts the
//! triplets (Eigen's setFromTriplets) and records where each triplet lands; later builds with
//! the same triplet positions (checked, entry by entry) only zero the values and add each
//! triplet into its slot - no sorting. A different pattern is simply built afresh. The cache
//! also lends a triplet buffer (triplets()) that keeps its capacity from step to step.

#include <algorithm>
#include <vector>

#include <Eigen/SparseCore>

namespace hsgsim::cfd {

class SparsityCache {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  using Triplets = std::vector<Eigen::Triplet<double>>;

  //! The matrix of the triplets (duplicates summed), n x n, compressed.
  const Matrix& build(const Triplets& t, Eigen::Index n) {
    rebuilt_ = !same_pattern(t, n);
    if (rebuilt_) {
      a_.resize(n, n);
      a_.setFromTriplets(t.begin(), t.end());
      a_.makeCompressed();
      rows_.resize(t.size());
      cols_.resize(t.size());
      slot_.resize(t.size());
      const int* outer = a_.outerIndexPtr();
      const int* inner = a_.innerIndexPtr();
      for (std::size_t k = 0; k < t.size(); ++k) {
        rows_[k] = t[k].row();
        cols_[k] = t[k].col();
        const int* b = inner + outer[t[k].row()];
        const int* e = inner + outer[t[k].row() + 1];
        slot_[k] = static_cast<int>(std::lower_bound(b, e, t[k].col()) - inner);
      }
      return a_;
    }
    double* v = a_.valuePtr();
    std::fill(v, v + a_.nonZeros(), 0.0);
    for (std::size_t k = 0; k < t.size(); ++k) v[slot_[k]] += t[k].value();
    return a_;
  }
  //! The matrix of the last build.
  [[nodiscard]] const Matrix& matrix() const { return a_; }
  //! Whether the last build had a new pattern (sorted afresh).
  [[nodiscard]] bool rebuilt() const { return rebuilt_; }
  //! An empty triplet buffer (its capacity kept between calls) to fill and pass to build().
  Triplets& triplets() {
    t_.clear();
    return t_;
  }

 private:
  [[nodiscard]] bool same_pattern(const std::vector<Eigen::Triplet<double>>& t, Eigen::Index n) const {
    if (a_.rows() != n || t.size() != rows_.size()) return false;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k].row() != rows_[k] || t[k].col() != cols_[k]) return false;
    return true;
  }
  Matrix a_;
  std::vector<int> rows_, cols_, slot_;
  Triplets t_;
  bool rebuilt_ = false;
};

}  // namespace hsgsim::cfd
