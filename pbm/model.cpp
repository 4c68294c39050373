#include "pbm/model.hpp"

#include <algorithm>
#include <cmath>

#include "pbm/mechanisms/aggregation.hpp"

namespace hsgsim::pbm {

Model::Model(Grid grid, const compartments::Network& network)
    : grid_(std::move(grid)), layout_{grid_.cells(), network.size()}, volume_(network.volume) {
  network.validate();
  const int K = layout_.K;
  E_ = Eigen::MatrixXd::Zero(K, K);
  for (int k = 0; k < K; ++k) {
    for (int l = 0; l < K; ++l) {
      if (l == k) continue;
      const double q = network.flow(l, k);
      E_(k, l) = q / volume_[static_cast<std::size_t>(k)];
      if (q > 0.0) exchange_ = true;
    }
    E_(k, k) = -network.outflow(k) / volume_[static_cast<std::size_t>(k)];
  }
}

void Model::add(std::unique_ptr<Mechanism> m) { mech_.push_back(std::move(m)); }

bool Model::set_kernel_scale(const std::vector<double>& scale) {
  for (auto& m : mech_)
    if (auto* a = dynamic_cast<Aggregation*>(m.get())) {
      a->set_scale(scale);
      return true;
    }
  return false;
}

std::vector<std::string> Model::mechanism_names() const {
  std::vector<std::string> n;
  for (const auto& m : mech_) n.push_back(m->name());
  if (exchange_) n.emplace_back("exchange");
  return n;
}

std::vector<double> Model::breakpoints() const {
  std::vector<double> b;
  for (const auto& m : mech_) {
    auto mb = m->breakpoints();
    b.insert(b.end(), mb.begin(), mb.end());
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

void Model::begin_segment(double t0, double t1) {
  segment_time_ = std::isfinite(t1) ? 0.5 * (t0 + t1) : t0 + 1.0 + std::abs(t0);
  Balances keep;  // exchange keeps all three (volume-weighted)
  for (const auto& m : mech_) {
    const Balances c = m->balances(segment_time_);
    keep.number = keep.number && c.number;
    keep.solid = keep.solid && c.solid;
    keep.liquid = keep.liquid && c.liquid && grid_.two_dimensional();
  }
  invariants_.clear();
  const int K = layout_.K;
  auto add = [&](int q, int k0, int k1, bool weighted) {
    LinearInvariant w;
    w.group = weighted ? -1 : k0;
    for (int k = k0; k < k1; ++k) {
      const double v = weighted ? volume_[static_cast<std::size_t>(k)] : 1.0;
      for (int c = 0; c < layout_.cells; ++c) {
        const double m = q == kOutNumber ? 1.0 : q == kOutSolid ? grid_.xs(c) : grid_.yl(c);
        w.index.push_back(layout_.n(c, k));
        w.weight.push_back(v * m);
      }
      w.index.push_back(layout_.out(k, q));
      w.weight.push_back(v);
    }
    invariants_.push_back(std::move(w));
  };
  const bool kept[3] = {keep.number, keep.solid, keep.liquid};
  for (int q = 0; q < 3; ++q) {
    if (!kept[q]) continue;
    if (exchange_) add(q, 0, K, true);
    else
      for (int k = 0; k < K; ++k) add(q, k, k + 1, false);
  }
}

void Model::rhs(double, const double* y, double* ydot) const {
  std::fill(ydot, ydot + layout_.size(), 0.0);
  for (const auto& m : mech_) m->add_rates(segment_time_, y, ydot);
  if (exchange_) {
    const Eigen::Map<const Eigen::MatrixXd> N(y, layout_.K, layout_.cells);
    Eigen::Map<Eigen::MatrixXd> dN(ydot, layout_.K, layout_.cells);
    dN.noalias() += E_ * N;
  }
}

bool Model::precondition_setup(double, const double* y, double gamma) {
  const int K = layout_.K;
  diag_.assign(layout_.number_size(), 0.0);
  for (const auto& m : mech_) m->add_jacobian_diagonal(segment_time_, y, diag_.data());
  if (!exchange_) {
    pdiag_.resize(diag_.size());
    for (std::size_t i = 0; i < diag_.size(); ++i) {
      const double d = 1.0 - gamma * diag_[i];
      if (!(d != 0.0) || !std::isfinite(d)) return false;
      pdiag_[i] = 1.0 / d;
    }
    return true;
  }
  plu_.resize(static_cast<std::size_t>(layout_.cells));
  Eigen::MatrixXd M(K, K);
  for (int c = 0; c < layout_.cells; ++c) {
    M = -gamma * E_;
    for (int k = 0; k < K; ++k) M(k, k) += 1.0 - gamma * diag_[layout_.n(c, k)];
    plu_[static_cast<std::size_t>(c)].compute(M);
    if (!std::isfinite(plu_[static_cast<std::size_t>(c)].determinant())) return false;
  }
  return true;
}

void Model::precondition_solve(const double* r, double* z) const {
  const int K = layout_.K;
  const std::size_t nn = layout_.number_size();
  if (!exchange_) {
    for (std::size_t i = 0; i < nn; ++i) z[i] = pdiag_[i] * r[i];
  } else {
    for (int c = 0; c < layout_.cells; ++c) {
      const Eigen::Map<const Eigen::VectorXd> rc(r + layout_.n(c, 0), K);
      Eigen::Map<Eigen::VectorXd> zc(z + layout_.n(c, 0), K);
      zc = plu_[static_cast<std::size_t>(c)].solve(rc);
    }
  }
  std::copy(r + nn, r + layout_.size(), z + nn);  // outside accumulators: identity
}

}  // namespace hsgsim::pbm
