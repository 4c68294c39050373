#pragma once
//! \file pipeline/case/schema.hpp
//! Every case-file key, declared once: type, unit, default, allowed range, doc line. The
//! declaration drives validation, `hsgsim schema` and docs/case-reference.md.

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hsgsim::pipeline {

enum class KeyType {
  quantity,      //!< a number in SI or a string with a unit of the key's dimension
  real,          //!< a dimensionless number
  integer,
  string,        //!< one of `choices` when given
  boolean,
  table,         //!< a [table] or inline table (its keys are declared under it)
  table_array,   //!< [[array of tables]]
  flow_list,     //!< [[from, to, flow], ...] exchange flows
  row_list,      //!< [[solid_mass, liquid_mass, number], ...] initial table
  string_list,   //!< ["a", "b"]
  quantity_list, //!< ascending [q1, q2, ...], numbers or unit strings of the key's unit
  real_list,     //!< [x1, x2, ...] dimensionless numbers, each within the key's range
};

struct KeySpec {
  std::string path;            //!< dotted; children of table arrays are "a.b.key"
  KeyType type = KeyType::real;
  std::string unit;            //!< SI unit of a quantity ("kg", "m3/s"), "" otherwise
  std::string default_text;    //!< as written in the docs; empty: no default
  std::optional<double> default_value;  //!< numeric default in SI
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  std::vector<std::string> choices;
  std::string doc;
  bool required = false;
};

const std::vector<KeySpec>& schema();
//! The declaration of `path` (array indices removed), or nullptr.
const KeySpec* find_key(const std::string& path);
//! The declared path nearest to `path` (edit distance), for "did you mean".
std::string nearest_key(const std::string& path);
//! Where a key that moved now lives ("" if it did not move).
[[nodiscard]] std::string renamed_key(const std::string& path);
//! The allowed range of a numeric key as text: "> 0", "[1, 4096]", ...
std::string range_text(const KeySpec& k);
//! The schema as a markdown table (`hsgsim schema`).
std::string schema_markdown();

}  // namespace hsgsim::pipeline
