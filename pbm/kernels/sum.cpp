//! Sum (Golovin) kernel beta = beta_1 (u + u') on total granule mass u = x + y [kg];
//! beta_1 in m^3/(kg s). Golovin (1963); Scott (1968) J. Atmos. Sci. 25, 54.
#include "pbm/kernels/kernel.hpp"

namespace hsgsim::pbm {
namespace {
class SumKernel final : public Kernel {
 public:
  std::string name() const override { return "sum"; }
  double shape(double x1, double y1, double x2, double y2) const override { return x1 + y1 + x2 + y2; }
  std::string scale_unit() const override { return "m3/(kg s)"; }
};
}  // namespace
std::unique_ptr<Kernel> make_sum_kernel(const KernelParams&) { return std::make_unique<SumKernel>(); }
}  // namespace hsgsim::pbm
