#include "pipeline/case/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace hsgsim::pipeline {

bool Dimension::operator==(const Dimension& o) const {
  for (int i = 0; i < 3; ++i)
    if (std::abs(e[static_cast<std::size_t>(i)] - o.e[static_cast<std::size_t>(i)]) > 1e-9) return false;
  return true;
}

std::string Dimension::str() const {
  static const char* names[3] = {"kg", "m", "s"};
  std::string num, den;
  int nden = 0;
  for (int i : {1, 0, 2}) {  // m, kg, s reads naturally: m3/(kg s)
    const double p = e[static_cast<std::size_t>(i)];
    if (std::abs(p) < 1e-9) continue;
    const double a = std::abs(p);
    std::string f = names[i];
    if (std::abs(a - 1.0) > 1e-9) f += fmt::format("{:g}", a);
    std::string& dst = p > 0 ? num : den;
    if (!dst.empty()) dst += " ";
    dst += f;
    if (p < 0) ++nden;
  }
  if (num.empty()) num = "1";
  if (den.empty()) return num;
  return nden > 1 ? num + "/(" + den + ")" : num + "/" + den;
}

namespace {
struct UnitDef { double factor; Dimension dim; };

const std::map<std::string, UnitDef, std::less<>>& units() {
  static const std::map<std::string, UnitDef, std::less<>> u = [] {
    const Dimension M{{1, 0, 0}}, L{{0, 1, 0}}, T{{0, 0, 1}}, one{};
    std::map<std::string, UnitDef, std::less<>> t;
    t["kg"] = {1, M}; t["g"] = {1e-3, M}; t["mg"] = {1e-6, M}; t["ug"] = {1e-9, M}; t["µg"] = {1e-9, M};
    t["m"] = {1, L}; t["cm"] = {1e-2, L}; t["mm"] = {1e-3, L}; t["um"] = {1e-6, L}; t["µm"] = {1e-6, L}; t["nm"] = {1e-9, L};
    t["s"] = {1, T}; t["ms"] = {1e-3, T}; t["us"] = {1e-6, T}; t["µs"] = {1e-6, T}; t["min"] = {60, T}; t["h"] = {3600, T};
    t["L"] = {1e-3, Dimension{{0, 3, 0}}}; t["mL"] = {1e-6, Dimension{{0, 3, 0}}};
    t["Hz"] = {1, Dimension{{0, 0, -1}}}; t["rpm"] = {2 * std::numbers::pi / 60, Dimension{{0, 0, -1}}};
    t["rad"] = {1, one}; t["deg"] = {std::numbers::pi / 180, one}; t["1"] = {1, one};
    t["N"] = {1, Dimension{{1, 1, -2}}}; t["Pa"] = {1, Dimension{{1, -1, -2}}}; t["kPa"] = {1e3, Dimension{{1, -1, -2}}};
    t["mPa"] = {1e-3, Dimension{{1, -1, -2}}}; t["cP"] = {1e-3, Dimension{{1, -1, -1}}};  // mPa s, centipoise: viscosities
    t["J"] = {1, Dimension{{1, 2, -2}}}; t["W"] = {1, Dimension{{1, 2, -3}}};
    return t;
  }();
  return u;
}

// What a message echoes of the user's text: at most 80 characters.
std::string echo(std::string_view s) {
  if (s.size() <= 80) return std::string(s);
  return fmt::format("{}... ({} characters)", s.substr(0, 77), s.size());
}

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}
  Quantity parse() {
    Quantity q = expr();
    skip();
    if (p_ != s_.size()) fail(fmt::format("unexpected '{}'", echo(s_.substr(p_))));
    return q;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(fmt::format("cannot read unit '{}': {}", echo(s_), why));
  }
  void skip() { while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t')) ++p_; }
  static void mul(Quantity& a, const Quantity& b, double sign) {
    a.value *= std::pow(b.value, sign);
    for (int i = 0; i < 3; ++i) a.dim.e[static_cast<std::size_t>(i)] += sign * b.dim.e[static_cast<std::size_t>(i)];
  }
  Quantity expr() {
    Quantity q = factor();
    for (;;) {
      skip();
      if (p_ >= s_.size() || s_[p_] == ')') return q;
      if (s_[p_] == '/') { ++p_; mul(q, factor(), -1.0); continue; }
      if (s_[p_] == '*' ) { ++p_; }
      mul(q, factor(), 1.0);
    }
  }
  Quantity factor() {
    skip();
    if (p_ >= s_.size()) fail("a unit is missing");
    Quantity q;
    if (s_[p_] == '(') {
      // each '(' is one level of recursion: a hostile unit of 200 000 '(' overflowed the stack
      if (++depth_ > kMaxDepth) fail(fmt::format("parentheses nested deeper than {}", kMaxDepth));
      ++p_;
      q = expr();
      skip();
      if (p_ >= s_.size() || s_[p_] != ')') fail("missing ')'");
      ++p_;
      --depth_;
    } else {
      const std::size_t b = p_;
      while (p_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[p_])) || static_cast<unsigned char>(s_[p_]) >= 0x80)) ++p_;
      std::string name(s_.substr(b, p_ - b));
      if (name.empty() && p_ < s_.size() && s_[p_] == '1') { ++p_; name = "1"; }
      if (name.empty()) fail(fmt::format("expected a unit name at '{}'", echo(s_.substr(b))));
      const auto it = units().find(name);
      if (it == units().end()) fail(fmt::format("unknown unit '{}'", echo(name)));
      q.value = it->second.factor;
      q.dim = it->second.dim;
    }
    // optional power: m3, s-1, m2.5, m^3
    if (p_ < s_.size() && s_[p_] == '^') ++p_;
    const bool caret = p_ > 0 && s_[p_ - 1] == '^';
    if (p_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[p_])) || s_[p_] == '-')) {
      // a power: an optional '-', digits, at most one '.' followed by digits (m3, s-1, m2.5)
      const std::size_t b = p_;
      if (s_[p_] == '-') ++p_;
      const auto digits = [&] {
        const std::size_t d0 = p_;
        while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) ++p_;
        return p_ - d0;
      };
      std::size_t nd = digits();
      if (p_ < s_.size() && s_[p_] == '.') {
        ++p_;
        const std::size_t nf = digits();
        if (nf == 0) fail(fmt::format("bad power '{}'", s_.substr(b, p_ - b)));
        nd += nf;
      }
      const std::string num(s_.substr(b, p_ - b));
      if (nd == 0 || nd > 6) fail(fmt::format("bad power '{}'", echo(num)));
      if (p_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[p_])) || s_[p_] == '.'))
        fail(fmt::format("bad power at '{}'", echo(s_.substr(b))));
      char* end = nullptr;
      const double e = std::strtod(num.c_str(), &end);
      if (end != num.c_str() + num.size()) fail(fmt::format("bad power '{}'", echo(num)));
      Quantity r;
      r.value = std::pow(q.value, e);
      for (int i = 0; i < 3; ++i) r.dim.e[static_cast<std::size_t>(i)] = q.dim.e[static_cast<std::size_t>(i)] * e;
      return r;
    }
    if (caret) fail(fmt::format("a power is missing after '^' in '{}'", echo(s_)));
    return q;
  }

  std::string_view s_;
  std::size_t p_ = 0;
  static constexpr int kMaxDepth = 32;
  int depth_ = 0;
};
}  // namespace

Quantity parse_unit(std::string_view unit) { return Parser(unit).parse(); }

Quantity parse_quantity(std::string_view text) {
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) throw std::invalid_argument(fmt::format("'{}' does not start with a number", echo(s)));
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("'{}' is not a finite number", echo(s)));
  std::string_view rest(end);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  if (rest.empty()) return {v, {}};
  Quantity u = parse_unit(rest);
  u.value *= v;
  if (!std::isfinite(u.value)) throw std::invalid_argument(fmt::format("'{}' is not a finite quantity in SI", echo(s)));
  return u;
}

std::string describe(const Dimension& d) {
  static const std::vector<std::pair<Dimension, const char*>> names = {
      {Dimension{{1, 0, 0}}, "mass"}, {Dimension{{0, 1, 0}}, "length"}, {Dimension{{0, 0, 1}}, "time"},
      {Dimension{{0, 3, 0}}, "volume"}, {Dimension{{0, 0, -1}}, "rate (1/s)"}, {Dimension{{1, -3, 0}}, "density"},
      {Dimension{{0, 3, -1}}, "volumetric flow"}, {Dimension{{0, -3, 0}}, "number concentration"},
      {Dimension{{0, 2, -2}}, "granular temperature (m2/s2)"}, {Dimension{}, "dimensionless number"}};
  for (const auto& [dim, n] : names)
    if (dim == d) return fmt::format("{} ({})", n, d.str());
  return d.str();
}

}  // namespace hsgsim::pipeline
