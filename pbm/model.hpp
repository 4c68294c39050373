#pragma once
//! \file pbm/model.hpp
//! The population balance of K compartments (thesis Eq. 8.1):
//!
//!   dN_k/dt = aggregation_k + layering_k + rewetting_k + nucleation_k
//!             + sum_l (Q_lk / V_k) N_l - (sum_l Q_kl / V_k) N_k,
//!
//! N_k the number concentration per grid cell [1/m^3 of compartment k]. The exchange is the
//! same linear K x K operator E on every grid cell, so the Jacobian is (dense aggregation
//! block per compartment) + (E on every cell). The preconditioner keeps E exactly and the
//! diagonal of every mechanism's Jacobian: per grid cell one K x K system
//! (I - gamma (E + diag_k)), factorised once per setup; GMRES supplies the rest.
//!
//! Invariants: every mechanism's rates keep what it must keep to round-off (aggregation:
//! solid and liquid mass with the outside accumulators; growth and exchange: number). An
//! inexact Newton-Krylov step would move a linear invariant by the linear residual, so the
//! model declares its invariants (invariants()) and the integrator projects every Newton
//! correction onto them: the integrated invariants hold to round-off.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "compartments/network.hpp"
#include "pbm/grid.hpp"
#include "pbm/mechanisms/mechanism.hpp"
#include "pbm/ode_problem.hpp"
#include "pbm/state.hpp"

namespace hsgsim::pbm {

class Model final : public OdeProblem {
 public:
  //! network: volumes and flows (validated here); exchange is included when any Q > 0.
  Model(Grid grid, const compartments::Network& network);

  void add(std::unique_ptr<Mechanism> m);

  [[nodiscard]] const Grid& grid() const { return grid_; }
  [[nodiscard]] const Layout& layout() const { return layout_; }
  [[nodiscard]] int compartments() const { return layout_.K; }
  [[nodiscard]] const std::vector<double>& volume() const { return volume_; }
  [[nodiscard]] bool has_exchange() const { return exchange_; }
  [[nodiscard]] const Eigen::MatrixXd& exchange_matrix() const { return E_; }
  [[nodiscard]] std::vector<std::string> mechanism_names() const;
  //! Sets the aggregation mechanism's kernel scale per compartment (pbm::Aggregation::set_scale);
  //! false when the model has no aggregation.
  bool set_kernel_scale(const std::vector<double>& scale);

  [[nodiscard]] std::size_t size() const override { return layout_.size(); }
  void rhs(double t, const double* y, double* ydot) const override;
  bool precondition_setup(double t, const double* y, double gamma) override;
  void precondition_solve(const double* r, double* z) const override;
  [[nodiscard]] std::vector<double> breakpoints() const override;
  //! Mechanisms are switched on and off (time windows) by the segment's midpoint, so a
  //! window's end point belongs to the segment being integrated, not to the next one.
  void begin_segment(double t0, double t1) override;
  //! Number, solid and liquid mass (with the outside accumulators) wherever no active
  //! mechanism makes their rate depend on the state (pbm::Balances): per compartment
  //! without exchange, volume-weighted over all compartments with it.
  [[nodiscard]] const std::vector<LinearInvariant>& invariants() const override { return invariants_; }

 private:
  Grid grid_;
  Layout layout_;
  std::vector<double> volume_;
  Eigen::MatrixXd E_;  // K x K: E(k, l) = Q_lk / V_k (l != k), E(k, k) = -outflow_k / V_k
  bool exchange_ = false;
  double segment_time_ = 0.0;  // a time inside the current segment (mechanism windows)
  std::vector<std::unique_ptr<Mechanism>> mech_;
  std::vector<LinearInvariant> invariants_;
  // preconditioner
  std::vector<double> diag_;
  std::vector<double> pdiag_;  // no exchange: 1 / (1 - gamma d)
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> plu_;

};

}  // namespace hsgsim::pbm
