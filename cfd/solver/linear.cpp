#include "cfd/solver/linear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/SparseLU>

#include "cfd/solver/amg.hpp"

namespace hsgsim::cfd {

LinearSolver::LinearSolver() = default;
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

void spmv(const RowMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const auto n = A.rows();
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = 0.0;
    for (int p = outer[i]; p < outer[i + 1]; ++p) s += val[p] * x(inner[p]);
    y(i) = s;
  }
}

bool Ilu0::same_pattern(const RowMatrix& A) const {
  if (A.rows() != n_ || static_cast<std::size_t>(A.nonZeros()) != inner_.size()) return false;
  return std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) && std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
}

void Ilu0::analyse(const RowMatrix& A) {
  ++analyses_;
  n_ = A.rows();
  const auto nnz = static_cast<std::size_t>(A.nonZeros());
  outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + n_ + 1);
  inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + nnz);
  val_.resize(nnz);
  diag_.assign(static_cast<std::size_t>(n_), -1);
  inv_diag_.assign(static_cast<std::size_t>(n_), 0.0);
  for (Eigen::Index i = 0; i < n_; ++i)
    for (int p = outer_[static_cast<std::size_t>(i)]; p < outer_[static_cast<std::size_t>(i) + 1]; ++p)
      if (inner_[static_cast<std::size_t>(p)] == i) diag_[static_cast<std::size_t>(i)] = p;
  // the updates of row i by each earlier row k of its lower part: the entries of row k's U
  // whose columns row i has (the IKJ elimination restricted to the pattern)
  first_.assign(nnz + 1, 0);
  upd_.clear();
  std::vector<int> pos(static_cast<std::size_t>(n_), -1);
  for (Eigen::Index i = 0; i < n_; ++i) {
    const int b = outer_[static_cast<std::size_t>(i)], e = outer_[static_cast<std::size_t>(i) + 1];
    for (int p = b; p < e; ++p) pos[static_cast<std::size_t>(inner_[static_cast<std::size_t>(p)])] = p;
    for (int p = b; p < e; ++p) {
      first_[static_cast<std::size_t>(p)] = static_cast<int>(upd_.size());
      const int k = inner_[static_cast<std::size_t>(p)];
      if (k >= i) continue;
      const int dk = diag_[static_cast<std::size_t>(k)];
      if (dk < 0) continue;  // a missing pivot: factorize() reports it
      for (int q = dk + 1; q < outer_[static_cast<std::size_t>(k) + 1]; ++q) {
        const int at = pos[static_cast<std::size_t>(inner_[static_cast<std::size_t>(q)])];
        if (at >= 0) upd_.push_back({at, q});
      }
    }
    for (int p = b; p < e; ++p) pos[static_cast<std::size_t>(inner_[static_cast<std::size_t>(p)])] = -1;
  }
  first_[nnz] = static_cast<int>(upd_.size());
}

bool Ilu0::factorize(const RowMatrix& A) {
  if (!same_pattern(A)) analyse(A);
  std::copy(A.valuePtr(), A.valuePtr() + A.nonZeros(), val_.begin());
  double* val = val_.data();
  const int* first = first_.data();
  const std::array<int, 2>* upd = upd_.data();
  const int* outer = outer_.data();
  const int* inner = inner_.data();
  double* inv = inv_diag_.data();
  // The row's pivot is updated in a register and the last row's 1 / pivot taken from one: the
  // dependence from row to row (through the entry left of the diagonal) is then its multiply,
  // the update's multiply and subtraction, and the division, not their stores and reloads.
  double last_inv = 0.0;
  for (int i = 0; i < static_cast<int>(n_); ++i) {
    const int d = diag_[static_cast<std::size_t>(i)];
    if (d < 0) return false;
    double pivot = val[d];
    for (int p = outer[i]; p < d; ++p) {
      const int k = inner[p];
      const double l = val[p] * (k == i - 1 ? last_inv : inv[k]);
      val[p] = l;
      for (int u = first[p]; u < first[p + 1]; ++u) {
        const int at = upd[u][0];
        if (at == d) pivot -= l * val[upd[u][1]];
        else val[at] -= l * val[upd[u][1]];
      }
    }
    val[d] = pivot;
    if (pivot == 0.0 || !std::isfinite(pivot)) return false;
    inv[i] = last_inv = 1.0 / pivot;
  }
  // U's rows scaled by 1 / U's diagonal, for the back substitution (after the elimination,
  // which reads U as it is)
  for (int i = 0; i < static_cast<int>(n_); ++i)
    for (int p = diag_[static_cast<std::size_t>(i)] + 1; p < outer[i + 1]; ++p) val[p] *= inv[i];
  return true;
}

// Each row's entry next to the diagonal (column i - 1 below it, i + 1 above), where it has one,
// is taken last and from a register: the value just computed. That dependence from row to row
// is then one multiply and one subtraction long (not a store, its reload and the row's other
// terms), the latency that bounds a triangular solve.
void Ilu0::solve_in_place(Eigen::VectorXd& x) const {
  const double* val = val_.data();
  const int* inner = inner_.data();
  const int* outer = outer_.data();
  const int* diag = diag_.data();
  double* y = x.data();
  const auto n = static_cast<int>(n_);
  double last = 0.0;  // the value of the row before
  for (int i = 0; i < n; ++i) {
    const int b = outer[i], d = diag[i];
    const bool next = d > b && inner[d - 1] == i - 1;
    double s = y[i];
    for (int p = b; p < d - (next ? 1 : 0); ++p) s -= val[p] * y[inner[p]];
    if (next) s -= val[d - 1] * last;
    y[i] = last = s;
  }
  for (int i = n - 1; i >= 0; --i) {
    const int d = diag[i], e = outer[i + 1];
    const bool next = d + 1 < e && inner[d + 1] == i + 1;
    double s = y[i] * inv_diag_[static_cast<std::size_t>(i)];
    for (int p = d + (next ? 2 : 1); p < e; ++p) s -= val[p] * y[inner[p]];
    if (next) s -= val[d + 1] * last;
    y[i] = last = s;
  }
}

void LinearSolver::precondition(const RowMatrix& A, Eigen::VectorXd& x) {
  if (use_pfmg_) pfmg_->apply(A, x);
  else ilu_.solve_in_place(x);
}

// Right-preconditioned BiCGSTAB (van der Vorst 1992) with a restart when r0 . r vanishes.
// `residual`: r_ holds b - A x already (solve's choice of the first guess).
bool LinearSolver::bicgstab(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool residual) {
  const auto n = A.rows();
  const double bb = b.squaredNorm();
  if (bb == 0.0) {
    x.setZero(n);
    return true;
  }
  const double tol2 = tolerance * tolerance * bb;
  if (!residual) {
    spmv(A, x, r_);
    r_ = b - r_;
  }
  if (r_.squaredNorm() <= tol2) return true;
  r0_ = r_;
  double r0n = r0_.squaredNorm();
  double rho = 1.0, alpha = 1.0, w = 1.0;
  p_.setZero(n);
  v_.setZero(n);
  constexpr double eps2 = std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
  int restarts = 0;
  for (iterations_ = 1; iterations_ <= max_iterations; ++iterations_) {
    const double rho_old = rho;
    rho = r0_.dot(r_);
    if (std::abs(rho) < eps2 * r0n) {  // r0 and r orthogonal: restart from the current residual
      if (++restarts > 10) return false;
      r0_ = r_;
      rho = r0n = r_.squaredNorm();
      p_.setZero();
      v_.setZero();
      alpha = w = 1.0;
    }
    const double beta = (rho / rho_old) * (alpha / w);
    p_ = r_ + beta * (p_ - w * v_);
    y_ = p_;
    precondition(A, y_);
    spmv(A, y_, v_);
    const double den = r0_.dot(v_);
    if (den == 0.0 || !std::isfinite(den)) return false;
    alpha = rho / den;
    s_ = r_ - alpha * v_;
    if (s_.squaredNorm() <= tol2) {
      x += alpha * y_;
      return x.allFinite();
    }
    z_ = s_;
    precondition(A, z_);
    spmv(A, z_, t_);
    const double tt = t_.squaredNorm();
    w = tt > 0.0 ? t_.dot(s_) / tt : 0.0;
    x += alpha * y_ + w * z_;
    r_ = s_ - w * t_;
    if (r_.squaredNorm() <= tol2) return x.allFinite();
    if (w == 0.0 || !std::isfinite(w)) return false;
  }
  iterations_ = max_iterations;  // (the loop left it one past)
  return false;
}

bool LinearSolver::solve(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, const Eigen::VectorXd* other) {
  iterations_ = mg_iterations_ = 0;
  direct_ = fallback_ = other_ = false;
  if (!A.isCompressed()) {
    RowMatrix c = A;
    c.makeCompressed();
    return solve(c, b, x, other);
  }
  if (x.size() != A.rows()) x.setZero(A.rows());
  bool residual = false;  // r_ = b - A x for the first guess x
  if (other && other->size() == x.size()) {
    // the guess with the smaller residual (a non-finite one loses)
    spmv(A, x, r_);
    r_ = b - r_;
    spmv(A, *other, t_);
    t_ = b - t_;
    const double rx = r_.squaredNorm(), ro = t_.squaredNorm();
    if (ro < rx || (!std::isfinite(rx) && std::isfinite(ro))) {
      x = *other;
      r_.swap(t_);
      other_ = true;
    }
    residual = true;
  }
  guess_ = x;
  if (method == Method::pfmg) {
    if (!pfmg_ || pfmg_->blocks() != blocks) pfmg_ = std::make_unique<StructBlockPreconditioner>(blocks);
    if (pfmg_->size() != A.rows()) throw std::invalid_argument("LinearSolver: the pfmg blocks do not tile the system");
    use_pfmg_ = pfmg_->setup(A);
    const bool ok = use_pfmg_ && bicgstab(A, b, x, residual);
    residual = residual && !use_pfmg_;  // (a bicgstab that ran has left r_ its own)
    use_pfmg_ = false;
    if (ok) return true;
    fallback_ = true;
    mg_iterations_ = iterations_;
    iterations_ = 0;  // (the ILU's own count follows; the multigrid's is added to it)
    x = guess_;
  }
  if (method == Method::amg) {
    if (!amg_ || A.rows() != amg_->size()) amg_ = std::make_unique<AmgSolver>(static_cast<int>(A.rows()));
    amg_->tolerance = tolerance;
    amg_->max_iterations = max_iterations;
    const bool ok = amg_->solve(A, b, x);
    if (ok) {
      iterations_ = amg_->iterations();
      return true;
    }
    fallback_ = true;
    x = guess_;
  }
  const bool ilu = ilu_.factorize(A) && bicgstab(A, b, x, residual);  // (x = guess_ again after a multigrid's failure)
  if (fallback_) iterations_ += method == Method::amg ? amg_->iterations() : mg_iterations_;  // the failed multigrid's iterations count too
  if (ilu) return true;
  x = guess_;
  return solve_direct(A, b, x);
}

bool LinearSolver::solve_direct(const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  direct_ = true;
  const Eigen::SparseMatrix<double> C = A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(C);
  if (lu.info() != Eigen::Success) return false;  // x left as it was
  Eigen::VectorXd y = lu.solve(b);
  if (!y.allFinite()) return false;
  x = std::move(y);
  return true;
}

}  // namespace hsgsim::cfd
