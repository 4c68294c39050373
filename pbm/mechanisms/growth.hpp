#pragma once
//! \file pbm/mechanisms/growth.hpp
//! Continuous growth along one internal coordinate: layering (solid mass grows) and
//! rewetting (liquid uptake). Every granule's mass on the chosen axis grows at
//!
//! | law      | dm/dt                        | rate unit     |
//! |----------|------------------------------|---------------|
//! | constant | G                            | kg/s          |
//! | mass     | sigma * x  (x: solid mass)   | 1/s           |
//! | surface  | k * pi * l^2 (l: diameter)   | kg/(m^2 s)    |
//!
//! The growth term -d(G n)/dm is discretised by a finite-volume scheme: number fluxes at
//! section edges from a Koren-limited (third-order where smooth) upwind reconstruction of the density per unit
//! ln(m) (bounded: no new extrema, N >= 0), first-order upwind next to the liquid axis' dry
//! section. Number is kept exactly; the flux through the upper edge goes to the outside
//! accumulators. The fluxes are computed from max(N, 0), so N >= 0 is invariant for the
//! semi-discrete system. On a geometric grid, mass-proportional growth is uniform advection in
//! ln(m): sigma t = ln(ratio) moves the distribution by one section.
//!
//! A spray (GrowthSpec::total > 0) fixes the mass flow instead of the rate: the law only says
//! how it is shared among the granules (surface: in proportion to pi l^2), and the rate is set
//! from the state at every evaluation, so the discrete scheme adds exactly `total` kg/s.

#include <limits>
#include <vector>

#include "pbm/grid.hpp"
#include "pbm/kernels/kernel.hpp"
#include "pbm/mechanisms/mechanism.hpp"

namespace hsgsim::pbm {

enum class GrowthAxis { solid, liquid };
enum class GrowthLaw { constant, mass, surface };

struct GrowthSpec {
  GrowthAxis axis = GrowthAxis::solid;
  GrowthLaw law = GrowthLaw::constant;
  double rate = 0.0;               //!< G, sigma or k (table above), >= 0
  std::vector<double> factor;      //!< per compartment multiplier (0 = off, 1 = on), size K
  double start = 0.0;              //!< active for start <= t < end [s]
  double end = std::numeric_limits<double>::infinity();
  KernelParams material;           //!< densities for the surface law's diameter
  //! > 0: a spray of this mass flow [kg/s]: the law only distributes it, its rate is set at
  //! every evaluation so that the discrete scheme adds exactly `total` kg/s over the
  //! compartments (sum_k factor_k V_k x the mass rate per m3 of compartment k), whatever the
  //! granules' surface or mass does meanwhile (aggregation shrinks the surface); `rate` is
  //! then unused. Needs `volume`.
  double total = 0.0;
  std::vector<double> volume;      //!< compartment volumes [m3] (with total)
};

class Growth final : public Mechanism {
 public:
  Growth(const Grid& grid, GrowthSpec spec);
  [[nodiscard]] std::string name() const override { return spec_.axis == GrowthAxis::solid ? "layering" : "rewetting"; }
  void add_rates(double t, const double* y, double* dydt) const override;
  void add_jacobian_diagonal(double t, const double* y, double* diag) const override;
  [[nodiscard]] std::vector<double> breakpoints() const override;
  //! Number always; the mass on the other axis (each granule keeps it while it grows).
  [[nodiscard]] Balances balances(double t) const override {
    if (!active(t)) return {};
    return spec_.axis == GrowthAxis::solid ? Balances{true, false, true} : Balances{true, true, false};
  }

  //! dm/dt [kg/s] of a granule with solid mass x and liquid mass y.
  [[nodiscard]] double speed(double x, double y) const;
  //! The rate factor applied to the edge speeds: 1, or with a total the one that makes the
  //! mass added per second equal to it for the state y (0 when nothing can grow).
  [[nodiscard]] double scale(const double* y) const;

 private:
  //! Calls flux(k, line, from_section, edge, edge_mass, F) for every non-zero number flux F
  //! [1/(m3 s)] of the scheme at the spec's rate (through edge `edge` from section `from`).
  template <class Flux>
  void for_each_flux(const double* y, Flux&& flux) const;
  [[nodiscard]] bool active(double t) const { return t >= spec_.start && t < spec_.end; }
  // along-axis view of cell c = (i, j): line index o, position p
  [[nodiscard]] int cell_of(int o, int p) const;

  Grid grid_;
  GrowthSpec spec_;
  Layout layout_;
  const Axis* axis_;        // the growing axis
  int lines_ = 0;           // sections of the other axis
  std::vector<double> g_;   // lines x (n+1): dm/dt at every edge of every line [kg/s]
  std::vector<double> width_;  // n: section width in the reconstruction coordinate
  std::vector<bool> log_;      // n: section uses ln(m) (false: the dry section, linear m)
};

}  // namespace hsgsim::pbm
