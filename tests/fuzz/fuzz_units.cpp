//! Fuzz target "units": parse_unit and parse_quantity (pipeline/case/units.hpp) on the same
//! text. Acceptable: a result, or std::invalid_argument (the case reader turns it into an
//! InputError at the key). Checked on a result: a quantity is finite, every exponent is
//! finite, and a dimension of half-integer exponents reads back from its own SI spelling
//! (Dimension::str(), which the messages print) as itself with the factor 1.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "fuzz_support.hpp"
#include "pipeline/case/units.hpp"

namespace {
using hsgsim::pipeline::Dimension;
using hsgsim::pipeline::Quantity;

void check_dimension(const std::string& text, const Dimension& d) {
  bool spelled = true;  // str() prints {:g}: exact for half-integers below 1000
  for (double e : d.e) {
    if (!std::isfinite(e)) hsgsim::fuzz::finding("units", fmt::format("'{}': exponent {}", text, e));
    spelled = spelled && std::abs(e) < 1000.0 && std::abs(2.0 * e - std::round(2.0 * e)) < 1e-9;
  }
  if (!spelled) return;
  const std::string si = d.str();
  Quantity back;
  try {
    back = hsgsim::pipeline::parse_unit(si);
  } catch (const std::invalid_argument& e) {
    hsgsim::fuzz::finding("units", fmt::format("'{}': its SI spelling '{}' does not read back: {}", text, si, e.what()));
  }
  if (!(back.dim == d) || std::abs(back.value - 1.0) > 1e-12)
    hsgsim::fuzz::finding("units", fmt::format("'{}': its SI spelling '{}' reads back as {} {}", text, si, back.value, back.dim.str()));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(hsgsim::fuzz::bytes(data, size));
  try {
    check_dimension(text, hsgsim::pipeline::parse_unit(text).dim);
  } catch (const std::invalid_argument&) {
  } catch (...) {
    hsgsim::fuzz::finding("units", hsgsim::fuzz::current_exception());
  }
  try {
    const Quantity q = hsgsim::pipeline::parse_quantity(text);
    if (!std::isfinite(q.value)) hsgsim::fuzz::finding("units", fmt::format("'{}' reads as {}", text, q.value));
    check_dimension(text, q.dim);
  } catch (const std::invalid_argument&) {
  } catch (...) {
    hsgsim::fuzz::finding("units", hsgsim::fuzz::current_exception());
  }
  return 0;
}
