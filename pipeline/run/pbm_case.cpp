#include "pipeline/run/pbm_case.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "pipeline/io/network_h5.hpp"
#include "pipeline/run/beta0_keys.hpp"

namespace hsgsim::pipeline {

namespace {
const std::map<std::string, std::string>& kernel_units() {
  static const std::map<std::string, std::string> u = {
      {"constant", "m3/s"}, {"sum", "m3/(kg s)"}, {"product", "m3/(kg2 s)"}, {"eke", "m2.5/s"}};
  return u;
}

compartments::Network network_from_case(const Case& c, std::vector<const toml::table*>& tables, const compartments::Network* given) {
  compartments::Network n;
  const toml::node* arr = c.root().at_path("pbm.compartments").node();
  if (given) {
    if (arr) throw c.error("pbm.compartments", "the compartments come from the flow; remove [[pbm.compartments]]");
    if (c.has("pbm.exchange.network")) throw c.error("pbm.exchange.network", "the compartments come from the flow; remove pbm.exchange.network");
    return *given;
  }
  if (c.has("pbm.exchange.network")) {
    if (arr) throw c.error("pbm.exchange.network", "give either [[pbm.compartments]] or a network file, not both");
    std::filesystem::path p = c.string("pbm.exchange.network");
    if (p.is_relative()) p = std::filesystem::path(c.source()).parent_path() / p;
    try {
      return read_network_h5(p.string());
    } catch (const std::exception& e) {
      throw c.error("pbm.exchange.network", e.what());
    }
  }
  if (!arr) return compartments::Network::single();
  std::map<std::string, int> index;
  int k = 0;
  for (const auto& e : *arr->as_array()) {
    const auto& t = *e.as_table();
    tables.push_back(&t);
    const std::string label = fmt::format("pbm.compartments[{}]", k);
    const toml::node* nm = t.get("name");
    const std::string name = nm ? nm->as_string()->get() : fmt::format("c{}", k);
    if (index.count(name)) throw c.error_at(nm, label + ".name", "duplicate compartment name");
    index[name] = k;
    const auto v = c.quantity_in(t, "pbm.compartments.volume", label + ".volume");
    if (!v) throw InputError(fmt::format("{}: {}.volume is missing (m3)", c.source(), label));
    n.name.push_back(name);
    n.volume.push_back(*v);
    ++k;
  }
  const auto K = static_cast<std::size_t>(k);
  n.Q.assign(K * K, 0.0);
  n.beta0.assign(K, std::numeric_limits<double>::quiet_NaN());
  n.alpha_s = n.beta0;
  n.theta = n.beta0;
  return n;
}

std::vector<double> factors(const Case& c, const std::string& path, const compartments::Network& n) {
  const auto names = c.string_list(path);
  std::vector<double> f(static_cast<std::size_t>(n.size()), names.empty() ? 1.0 : 0.0);
  for (const auto& nm : names) {
    bool found = false;
    for (int k = 0; k < n.size(); ++k)
      if (!n.name.empty() && n.name[static_cast<std::size_t>(k)] == nm) { f[static_cast<std::size_t>(k)] = 1.0; found = true; }
    if (!found) throw c.error(path, fmt::format("no compartment named '{}'; known: {}", nm, fmt::join(n.name, ", ")));
  }
  return f;
}
}  // namespace

std::string to_carrier_flows(compartments::Network& n) {
  const int K = n.size();
  bool known = n.alpha_s.size() == static_cast<std::size_t>(K);
  for (double a : n.alpha_s) known = known && std::isfinite(a) && a > 0.0;
  if (!known) return "network Q taken as the carrier flow (alpha_s unknown)";
  for (int k = 0; k < K; ++k)
    for (int l = 0; l < K; ++l) n.Q[static_cast<std::size_t>(k * K + l)] /= n.alpha_s[static_cast<std::size_t>(k)];
  return "network Q (solids flux) divided by the source compartment's alpha_s: the carrier flow of granules per m3";
}

PbmSetup pbm_setup(const Case& c, const compartments::Network* network) {
  PbmSetup out;
  pbm::PbmSpec& s = out.spec;
  s.material.solid_density = c.quantity("material.density");
  s.material.liquid_density = c.quantity("material.liquid_density");
  s.material.porosity = c.real("material.porosity");
  if (!c.has("pbm.grid.solid_mass")) throw InputError(fmt::format("{}: [pbm.grid] solid_mass is missing", c.source()));
  s.solid = {c.quantity("pbm.grid.solid_mass.min"), c.real("pbm.grid.solid_mass.ratio"),
             static_cast<int>(c.integer("pbm.grid.solid_mass.sections"))};
  if (c.has("pbm.grid.liquid_mass"))
    s.liquid = {c.quantity("pbm.grid.liquid_mass.min"), c.real("pbm.grid.liquid_mass.ratio"),
                static_cast<int>(c.integer("pbm.grid.liquid_mass.sections"))};
  else
    s.liquid = {0.0, 2.0, 0};

  const std::string dist = c.string("pbm.initial.distribution");
  s.initial.shape = dist == "monodisperse" ? pbm::InitialShape::monodisperse
                    : dist == "lognormal"  ? pbm::InitialShape::lognormal
                    : dist == "table"      ? pbm::InitialShape::table
                                           : pbm::InitialShape::exponential;
  s.initial.number = c.quantity("pbm.initial.number");
  s.initial.liquid_mass = c.quantity("pbm.initial.liquid_mass");
  s.initial.sigma_g = c.real("pbm.initial.sigma_g");
  if (s.initial.shape == pbm::InitialShape::table) {
    if (!c.has("pbm.initial.rows")) throw c.error("pbm.initial.distribution", "\"table\" needs pbm.initial.rows");
    for (const auto& e : *c.root().at_path("pbm.initial.rows").as_array()) {
      const auto& r = *e.as_array();
      s.initial.rows.push_back({c.to_quantity(*r.get(0), "pbm.initial.rows", "kg"), c.to_quantity(*r.get(1), "pbm.initial.rows", "kg"),
                                c.to_quantity(*r.get(2), "pbm.initial.rows", "1/m3")});
    }
  } else if (s.initial.number > 0.0) {
    if (!c.has("pbm.initial.solid_mass"))
      throw InputError(fmt::format("{}: pbm.initial.solid_mass is missing (needed for distribution = \"{}\")", c.source(), dist));
    s.initial.solid_mass = c.quantity("pbm.initial.solid_mass");
  }
  if (s.liquid.sections == 0 && s.initial.liquid_mass > 0.0)
    throw c.error("pbm.initial.liquid_mass", "the case has no [pbm.grid] liquid_mass, so granules carry no liquid; add the liquid grid or set 0");

  // a process (run/process.hpp) sets the times from its stages and has no pbm.time.end
  s.t_end = c.has("pbm.time.end") ? c.quantity("pbm.time.end") : 0.0;
  s.outputs = static_cast<int>(c.integer("pbm.time.outputs"));
  s.rtol = c.real("pbm.solver.rtol");
  s.atol = c.quantity_opt("pbm.solver.atol");
  s.eps_lin = c.real("pbm.solver.linear_tolerance");
  s.max_steps = c.integer("pbm.solver.max_steps");
  s.constraints = c.string("pbm.solver.positivity") == "constraints";
  // a run whose solid mass has mostly left the grid cannot report the vessel's d50 (it lies
  // beyond the largest section) and would spend its time on the leftovers: it fails there
  s.max_outside_fraction = c.real("pbm.solver.max_outside_fraction");

  std::vector<const toml::table*> tables;
  s.network = network_from_case(c, tables, network);
  const bool from_network = network || c.has("pbm.exchange.network");
  const int K = s.network.size();
  // A network file's Q is the solids volumetric flux (the contract). The population
  // balance carries granules per m3 of compartment, so a solids flux Q_kl moves Q_kl / alpha_k
  // m3 of compartment k: the carrier flow. (Flows in the case file are carrier flows.)
  if (from_network) {
    out.exchange_convention = to_carrier_flows(s.network);
  } else {
    out.exchange_convention = "pbm.exchange.flows: carrier flows (m3 of compartment per s)";
  }
  if (c.has("pbm.exchange.flows")) {
    std::map<std::string, int> index;
    for (int k = 0; k < K; ++k) index[s.network.name[static_cast<std::size_t>(k)]] = k;
    for (const auto& e : *c.root().at_path("pbm.exchange.flows").as_array()) {
      const auto& r = *e.as_array();
      const std::string a = r[0].as_string()->get(), b = r[1].as_string()->get();
      for (const auto& nm : {a, b})
        if (!index.count(nm))
          throw c.error_at(&e, "pbm.exchange.flows", fmt::format("no compartment named '{}'; known: {}", nm, fmt::join(s.network.name, ", ")));
      if (a == b) throw c.error_at(&e, "pbm.exchange.flows", "a compartment cannot flow into itself");
      s.network.Q[static_cast<std::size_t>(index[a] * K + index[b])] += c.to_quantity(*r.get(2), "pbm.exchange.flows", "m3/s");
    }
  }

  if (c.has("pbm.aggregation")) {
    const std::string kernel = c.string("pbm.aggregation.kernel");
    const std::string unit = kernel_units().at(kernel);
    pbm::AggregationSpec a{kernel, std::vector<double>(static_cast<std::size_t>(K), 0.0)};
    const auto rate = c.quantity_opt("pbm.aggregation.rate", unit);
    if (kernel != "eke") {
      if (!rate) throw InputError(fmt::format("{}: pbm.aggregation.rate is missing; the {} kernel needs it in {}", c.source(), kernel, unit));
      a.scale.assign(static_cast<std::size_t>(K), *rate);
      out.beta0_convention = fmt::format("{} kernel, rate {:g} {} in every compartment", kernel, *rate, unit);
    } else {
      // beta0 per compartment: given, or from alpha and theta by thesis Eq. 8.5
      const Beta0Keys b0k = beta0_keys(c, "pbm.aggregation.efficiency", "pbm.aggregation.mean_mass");
      const double psi = b0k.psi;
      const double amax = c.real("material.packing_limit");
      double mn = 0.0;
      std::string mn_text;
      if (b0k.mean_mass) {
        mn = *b0k.mean_mass;
        mn_text = fmt::format("m_n = {:g} kg ({})", mn, c.has("beta0.mean_mass") ? "beta0.mean_mass" : "pbm.aggregation.mean_mass");
      } else {
        mn = s.initial.shape == pbm::InitialShape::table || s.initial.number == 0.0 ? 0.0 : s.initial.solid_mass + s.initial.liquid_mass;
        mn_text = fmt::format("m_n = {:g} kg (initial mean granule mass)", mn);
      }
      std::vector<std::string> how;
      for (int k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const std::string label = fmt::format("pbm.compartments[{}]", k);
        std::optional<double> b0, alpha, theta;
        if (!tables.empty()) {
          b0 = c.quantity_in(*tables[kk], "pbm.compartments.beta0", label + ".beta0");
          alpha = c.real_in(*tables[kk], "pbm.compartments.alpha");
          theta = c.quantity_in(*tables[kk], "pbm.compartments.theta", label + ".theta");
        } else if (std::isfinite(s.network.beta0[kk])) {
          b0 = s.network.beta0[kk];
        }
        if (b0) {
          a.scale[kk] = *b0;
          how.push_back(fmt::format("{}: beta0 given", s.network.name[kk]));
        } else if (alpha && theta) {
          if (!(*alpha < amax)) throw InputError(fmt::format("{}: {}.alpha = {} must be below material.packing_limit = {}", c.source(), label, *alpha, amax));
          if (!(mn > 0.0)) throw c.error("pbm.aggregation", "beta0 from alpha and theta needs pbm.aggregation.mean_mass (no initial granules)");
          const double g0 = 1.0 / (1.0 - std::cbrt(*alpha / amax));
          a.scale[kk] = psi * g0 * std::sqrt(3.0 * mn * *theta / s.material.solid_density);
          how.push_back(fmt::format("{}: beta0 = psi g0 sqrt(3 m_n Theta/rho_s) = {:.4g} m2.5/s (Eq. 8.5)", s.network.name[kk], a.scale[kk]));
        } else if (rate) {
          a.scale[kk] = *rate;
          how.push_back(fmt::format("{}: beta0 = pbm.aggregation.rate", s.network.name[kk]));
        } else {
          throw InputError(fmt::format("{}: the eke kernel needs beta0 for compartment '{}': give {}.beta0, or alpha and theta, or pbm.aggregation.rate",
                                       c.source(), s.network.name[kk], label));
        }
      }
      out.beta0_convention = fmt::format("eke kernel; {}; psi = {:g}; {}", mn_text, psi, fmt::join(how, "; "));
    }
    s.aggregation = a;
  }

  const double inf = std::numeric_limits<double>::infinity();
  for (const char* mech : {"layering", "rewetting"}) {
    const std::string m = std::string("pbm.") + mech;
    if (!c.has(m)) continue;
    pbm::GrowthSpec g;
    g.axis = std::string(mech) == "layering" ? pbm::GrowthAxis::solid : pbm::GrowthAxis::liquid;
    const std::string law = c.string(m + ".law");
    g.law = law == "mass" ? pbm::GrowthLaw::mass : law == "surface" ? pbm::GrowthLaw::surface : pbm::GrowthLaw::constant;
    const std::string unit = law == "mass" ? "1/s" : law == "surface" ? "kg/(m2 s)" : "kg/s";
    g.rate = c.quantity(m + ".rate", unit);
    g.start = c.quantity(m + ".start");
    g.end = c.quantity_opt(m + ".end").value_or(inf);
    if (!(g.end > g.start)) throw c.error(m + ".end", fmt::format("must be after {}.start", m));
    g.factor = factors(c, m + ".compartments", s.network);
    g.material = s.material;
    if (g.axis == pbm::GrowthAxis::liquid && s.liquid.sections == 0)
      throw c.error(m, "rewetting needs a liquid grid: add [pbm.grid] liquid_mass");
    s.growth.push_back(g);
  }
  if (c.has("pbm.nucleation")) {
    pbm::NucleationSpec nu;
    nu.rate = c.quantity("pbm.nucleation.rate");
    nu.solid_mass = c.quantity("pbm.nucleation.solid_mass");
    nu.liquid_mass = c.quantity("pbm.nucleation.liquid_mass");
    nu.start = c.quantity("pbm.nucleation.start");
    nu.end = c.quantity_opt("pbm.nucleation.end").value_or(inf);
    if (!(nu.end > nu.start)) throw c.error("pbm.nucleation.end", "must be after pbm.nucleation.start");
    nu.factor = factors(c, "pbm.nucleation.compartments", s.network);
    s.nucleation.push_back(nu);
  }
  return out;
}

}  // namespace hsgsim::pipeline
