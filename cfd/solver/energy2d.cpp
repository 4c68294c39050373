#include "cfd/solver/energy2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace hsgsim::cfd {

namespace {
// The terms of the system to sink(row, column, value) and its right side into b.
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
  // Row by row, each row's entries in the order of its columns (c - nx, c - 1, c, c + 1,
  // c + nx), each once. A face between cells P < N with conduction kf and convection C (along
  // +x / +y; upwind, both directions always emitted, one of them 0, so that the pattern does
  // not depend on the flux signs) gives row P kf + max(C, 0) on the diagonal and -kf - max(-C, 0)
  // at N, row N kf + max(-C, 0) and -kf - max(C, 0) at P. The diagonal sums diag_c, then the
  // faces west, east, south, north, then the walls west, east, south, north. Each face is
  // evaluated once: the x-face between two cells carried along the row, the y-faces of the
  // row above kept for it.
  struct Face {
    double kf = 0.0, cp = 0.0, cm = 0.0;
  };
  auto conv = [&](std::size_t f) { return e.convection.empty() ? 0.0 : e.convection[f]; };
  auto face = [&](int P, int N, double C, double area, double dist) {
    return Face{0.5 * (e.kappa[static_cast<std::size_t>(P)] + e.kappa[static_cast<std::size_t>(N)]) * area / dist, std::max(C, 0.0), std::max(-C, 0.0)};
  };
  auto x_face = [&](int i, int j) {  // between cells (i - 1, j) and (i, j)
    return face(g.cell(i - 1, j), g.cell(i, j), conv(static_cast<std::size_t>(j * (nx + 1) + i)), g.area_x(i, j), g.xc(i) - g.xc(i - 1));
  };
  auto y_face = [&](int i, int j) {  // between cells (i, j - 1) and (i, j)
    return face(g.cell(i, j - 1), g.cell(i, j), conv(nxf + static_cast<std::size_t>(j * nx + i)), g.area_y(i, j), g.yc(j) - g.yc(j - 1));
  };
  auto wall = [&](int c, double area, double dist, double tw, double& diag) {
    const double k = e.kappa[static_cast<std::size_t>(c)] * area / dist;
    diag += k;
    b(c) += k * tw;
  };
  std::vector<Face> below(static_cast<std::size_t>(nx)), above(static_cast<std::size_t>(nx));  // the y-faces under and over the row
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) above[static_cast<std::size_t>(i)] = j + 1 < ny ? y_face(i, j + 1) : Face{};
    Face west;  // the x-face left of cell i
    for (int i = 0; i < nx; ++i) {
      const int c = g.cell(i, j);
      const Face east = i + 1 < nx ? x_face(i + 1, j) : Face{};
      const Face& south = below[static_cast<std::size_t>(i)];
      const Face& north = above[static_cast<std::size_t>(i)];
      double diag = e.diag[static_cast<std::size_t>(c)];
      if (i > 0) diag += west.kf, diag += west.cm;
      if (i + 1 < nx) diag += east.kf, diag += east.cp;
      if (j > 0) diag += south.kf, diag += south.cm;
      if (j + 1 < ny) diag += north.kf, diag += north.cp;
      if (e.wall_theta) {
        if (i == 0 && !axis) wall(c, g.area_x(0, j), g.xc(0) - xf.front(), e.wall_theta(xf.front(), g.yc(j)), diag);
        if (i == nx - 1) wall(c, g.area_x(nx, j), xf.back() - g.xc(nx - 1), e.wall_theta(xf.back(), g.yc(j)), diag);
        if (j == 0) wall(c, g.area_y(i, 0), g.yc(0) - yf.front(), e.wall_theta(g.xc(i), yf.front()), diag);
        if (j == ny - 1) wall(c, g.area_y(i, ny), yf.back() - g.yc(ny - 1), e.wall_theta(g.xc(i), yf.back()), diag);
      }
      if (j > 0) add(c, c - nx, -south.kf - south.cp);
      if (i > 0) add(c, c - 1, -west.kf - west.cp);
      add(c, c, diag);
      if (i + 1 < nx) add(c, c + 1, -east.kf - east.cm);
      if (j + 1 < ny) add(c, c + nx, -north.kf - north.cm);
      west = east;
    }
    std::swap(below, above);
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
