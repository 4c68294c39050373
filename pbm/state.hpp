#pragma once
//! \file pbm/state.hpp
//! Layout of the population-balance state vector.
//!
//! The state holds number concentrations N[c][k] (granules per m^3 of compartment k in grid
//! cell c), compartments innermost so that every per-pair operation vectorises over k, and
//! after them three "outside" accumulators per compartment: the number, solid mass and
//! liquid mass (per m^3 of compartment) that have left the grid through its upper edges.
//! With them, the aggregation rates keep the total solid and liquid mass to round-off.

#include <cstddef>

namespace hsgsim::pbm {

enum Outside : int { kOutNumber = 0, kOutSolid = 1, kOutLiquid = 2 };

struct Layout {
  int cells = 0;  //!< grid cells (ns * nl)
  int K = 1;      //!< compartments

  [[nodiscard]] std::size_t n(int c, int k) const { return static_cast<std::size_t>(c) * K + k; }
  [[nodiscard]] std::size_t number_size() const { return static_cast<std::size_t>(cells) * K; }
  [[nodiscard]] std::size_t out(int k, int q) const { return number_size() + 3 * static_cast<std::size_t>(k) + q; }
  [[nodiscard]] std::size_t size() const { return number_size() + 3 * static_cast<std::size_t>(K); }
};

}  // namespace hsgsim::pbm
