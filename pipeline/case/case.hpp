#pragma once
//! \file pipeline/case/case.hpp
//! A case file: TOML text, --set overrides, validation against the schema, and typed
//! access in SI units. Every problem becomes one InputError naming file:line:column, the
//! key, the value and what is allowed.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "pipeline/case/schema.hpp"
#include "pipeline/case/units.hpp"

namespace hsgsim::pipeline {

//! Bad user input (CLI exit code 2).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

class Case {
 public:
  //! Parses, applies the overrides ("key.path=value") and validates every key.
  static Case from_file(const std::string& path, const std::vector<std::string>& overrides = {});
  static Case from_string(const std::string& text, const std::string& source, const std::vector<std::string>& overrides = {});

  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& text() const { return text_; }
  [[nodiscard]] const toml::table& root() const { return root_; }
  //! The case as it runs: the file's keys with the --set overrides applied, as TOML. Every
  //! output file stores it as `/case_effective` beside the file's own text (`/case`).
  [[nodiscard]] std::string effective_text() const;

  [[nodiscard]] bool has(const std::string& path) const;
  //! A quantity in SI. Uses the declared default when absent; a required or default-less
  //! absent key throws. `unit` overrides the declared unit (keys whose unit depends on a
  //! model, like pbm.aggregation.rate).
  [[nodiscard]] double quantity(const std::string& path, const std::string& unit = "") const;
  [[nodiscard]] std::optional<double> quantity_opt(const std::string& path, const std::string& unit = "") const;
  [[nodiscard]] double real(const std::string& path) const;
  [[nodiscard]] std::optional<double> real_opt(const std::string& path) const;
  [[nodiscard]] long integer(const std::string& path) const;
  [[nodiscard]] std::string string(const std::string& path) const;
  [[nodiscard]] std::vector<std::string> string_list(const std::string& path) const;

  //! Value of a key inside one table of a table array (e.g. pbm.compartments[2].volume).
  [[nodiscard]] std::optional<double> quantity_in(const toml::table& t, const std::string& spec_path, const std::string& label,
                                                  const std::string& unit = "") const;
  [[nodiscard]] std::optional<double> real_in(const toml::table& t, const std::string& spec_path) const;
  //! Converts one node to a quantity of `unit` (its SI spelling); errors name `label`.
  [[nodiscard]] double to_quantity(const toml::node& n, const std::string& label, const std::string& unit) const;

  //! An InputError located at the node of `path` (or the file when absent).
  [[nodiscard]] InputError error(const std::string& path, const std::string& message) const;
  [[nodiscard]] InputError error_at(const toml::node* n, const std::string& label, const std::string& message) const;

 private:
  Case() = default;
  void validate() const;
  void validate_table(const toml::table& t, const std::string& prefix) const;
  void validate_leaf(const toml::node& n, const KeySpec& k, const std::string& label) const;
  void check_range(const toml::node& n, const KeySpec& k, const std::string& label, double v) const;
  [[nodiscard]] const toml::node* node(const std::string& path) const;
  [[nodiscard]] std::string where(const toml::node* n) const;
  void apply_override(const std::string& assignment);

  std::string source_, text_;
  toml::table root_;
  std::vector<std::string> overridden_;  // paths set on the command line
};

//! The value of a node as the user wrote it, for messages: cut to 80 characters.
std::string show(const toml::node& n);
//! The whole value.
std::string show_full(const toml::node& n);

//! f() for a case: a module's std::invalid_argument (a value outside its physical range, found
//! where the case's values meet the model) becomes the InputError "SOURCE: what" (exit 2).
template <class F> decltype(auto) for_case(const Case& c, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw InputError(c.source() + ": " + e.what());
  }
}

}  // namespace hsgsim::pipeline
