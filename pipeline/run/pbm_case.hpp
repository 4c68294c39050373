#pragma once
//! \file pipeline/run/pbm_case.hpp
//! Maps a validated case onto pbm::PbmSpec (SI structs), with located errors.
#include <string>

#include "pbm/problem.hpp"
#include "pipeline/case/case.hpp"

namespace hsgsim::pipeline {

struct PbmSetup {
  pbm::PbmSpec spec;
  std::string beta0_convention;  //!< how beta0 was obtained per compartment (output attribute)
  std::string exchange_convention;  //!< what the exchange flows are (output attribute)
};

//! pbm.time.end absent (a process): t_end = 0, set by the caller. `network`: the compartments
//! of the chain's flow, in memory (as a pbm.exchange.network file would give them: Q the solids
//! flux, beta0 per compartment); then the case must not name compartments itself.
[[nodiscard]] PbmSetup pbm_setup(const Case& c, const compartments::Network* network = nullptr);

//! A network of the compartments (network.h5, or in memory) as the population balance takes
//! it: Q, the solids volumetric flux (the contract), divided by the source compartment's
//! alpha_s, the carrier flow of granules per m3. Returns the convention (an output attribute).
std::string to_carrier_flows(compartments::Network& n);

}  // namespace hsgsim::pipeline
