#pragma once
//! \file pipeline/io/network_h5.hpp
//! Reads the Network contract (ARCHITECTURE.md) from an HDF5 file.
#include <string>

#include "compartments/network.hpp"

namespace hsgsim::pipeline {
//! Reads /network/volume, /network/Q (K x K) and, when present, /network/beta0, alpha_s,
//! theta, name and cell_compartment. Throws std::runtime_error naming file and dataset.
compartments::Network read_network_h5(const std::string& path);
}  // namespace hsgsim::pipeline
