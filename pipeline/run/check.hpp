#pragma once
//! \file pipeline/run/check.hpp
//! Everything `hsgsim check` validates, before any work: the flow scene, the chain's structure
//! and the population balance (in a chain its compartments and the eke kernel's beta0 come
//! from the flow, so the rest of [pbm] is checked on one stand-in compartment with a nominal
//! beta0). Used by every command before it starts, and by `hsgsim sweep` for every case.
#include <string>
#include <vector>

#include "pipeline/case/case.hpp"

namespace hsgsim::pipeline {

[[nodiscard]] bool is_chain(const Case& c);
//! Throws InputError naming the problem (the case as read, its --set overrides applied).
void check_case(const Case& c, bool want_cfd, bool want_pbm);

}  // namespace hsgsim::pipeline
