#include "cfd/solver/ldlt.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>  // (Eigen's MetisSupport reports METIS' errors on std::cerr)
#include <stdexcept>

#include <Eigen/MetisSupport>
#include <fmt/format.h>

namespace hsgsim::cfd {

bool SparseLdlt::analysed(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) const {
  return A.rows() == n_ && A.cols() == n_ && static_cast<std::size_t>(A.nonZeros()) == inner_.size() &&
         std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) && std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
}

void SparseLdlt::analyse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) {
  n_ = static_cast<int>(A.rows());
  const auto un = static_cast<std::size_t>(n_);
  const auto nnz = static_cast<std::size_t>(A.nonZeros());
  outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + n_ + 1);
  inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + nnz);
  // the ordering: METIS' nested dissection of the pattern (Eigen's MetisOrdering gives the
  // inverse permutation)
  {
    const Eigen::SparseMatrix<double> S = A;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    Eigen::MetisOrdering<int> order;
    order(S, inverse);
    perm_.resize(un);
    if (inverse.size() != n_) {  // METIS failed (Eigen leaves the permutation empty): no ordering, as Eigen does
      for (std::size_t i = 0; i < un; ++i) perm_[i] = static_cast<int>(i);
    } else {
      for (std::size_t i = 0; i < un; ++i) perm_[static_cast<std::size_t>(inverse.indices()[static_cast<Eigen::Index>(i)])] = static_cast<int>(i);
    }
  }
  // the ordered upper triangle by columns (a counting sort), each entry's place in A's values
  col_begin_.assign(un + 1, 0);
  for (int r = 0; r < n_; ++r)
    for (int q = outer_[static_cast<std::size_t>(r)]; q < outer_[static_cast<std::size_t>(r) + 1]; ++q) {
      const int pr = perm_[static_cast<std::size_t>(r)], pc = perm_[static_cast<std::size_t>(inner_[static_cast<std::size_t>(q)])];
      if (pr <= pc) ++col_begin_[static_cast<std::size_t>(pc) + 1];
    }
  for (std::size_t k = 0; k < un; ++k) col_begin_[k + 1] += col_begin_[k];
  col_row_.resize(static_cast<std::size_t>(col_begin_[un]));
  col_src_.resize(col_row_.size());
  {
    std::vector<int> next(col_begin_.begin(), col_begin_.end() - 1);
    for (int r = 0; r < n_; ++r)
      for (int q = outer_[static_cast<std::size_t>(r)]; q < outer_[static_cast<std::size_t>(r) + 1]; ++q) {
        const int pr = perm_[static_cast<std::size_t>(r)], pc = perm_[static_cast<std::size_t>(inner_[static_cast<std::size_t>(q)])];
        if (pr > pc) continue;
        const auto at = static_cast<std::size_t>(next[static_cast<std::size_t>(pc)]++);
        col_row_[at] = pr;
        col_src_[at] = q;
      }
  }
  // the elimination tree: the parent of i is the first k > i whose row of L has i
  std::vector<int> parent(un, -1), flag(un, -1);
  for (int k = 0; k < n_; ++k) {
    flag[static_cast<std::size_t>(k)] = k;
    for (int e = col_begin_[static_cast<std::size_t>(k)]; e < col_begin_[static_cast<std::size_t>(k) + 1]; ++e)
      for (int i = col_row_[static_cast<std::size_t>(e)]; flag[static_cast<std::size_t>(i)] != k; i = parent[static_cast<std::size_t>(i)]) {
        if (parent[static_cast<std::size_t>(i)] < 0) parent[static_cast<std::size_t>(i)] = k;
        flag[static_cast<std::size_t>(i)] = k;
      }
  }
  // each row's pattern: from each entry of the ordered column up the tree to a node already
  // taken, each such path reversed onto a stack, so that a node comes after its descendants
  std::fill(flag.begin(), flag.end(), -1);
  std::vector<int> path(un), stack(un), count(un, 0);
  row_begin_.assign(un + 1, 0);
  row_col_.clear();
  for (int k = 0; k < n_; ++k) {
    std::size_t top = un;
    flag[static_cast<std::size_t>(k)] = k;
    for (int e = col_begin_[static_cast<std::size_t>(k)]; e < col_begin_[static_cast<std::size_t>(k) + 1]; ++e) {
      std::size_t len = 0;
      for (int i = col_row_[static_cast<std::size_t>(e)]; flag[static_cast<std::size_t>(i)] != k; i = parent[static_cast<std::size_t>(i)]) {
        path[len++] = i;
        flag[static_cast<std::size_t>(i)] = k;
      }
      while (len > 0) stack[--top] = path[--len];
    }
    for (std::size_t t = top; t < un; ++t) {
      row_col_.push_back(stack[t]);
      ++count[static_cast<std::size_t>(stack[t])];
    }
    row_begin_[static_cast<std::size_t>(k) + 1] = static_cast<int>(row_col_.size());
  }
  // L by columns, each column's entries in the order of their rows
  lp_.assign(un + 1, 0);
  for (std::size_t i = 0; i < un; ++i) lp_[i + 1] = lp_[i] + count[i];
  li_.resize(row_col_.size());
  row_slot_.resize(row_col_.size());
  std::vector<int> next(lp_.begin(), lp_.end() - 1);
  for (int k = 0; k < n_; ++k)
    for (int t = row_begin_[static_cast<std::size_t>(k)]; t < row_begin_[static_cast<std::size_t>(k) + 1]; ++t) {
      const int s = next[static_cast<std::size_t>(row_col_[static_cast<std::size_t>(t)])]++;
      row_slot_[static_cast<std::size_t>(t)] = s;
      li_[static_cast<std::size_t>(s)] = k;
    }
  lx_.assign(li_.size(), 0.0);
  inv_d_.assign(un, 0.0);
  y_.assign(un, 0.0);
}

bool SparseLdlt::factorize(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) {
  const double* a = A.valuePtr();
  const int* lp = lp_.data();
  const int* li = li_.data();
  double* lx = lx_.data();
  double* y = y_.data();  // all zero between rows
  for (int k = 0; k < n_; ++k) {
    // row k of L: solve L(0:k-1, 0:k-1) D y = A(0:k-1, k), the unknowns in topological order
    for (int e = col_begin_[static_cast<std::size_t>(k)]; e < col_begin_[static_cast<std::size_t>(k) + 1]; ++e)
      y[col_row_[static_cast<std::size_t>(e)]] += a[col_src_[static_cast<std::size_t>(e)]];
    double d = y[k];
    y[k] = 0.0;
    for (int t = row_begin_[static_cast<std::size_t>(k)]; t < row_begin_[static_cast<std::size_t>(k) + 1]; ++t) {
      const int i = row_col_[static_cast<std::size_t>(t)], s = row_slot_[static_cast<std::size_t>(t)];
      const double yi = y[i];
      y[i] = 0.0;
      for (int p = lp[i]; p < s; ++p) y[li[p]] -= lx[p] * yi;  // column i's entries above row k
      const double l = yi * inv_d_[static_cast<std::size_t>(i)];
      d -= l * yi;
      lx[s] = l;
    }
    if (d == 0.0 || !std::isfinite(d)) return false;  // (y is all zero again: the row cleared what it touched)
    inv_d_[static_cast<std::size_t>(k)] = 1.0 / d;
  }
  return true;
}

void SparseLdlt::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  if (b.size() != n_) throw std::invalid_argument(fmt::format("LDLT: a right side of {} for {} unknowns", b.size(), n_));
  const Eigen::VectorXd* in = &b;
  Eigen::VectorXd copy;
  if (&x == &b) in = &(copy = b);  // (x may be b: resized below)
  x.resize(n_);
  const int* lp = lp_.data();
  const int* li = li_.data();
  const double* lx = lx_.data();
  double* y = y_.data();
  for (int i = 0; i < n_; ++i) y[perm_[static_cast<std::size_t>(i)]] = (*in)(i);
  for (int j = 0; j < n_; ++j) {  // L z = y, then D
    const double v = y[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) y[li[p]] -= lx[p] * v;
    y[j] = v * inv_d_[static_cast<std::size_t>(j)];
  }
  for (int j = n_ - 1; j >= 0; --j) {  // L^T x = z
    double s = y[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) s -= lx[p] * y[li[p]];
    y[j] = s;
  }
  for (int i = 0; i < n_; ++i) x(i) = y[perm_[static_cast<std::size_t>(i)]];
  std::fill(y_.begin(), y_.end(), 0.0);  // (factorize's work row starts from zero)
}

}  // namespace hsgsim::cfd
