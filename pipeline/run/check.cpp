#include "pipeline/run/check.hpp"

#include <fmt/format.h>

#include "pipeline/run/beta0_keys.hpp"
#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/process.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

bool is_chain(const Case& c) { return c.has("cfd") && c.has("compartments") && c.has("pbm"); }

void check_case(const Case& c, bool want_cfd, bool want_pbm) {
  const bool has_cfd = c.has("cfd"), has_pbm = c.has("pbm");
  if (c.has("process")) (void)process_setup(c);  // first: it names what a process replaces
  // beta0's one owner: a setting given in [beta0] and as a module key is refused before any work
  if (c.has("compartments")) (void)beta0_keys(c, "compartments.efficiency", "compartments.mean_mass");
  if (has_pbm) (void)beta0_keys(c, "pbm.aggregation.efficiency", "pbm.aggregation.mean_mass");
  if (want_cfd && has_cfd) (void)cfd_setup(c);
  if (!want_pbm || !has_pbm) return;
  if (want_cfd && is_chain(c)) {
    if (c.has("pbm.compartments") || c.has("pbm.exchange"))
      throw InputError(fmt::format("{}: with [cfd], [compartments] and [pbm] the compartments come from the flow; remove "
                                   "[[pbm.compartments]] and [pbm.exchange]",
                                   c.source()));
    // the flow's compartments are not known before it runs: one stand-in compartment with a
    // beta0, so that everything else of [pbm] is checked
    compartments::Network stand_in = compartments::Network::single(1e-3);
    stand_in.beta0 = {1e-12};
    stand_in.alpha_s = {0.5};
    stand_in.theta = {1e-3};
    (void)pbm_setup_checked(c, &stand_in);
  } else {
    (void)pbm_setup_checked(c);
  }
}

}  // namespace hsgsim::pipeline
