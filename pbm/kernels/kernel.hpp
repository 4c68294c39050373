#pragma once
//! \file pbm/kernels/kernel.hpp
//! Aggregation kernels. A kernel is split into a size-dependent shape beta_hat(a, b) and a
//! per-compartment scale s_k, beta_k(a, b) = s_k * beta_hat(a, b), so the shape can be
//! tabulated once per grid and the scale carries the flow information:
//!
//! | name     | beta_hat                              | scale s_k         | unit of s_k    |
//! |----------|---------------------------------------|-------------------|----------------|
//! | constant | 1                                     | rate              | m^3/s          |
//! | sum      | (x + y) + (x' + y')                   | rate              | m^3/(kg s)     |
//! | product  | (x + y)(x' + y')                      | rate              | m^3/(kg^2 s)   |
//! | eke      | (l + l')^2 sqrt(1/l^3 + 1/l'^3)       | beta0_k           | m^2.5/s        |
//!
//! x, x' are solid masses, y, y' liquid masses [kg]; l is the granule diameter [m] of a
//! sphere of volume (x/rho_s + y/rho_l)/(1 - porosity). EKE: equipartition-of-kinetic-energy
//! kernel, Hounslow (1998) Kona 16, 179; Tan et al. (2004) Powder Technol. 142, 103; thesis
//! Eqs. 8.2 and 8.4.

#include <memory>
#include <string>
#include <vector>

namespace hsgsim::pbm {

struct KernelParams {
  double solid_density = 1500.0;   //!< rho_s [kg/m^3]
  double liquid_density = 1000.0;  //!< rho_l [kg/m^3]
  double porosity = 0.0;           //!< intragranular porosity [-], 0 <= eps < 1
};

//! Equivalent sphere diameter [m] of a granule of solid mass x and liquid mass y [kg].
[[nodiscard]] double granule_diameter(double x, double y, const KernelParams& p);

class Kernel {
 public:
  virtual ~Kernel() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  //! The size-dependent part beta_hat for granules (x1, y1) and (x2, y2); symmetric.
  [[nodiscard]] virtual double shape(double x1, double y1, double x2, double y2) const = 0;
  //! SI unit of the scale that multiplies shape() (e.g. "m3/s").
  [[nodiscard]] virtual std::string scale_unit() const = 0;
};

std::unique_ptr<Kernel> make_constant_kernel(const KernelParams&);
std::unique_ptr<Kernel> make_sum_kernel(const KernelParams&);
std::unique_ptr<Kernel> make_product_kernel(const KernelParams&);
std::unique_ptr<Kernel> make_eke_kernel(const KernelParams&);

//! Kernel by name; throws std::invalid_argument listing kernel_names() for an unknown name.
std::unique_ptr<Kernel> make_kernel(const std::string& name, const KernelParams& p);
const std::vector<std::string>& kernel_names();

}  // namespace hsgsim::pbm
