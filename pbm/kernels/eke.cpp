//! EKE kernel (thesis Eq. 8.4; Hounslow 1998; Tan et al. 2004):
//!   beta_hat(l, l') = (l + l')^2 sqrt(1/l^3 + 1/l'^3)   [m^0.5]
//! with l the equivalent sphere diameter of each granule (granule_diameter()). The scale
//! beta0 [m^2.5/s] (Eq. 8.5) comes from the compartment, so beta is in m^3/s.
//! Homogeneous of degree 1/2 in l, 1/6 in volume: no gelation.
#include <cmath>

#include "pbm/kernels/kernel.hpp"

namespace hsgsim::pbm {
namespace {
class EkeKernel final : public Kernel {
 public:
  explicit EkeKernel(const KernelParams& p) : p_(p) {}
  std::string name() const override { return "eke"; }
  double shape(double x1, double y1, double x2, double y2) const override {
    const double l1 = granule_diameter(x1, y1, p_);
    const double l2 = granule_diameter(x2, y2, p_);
    const double s = l1 + l2;
    return s * s * std::sqrt(1.0 / (l1 * l1 * l1) + 1.0 / (l2 * l2 * l2));
  }
  std::string scale_unit() const override { return "m2.5/s"; }

 private:
  KernelParams p_;
};
}  // namespace
std::unique_ptr<Kernel> make_eke_kernel(const KernelParams& p) { return std::make_unique<EkeKernel>(p); }
}  // namespace hsgsim::pbm
