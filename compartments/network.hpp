#pragma once
//! \file compartments/network.hpp
//! The Network contract (compartments -> pbm): K well-mixed compartments with volumes and
//! the exchange flows between them. See ARCHITECTURE.md, "The two contracts".
//!
//! Units: volume m^3, flows m^3/s, beta0 m^2.5/s, theta m^2/s^2, alpha_s dimensionless.
//! Q(k,l) is the volumetric flow from compartment k to compartment l (row k = flows out
//! of k); the diagonal is ignored and must be zero.

#include <string>
#include <vector>

namespace hsgsim::compartments {

struct Network {
  std::vector<std::string> name;   //!< K names (may be generated: "c0", "c1", ...)
  std::vector<double> volume;      //!< V_k [m^3], > 0
  std::vector<double> alpha_s;     //!< solids volume fraction [-], NaN where unknown
  std::vector<double> beta0;       //!< aggregation-rate prefactor [m^2.5/s], NaN where unknown
  std::vector<double> theta;       //!< granular temperature [m^2/s^2], NaN where unknown
  //! Rate-equivalent beta0 [m^2.5/s]: sum_i beta0_i alpha_i^2 V_i / (alpha_s^2 V) over the
  //! compartment's cells. With the granules spread in proportion to the solids (N_i ~ alpha_i,
  //! as they follow the flow), a well-mixed compartment of this beta0 aggregates exactly as fast
  //! as its cells together (the EKE rate per volume is beta0 N^2); the solids-weighted beta0
  //! underestimates it by <alpha^2>/<alpha>^2 where dense and dilute cells share a compartment.
  //! Empty or NaN: unknown.
  std::vector<double> beta0_rate;
  std::vector<double> Q;           //!< K*K row-major, Q[k*K+l] = flow k->l [m^3/s]
  std::vector<int> cell_compartment; //!< optional: CFD cell -> compartment id

  [[nodiscard]] int size() const { return static_cast<int>(volume.size()); }
  [[nodiscard]] double flow(int k, int l) const { return Q[static_cast<std::size_t>(k * size() + l)]; }

  //! Sum over l of Q(k,l): the total outflow of k [m^3/s].
  [[nodiscard]] double outflow(int k) const;
  //! Sum over l of Q(l,k): the total inflow to k [m^3/s].
  [[nodiscard]] double inflow(int k) const;
  //! max_k |inflow - outflow| / max(total throughput, tiny): 0 for a balanced network.
  [[nodiscard]] double relative_imbalance() const;

  //! Throws std::invalid_argument naming the offending entry when sizes disagree, a
  //! volume is not positive and finite, a flow is negative or not finite, or the
  //! diagonal of Q is non-zero.
  void validate() const;

  //! One well-mixed compartment of volume v (the default when a case names none).
  static Network single(double v = 1.0);
};

}  // namespace hsgsim::compartments
