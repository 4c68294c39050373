#pragma once
//! \file pbm/mechanisms/deposit.hpp
//! Mass-exact placement of new granules on the grid (shared by aggregation and nucleation).

#include "pbm/grid.hpp"
#include "pbm/state.hpp"

namespace hsgsim::pbm {

//! Adds `number` new granules of total solid mass `solid` and liquid mass `liquid` (per m^3
//! of compartment k), all lying in cell (ic, jc), to dydt: the cell-average point is split
//! on the four surrounding pivots (cell_average_split); weight that falls beyond the grid
//! goes to compartment k's outside accumulators with the exact mass remainder, so number,
//! solid and liquid mass are all kept.
void deposit(const Grid& g, const Layout& L, int ic, int jc, int k, double number, double solid, double liquid,
             double* dydt);

}  // namespace hsgsim::pbm
