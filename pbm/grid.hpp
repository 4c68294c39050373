#pragma once
//! \file pbm/grid.hpp
//! Sectional grids of the population balance: one Axis per internal coordinate (granule
//! solid mass, granule liquid mass), and their tensor product Grid.
//!
//! An Axis has n sections [e_i, e_{i+1}) with geometric edges e_i = min * ratio^i and
//! pivots at the arithmetic midpoints x_i = (e_i + e_{i+1})/2, so pivots are geometric too
//! (x_{i+1} = ratio * x_i) and two granules at pivot x_i make one at 2 x_i, which is pivot
//! x_{i+1} exactly when ratio = 2. The liquid axis starts at zero: its first section is
//! [0, min) with its pivot at 0 (dry granules), the others are geometric from min.
//! A one-section axis with pivot 0 ("none") stands for an untracked coordinate (1D model).

#include <string>
#include <vector>

namespace hsgsim::pbm {

class Axis {
 public:
  //! Geometric axis: n sections, first lower edge `min` (> 0), edge ratio `ratio` (> 1).
  //! With from_zero, the first section is [0, min) with pivot 0 and the n-1 others are
  //! geometric from min.
  static Axis geometric(double min, double ratio, int n, bool from_zero = false);
  //! The untracked coordinate: one section, pivot 0.
  static Axis none();

  [[nodiscard]] int size() const { return static_cast<int>(pivot_.size()); }
  [[nodiscard]] bool tracked() const { return tracked_; }
  [[nodiscard]] bool from_zero() const { return from_zero_; }
  [[nodiscard]] double ratio() const { return ratio_; }
  [[nodiscard]] const std::vector<double>& edges() const { return edge_; }    //!< n+1 [kg]
  [[nodiscard]] const std::vector<double>& pivots() const { return pivot_; }  //!< n [kg]
  [[nodiscard]] double pivot(int i) const { return pivot_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double edge(int i) const { return edge_[static_cast<std::size_t>(i)]; }
  //! The pivot one section beyond the last (ratio * last pivot): where mass that leaves
  //! the grid is booked, so that the outside reservoir keeps mass exactly.
  [[nodiscard]] double virtual_pivot() const;

  //! Section index holding v: 0..n-1, or n when v >= the upper edge. Values below the
  //! first edge map to 0 (they only arise from round-off on a from-zero axis).
  [[nodiscard]] int locate(double v) const;

 private:
  std::vector<double> edge_, pivot_;
  double ratio_ = 1.0;
  bool from_zero_ = false;
  bool tracked_ = true;
};

//! Tensor-product grid: cell c = i * nl + j holds granules with solid mass in section i and
//! liquid mass in section j.
class Grid {
 public:
  Grid(Axis solid, Axis liquid);
  [[nodiscard]] const Axis& solid() const { return solid_; }
  [[nodiscard]] const Axis& liquid() const { return liquid_; }
  [[nodiscard]] int ns() const { return solid_.size(); }
  [[nodiscard]] int nl() const { return liquid_.size(); }
  [[nodiscard]] int cells() const { return ns() * nl(); }
  [[nodiscard]] int cell(int i, int j) const { return i * nl() + j; }
  [[nodiscard]] bool two_dimensional() const { return liquid_.tracked(); }
  [[nodiscard]] double xs(int c) const { return solid_.pivot(c / nl()); }  //!< solid pivot [kg]
  [[nodiscard]] double yl(int c) const { return liquid_.pivot(c % nl()); } //!< liquid pivot [kg]

 private:
  Axis solid_, liquid_;
};

//! Four-pivot (bilinear) cell-average split of a point (x, y) lying in cell (i, j):
//! weights w on pivots (i0..i0+1) x (j0..j0+1) reproduce number, x and y (and x*y)
//! exactly. An index equal to the axis size means "beyond the grid". A point below the
//! first solid pivot (only the initial distribution's part below it) has no pivot on its
//! left: it is booked on the first pivot with its number scaled by x/x_0, which keeps its
//! solid mass, and with all its liquid (the liquid point scaled by x_0/x).
struct Split {
  int i[2];
  int j[2];
  double wi[2];  //!< weights along the solid axis, sum 1
  double wj[2];  //!< weights along the liquid axis, sum 1
};
//! Split for a point (x, y) whose section indices are (ic, jc) (both inside the grid).
[[nodiscard]] Split cell_average_split(const Grid& g, int ic, int jc, double x, double y);

}  // namespace hsgsim::pbm
