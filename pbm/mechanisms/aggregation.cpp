#include "pbm/mechanisms/aggregation.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

Aggregation::Aggregation(const Grid& grid, const Kernel& kernel, std::vector<double> scale)
    : grid_(grid), layout_{grid.cells(), static_cast<int>(scale.size())}, scale_(std::move(scale)) {
  for (std::size_t k = 0; k < scale_.size(); ++k)
    if (!(scale_[k] >= 0.0) || !std::isfinite(scale_[k]))
      throw std::invalid_argument(fmt::format("aggregation: kernel scale of compartment {} = {} {}; allowed: finite and >= 0",
                                              k, scale_[k], kernel.scale_unit()));
  const int n = grid_.cells();
  shape_.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      const double s = kernel.shape(grid_.xs(a), grid_.yl(a), grid_.xs(b), grid_.yl(b));
      if (!std::isfinite(s) || s < 0.0)
        throw std::domain_error(fmt::format("aggregation: kernel '{}' gives {} for cells {} and {}", kernel.name(), s, a, b));
      shape_(a, b) = shape_(b, a) = s;
    }
  // Pair -> target table, grouped by target cell (counting sort).
  std::vector<int> target;
  std::vector<int> pa, pb;
  std::vector<double> pw;
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      const double x = grid_.xs(a) + grid_.xs(b);
      const double yv = grid_.yl(a) + grid_.yl(b);
      const int i = grid_.solid().locate(x);
      const int j = grid_.liquid().locate(yv);
      const double w = (a == b ? 0.5 : 1.0) * shape_(a, b);
      if (i >= grid_.ns() || j >= grid_.nl()) {
        out_a_.push_back(a);
        out_b_.push_back(b);
        out_w_.push_back(w);
        out_px_.push_back(x);
        out_py_.push_back(yv);
        continue;
      }
      const int c = grid_.cell(i, j);
      pa.push_back(a);
      pb.push_back(b);
      pw.push_back(w);
      target.push_back(c);
      ++count[static_cast<std::size_t>(c) + 1];
    }
  start_.assign(count.size(), 0);
  std::partial_sum(count.begin(), count.end(), start_.begin());
  const std::size_t np = pa.size();
  a_.resize(np);
  b_.resize(np);
  w_.resize(np);
  px_.resize(np);
  py_.resize(np);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t p = 0; p < np; ++p) {
    const auto q = static_cast<std::size_t>(fill[static_cast<std::size_t>(target[p])]++);
    a_[q] = pa[p];
    b_[q] = pb[p];
    w_[q] = pw[p];
    px_[q] = grid_.xs(pa[p]) + grid_.xs(pb[p]);
    py_[q] = grid_.yl(pa[p]) + grid_.yl(pb[p]);
  }
  scratch_.resize(layout_.K, n);
  positive_.resize(layout_.K, n);
}

void Aggregation::birth_into(int c, const double* y, double* B, double* X, double* Y) const {
  const int K = layout_.K;
  for (int k = 0; k < K; ++k) B[k] = X[k] = Y[k] = 0.0;
  const auto end = static_cast<std::size_t>(start_[static_cast<std::size_t>(c) + 1]);
  for (auto p = static_cast<std::size_t>(start_[static_cast<std::size_t>(c)]); p < end; ++p) {
    const double* na = y + layout_.n(a_[p], 0);
    const double* nb = y + layout_.n(b_[p], 0);
    const double w = w_[p], x = px_[p], yv = py_[p];
    for (int k = 0; k < K; ++k) {
      const double r = w * na[k] * nb[k];
      B[k] += r;
      X[k] += r * x;
      Y[k] += r * yv;
    }
  }
}

void Aggregation::add_rates(double, const double* yin, double* dydt) const {
  const int K = layout_.K;
  const int n = grid_.cells();
  // Rates are evaluated on N+ = max(N, 0): CVODE accepts components down to -0.1 atol,
  // and a negative concentration must neither aggregate nor unbalance birth and death.
  positive_ = Eigen::Map<const Eigen::MatrixXd>(yin, K, n).cwiseMax(0.0);
  const double* y = positive_.data();
  const Eigen::Map<const Eigen::MatrixXd> N(y, K, n);
  scratch_.noalias() = N * shape_;  // (K x n)(n x n): sum_d N_d beta_hat(d, c)
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < K; ++k) dydt[layout_.n(c, k)] -= scale_[static_cast<std::size_t>(k)] * N(k, c) * scratch_(k, c);

  std::vector<double> buf(3 * static_cast<std::size_t>(K));
  double* B = buf.data();
  double* X = B + K;
  double* Y = X + K;
  for (int c = 0; c < n; ++c) {
    if (start_[static_cast<std::size_t>(c)] == start_[static_cast<std::size_t>(c) + 1]) continue;
    birth_into(c, y, B, X, Y);
    const int ic = c / grid_.nl(), jc = c % grid_.nl();
    for (int k = 0; k < K; ++k) {
      const double s = scale_[static_cast<std::size_t>(k)];
      deposit(grid_, layout_, ic, jc, k, s * B[k], s * X[k], s * Y[k], dydt);
    }
  }
  for (std::size_t p = 0; p < out_a_.size(); ++p) {
    for (int k = 0; k < K; ++k) {
      const double r = scale_[static_cast<std::size_t>(k)] * out_w_[p] * y[layout_.n(out_a_[p], k)] * y[layout_.n(out_b_[p], k)];
      dydt[layout_.out(k, kOutNumber)] += r;
      dydt[layout_.out(k, kOutSolid)] += r * out_px_[p];
      dydt[layout_.out(k, kOutLiquid)] += r * out_py_[p];
    }
  }
}

void Aggregation::add_jacobian_diagonal(double, const double* yin, double* diag) const {
  const int K = layout_.K;
  const int n = grid_.cells();
  positive_ = Eigen::Map<const Eigen::MatrixXd>(yin, K, n).cwiseMax(0.0);
  const auto& N = positive_;
  scratch_.noalias() = N * shape_;
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < K; ++k)
      diag[layout_.n(c, k)] -= scale_[static_cast<std::size_t>(k)] * (scratch_(k, c) + shape_(c, c) * N(k, c));
}

void aggregation_rates_reference(const Grid& grid, const Kernel& kernel, const std::vector<double>& scale,
                                 const double* y, double* dydt) {
  const int K = static_cast<int>(scale.size());
  const int n = grid.cells();
  const Layout L{n, K};
  for (int k = 0; k < K; ++k) {
    std::vector<double> B(static_cast<std::size_t>(n), 0.0), X(B), Y(B);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const double beta = scale[static_cast<std::size_t>(k)] * kernel.shape(grid.xs(a), grid.yl(a), grid.xs(b), grid.yl(b));
        const double r = beta * y[L.n(a, k)] * y[L.n(b, k)];
        dydt[L.n(a, k)] -= r;  // death of a with every b
        if (b < a) continue;   // each unordered pair is born once
        const double rb = (a == b ? 0.5 : 1.0) * r;
        const double x = grid.xs(a) + grid.xs(b), yv = grid.yl(a) + grid.yl(b);
        const int i = grid.solid().locate(x), j = grid.liquid().locate(yv);
        if (i >= grid.ns() || j >= grid.nl()) {
          dydt[L.out(k, kOutNumber)] += rb;
          dydt[L.out(k, kOutSolid)] += rb * x;
          dydt[L.out(k, kOutLiquid)] += rb * yv;
          continue;
        }
        const auto c = static_cast<std::size_t>(grid.cell(i, j));
        B[c] += rb;
        X[c] += rb * x;
        Y[c] += rb * yv;
      }
    }
    for (int c = 0; c < n; ++c)
      deposit(grid, L, c / grid.nl(), c % grid.nl(), k, B[static_cast<std::size_t>(c)], X[static_cast<std::size_t>(c)],
              Y[static_cast<std::size_t>(c)], dydt);
  }
}

}  // namespace hsgsim::pbm
