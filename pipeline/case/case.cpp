#include "pipeline/case/case.hpp"

#include <cmath>
#include <limits>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace hsgsim::pipeline {

namespace {
// What a message echoes of a user's value: at most this many characters (a key holding a
// 5 MB array must not write megabytes to stderr).
constexpr std::size_t kShowMax = 80;

// s cut to kShowMax characters; `total`: the length to report (of the value s was made from)
std::string cut(std::string s, std::size_t total = 0) {
  if (total == 0) total = s.size();
  if (s.size() <= kShowMax && total == s.size()) return s;
  std::size_t k = std::min(s.size(), kShowMax - 3);
  while (k > 0 && k < s.size() && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80) --k;  // not inside a UTF-8 character
  return fmt::format("{}... ({} characters)", s.substr(0, k), total);
}
}  // namespace

std::string show(const toml::node& n) {
  // one line: toml++ prints arrays over several lines
  std::string s = show_full(n), o;
  o.reserve(std::min<std::size_t>(s.size(), 4 * kShowMax));
  bool space = false;
  for (const char ch : s) {
    if (o.size() > 4 * kShowMax) break;
    if (ch == '\n' || ch == '\r' || ch == ' ' || ch == '\t') {
      space = true;
      continue;
    }
    if (space && !o.empty() && o.back() != '[' && o.back() != '{') o += ' ';
    space = false;
    o += ch;
  }
  return o.size() > kShowMax || s.size() > 4 * kShowMax ? cut(std::move(o), s.size()) : o;
}

std::string show_full(const toml::node& n) {
  std::ostringstream os;
  if (const auto* s = n.as_string()) os << '"' << s->get() << '"';
  else if (const auto* a = n.as_array()) os << *a;
  else if (n.is_table()) os << "{...}";
  else if (const auto* d = n.as_floating_point()) os << fmt::format("{:g}", d->get());
  else n.visit([&](const auto& v) { os << v; });
  return os.str();
}

Case Case::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path, overrides);
}

Case Case::from_string(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  Case c;
  c.source_ = source;
  c.text_ = text;
  try {
    c.root_ = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, b.line, b.column, e.description()));
  }
  for (const auto& o : overrides) c.apply_override(o);
  c.validate();
  return c;
}

void Case::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected key.path=value", cut(assignment)));
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // bare text: a string ("2 min", "eke")
  }
  toml::table* t = &root_;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw InputError(fmt::format("--set {}: empty key in '{}'", cut(assignment), cut(path)));
    if (dot == std::string::npos) {
      t->insert_or_assign(part, *parsed.get("v"));
      break;
    }
    auto* next = t->get(part);
    if (!next) {
      t->insert(part, toml::table{});
      next = t->get(part);
    }
    if (!next->is_table())
      throw InputError(fmt::format("--set {}: '{}' is not a table (set keys inside arrays of tables in the case file)", cut(assignment),
                                   cut(path.substr(0, dot))));
    t = next->as_table();
    start = dot + 1;
  }
  overridden_.push_back(path);
}

std::string Case::where(const toml::node* n) const {
  if (!n) return source_;
  const auto& b = n->source().begin;
  if (b.line == 0) return "--set";
  return fmt::format("{}:{}:{}", source_, b.line, b.column);
}

InputError Case::error_at(const toml::node* n, const std::string& label, const std::string& message) const {
  if (n) return InputError(fmt::format("{}: {} = {}: {}", where(n), cut(label), show(*n), message));
  return InputError(fmt::format("{}: {}: {}", source_, cut(label), message));
}

InputError Case::error(const std::string& path, const std::string& message) const { return error_at(node(path), path, message); }

const toml::node* Case::node(const std::string& path) const { return root_.at_path(path).node(); }

std::string Case::effective_text() const {
  std::ostringstream os;
  os << root_;
  return os.str();
}

bool Case::has(const std::string& path) const { return node(path) != nullptr; }

void Case::validate() const {
  validate_table(root_, "");
  // required keys of the tables that are present
  for (const auto& k : schema()) {
    if (!k.required) continue;
    const auto dot = k.path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : k.path.substr(0, dot);
    const KeySpec* ps = find_key(parent);
    if (ps && ps->type == KeyType::table_array) continue;  // checked where read
    if ((parent.empty() || has(parent)) && !has(k.path))
      throw InputError(fmt::format("{}: {} is missing ({}); required when [{}] is given", source_, k.path, k.doc, parent));
  }
}

void Case::validate_table(const toml::table& t, const std::string& prefix) const {
  for (const auto& [key, value] : t) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    const KeySpec* k = find_key(path);
    if (!k) {
      if (const std::string to = renamed_key(path); !to.empty())
        throw error_at(&value, path, fmt::format("this key has moved to its model's table; allowed: {}", to));
      throw error_at(&value, path, fmt::format("unknown key; did you mean '{}'? (`hsgsim schema` lists every key)", nearest_key(path)));
    }
    if (k->type == KeyType::table) {
      if (!value.is_table()) throw error_at(&value, path, "expected a table");
      validate_table(*value.as_table(), path);
    } else if (k->type == KeyType::table_array) {
      const auto* arr = value.as_array();
      if (!arr || !arr->is_array_of_tables()) throw error_at(&value, path, fmt::format("expected [[{}]] tables", path));
      for (const auto& e : *arr) validate_table(*e.as_table(), path);
    } else {
      validate_leaf(value, *k, path);
    }
  }
}

void Case::check_range(const toml::node& n, const KeySpec& k, const std::string& label, double v) const {
  const bool lo_bad = k.min_open ? !(v > k.min) : !(v >= k.min);
  const bool hi_bad = k.max_open ? !(v < k.max) : !(v <= k.max);
  if (!std::isfinite(v) || lo_bad || hi_bad)
    throw error_at(&n, label, fmt::format("out of range; allowed: {}{}", range_text(k), k.unit.empty() ? "" : " " + k.unit));
}

double Case::to_quantity(const toml::node& n, const std::string& label, const std::string& unit) const {
  const Dimension want = unit.empty() ? Dimension{} : parse_unit(unit).dim;
  if (const auto v = n.value<double>(); v && !n.is_string()) return *v;  // bare numbers are SI
  const auto* s = n.as_string();
  if (!s) throw error_at(&n, label, fmt::format("expected a number or a string with a unit of {}", describe(want)));
  Quantity qv;
  try {
    qv = parse_quantity(s->get());
  } catch (const std::invalid_argument& e) {
    throw error_at(&n, label, fmt::format("{}; expected a {}", e.what(), describe(want)));
  }
  if (!(qv.dim == want))
    throw error_at(&n, label, fmt::format("wrong unit: expected a {}, got a {}", describe(want), describe(qv.dim)));
  return qv.value;
}

void Case::validate_leaf(const toml::node& n, const KeySpec& k, const std::string& label) const {
  switch (k.type) {
    case KeyType::quantity: {
      if (k.unit.empty()) {  // model-dependent unit: only readability here
        if (const auto* s = n.as_string()) {
          try { (void)parse_quantity(s->get()); } catch (const std::invalid_argument& e) { throw error_at(&n, label, e.what()); }
        } else if (!n.is_number()) {
          throw error_at(&n, label, "expected a number or a string with a unit");
        }
        return;
      }
      check_range(n, k, label, to_quantity(n, label, k.unit));
      return;
    }
    case KeyType::real:
      if (!n.is_number()) throw error_at(&n, label, fmt::format("expected a number; allowed: {}", range_text(k)));
      check_range(n, k, label, *n.value<double>());
      return;
    case KeyType::integer:
      if (!n.is_integer()) throw error_at(&n, label, fmt::format("expected an integer; allowed: {}", range_text(k)));
      check_range(n, k, label, static_cast<double>(*n.value<int64_t>()));
      return;
    case KeyType::string:
      if (!n.is_string()) throw error_at(&n, label, "expected a string");
      if (!k.choices.empty()) {
        const std::string v = n.as_string()->get();
        bool ok = false;
        for (const auto& c : k.choices) ok = ok || c == v;
        if (!ok) throw error_at(&n, label, fmt::format("unknown choice; allowed: {}", fmt::join(k.choices, ", ")));
      }
      return;
    case KeyType::boolean:
      if (!n.is_boolean()) throw error_at(&n, label, "expected true or false");
      return;
    case KeyType::quantity_list: {
      const auto* a = n.as_array();
      if (!a) throw error_at(&n, label, "expected a list [q1, q2, ...]");
      double prev = -std::numeric_limits<double>::infinity();
      for (const auto& e : *a) {
        const double v = to_quantity(e, label, k.unit);
        if (!std::isfinite(v) || !(v > prev)) throw error_at(&e, label, "the list must be finite and ascending");
        prev = v;
      }
      return;
    }
    case KeyType::real_list: {
      const auto* a = n.as_array();
      if (!a || a->empty()) throw error_at(&n, label, fmt::format("expected a list of numbers [x1, x2, ...]; allowed: each {}", range_text(k)));
      for (const auto& e : *a) {
        if (!e.is_number()) throw error_at(&e, label, fmt::format("expected a number; allowed: {}", range_text(k)));
        check_range(e, k, label, *e.value<double>());
      }
      return;
    }
    case KeyType::string_list: {
      const auto* a = n.as_array();
      if (!a || (!a->empty() && !a->is_homogeneous(toml::node_type::string))) throw error_at(&n, label, "expected a list of names, [\"a\", \"b\"]");
      return;
    }
    case KeyType::flow_list: {
      const auto* a = n.as_array();
      if (!a) throw error_at(&n, label, "expected [[from, to, flow], ...]");
      for (const auto& e : *a) {
        const auto* r = e.as_array();
        if (!r || r->size() != 3 || !(*r)[0].is_string() || !(*r)[1].is_string())
          throw error_at(&e, label, "each flow is [\"from\", \"to\", \"1e-5 m3/s\"]");
        const double qv = to_quantity(*r->get(2), label, "m3/s");
        if (!(qv >= 0.0)) throw error_at(r->get(2), label, "a flow must be >= 0 m3/s (give the reverse pair for the other direction)");
      }
      return;
    }
    case KeyType::row_list: {
      const auto* a = n.as_array();
      if (!a) throw error_at(&n, label, "expected [[solid_mass, liquid_mass, number], ...]");
      for (const auto& e : *a) {
        const auto* r = e.as_array();
        if (!r || r->size() != 3) throw error_at(&e, label, "each row is [solid_mass, liquid_mass, number]");
        const double xs = to_quantity(*r->get(0), label, "kg"), yl = to_quantity(*r->get(1), label, "kg");
        const double nn = to_quantity(*r->get(2), label, "1/m3");
        if (!(xs > 0) || !(yl >= 0) || !(nn >= 0)) throw error_at(&e, label, "need solid_mass > 0, liquid_mass >= 0, number >= 0");
      }
      return;
    }
    case KeyType::table:
    case KeyType::table_array:
      return;
  }
}

std::optional<double> Case::quantity_opt(const std::string& path, const std::string& unit) const {
  const KeySpec* k = find_key(path);
  const toml::node* n = node(path);
  if (!n) return k ? k->default_value : std::nullopt;
  return to_quantity(*n, path, unit.empty() && k ? k->unit : unit);
}

double Case::quantity(const std::string& path, const std::string& unit) const {
  const auto v = quantity_opt(path, unit);
  if (!v) throw InputError(fmt::format("{}: {} is missing; {}", source_, path, find_key(path) ? find_key(path)->doc : ""));
  return *v;
}

std::optional<double> Case::real_opt(const std::string& path) const {
  const toml::node* n = node(path);
  if (!n) {
    const KeySpec* k = find_key(path);
    return k ? k->default_value : std::nullopt;
  }
  return n->value<double>();
}

double Case::real(const std::string& path) const {
  const auto v = real_opt(path);
  if (!v) throw InputError(fmt::format("{}: {} is missing", source_, path));
  return *v;
}

long Case::integer(const std::string& path) const {
  const toml::node* n = node(path);
  if (!n) {
    const KeySpec* k = find_key(path);
    if (k && k->default_value) return static_cast<long>(*k->default_value);
    throw InputError(fmt::format("{}: {} is missing", source_, path));
  }
  return static_cast<long>(*n->value<int64_t>());
}

std::string Case::string(const std::string& path) const {
  const toml::node* n = node(path);
  if (!n) {
    const KeySpec* k = find_key(path);
    if (k && !k->default_text.empty()) return k->default_text;
    throw InputError(fmt::format("{}: {} is missing", source_, path));
  }
  return n->as_string()->get();
}

std::vector<std::string> Case::string_list(const std::string& path) const {
  std::vector<std::string> out;
  if (const toml::node* n = node(path))
    for (const auto& e : *n->as_array()) out.push_back(e.as_string()->get());
  return out;
}

std::optional<double> Case::quantity_in(const toml::table& t, const std::string& spec_path, const std::string& label,
                                        const std::string& unit) const {
  const auto key = spec_path.substr(spec_path.rfind('.') + 1);
  const toml::node* n = t.get(key);
  if (!n) return std::nullopt;
  const KeySpec* k = find_key(spec_path);
  return to_quantity(*n, label, unit.empty() && k ? k->unit : unit);
}

std::optional<double> Case::real_in(const toml::table& t, const std::string& spec_path) const {
  const toml::node* n = t.get(spec_path.substr(spec_path.rfind('.') + 1));
  if (!n) return std::nullopt;
  return n->value<double>();
}

}  // namespace hsgsim::pipeline
