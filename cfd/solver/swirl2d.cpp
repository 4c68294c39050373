#include "cfd/solver/swirl2d.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace hsgsim::cfd {

double swirl_lever(const Grid2D& g, int i) { return g.geometry() == Geometry2D::axisymmetric ? g.xc(i) : 1.0; }

void swirl_faces(const SwirlProblem2D& p, SwirlFaces& f) {
  if (!p.grid || !p.wall_w) throw std::invalid_argument("swirl: grid and wall_w are required");
  const Grid2D& g = *p.grid;
  const int nx = g.nx(), ny = g.ny(), n = g.cells();
  if (p.mu.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument(fmt::format("swirl: {} cells but mu {}", n, p.mu.size()));
  for (int c = 0; c < n; ++c)
    if (!(p.mu[static_cast<std::size_t>(c)] > 0.0) || !std::isfinite(p.mu[static_cast<std::size_t>(c)]))
      throw std::invalid_argument(fmt::format("swirl: mu = {} Pa s in cell {}; allowed: finite and > 0", p.mu[static_cast<std::size_t>(c)], c));
  if (p.mu_x.empty() != p.mu_y.empty() ||
      (!p.mu_x.empty() && (p.mu_x.size() != static_cast<std::size_t>((nx + 1) * ny) || p.mu_y.size() != static_cast<std::size_t>(nx * (ny + 1)))))
    throw std::invalid_argument(fmt::format("swirl: face viscosities {} and {}; allowed: both empty, or {} and {}", p.mu_x.size(), p.mu_y.size(),
                                            (nx + 1) * ny, nx * (ny + 1)));
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  for (int j = 0; j < ny && !p.mu_x.empty(); ++j)
    for (int i = 1; i < nx; ++i)
      if (!positive(p.mu_x[static_cast<std::size_t>(j * (nx + 1) + i)]))
        throw std::invalid_argument(fmt::format("swirl: mu = {} Pa s on the r-face ({}, {}); allowed: finite and > 0", p.mu_x[static_cast<std::size_t>(j * (nx + 1) + i)], i, j));
  for (int j = 1; j < ny && !p.mu_y.empty(); ++j)
    for (int i = 0; i < nx; ++i)
      if (!positive(p.mu_y[static_cast<std::size_t>(j * nx + i)]))
        throw std::invalid_argument(fmt::format("swirl: mu = {} Pa s on the z-face ({}, {}); allowed: finite and > 0", p.mu_y[static_cast<std::size_t>(j * nx + i)], i, j));
  for (int s = 0; s < 4; ++s) {
    const std::size_t want = static_cast<std::size_t>(s < 2 ? ny : nx);
    if (!p.wall_mu[static_cast<std::size_t>(s)].empty() && p.wall_mu[static_cast<std::size_t>(s)].size() != want)
      throw std::invalid_argument(fmt::format("swirl: wall viscosity of side {} has {} values, not {}", s, p.wall_mu[static_cast<std::size_t>(s)].size(), want));
  }
  const bool axi = g.geometry() == Geometry2D::axisymmetric;
  const auto& xf = g.x_edges();
  const auto& yf = g.y_edges();
  const bool axis = axi && xf.front() == 0.0;
  auto R = [&](double r) { return axi ? r : 1.0; };  // the lever arm (Cartesian: 1)
  auto mu = [&](int c) { return p.mu[static_cast<std::size_t>(c)]; };
  auto wall_mu = [&](Side s, int k, int c) {
    const auto& v = p.wall_mu[static_cast<std::size_t>(s)];
    return v.empty() ? mu(c) : v[static_cast<std::size_t>(k)];
  };
  f.to_inner.assign(static_cast<std::size_t>((nx + 1) * ny), 0.0);
  f.to_outer.assign(f.to_inner.size(), 0.0);
  f.z.assign(static_cast<std::size_t>(nx * (ny + 1)), 0.0);
  for (int s = 0; s < 4; ++s) f.wall[static_cast<std::size_t>(s)].assign(s == 0 && axis ? 0 : static_cast<std::size_t>(s < 2 ? ny : nx), 0.0);
  f.b.setZero(n);
  f.walls.clear();
  auto harmonic = [](double a, double c) { return 2.0 * a * c / (a + c); };
  const bool faces = !p.mu_x.empty();
  for (int j = 0; j < ny; ++j) {
    // r-face between cells a (inside) and c (outside) at radius rf, distance d:
    //   tau_rt = mu_f rf (w_c/r_c - w_a/r_a)/d; torque = rf tau A (outward from a)
    for (int i = 1; i < nx; ++i) {
      const int a = g.cell(i - 1, j), c = g.cell(i, j);
      const double rf = xf[static_cast<std::size_t>(i)], muf = faces ? p.mu_x[static_cast<std::size_t>(j * (nx + 1) + i)] : harmonic(mu(a), mu(c));
      const double k = R(rf) * muf * (axi ? rf : 1.0) * g.area_x(i, j) / (g.xc(i) - g.xc(i - 1));
      const auto at = static_cast<std::size_t>(j * (nx + 1) + i);
      f.to_inner[at] = axi ? k / g.xc(i - 1) : k;
      f.to_outer[at] = axi ? k / g.xc(i) : k;
    }
    // west wall (not on the axis) and east wall: w_wall at the face, half a cell away
    auto wall_r = [&](Side side, int i_cell, int i_face, double rf, double dist) {
      const int a = g.cell(i_cell, j);
      const double ra = g.xc(i_cell);
      const double ww = p.wall_w(rf, g.yc(j));
      const double k = R(rf) * wall_mu(side, j, a) * (axi ? rf : 1.0) * g.area_x(i_face, j) / dist;
      // torque on the cell from the wall = k (w_w/r_w - w_a/r_a) (Cartesian: k (w_w - w_a))
      const double ca = axi ? k / ra : k, cw = axi ? k / rf : k;
      f.wall[static_cast<std::size_t>(side)][static_cast<std::size_t>(j)] = -ca;
      f.b(a) -= cw * ww;
      f.walls.push_back({side, a, -ca, cw * ww});
    };
    if (!axis) wall_r(Side::west, 0, 0, xf.front(), g.xc(0) - xf.front());
    wall_r(Side::east, nx - 1, nx, xf.back(), xf.back() - g.xc(nx - 1));
  }
  for (int i = 0; i < nx; ++i) {
    const double rc = g.xc(i);
    for (int j = 1; j < ny; ++j) {
      const int a = g.cell(i, j - 1), c = g.cell(i, j);
      const double muf = faces ? p.mu_y[static_cast<std::size_t>(j * nx + i)] : harmonic(mu(a), mu(c));
      f.z[static_cast<std::size_t>(j * nx + i)] = R(rc) * muf * g.area_y(i, j) / (g.yc(j) - g.yc(j - 1));
    }
    auto wall_z = [&](Side side, int j_cell, int j_face, double zf, double dist) {
      const int a = g.cell(i, j_cell);
      const double ww = p.wall_w(rc, zf);
      const double k = R(rc) * wall_mu(side, i, a) * g.area_y(i, j_face) / dist;
      f.wall[static_cast<std::size_t>(side)][static_cast<std::size_t>(i)] = -k;
      f.b(a) -= k * ww;
      f.walls.push_back({side, a, -k, k * ww});
    };
    wall_z(Side::south, 0, 0, yf.front(), g.yc(0) - yf.front());
    wall_z(Side::north, ny - 1, ny, yf.back(), yf.back() - g.yc(ny - 1));
  }
}

SwirlOperator swirl_viscous(const SwirlProblem2D& p) {
  SwirlFaces f;
  swirl_faces(p, f);
  const Grid2D& g = *p.grid;
  const int nx = g.nx(), ny = g.ny();
  SwirlOperator op;
  auto& T = op.triplets;
  T.reserve(static_cast<std::size_t>(5 * g.cells()));
  auto add = [&](int r, int c, double v) { T.emplace_back(r, c, v); };
  // each cell's row: sum of face torques (as coefficients of w) = b
  for (int j = 0; j < ny; ++j) {
    for (int i = 1; i < nx; ++i) {
      const int a = g.cell(i - 1, j), c = g.cell(i, j);
      const auto at = static_cast<std::size_t>(j * (nx + 1) + i);
      add(a, c, f.to_outer[at]);
      add(a, a, -f.to_inner[at]);
      add(c, a, f.to_inner[at]);
      add(c, c, -f.to_outer[at]);
    }
    if (!f.wall[0].empty()) add(g.cell(0, j), g.cell(0, j), f.wall[0][static_cast<std::size_t>(j)]);
    add(g.cell(nx - 1, j), g.cell(nx - 1, j), f.wall[1][static_cast<std::size_t>(j)]);
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 1; j < ny; ++j) {
      const int a = g.cell(i, j - 1), c = g.cell(i, j);
      const double k = f.z[static_cast<std::size_t>(j * nx + i)];
      add(a, c, k);
      add(a, a, -k);
      add(c, a, k);
      add(c, c, -k);
    }
    add(g.cell(i, 0), g.cell(i, 0), f.wall[2][static_cast<std::size_t>(i)]);
    add(g.cell(i, ny - 1), g.cell(i, ny - 1), f.wall[3][static_cast<std::size_t>(i)]);
  }
  op.b = std::move(f.b);
  op.walls = std::move(f.walls);
  return op;
}

SwirlSolution solve_swirl(const SwirlProblem2D& p) {
  SwirlOperator op = swirl_viscous(p);
  const Grid2D& g = *p.grid;
  const int n = g.cells();
  if (p.source.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument(fmt::format("swirl: {} cells but source {}", n, p.source.size()));
  SwirlSolution s;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const int c = g.cell(i, j);
      const double t = swirl_lever(g, i) * g.volume(i, j) * p.source[static_cast<std::size_t>(c)];
      op.b(c) -= t;
      s.torque_sources += t;
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(op.triplets.begin(), op.triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("swirl: singular system");
  const Eigen::VectorXd w = lu.solve(op.b);
  s.w.assign(w.data(), w.data() + n);
  for (const auto& e : op.walls) s.torque_walls += e.k_cell * w(e.cell) + e.k_wall;
  return s;
}

}  // namespace hsgsim::cfd
