#include "compartments/network.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::compartments {

double Network::outflow(int k) const {
  double s = 0.0;
  for (int l = 0; l < size(); ++l) {
    if (l != k) s += flow(k, l);
  }
  return s;
}

double Network::inflow(int k) const {
  double s = 0.0;
  for (int l = 0; l < size(); ++l) {
    if (l != k) s += flow(l, k);
  }
  return s;
}

double Network::relative_imbalance() const {
  double worst = 0.0;
  double scale = 0.0;
  for (int k = 0; k < size(); ++k) {
    worst = std::max(worst, std::abs(inflow(k) - outflow(k)));
    scale = std::max(scale, std::max(inflow(k), outflow(k)));
  }
  return scale > 0.0 ? worst / scale : 0.0;
}

void Network::validate() const {
  const auto K = volume.size();
  if (K == 0) throw std::invalid_argument("network: no compartments (K = 0); need at least 1");
  if (Q.size() != K * K)
    throw std::invalid_argument(fmt::format("network: Q has {} entries, expected K*K = {}", Q.size(), K * K));
  auto check_len = [K](const std::vector<double>& v, const char* what) {
    if (!v.empty() && v.size() != K)
      throw std::invalid_argument(fmt::format("network: {} has {} entries, expected K = {}", what, v.size(), K));
  };
  check_len(alpha_s, "alpha_s");
  check_len(beta0, "beta0");
  check_len(theta, "theta");
  check_len(beta0_rate, "beta0_rate");
  if (!name.empty() && name.size() != K)
    throw std::invalid_argument(fmt::format("network: name has {} entries, expected K = {}", name.size(), K));
  for (std::size_t k = 0; k < K; ++k) {
    if (!(volume[k] > 0.0) || !std::isfinite(volume[k]))
      throw std::invalid_argument(fmt::format("network: volume[{}] = {} m3; allowed: finite and > 0", k, volume[k]));
    for (std::size_t l = 0; l < K; ++l) {
      const double q = Q[k * K + l];
      if (!std::isfinite(q) || q < 0.0)
        throw std::invalid_argument(fmt::format("network: Q[{}][{}] = {} m3/s; allowed: finite and >= 0", k, l, q));
      if (k == l && q != 0.0)
        throw std::invalid_argument(fmt::format("network: Q[{}][{}] = {} m3/s; a compartment cannot flow into itself (diagonal must be 0)", k, l, q));
    }
  }
}

Network Network::single(double v) {
  Network n;
  n.name = {"well-mixed"};
  n.volume = {v};
  n.alpha_s = {std::numeric_limits<double>::quiet_NaN()};
  n.beta0 = {std::numeric_limits<double>::quiet_NaN()};
  n.theta = {std::numeric_limits<double>::quiet_NaN()};
  n.Q = {0.0};
  return n;
}

}  // namespace hsgsim::compartments
