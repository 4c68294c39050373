#include "pbm/mechanisms/aggregation.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

void Aggregation::set_scale(std::vector<double> scale) {
  if (scale.size() != scale_.size())
    throw std::invalid_argument(fmt::format("aggregation: {} kernel scales for {} compartments", scale.size(), scale_.size()));
  for (std::size_t k = 0; k < scale.size(); ++k)
    if (!(scale[k] >= 0.0) || !std::isfinite(scale[k]))
      throw std::invalid_argument(fmt::format("aggregation: kernel scale of compartment {} = {}; allowed: finite and >= 0", k, scale[k]));
  scale_ = std::move(scale);
}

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
  // For the preconditioner: the share of each pair's aggregate that its own split puts
  // back on the pivot of each partner (a granule that takes up a much smaller one mostly
  // stays in its section, so its birth there nearly cancels its death)
  self_a_.assign(np, 0.0);
  self_b_.assign(np, 0.0);
  for (int c = 0; c < n; ++c)
    for (auto q = static_cast<std::size_t>(start_[static_cast<std::size_t>(c)]); q < static_cast<std::size_t>(start_[static_cast<std::size_t>(c) + 1]); ++q) {
      const Split sp = cell_average_split(grid_, c / grid_.nl(), c % grid_.nl(), px_[q], py_[q]);
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v) {
          if (sp.i[u] >= grid_.ns() || sp.j[v] >= grid_.nl()) continue;
          const int d = grid_.cell(sp.i[u], sp.j[v]);
          const double wgt = sp.wi[u] * sp.wj[v];
          if (d == a_[q]) self_a_[q] += wgt;
          if (d == b_[q]) self_b_[q] += wgt;
        }
    }
  scratch_.resize(layout_.K, n);
  positive_.resize(layout_.K, n);
  births_ = pick_births(layout_.K);
  sums_ = pick_sums(layout_.K);
}

namespace {
// Births into one target cell over its pairs [begin, end). KC > 0: the compartment count at
// compile time, so the accumulators live in registers and the compartment loop unrolls
// (2x faster than the run-time loop, which keeps them in memory); KC = 0: any count.
template <int KC>
void births(std::size_t begin, std::size_t end, const int* __restrict pa, const int* __restrict pb,
            const double* __restrict pw, const double* __restrict px, const double* __restrict py,
            const double* __restrict y, int Krt, double* __restrict B, double* __restrict X, double* __restrict Y) {
  if constexpr (KC > 0) {
    double b[KC] = {}, xm[KC] = {}, ym[KC] = {};
    for (std::size_t p = begin; p < end; ++p) {
      const double* na = y + static_cast<std::size_t>(pa[p]) * KC;
      const double* nb = y + static_cast<std::size_t>(pb[p]) * KC;
      const double w = pw[p], x = px[p], yv = py[p];
      for (int k = 0; k < KC; ++k) {
        const double r = w * na[k] * nb[k];
        b[k] += r;
        xm[k] += r * x;
        ym[k] += r * yv;
      }
    }
    for (int k = 0; k < KC; ++k) {
      B[k] = b[k];
      X[k] = xm[k];
      Y[k] = ym[k];
    }
  } else {
    const int K = Krt;
    for (int k = 0; k < K; ++k) B[k] = X[k] = Y[k] = 0.0;
    for (std::size_t p = begin; p < end; ++p) {
      const double* na = y + static_cast<std::size_t>(pa[p]) * static_cast<std::size_t>(K);
      const double* nb = y + static_cast<std::size_t>(pb[p]) * static_cast<std::size_t>(K);
      const double w = pw[p], x = px[p], yv = py[p];
      for (int k = 0; k < K; ++k) {
        const double r = w * na[k] * nb[k];
        B[k] += r;
        X[k] += r * x;
        Y[k] += r * yv;
      }
    }
  }
}
// Collision sums S(k, c) = sum_d shape(d, c) N(k, d) for all cells c (shape symmetric,
// column-major n x n; N and S: K x n column-major). The same compile-time-K pattern as
// births(); faster here than Eigen's GEMM, which repacks the n x n shape on every call.
template <int KC>
void collision_sums(int n, const double* __restrict shape, const double* __restrict N, int Krt, double* __restrict S) {
  const int K = KC > 0 ? KC : Krt;
  for (int c = 0; c < n; ++c) {
    const double* col = shape + static_cast<std::size_t>(c) * static_cast<std::size_t>(n);
    double* out = S + static_cast<std::size_t>(c) * static_cast<std::size_t>(K);
    if constexpr (KC > 0) {
      double acc[KC] = {};
      for (int d = 0; d < n; ++d) {
        const double w = col[d];
        const double* nd = N + static_cast<std::size_t>(d) * KC;
        for (int k = 0; k < KC; ++k) acc[k] += w * nd[k];
      }
      for (int k = 0; k < KC; ++k) out[k] = acc[k];
    } else {
      for (int k = 0; k < K; ++k) out[k] = 0.0;
      for (int d = 0; d < n; ++d) {
        const double w = col[d];
        const double* nd = N + static_cast<std::size_t>(d) * static_cast<std::size_t>(K);
        for (int k = 0; k < K; ++k) out[k] += w * nd[k];
      }
    }
  }
}

// The compiled variant for K = 1 .. kMaxCompiledK compartments, else the run-time loop.
constexpr int kMaxCompiledK = 12;
template <int... Ks>
auto sums_for(int K, std::integer_sequence<int, Ks...>) {
  auto f = &collision_sums<0>;
  (void)((K == Ks + 1 ? (f = &collision_sums<Ks + 1>, true) : false) || ...);
  return f;
}
template <int... Ks>
auto births_for(int K, std::integer_sequence<int, Ks...>) {
  auto f = &births<0>;
  (void)((K == Ks + 1 ? (f = &births<Ks + 1>, true) : false) || ...);
  return f;
}
}  // namespace

Aggregation::SumFn Aggregation::pick_sums(int K) { return sums_for(K, std::make_integer_sequence<int, kMaxCompiledK>{}); }
Aggregation::BirthFn Aggregation::pick_births(int K) { return births_for(K, std::make_integer_sequence<int, kMaxCompiledK>{}); }

void Aggregation::birth_into(int c, const double* y, double* B, double* X, double* Y) const {
  births_(static_cast<std::size_t>(start_[static_cast<std::size_t>(c)]),
          static_cast<std::size_t>(start_[static_cast<std::size_t>(c) + 1]), a_.data(), b_.data(), w_.data(), px_.data(),
          py_.data(), y, layout_.K, B, X, Y);
}

void Aggregation::add_rates(double, const double* yin, double* dydt) const {
  const int K = layout_.K;
  const int n = grid_.cells();
  // Rates are evaluated on N+ = max(N, 0): CVODE accepts components down to -0.1 atol,
  // and a negative concentration must neither aggregate nor unbalance birth and death.
  positive_ = Eigen::Map<const Eigen::MatrixXd>(yin, K, n).cwiseMax(0.0);
  const double* y = positive_.data();
  const Eigen::Map<const Eigen::MatrixXd> N(y, K, n);
  sums_(n, shape_.data(), y, K, scratch_.data());  // sum_d N_d beta_hat(d, c)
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
  sums_(n, shape_.data(), N.data(), K, scratch_.data());
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < K; ++k)
      diag[layout_.n(c, k)] -= scale_[static_cast<std::size_t>(k)] * (scratch_(k, c) + shape_(c, c) * N(k, c));
  // births back into the partner's own cell: d(w beta N_a N_b)/dN_a = w beta N_b, times the
  // share of the aggregate split onto a's pivot
  for (std::size_t q = 0; q < a_.size(); ++q) {
    if (self_a_[q] == 0.0 && self_b_[q] == 0.0) continue;
    const int a = a_[q], b = b_[q];
    for (int k = 0; k < K; ++k) {
      const double r = scale_[static_cast<std::size_t>(k)] * w_[q];
      diag[layout_.n(a, k)] += r * N(k, b) * self_a_[q] * (a == b ? 2.0 : 1.0);
      if (a != b) diag[layout_.n(b, k)] += r * N(k, a) * self_b_[q];
    }
  }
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
