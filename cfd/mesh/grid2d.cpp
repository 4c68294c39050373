#include "cfd/mesh/grid2d.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::cfd {

std::vector<double> graded_edges(double a, double b, int n, double ratio, bool both) {
  if (n < 1 || !(b > a) || !(ratio > 0.0) || !std::isfinite(a) || !std::isfinite(b))
    throw std::invalid_argument(fmt::format("grid edges: {} cells over [{}, {}] with ratio {}; allowed: n >= 1, b > a, ratio > 0", n, a, b, ratio));
  std::vector<double> w(static_cast<std::size_t>(n));
  if (!both) {
    const double q = n > 1 ? std::pow(ratio, 1.0 / (n - 1)) : 1.0;
    for (int k = 0; k < n; ++k) w[static_cast<std::size_t>(k)] = std::pow(q, k);
  } else {
    const double half = 0.5 * (n - 1);
    const double q = n > 2 ? std::pow(ratio, 1.0 / half) : 1.0;
    for (int k = 0; k < n; ++k) w[static_cast<std::size_t>(k)] = std::pow(q, half - std::abs(k - half));
  }
  double total = 0.0;
  for (double x : w) total += x;
  std::vector<double> e(static_cast<std::size_t>(n) + 1, a);
  for (int k = 0; k < n; ++k) e[static_cast<std::size_t>(k) + 1] = e[static_cast<std::size_t>(k)] + (b - a) * w[static_cast<std::size_t>(k)] / total;
  e.back() = b;
  return e;
}

Grid2D::Grid2D(Geometry2D g, std::vector<double> x_edges, std::vector<double> y_edges, double depth)
    : g_(g), xf_(std::move(x_edges)), yf_(std::move(y_edges)), depth_(depth) {
  auto check = [](const std::vector<double>& e, const char* what) {
    if (e.size() < 2) throw std::invalid_argument(fmt::format("grid: {} needs at least 2 edges", what));
    for (std::size_t k = 1; k < e.size(); ++k)
      if (!(e[k] > e[k - 1]) || !std::isfinite(e[k]))
        throw std::invalid_argument(fmt::format("grid: {} edges must ascend; edge {} = {} after {}", what, k, e[k], e[k - 1]));
  };
  check(xf_, g == Geometry2D::axisymmetric ? "r" : "x");
  check(yf_, g == Geometry2D::axisymmetric ? "z" : "y");
  if (g == Geometry2D::axisymmetric && xf_.front() < 0.0)
    throw std::invalid_argument(fmt::format("grid: r starts at {} m; allowed: >= 0", xf_.front()));
  if (g == Geometry2D::cartesian && !(depth > 0.0)) throw std::invalid_argument(fmt::format("grid: depth {} m; allowed: > 0", depth));
  nx_ = static_cast<int>(xf_.size()) - 1;
  ny_ = static_cast<int>(yf_.size()) - 1;
}

FlowField Grid2D::flow_field() const {
  FlowField f;
  f.scene = "grid2d";
  f.attributes["geometry"] = g_ == Geometry2D::cartesian ? fmt::format("2D Cartesian, {} m deep", depth_)
                                                          : "2D axisymmetric (r, z), one full revolution";
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      f.cell_centre.push_back({xc(i), yc(j), 0.0});
      f.cell_volume.push_back(volume(i, j));
    }
  auto add = [&](int a, int b, std::array<double, 3> c, std::array<double, 3> n, double area, const char* patch) {
    f.owner.push_back(a);
    f.neighbour.push_back(b);
    f.face_centre.push_back(c);
    f.face_normal.push_back(n);
    f.face_area.push_back(area);
    f.phi_s.push_back(0.0);
    f.boundary_patch.emplace_back(patch);
  };
  const bool on_axis = g_ == Geometry2D::axisymmetric && xf_.front() == 0.0;
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i <= nx_; ++i) {
      const double x = xf_[static_cast<std::size_t>(i)];
      const std::array<double, 3> c{x, yc(j), 0.0};
      if (i == 0) {
        if (!on_axis) add(cell(0, j), -1, c, {-1, 0, 0}, area_x(0, j), "west");
      } else if (i == nx_) {
        add(cell(nx_ - 1, j), -1, c, {1, 0, 0}, area_x(i, j), "east");
      } else {
        add(cell(i - 1, j), cell(i, j), c, {1, 0, 0}, area_x(i, j), "");
      }
    }
  for (int j = 0; j <= ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const std::array<double, 3> c{xc(i), yf_[static_cast<std::size_t>(j)], 0.0};
      if (j == 0) add(cell(i, 0), -1, c, {0, -1, 0}, area_y(i, 0), "south");
      else if (j == ny_) add(cell(i, ny_ - 1), -1, c, {0, 1, 0}, area_y(i, j), "north");
      else add(cell(i, j - 1), cell(i, j), c, {0, 1, 0}, area_y(i, j), "");
    }
  f.validate();
  return f;
}

}  // namespace hsgsim::cfd
