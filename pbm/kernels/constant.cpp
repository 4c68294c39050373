//! Constant kernel beta = beta_c [m^3/s]: Smoluchowski's solvable case, for verification.
#include "pbm/kernels/kernel.hpp"

namespace hsgsim::pbm {
namespace {
class ConstantKernel final : public Kernel {
 public:
  std::string name() const override { return "constant"; }
  double shape(double, double, double, double) const override { return 1.0; }
  std::string scale_unit() const override { return "m3/s"; }
};
}  // namespace
std::unique_ptr<Kernel> make_constant_kernel(const KernelParams&) { return std::make_unique<ConstantKernel>(); }
}  // namespace hsgsim::pbm
