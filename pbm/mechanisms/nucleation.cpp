#include "pbm/mechanisms/nucleation.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

Nucleation::Nucleation(const Grid& grid, NucleationSpec spec)
    : grid_(grid), spec_(std::move(spec)), layout_{grid.cells(), static_cast<int>(spec_.factor.size())} {
  if (!(spec_.rate >= 0.0) || !std::isfinite(spec_.rate))
    throw std::invalid_argument(fmt::format("nucleation: rate = {} 1/(m3 s); allowed: finite and >= 0", spec_.rate));
  const Axis& s = grid_.solid();
  if (!(spec_.solid_mass >= s.pivot(0) && spec_.solid_mass <= s.pivot(s.size() - 1)))
    throw std::invalid_argument(fmt::format("nucleation: solid_mass = {:g} kg; allowed: between the first and last solid pivots [{:g}, {:g}] kg",
                                            spec_.solid_mass, s.pivot(0), s.pivot(s.size() - 1)));
  const Axis& l = grid_.liquid();
  if (!l.tracked() && spec_.liquid_mass != 0.0)
    throw std::invalid_argument(fmt::format("nucleation: liquid_mass = {:g} kg but the grid has no liquid axis", spec_.liquid_mass));
  if (l.tracked() && !(spec_.liquid_mass >= 0.0 && spec_.liquid_mass <= l.pivot(l.size() - 1)))
    throw std::invalid_argument(fmt::format("nucleation: liquid_mass = {:g} kg; allowed: [0, {:g}] kg (the last liquid pivot)",
                                            spec_.liquid_mass, l.pivot(l.size() - 1)));
  if (!(spec_.end > spec_.start))
    throw std::invalid_argument(fmt::format("nucleation: end = {} s must be after start = {} s", spec_.end, spec_.start));
  ic_ = s.locate(spec_.solid_mass);
  jc_ = l.locate(spec_.liquid_mass);
  if (ic_ >= s.size()) ic_ = s.size() - 1;  // x_n at the last pivot exactly
  if (jc_ >= l.size()) jc_ = l.size() - 1;
}

void Nucleation::add_rates(double t, const double*, double* dydt) const {
  if (!(t >= spec_.start && t < spec_.end)) return;
  for (int k = 0; k < layout_.K; ++k) {
    const double B = spec_.rate * spec_.factor[static_cast<std::size_t>(k)];
    deposit(grid_, layout_, ic_, jc_, k, B, B * spec_.solid_mass, B * spec_.liquid_mass, dydt);
  }
}

std::vector<double> Nucleation::breakpoints() const { return window_breakpoints(spec_.start, spec_.end); }

}  // namespace hsgsim::pbm
