//! Product kernel beta = beta_2 u u' on total granule mass u = x + y [kg]; beta_2 in
//! m^3/(kg^2 s). Gels at t_g = 1/(beta_2 M2(0)) (Leyvraz & Tschudi 1981).
#include "pbm/kernels/kernel.hpp"

namespace hsgsim::pbm {
namespace {
class ProductKernel final : public Kernel {
 public:
  std::string name() const override { return "product"; }
  double shape(double x1, double y1, double x2, double y2) const override { return (x1 + y1) * (x2 + y2); }
  std::string scale_unit() const override { return "m3/(kg2 s)"; }
};
}  // namespace
std::unique_ptr<Kernel> make_product_kernel(const KernelParams&) { return std::make_unique<ProductKernel>(); }
}  // namespace hsgsim::pbm
