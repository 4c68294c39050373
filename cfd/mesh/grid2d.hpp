#pragma once
//! \file cfd/mesh/grid2d.hpp
//! Structured 2D grids for the transient solver (issue 4): Cartesian (x, y) with a depth,
//! or axisymmetric (r, z) for one full revolution (swirl is the third velocity component).
//! Cells (i, j), i along x or r, j along y or z, index c = j nx + i. Edges may be graded
//! geometrically towards one or both walls (the dense sheared layers).
//!
//!   Cartesian:    V = dx dy depth,              A_x = dy depth,            A_y = dx depth
//!   axisymmetric: V = pi (r_e^2 - r_w^2) dz,    A_r = 2 pi r_face dz,      A_z = pi (r_e^2 - r_w^2)

#include <numbers>
#include <vector>

#include "cfd/field.hpp"

namespace hsgsim::cfd {

enum class Geometry2D { cartesian, axisymmetric };

//! The four boundaries of a structured 2D grid: west x = x_min (r_min, the axis at r = 0),
//! east x = x_max, south y = y_min, north y = y_max.
enum class Side { west = 0, east = 1, south = 2, north = 3 };

//! Edges of one axis: n cells over [a, b]; ratio = width of the last cell / width of the
//! first (1: uniform); both = true: graded symmetrically towards both ends (ratio = middle /
//! end width). Throws std::invalid_argument for n < 1, b <= a or ratio <= 0.
[[nodiscard]] std::vector<double> graded_edges(double a, double b, int n, double ratio = 1.0, bool both = false);

class Grid2D {
 public:
  //! x (or r) edges and y (or z) edges, ascending; an axisymmetric grid needs r >= 0.
  Grid2D(Geometry2D g, std::vector<double> x_edges, std::vector<double> y_edges, double depth = 1.0);

  [[nodiscard]] Geometry2D geometry() const { return g_; }
  [[nodiscard]] int nx() const { return nx_; }
  [[nodiscard]] int ny() const { return ny_; }
  [[nodiscard]] int cells() const { return nx_ * ny_; }
  [[nodiscard]] int cell(int i, int j) const { return j * nx_ + i; }
  [[nodiscard]] double depth() const { return depth_; }  //!< Cartesian depth [m]
  [[nodiscard]] double dx(int i) const { return xf_[static_cast<std::size_t>(i) + 1] - xf_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double dy(int j) const { return yf_[static_cast<std::size_t>(j) + 1] - yf_[static_cast<std::size_t>(j)]; }
  //! The area normal to y between x = a and x = b: pi (b^2 - a^2) axisymmetric, (b - a) depth Cartesian.
  [[nodiscard]] double y_area_between(double a, double b) const {
    return g_ == Geometry2D::cartesian ? (b - a) * depth_ : std::numbers::pi * (b * b - a * a);
  }
  [[nodiscard]] const std::vector<double>& x_edges() const { return xf_; }
  [[nodiscard]] const std::vector<double>& y_edges() const { return yf_; }
  [[nodiscard]] double xc(int i) const { return 0.5 * (xf_[static_cast<std::size_t>(i)] + xf_[static_cast<std::size_t>(i) + 1]); }
  [[nodiscard]] double yc(int j) const { return 0.5 * (yf_[static_cast<std::size_t>(j)] + yf_[static_cast<std::size_t>(j) + 1]); }
  [[nodiscard]] double volume(int i, int j) const {
    const double x0 = xf_[static_cast<std::size_t>(i)], x1 = xf_[static_cast<std::size_t>(i) + 1];
    return g_ == Geometry2D::cartesian ? (x1 - x0) * dy(j) * depth_ : std::numbers::pi * (x1 * x1 - x0 * x0) * dy(j);
  }
  //! Area of the face normal to x at edge i (0..nx) of row j [m^2] (0 on the axis).
  [[nodiscard]] double area_x(int i, int j) const {
    return g_ == Geometry2D::cartesian ? dy(j) * depth_ : 2.0 * std::numbers::pi * xf_[static_cast<std::size_t>(i)] * dy(j);
  }
  //! Area of the face normal to y at edge j (0..ny) of column i [m^2].
  [[nodiscard]] double area_y(int i, int /*j*/) const { return y_area_between(xf_[static_cast<std::size_t>(i)], xf_[static_cast<std::size_t>(i) + 1]); }
  //! The mesh part of a FlowField (no fields; phi_s = 0): interior faces owner -> neighbour
  //! along +x and +y, boundary faces named west, east, south, north (axisymmetric: axis for
  //! a west edge at r = 0, whose zero-area faces are left out).
  [[nodiscard]] FlowField flow_field() const;

 private:
  Geometry2D g_;
  std::vector<double> xf_, yf_;
  double depth_;
  int nx_, ny_;
};

}  // namespace hsgsim::cfd
