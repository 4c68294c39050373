#pragma once
//! \file pbm/mechanisms/aggregation.hpp
//! Aggregation by the two-dimensional cell average technique (CAT).
//!
//!   dN_c/dt = B_c - N_c sum_d beta(c, d) N_d,
//!   birth: every pair (a, b), a <= b, aggregates at rate w_ab beta(a, b) N_a N_b
//!   (w = 1/2 for a = b, else 1) into the cell c holding (x_a + x_b, y_a + y_b).
//!
//! CAT (Kumar et al. 2006 Chem. Eng. Sci. 61, 3327; 2D: Kumar et al. 2008 Comput. Chem.
//! Eng. 32, 1810): births are first summed per cell as number B_c and masses X_c, Y_c; the
//! cell-average point (X_c/B_c, Y_c/B_c) is then split onto the four surrounding pivots with
//! bilinear weights, which keep number, solid and liquid mass exactly. Births beyond the
//! last section go to the outside accumulators (pbm::Layout), so the total mass is kept to
//! round-off and the mass that left the grid is reported.
//!
//! Performance: the pair -> target table (grouped by target cell), the kernel shape and the
//! pair masses are precomputed; compartments are innermost; the per-compartment kernel
//! scale multiplies once per cell. aggregation_rates_reference() is the plain double loop
//! kept as the verification reference.
//!
//! The rates are evaluated on max(N, 0) (CVODE accepts tiny negative values, |N| < 0.1 atol,
//! under its positivity constraint); with it, births are never negative and the mass
//! balance holds for every state the integrator visits. Not thread-safe (scratch buffers).

#include <vector>

#include <Eigen/Core>

#include "pbm/grid.hpp"
#include "pbm/kernels/kernel.hpp"
#include "pbm/mechanisms/mechanism.hpp"

namespace hsgsim::pbm {

class Aggregation final : public Mechanism {
 public:
  //! scale: the kernel scale s_k per compartment (pbm::Kernel), size K, each >= 0.
  Aggregation(const Grid& grid, const Kernel& kernel, std::vector<double> scale);

  [[nodiscard]] std::string name() const override { return "aggregation"; }
  void add_rates(double t, const double* y, double* dydt) const override;
  void add_jacobian_diagonal(double t, const double* y, double* diag) const override;
  [[nodiscard]] Balances balances(double) const override { return {false, true, true}; }

  [[nodiscard]] std::size_t pair_count() const { return a_.size() + out_a_.size(); }
  [[nodiscard]] const std::vector<double>& scale() const { return scale_; }
  //! New kernel scales (same K, each finite and >= 0), keeping the pair tables: a process
  //! carries beta0 along the growth between flows without reassembling the model.
  void set_scale(std::vector<double> scale);

 private:
  void birth_into(int c, const double* y, double* B, double* X, double* Y) const;
  using BirthFn = void (*)(std::size_t, std::size_t, const int*, const int*, const double*, const double*,
                           const double*, const double*, int, double*, double*, double*);
  static BirthFn pick_births(int K);
  using SumFn = void (*)(int, const double*, const double*, int, double*);
  static SumFn pick_sums(int K);

  Grid grid_;
  Layout layout_;
  std::vector<double> scale_;
  Eigen::MatrixXd shape_;  // cells x cells kernel shape beta_hat
  // pairs with a target inside the grid, grouped by target: [start_[c], start_[c+1])
  std::vector<int> start_, a_, b_;
  std::vector<double> w_, px_, py_;  // w_ab * beta_hat_ab, pair solid and liquid mass
  std::vector<double> self_a_, self_b_;  // share of the pair's split on a's and b's own pivot
  // pairs whose aggregate lies beyond the grid
  std::vector<int> out_a_, out_b_;
  std::vector<double> out_w_, out_px_, out_py_;
  BirthFn births_ = nullptr;  // the birth loop for this compartment count
  SumFn sums_ = nullptr;      // the collision sums for this compartment count
  mutable Eigen::MatrixXd scratch_;   // K x cells: sum_d beta_hat(c, d) N_d
  mutable Eigen::MatrixXd positive_;  // K x cells: max(N, 0)
};

//! The naive reference: a double loop over all ordered cell pairs evaluating the kernel on
//! the fly, locating each aggregate and splitting each cell's births as CAT does. Slow;
//! for verification and the benchmark only.
void aggregation_rates_reference(const Grid& grid, const Kernel& kernel, const std::vector<double>& scale,
                                 const double* y, double* dydt);

}  // namespace hsgsim::pbm
