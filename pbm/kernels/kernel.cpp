#include "pbm/kernels/kernel.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace hsgsim::pbm {

double granule_diameter(double x, double y, const KernelParams& p) {
  const double v = (x / p.solid_density + y / p.liquid_density) / (1.0 - p.porosity);
  return std::cbrt(6.0 * v / std::numbers::pi);
}

namespace {
using Factory = std::unique_ptr<Kernel> (*)(const KernelParams&);
// The name table: adding a kernel is one file in pbm/kernels/ and one line here.
const std::vector<std::pair<std::string, Factory>>& table() {
  static const std::vector<std::pair<std::string, Factory>> t = {
      {"constant", &make_constant_kernel},
      {"sum", &make_sum_kernel},
      {"product", &make_product_kernel},
      {"eke", &make_eke_kernel},
  };
  return t;
}
}  // namespace

const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, f] : table()) n.push_back(k);
    return n;
  }();
  return names;
}

std::unique_ptr<Kernel> make_kernel(const std::string& name, const KernelParams& p) {
  for (const auto& [k, f] : table())
    if (k == name) return f(p);
  throw std::invalid_argument(fmt::format("aggregation kernel '{}' is unknown; allowed: {}", name,
                                          fmt::join(kernel_names(), ", ")));
}

}  // namespace hsgsim::pbm
