#include "compartments/build.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::compartments {

BuildResult build_network(const cfd::FlowField& mesh, const CellFields& fin, const BuildOptions& o) {
  CellFields f = fin;
  if (o.dispersion.enabled) {  // the auto method weighs exchange by it too
    f.dispersion.resize(mesh.faces());
    for (std::size_t e = 0; e < mesh.faces(); ++e) f.dispersion[e] = dispersive_flow(mesh, f, o.dispersion, e);
  }
  const int n = static_cast<int>(mesh.cells());
  const CellGraph g = CellGraph::from_faces(n, mesh.owner, mesh.neighbour);
  std::vector<int> comp_of_cell;
  const int parts = g.components(comp_of_cell, [](int, int) { return true; });
  if (parts > 1) {
    int other = 0;
    while (comp_of_cell[static_cast<std::size_t>(other)] == 0) ++other;
    throw std::invalid_argument(fmt::format("the mesh is disconnected: {} separate parts (cells 0 and {} share no path of faces); "
                                            "compartments need one connected domain", parts, other));
  }
  BuildResult r;
  int K = 0;
  std::vector<std::string> method_notes;
  const std::vector<int> comp = partition(g, f, mesh.face_area, o.partition, K, &method_notes);
  // contiguity (every method promises it): each compartment one connected piece
  std::vector<int> piece;
  const int pieces = g.components(piece, [&](int a, int b) { return comp[static_cast<std::size_t>(a)] == comp[static_cast<std::size_t>(b)]; });
  if (pieces != K) throw std::logic_error(fmt::format("partition '{}' gave {} compartments in {} pieces", o.partition.method, K, pieces));
  // means
  Network& net = r.network;
  net.volume.assign(static_cast<std::size_t>(K), 0.0);
  net.alpha_s = net.beta0 = net.theta = net.volume;
  r.report.assign(static_cast<std::size_t>(K), {});
  std::vector<double> S(static_cast<std::size_t>(K), 0.0), s1(S), s2(S), th_w(S), th_known(S), rate(S);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(comp[static_cast<std::size_t>(i)]);
    const auto ui = static_cast<std::size_t>(i);
    const double V = f.volume[ui], w = f.alpha[ui] * V, lb = log_beta0(f.beta0[ui]);
    net.volume[k] += V;
    net.alpha_s[k] += f.alpha[ui] * V;
    S[k] += w;
    net.beta0[k] += w * f.beta0[ui];
    rate[k] += f.beta0[ui] * f.alpha[ui] * f.alpha[ui] * V;
    if (std::isfinite(f.theta[ui])) {
      net.theta[k] += w * f.theta[ui];
      th_w[k] += w;
      th_known[k] += 1.0;
    }
    s1[k] += w * lb;
    s2[k] += w * lb * lb;
    ++r.report[k].cells;
  }
  for (std::size_t k = 0; k < static_cast<std::size_t>(K); ++k) {
    net.alpha_s[k] /= net.volume[k];
    net.beta0[k] = S[k] > 0 ? net.beta0[k] / S[k] : 0.0;
    net.beta0_rate.push_back(S[k] > 0 ? rate[k] / (net.alpha_s[k] * net.alpha_s[k] * net.volume[k]) : 0.0);
    // solids-weighted; a compartment without solids has none (0); NaN only where the
    // snapshot has no Theta (the Network contract's "unknown")
    net.theta[k] = th_w[k] > 0 ? net.theta[k] / th_w[k] : th_known[k] > 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    net.name.push_back(fmt::format("c{}", k));
    const double m1 = S[k] > 0 ? s1[k] / S[k] : 0.0;
    r.report[k].beta0_spread = S[k] > 0 ? std::sqrt(std::max(0.0, s2[k] / S[k] - m1 * m1)) : 0.0;
  }
  net.cell_compartment = comp;
  // flows
  const std::vector<double> Q0 = exchange_flows(mesh, f, comp, K, o.dispersion);
  r.imbalance_before = imbalance(Q0, K);
  if (o.reconcile) {
    const Reconciled rc = reconcile(Q0, K);
    net.Q = rc.Q;
    r.imbalance_after = rc.imbalance_after;
    r.max_change = rc.change;
    r.clamped_flows = rc.clamped;
  } else {
    net.Q = Q0;
    r.imbalance_after = r.imbalance_before;
  }
  net.validate();
  // report
  const double l = o.partition.granule_diameter;
  const double ns = o.partition.number_density > 0.0 ? o.partition.number_density : 6.0 / (std::numbers::pi * l * l * l);
  for (int k = 0; k < K; ++k) {
    CompartmentReport& c = r.report[static_cast<std::size_t>(k)];
    c.volume = net.volume[static_cast<std::size_t>(k)];
    c.alpha = net.alpha_s[static_cast<std::size_t>(k)];
    c.beta0 = net.beta0[static_cast<std::size_t>(k)];
    c.theta = net.theta[static_cast<std::size_t>(k)];
    const double out = net.outflow(k);
    c.residence_time = out > 0.0 ? c.alpha * c.volume / out : std::numeric_limits<double>::infinity();
    const double rate = 4.0 * std::sqrt(2.0) * c.beta0 * c.alpha * ns * std::sqrt(l);
    c.damkohler = rate > 0.0 ? rate * c.residence_time : 0.0;  // no aggregation: 0 whatever the residence time
  }
  r.boundary_flux = f.boundary_flux;
  r.notes = f.derived;
  r.notes.insert(r.notes.end(), method_notes.begin(), method_notes.end());
  return r;
}

}  // namespace hsgsim::compartments
