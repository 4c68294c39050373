#pragma once
//! \file pbm/summary.hpp
//! Moments and size statistics of a population-balance state.
//!
//! Moments per compartment on the pivots: M_kl = sum_c N_c x_c^k y_c^l [kg^(k+l)/m^3],
//! x solid and y liquid mass. d10, d50, d90: mass-based percentiles of the equivalent
//! sphere diameter (pbm::granule_diameter) over the whole vessel (all compartments,
//! weighted by volume), read the way the sectional method represents the population: a
//! cell holds its granules at its pivot, so its mass is spread uniformly in ln(d) over the
//! pivot's own bin, from the diameter at the geometric midpoints to the neighbouring pivots
//! below to that at the midpoints above (pivot_bin()); the pivot is the centre of its bin
//! in ln d. Percentiles then move continuously as mass moves between cells instead of
//! sticking at pivots. (Spreading a cell's mass over its section [e_i, e_i+1) instead puts
//! the pivot, the arithmetic midpoint, above the bin's centre, and read the d50 of an
//! exponential start 2.7 % low on a ratio-2 grid; the pivot bins read it 0.8 % low, and the
//! error is second order in the section width: tests/pbm/test_summary.cpp.)

#include <array>
#include <vector>

#include "pbm/grid.hpp"
#include "pbm/kernels/kernel.hpp"
#include "pbm/state.hpp"

namespace hsgsim::pbm {

//! How the percentiles are read (for the outputs' documentation).
inline constexpr const char* kPercentileMethod =
    "mass-based, equivalent sphere diameter of volume (m_s/rho_s + m_l/rho_l)/(1 - porosity), whole vessel; each cell's mass "
    "spread uniformly in ln d over its pivot's bin (from the geometric midpoints to the neighbouring pivots below to those above)";

//! The moment orders written to the outputs, (k, l) of M_kl.
inline constexpr std::array<std::array<int, 2>, 6> kMomentOrders{{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 0}, {0, 2}}};

//! M_kl of compartment `comp` on the pivots [kg^(k+l)/m^3].
[[nodiscard]] double moment(const Grid& g, const Layout& L, const double* y, int comp, int k, int l);

struct VesselSummary {
  double d10 = 0, d50 = 0, d90 = 0;       //!< [m]; NaN when the vessel holds no granules
  double number = 0;                      //!< granules in the grid [-]
  double solid_mass = 0, liquid_mass = 0; //!< in the grid [kg]
  double outside_number = 0;              //!< granules that left the grid [-]
  double outside_solid = 0, outside_liquid = 0;  //!< mass that left the grid [kg]
  //! Sauter mean diameter sum(n d^3) / sum(n d^2) [m] on the pivots (the granules beyond the
  //! grid as one class at their mean masses); NaN without granules. The momentum-relevant
  //! mean: drag and collision rates per unit solids volume scale with the surface per volume.
  double d32 = 0;
  //! Envelope volume of all granules (grid and outside), (m_s / rho_s + m_l / rho_l) / (1 -
  //! porosity) summed [m^3]: the solids volume a flow of these granules has.
  double envelope_volume = 0;
};

[[nodiscard]] VesselSummary summarise(const Grid& g, const Layout& L, const std::vector<double>& volume,
                                      const KernelParams& material, const double* y);

//! The smallest section number of a state and where it is.
struct Lowest {
  double value = 0.0;   //!< [1/m^3]
  int compartment = -1, solid_section = -1, liquid_section = -1;
};
[[nodiscard]] Lowest lowest_number(const Grid& g, const Layout& L, const double* y);

//! Where a state component lies: a section (solid, liquid) of a compartment, or one of its
//! outside accumulators (solid_section = -1, outside = pbm::Outside).
struct Component {
  int compartment = -1, solid_section = -1, liquid_section = -1, outside = -1;
};
[[nodiscard]] Component component_of(const Grid& g, const Layout& L, std::size_t index);

//! Granule mass spread uniformly in ln(d) over [d_lo, d_hi] (d_lo = d_hi: at one size).
struct SizeBin {
  double d_lo = 0, d_hi = 0;  //!< [m], 0 < d_lo <= d_hi
  double mass = 0;            //!< [kg]
};

//! The bin of section i of an axis in the percentile reading: [lo, hi] around its pivot,
//! bounded by the geometric means with the neighbouring pivots (half a section beyond the
//! first and last pivots); next to the liquid axis' dry section (pivot 0) the bound is the
//! edge between them. Untracked axis: [0, 0].
struct Bin { double lo = 0, hi = 0; };
[[nodiscard]] Bin pivot_bin(const Axis& a, int i);

//! Mass-based percentile p in (0, 1) of diameter [m]; NaN when there is no mass.
[[nodiscard]] double mass_percentile(const std::vector<SizeBin>& bins, double p);

}  // namespace hsgsim::pbm
