//! Fuzz target "case": the case reader as `hsgsim check CASE --set ...` uses it - TOML,
//! the schema, units, --set overrides - and, for a case that parses, the setup checks of the
//! scenes (cfd_setup, pbm_setup_checked), in the order of pipeline/main.cpp's check command.
//! Input: the case text; after a line "#--set", each further line is one --set KEY=VALUE.
//! Acceptable: success, or an InputError (exit 2). Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/run_pbm.hpp"

namespace {
using hsgsim::pipeline::Case;

// pipeline/main.cpp, `check`: the same calls in the same order (a case with none of
// [cfd], [compartments], [pbm] or with a chain's [[pbm.compartments]] is an InputError there)
void check(const Case& c, const std::vector<std::string>& sets) {
  const bool has_cfd = c.has("cfd"), has_pbm = c.has("pbm");
  if (has_cfd) (void)hsgsim::pipeline::cfd_setup(c);
  if (has_pbm && has_cfd && c.has("compartments")) {
    if (c.has("pbm.compartments") || c.has("pbm.exchange")) return;
    std::vector<std::string> more = sets;
    if (c.has("pbm.aggregation") && c.string("pbm.aggregation.kernel") == "eke" && !c.has("pbm.aggregation.rate"))
      more.emplace_back("pbm.aggregation.rate=1e-12");
    (void)hsgsim::pipeline::pbm_setup_checked(Case::from_string(c.text(), c.source(), more));
  } else if (has_pbm) {
    (void)hsgsim::pipeline::pbm_setup_checked(c);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string in(hsgsim::fuzz::bytes(data, size));
  std::string text = in;
  std::vector<std::string> sets;
  static const std::string kMark = "#--set\n";
  std::size_t m = in.rfind(kMark, 0) == 0 ? 0 : in.find("\n" + kMark);
  if (m != std::string::npos) {
    text = in.substr(0, m);
    std::size_t p = m + kMark.size() + (m == 0 ? 0 : 1);
    while (p < in.size()) {
      const std::size_t e = in.find('\n', p);
      sets.push_back(in.substr(p, e == std::string::npos ? std::string::npos : e - p));
      p = e == std::string::npos ? in.size() : e + 1;
    }
  }
  try {
    const Case c = Case::from_string(text, "fuzz.toml", sets);
    check(c, sets);
    hsgsim::fuzz::outcome("case", "ok");
  } catch (const hsgsim::pipeline::InputError& e) {
    hsgsim::fuzz::outcome("case", std::string("rejected: ") + e.what());
    // exit 2 with a message: the expected answer to a bad case
  } catch (...) {
    hsgsim::fuzz::finding("case", hsgsim::fuzz::current_exception());
  }
  return 0;
}
