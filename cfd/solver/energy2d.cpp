#include "cfd/solver/energy2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace hsgsim::cfd {

namespace {
// The terms of the system to sink(row, column, value) (repeats summed by the receiver) and
// its right side into b.
template <class Sink> void energy_terms(const EnergyAssembly2D& e, Sink&& add, Eigen::VectorXd& b) {
  if (!e.grid) throw std::invalid_argument("energy: a grid is required");
  const Grid2D& g = *e.grid;
  const int nx = g.nx(), ny = g.ny(), n = g.cells();
  const auto un = static_cast<std::size_t>(n);
  const std::size_t nxf = static_cast<std::size_t>((nx + 1) * ny), nf = nxf + static_cast<std::size_t>(nx * (ny + 1));
  if (e.kappa.size() != un || e.diag.size() != un || e.rhs.size() != un || (!e.convection.empty() && e.convection.size() != nf))
    throw std::invalid_argument(fmt::format("energy: {} cells and {} faces but kappa {}, diag {}, rhs {}, convection {}", n, nf, e.kappa.size(),
                                            e.diag.size(), e.rhs.size(), e.convection.size()));
  const auto& xf = g.x_edges();
  const auto& yf = g.y_edges();
  const bool axis = g.geometry() == Geometry2D::axisymmetric && xf.front() == 0.0;
  b = Eigen::Map<const Eigen::VectorXd>(e.rhs.data(), n);
  for (int c = 0; c < n; ++c) add(c, c, e.diag[static_cast<std::size_t>(c)]);
  auto face = [&](int P, int N, double C, double area, double dist) {
    const double kf = 0.5 * (e.kappa[static_cast<std::size_t>(P)] + e.kappa[static_cast<std::size_t>(N)]) * area / dist;
    add(P, P, kf);
    add(N, N, kf);
    add(P, N, -kf);
    add(N, P, -kf);
    // upwind, both directions always emitted (one of them 0): the pattern does not depend on
    // the flux signs
    const double cp = std::max(C, 0.0), cm = std::max(-C, 0.0);
    add(P, P, cp);
    add(N, P, -cp);
    add(N, N, cm);
    add(P, N, -cm);
  };
  auto conv = [&](std::size_t f) { return e.convection.empty() ? 0.0 : e.convection[f]; };
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i)
      face(g.cell(i - 1, j), g.cell(i, j), conv(static_cast<std::size_t>(j * (nx + 1) + i)), g.area_x(i, j), g.xc(i) - g.xc(i - 1));
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      face(g.cell(i, j - 1), g.cell(i, j), conv(nxf + static_cast<std::size_t>(j * nx + i)), g.area_y(i, j), g.yc(j) - g.yc(j - 1));
  if (e.wall_theta) {
    auto wall = [&](int c, double area, double dist, double tw) {
      const double k = e.kappa[static_cast<std::size_t>(c)] * area / dist;
      add(c, c, k);
      b(c) += k * tw;
    };
    for (int j = 0; j < ny; ++j) {
      if (!axis) wall(g.cell(0, j), g.area_x(0, j), g.xc(0) - xf.front(), e.wall_theta(xf.front(), g.yc(j)));
      wall(g.cell(nx - 1, j), g.area_x(nx, j), xf.back() - g.xc(nx - 1), e.wall_theta(xf.back(), g.yc(j)));
    }
    for (int i = 0; i < nx; ++i) {
      wall(g.cell(i, 0), g.area_y(i, 0), g.yc(0) - yf.front(), e.wall_theta(g.xc(i), yf.front()));
      wall(g.cell(i, ny - 1), g.area_y(i, ny), yf.back() - g.yc(ny - 1), e.wall_theta(g.xc(i), yf.back()));
    }
  }
}
}  // namespace

EnergySystem2D assemble_energy(const EnergyAssembly2D& e) {
  SparsityCache::Triplets T;
  EnergySystem2D s;
  energy_terms(e, [&T](int r, int c, double v) { T.emplace_back(r, c, v); }, s.b);
  s.A.resize(s.b.size(), s.b.size());
  s.A.setFromTriplets(T.begin(), T.end());
  return s;
}

const SparsityCache::Matrix& assemble_energy(const EnergyAssembly2D& e, SparsityCache& cache, Eigen::VectorXd& b) {
  return cache.assemble(static_cast<Eigen::Index>(e.kappa.size()),
                        [&](SparsityCache& sink) { energy_terms(e, [&sink](int r, int c, double v) { sink.add(r, c, v); }, b); });
}

EnergySolution solve_energy(const EnergyProblem2D& p, double theta_guess) {
  if (!p.grid || !p.closures || !p.wall_theta) throw std::invalid_argument("energy: grid, closures and wall_theta are required");
  const Grid2D& g = *p.grid;
  const auto n = static_cast<std::size_t>(g.cells());
  if (p.alpha.size() != n || p.production.size() != n || p.source.size() != n)
    throw std::invalid_argument(fmt::format("energy: {} cells but alpha {}, production {}, source {}", n, p.alpha.size(),
                                            p.production.size(), p.source.size()));
  const Closures& cl = *p.closures;
  const Material& m = cl.material();
  for (std::size_t c = 0; c < n; ++c)
    if (!(p.alpha[c] > 0.0 && p.alpha[c] < m.packing_limit))
      throw std::invalid_argument(fmt::format("energy: alpha = {} in cell {}; allowed: 0 < alpha < {}", p.alpha[c], c, m.packing_limit));
  if (!(theta_guess > 0.0)) throw std::invalid_argument(fmt::format("energy: Theta guess {} m2/s2; allowed: > 0", theta_guess));
  EnergySolution s;
  s.theta.assign(n, theta_guess);
  EnergyAssembly2D e;
  e.grid = &g;
  e.wall_theta = p.wall_theta;
  e.kappa.resize(n);
  e.diag.resize(n);
  e.rhs.resize(n);
  for (s.iterations = 1; s.iterations <= p.max_iterations; ++s.iterations) {
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const auto c = static_cast<std::size_t>(g.cell(i, j));
        const LocalState L = cl.at(p.alpha[c], s.theta[c], 0.0);
        const double V = g.volume(i, j);
        e.kappa[c] = L.conductivity;
        e.diag[c] = V * 1.5 * L.dissipation / s.theta[c];
        e.rhs[c] = V * (p.production[c] + p.source[c] + 0.5 * L.dissipation);
      }
    const EnergySystem2D sys = assemble_energy(e);
    const Eigen::SparseMatrix<double> A = sys.A;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
    if (lu.info() != Eigen::Success) {
      s.message = "singular system";
      return s;
    }
    const Eigen::VectorXd t = lu.solve(sys.b);
    double change = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      const double v = t(static_cast<Eigen::Index>(c));
      if (!(v > 0.0) || !std::isfinite(v)) {
        s.message = fmt::format("Theta = {} in cell {} at iteration {}", v, c, s.iterations);
        return s;
      }
      change = std::max(change, std::abs(v / s.theta[c] - 1.0));
      s.theta[c] = v;
    }
    if (change < p.tolerance) {
      s.converged = true;
      return s;
    }
  }
  s.message = fmt::format("no convergence in {} Picard iterations", p.max_iterations);
  return s;
}

}  // namespace hsgsim::cfd
