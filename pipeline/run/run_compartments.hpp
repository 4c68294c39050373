#pragma once
//! \file pipeline/run/run_compartments.hpp
//! hsgsim compartments SNAPSHOT... --out DIR: read the snapshots (hsgsim flow.h5 or VTK),
//! average a time series, build the network (compartments/build.hpp) and write
//! DIR/network.h5, DIR/compartments.vtu, DIR/compartments.csv, DIR/beta0_distribution.csv
//! and, for 2D meshes, DIR/compartments.png and DIR/beta0_distribution.png.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cfd/field.hpp"
#include "compartments/network.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

struct CompartmentsCommand {
  std::vector<std::string> snapshots;
  std::optional<std::string> method;             //!< overrides compartments.method
  std::map<std::string, std::string> rename;     //!< target field -> name in the files
  //! In memory instead of snapshots (a process's flow): this field, named `flow_label` in
  //! messages and network.h5's `snapshots` attribute.
  const cfd::FlowField* flow = nullptr;
  std::string flow_label;
  compartments::Network* network_out = nullptr;  //!< the network built, for a caller that goes on in memory
};

//! c: the case (its [material] and [compartments] tables; defaults when absent).
int run_compartments(const Case& c, const CompartmentsCommand& cmd, const RunOptions& opt);

}  // namespace hsgsim::pipeline
