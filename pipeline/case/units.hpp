#pragma once
//! \file pipeline/case/units.hpp
//! Quantities with units in case files: "1.3 mm", "800 rpm", "1e-4 m3/(kg s)",
//! "3e-6 m2.5/s". A unit expression is a product of factors (juxtaposed or '*'), each
//! optionally raised to a power written after it (m3, s-1, m2.5, or m^3); '/' divides by
//! the next factor, parentheses group: "1/(m3 s)". Angles (rad, deg) are dimensionless.

#include <array>
#include <string>
#include <string_view>

namespace hsgsim::pipeline {

//! Exponents of kg, m, s.
struct Dimension {
  std::array<double, 3> e{0.0, 0.0, 0.0};
  [[nodiscard]] bool operator==(const Dimension& o) const;
  [[nodiscard]] std::string str() const;  //!< SI spelling, e.g. "m3/(kg s)"; "1" when none
};

struct Quantity {
  double value = 0.0;  //!< in SI
  Dimension dim;
};

//! Parses a unit expression; throws std::invalid_argument with the offending unit.
[[nodiscard]] Quantity parse_unit(std::string_view unit);
//! Parses "number unit" (or a bare number: dimensionless).
[[nodiscard]] Quantity parse_quantity(std::string_view text);
//! A name for a dimension when it has one ("mass", "time", ...), else its SI unit.
[[nodiscard]] std::string describe(const Dimension& d);

}  // namespace hsgsim::pipeline
