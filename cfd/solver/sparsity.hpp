#pragma once
//! \file cfd/solver/sparsity.hpp
//! Sparse matrices rebuilt every time step on the same pattern: the first build sorts the
//! triplets (Eigen's setFromTriplets) and records where each triplet lands; later builds with
//! the same triplet positions (checked, entry by entry) only zero the values and add each
//! triplet into its slot - no sorting. A different pattern is simply built afresh. Or
//! streamed (begin / add / finish, below): the terms go straight into their slots.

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
    rebuilt_ = false;
    if (a_.rows() == n && t.size() == at_.size()) {
      // one pass: check each triplet's position against the recorded one and add it in
      double* v = a_.valuePtr();
      std::fill(v, v + a_.nonZeros(), 0.0);
      std::size_t k = 0;
      for (; k < t.size(); ++k) {
        const Slot& s = at_[k];
        if (t[k].row() != s.row || t[k].col() != s.col) break;
        v[s.slot] += t[k].value();
      }
      if (k == t.size()) return a_;
    }
    rebuilt_ = true;
    a_.resize(n, n);
    a_.setFromTriplets(t.begin(), t.end());
    a_.makeCompressed();
    at_.resize(t.size());
    const int* outer = a_.outerIndexPtr();
    const int* inner = a_.innerIndexPtr();
    for (std::size_t k = 0; k < t.size(); ++k) {
      const int* b = inner + outer[t[k].row()];
      const int* e = inner + outer[t[k].row() + 1];
      at_[k] = {t[k].row(), t[k].col(), static_cast<int>(std::lower_bound(b, e, t[k].col()) - inner)};
    }
    return a_;
  }
  //! Streaming build, without a triplet buffer: terms(*this) calls add(row, col, value) for
  //! each term, in a fixed order. While the terms' positions repeat those of the cached
  //! pattern, each value goes straight into its slot; when they do not (or there is no pattern
  //! yet), terms is called once more with the cache recording triplets, and the new pattern is
  //! built from them. terms must therefore start from scratch on every call (its other outputs
  //! too). Returns the matrix.
  template <class Terms> const Matrix& assemble(Eigen::Index n, Terms&& terms) {
    do {
      begin(n);
      terms(*this);
    } while (!finish());
    return a_;
  }
  //! The steps of assemble(): begin(n), add() each term, then finish(), false when the terms
  //! departed from the cached pattern (assemble again; the cache now records).
  void begin(Eigen::Index n) {
    n_ = n;
    k_ = 0;
    streaming_ = a_.rows() == n && !at_.empty();
    departed_ = false;
    t_.clear();
    if (streaming_) std::fill(a_.valuePtr(), a_.valuePtr() + a_.nonZeros(), 0.0);
  }
  void add(int row, int col, double v) {
    if (!streaming_) {
      t_.emplace_back(row, col, v);
      return;
    }
    if (k_ < at_.size() && at_[k_].row == row && at_[k_].col == col) {
      a_.valuePtr()[at_[k_].slot] += v;
      ++k_;
    } else {
      departed_ = true;
    }
  }
  bool finish() {
    if (streaming_) {
      rebuilt_ = false;
      if (!departed_ && k_ == at_.size()) return true;
      at_.clear();  // the next begin() records
      return false;
    }
    build(t_, n_);
    Triplets().swap(t_);  // the pattern is recorded: the triplet buffer (16 B a term, a quarter of a step's memory) is given back
    return true;
  }

  //! The matrix of the last build.
  [[nodiscard]] const Matrix& matrix() const { return a_; }
  //! Whether the last build had a new pattern (sorted afresh).
  [[nodiscard]] bool rebuilt() const { return rebuilt_; }

 private:
  struct Slot {
    int row, col, slot;  // a triplet's position and where it lands in the value array
  };
  Matrix a_;
  std::vector<Slot> at_;
  Triplets t_;
  bool rebuilt_ = false;
  // streaming
  Eigen::Index n_ = 0;
  std::size_t k_ = 0;
  bool streaming_ = false, departed_ = false;
};

}  // namespace hsgsim::cfd
