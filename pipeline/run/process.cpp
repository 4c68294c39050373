#include "pipeline/run/process.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>

#include <H5Cpp.h>
#include <fmt/format.h>

#include "pbm/problem.hpp"
#include "pbm/summary.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/io/h5.hpp"
#include "pipeline/io/pbm_output.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/report/report_html.hpp"
#include "pipeline/run/pbm_case.hpp"
#include "pipeline/run/run_cfd.hpp"
#include "pipeline/run/run_compartments.hpp"
#include "pipeline/run/stop.hpp"

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

double WettingColumn::at(double x, double constant) const {
  if (value.empty()) return constant;
  if (x <= ratio.front()) return value.front();
  if (x >= ratio.back()) return value.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(ratio.begin(), ratio.end(), x) - ratio.begin());
  const double w = (x - ratio[hi - 1]) / (ratio[hi] - ratio[hi - 1]);
  return value[hi - 1] + w * (value[hi] - value[hi - 1]);
}

StokesRestitution stokes_restitution(const StokesWetting& w, double e_dry, double d, double rho, double ls, double theta) {
  StokesRestitution r;
  r.e = r.e_wet = e_dry;
  const double h = ls / (1.0 + ls) * rho * d / (6.0 * w.liquid_density);
  const double u0 = 4.0 * std::sqrt(std::max(theta, 0.0) / std::numbers::pi);
  if (!(h > w.asperity) || !(u0 > 0.0)) return r;  // no layer over the asperities (or no collisions yet): dry
  r.stokes = 4.0 * rho * d * u0 / (9.0 * w.viscosity);
  r.critical = (1.0 + 1.0 / e_dry) * std::log(h / w.asperity);
  r.e_wet = e_dry * (1.0 - r.critical / r.stokes);
  const double width = 0.1 * w.floor, z = (r.e_wet - w.floor) / width;  // e = f + w ln(1 + exp((e_wet - f)/w)), w = f/10
  r.e = w.floor + width * (z > 30.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)));
  r.e = std::min(r.e, e_dry);  // the floor's lift (< w e^-(e_dry - f)/w there) never takes it above the dry value
  return r;
}

ProcessSpec process_setup(const Case& c) {
  ProcessSpec p;
  bool solves = false;  // some stage solves its flow (the others give a snapshot)
  if (const toml::node* arr = c.root().at_path("process.stages").node(); arr && arr->is_array())
    for (const auto& e : *arr->as_array())
      solves = solves || !e.as_table()->get("snapshot");
  if (solves && (!c.has("cfd") || c.string("cfd.scene") != "disc_impeller"))
    throw c.error("process", "a process needs [cfd] with scene = \"disc_impeller\" (the granulator whose impeller speed each stage sets), "
                             "or a snapshot for every stage (process.stages.snapshot)");
  if (!c.has("compartments")) throw c.error("process", "a process needs [compartments] (how each stage's flow is divided)");
  if (!c.has("pbm")) throw c.error("process", "a process needs [pbm] (the granules: [pbm.grid], [pbm.initial], mechanisms)");
  const std::pair<const char*, const char*> replaced[] = {
      {"pbm.time", "the stages' durations set the times (process.output_interval the outputs)"},
      {"pbm.rewetting", "the stages' liquid_rate adds the liquid (liquid_as = \"rewetting\")"},
      {"pbm.nucleation", "the stages' liquid_rate adds the liquid (liquid_as = \"nuclei\")"},
      {"pbm.compartments", "the compartments come from each stage's flow"},
      {"pbm.exchange", "the exchange flows come from each stage's flow"},
      {"pbm.initial.number", "the number follows from the flow's solids (the case gives the shape: distribution, solid_mass, liquid_mass)"},
      {"pbm.layering.compartments", "the compartments change with the flow; layering acts in all of them"},
      {"cfd.beta0", "give beta0's psi and m_n in [beta0], read by the flow, the compartments and the population alike"},
      {"compartments.efficiency", "give psi in [beta0]"},
      {"compartments.mean_mass", "give m_n in [beta0] (omit: the granules' number-mean mass as they are)"},
      {"pbm.aggregation.efficiency", "give psi in [beta0]"},
      {"pbm.aggregation.mean_mass", "give m_n in [beta0] (omit: the granules' number-mean mass as they are)"},
  };
  for (const auto& [key, why] : replaced)
    if (c.has(key)) throw c.error(key, fmt::format("not allowed with [[process.stages]]: {}", why));
  if (c.string("pbm.initial.distribution") == "table") throw c.error("pbm.initial.distribution", "a process needs a shape (exponential, monodisperse, lognormal), not a table of numbers");
  if (!c.has("pbm.initial.solid_mass")) throw c.error("pbm.initial", "pbm.initial.solid_mass is missing: the mean (median) granule solid mass of the start");
  const toml::node* arr = c.root().at_path("process.stages").node();
  if (!arr || !arr->is_array() || arr->as_array()->empty())
    throw c.error("process", "no [[process.stages]]: give at least one stage (name, duration)");
  const double case_speed = solves ? c.quantity("cfd.disc_impeller.speed") : 0.0;
  int i = 0;
  for (const auto& e : *arr->as_array()) {
    const auto& t = *e.as_table();
    const std::string label = fmt::format("process.stages[{}]", i);
    StageSpec s;
    const toml::node* nm = t.get("name");
    if (!nm) throw c.error_at(&e, label + ".name", "is missing (a name for the stage, e.g. \"wet massing\")");
    s.name = nm->as_string()->get();
    if (s.name.empty() || s.name.size() > 64 ||
        !std::all_of(s.name.begin(), s.name.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == ' ' || ch == '-' || ch == '_'; }))
      throw c.error_at(nm, label + ".name", "allowed: 1 to 64 letters, digits, spaces, '-' and '_' (it names a directory)");
    const auto d = c.quantity_in(t, "process.stages.duration", label + ".duration");
    if (!d) throw c.error_at(&e, label + ".duration", "is missing (a time > 0, e.g. \"2 min\")");
    s.duration = *d;
    s.speed = c.quantity_in(t, "process.stages.speed", label + ".speed").value_or(case_speed);
    s.liquid_rate = c.quantity_in(t, "process.stages.liquid_rate", label + ".liquid_rate").value_or(0.0);
    if (const toml::node* n = t.get("liquid_as")) s.nuclei = n->as_string()->get() == "nuclei";
    if (const toml::node* n = t.get("liquid_to")) s.liquid_to = n->as_string()->get();
    if (s.nuclei && s.liquid_rate > 0.0) {
      const auto xs = c.quantity_in(t, "process.stages.nucleus_solid_mass", label + ".nucleus_solid_mass");
      const auto yl = c.quantity_in(t, "process.stages.nucleus_liquid_mass", label + ".nucleus_liquid_mass");
      if (!xs || !yl) throw c.error_at(&e, label, "liquid_as = \"nuclei\" needs nucleus_solid_mass and nucleus_liquid_mass (kg)");
      s.nucleus_solid = *xs;
      s.nucleus_liquid = *yl;
    }
    if (const toml::node* n = t.get("snapshot")) {
      fs::path path = n->as_string()->get();
      if (path.is_relative()) path = fs::path(c.source()).parent_path() / path;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) throw c.error_at(n, label + ".snapshot", fmt::format("{}: no such file", path.string()));
      s.snapshot = fs::absolute(path).string();
    }
    if (s.liquid_rate > 0.0 && !c.has("pbm.grid.liquid_mass"))
      throw c.error_at(&e, label + ".liquid_rate", "the granules carry no liquid: add [pbm.grid] liquid_mass");
    s.aggregation = c.has("pbm.aggregation");
    s.layering = c.has("pbm.layering");
    if (const toml::node* m = t.get("mechanisms")) {
      s.aggregation = s.layering = false;
      for (const auto& x : *m->as_array()) {
        const std::string name = x.as_string()->get();
        if (name == "aggregation" || name == "layering") {
          if (!c.has("pbm." + name)) throw c.error_at(&x, label + ".mechanisms", fmt::format("the case has no [pbm.{}]", name));
          (name == "aggregation" ? s.aggregation : s.layering) = true;
        } else {
          throw c.error_at(&x, label + ".mechanisms", fmt::format("unknown mechanism '{}'; allowed: aggregation, layering (the liquid comes from liquid_rate)", name.substr(0, 80)));
        }
      }
    }
    p.stages.push_back(s);
    ++i;
  }
  p.flow_tolerance = c.real("process.flow_tolerance");
  p.output_interval = c.quantity("process.output_interval");
  p.d50 = c.string("process.flow_diameter") == "d50";
  p.warm_start = c.string("process.warm_start") == "yes";
  p.warm_windows = c.real("process.warm_windows");
  p.extrapolate = c.string("process.beta0_between_flows") == "extrapolated";
  if (c.has("process.wetting")) {
    std::vector<double> ratio;
    if (c.has("process.wetting.liquid_solid_ratio"))
      for (const auto& x : *c.root().at_path("process.wetting.liquid_solid_ratio").as_array()) ratio.push_back(c.to_quantity(x, "process.wetting.liquid_solid_ratio", ""));
    if (!ratio.empty() && ratio.front() < 0.0) throw c.error("process.wetting.liquid_solid_ratio", "allowed: ratios >= 0");
    for (const char* col : {"restitution", "specularity"}) {
      const std::string key = std::string("process.wetting.") + col;
      if (!c.has(key)) continue;
      if (ratio.empty()) throw c.error(key, "needs process.wetting.liquid_solid_ratio (the rows)");
      std::vector<double> v;
      for (const auto& x : *c.root().at_path(key).as_array()) v.push_back(*x.value<double>());
      if (v.size() != ratio.size())
        throw c.error(key, fmt::format("{} values for {} rows of liquid_solid_ratio; allowed: one value per row", v.size(), ratio.size()));
      (std::string(col) == "restitution" ? p.restitution : p.specularity) = WettingColumn{ratio, v};
    }
    if (c.has("process.wetting.stokes")) {
      if (c.has("process.wetting.restitution"))
        throw c.error("process.wetting.stokes", "the restitution comes from the Stokes number or from the restitution column, not both; allowed: one of them");
      p.stokes.on = true;
      p.stokes.viscosity = c.quantity("process.wetting.stokes.binder_viscosity");
      p.stokes.asperity = c.quantity("process.wetting.stokes.asperity");
      p.stokes.floor = c.real("process.wetting.stokes.floor");
      if (!(p.stokes.floor < c.real("material.restitution")))
        throw c.error("process.wetting.stokes.floor", fmt::format("{:g} is not below the dry restitution material.restitution = {:g}; allowed: floor < material.restitution",
                                                                   p.stokes.floor, c.real("material.restitution")));
      p.stokes.liquid_density = c.quantity("material.liquid_density");
    }
  }
  return p;
}

namespace {
// sum alpha_s V over the compartments [m3]: the flow's solids (envelope) volume
double solids_volume(const compartments::Network& n) {
  double v = 0.0;
  for (int k = 0; k < n.size(); ++k) v += n.alpha_s[static_cast<std::size_t>(k)] * n.volume[static_cast<std::size_t>(k)];
  return v;
}
}  // namespace

std::vector<double> redistribute(const pbm::Layout& from, const std::vector<double>& vol_from, const std::vector<double>& y,
                                 const compartments::Network& to) {
  const int K = to.size();
  const double solids = solids_volume(to);
  if (!(solids > 0.0)) throw std::invalid_argument("the flow holds no solids: its compartments cannot take the granules");
  pbm::Layout L{from.cells, K};
  std::vector<double> out(L.size(), 0.0);
  auto place = [&](double total, auto index) {
    for (int k = 0; k < K; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      out[index(k)] = total * (to.alpha_s[kk] * to.volume[kk] / solids) / to.volume[kk];
    }
  };
  for (int c = 0; c < from.cells; ++c) {
    double total = 0.0;
    for (int k = 0; k < from.K; ++k) total += y[from.n(c, k)] * vol_from[static_cast<std::size_t>(k)];
    place(total, [&](int k) { return L.n(c, k); });
  }
  for (int q = 0; q < 3; ++q) {
    double total = 0.0;
    for (int k = 0; k < from.K; ++k) total += y[from.out(k, q)] * vol_from[static_cast<std::size_t>(k)];
    place(total, [&](int k) { return L.out(k, q); });
  }
  return out;
}

namespace {

// What the flow is solved for: the granules as they are (and the stage's speed).
struct FlowInputs {
  double speed = 0, diameter = 0, density = 0, restitution = 0, specularity = 0, mass = 0, mean_mass = 0, liquid_solid = 0;
  double stokes = 0, critical_stokes = 0;  //!< St and St* of [process.wetting.stokes] (0: not used, or dry)
};

// How far the granules have moved from the last flow's. With the Stokes restitution, e is not
// an input of its own but follows from d, the density, L/S (all compared) and the last flow's
// Theta: comparing it would re-solve on the Theta that the last solve itself changed (and a
// restart from the checkpoint after a solve would re-solve at once, where the uninterrupted run
// waited for its next output); e takes the latest Theta at every re-solve instead.
double moved(const FlowInputs& a, const FlowInputs& b, bool restitution_is_input) {
  auto rel = [](double x, double y) { return std::abs(x - y) / std::max(std::abs(y), 1e-300); };
  double m = std::max({rel(a.diameter, b.diameter), rel(a.density, b.density), rel(a.specularity, b.specularity), rel(a.mass, b.mass)});
  if (restitution_is_input) m = std::max(m, rel(a.restitution, b.restitution));
  return m;
}

// The last flow and its compartments, as the population uses them.
struct FlowState {
  int index = 0;  // 1, 2, ... (0: none yet)
  std::string dir;  // flows/<k>-<stage>, relative to the output directory
  FlowInputs in;
  compartments::Network net;  // raw: Q the solids flux
  double torque = 0, mean_beta0 = 0, mean_theta = 0;
  //! beta0 between this flow and the next: mean beta0 ~ d^exponent, the secant through the
  //! previous flow at the same speed (1.5, m_n's share alone, without one)
  double exponent = 1.5;
  int stage = -1;         // the stage that solved (or read) it
  bool snapshot = false;  // read from the stage's snapshot, not solved
};

struct Checkpointed {
  double t = 0.0;
  int stage = 0;
  std::vector<double> y;
  FlowState flow;
  std::string timeline, flows_csv;
  std::vector<double> times;               // the vessel record
  std::vector<std::vector<double>> states;  // vessel concentrations (one compartment of volume vessel_volume)
  double vessel_volume = 0.0;
  double cfd_s = 0, compartments_s = 0, pbm_s = 0;
  double wall_before = 0;  // wall time of the runs before a restart [s]
  long pbm_steps = 0, pbm_rhs = 0;
};

std::string stage_dir_name(int k, const std::string& stage) {
  std::string s = stage;
  std::replace(s.begin(), s.end(), ' ', '_');
  return fmt::format("{:02d}-{}", k, s);
}

// The compartments that hold solids: those without (the empty freeboard above the bed, alpha_s
// = 0, no solids flux in or out) carry no granules and are left out of the population.
compartments::Network holding_solids(const compartments::Network& n) {
  const double solids = solids_volume(n);
  std::vector<int> keep;
  for (int k = 0; k < n.size(); ++k)
    if (n.alpha_s[static_cast<std::size_t>(k)] * n.volume[static_cast<std::size_t>(k)] > 1e-12 * solids) keep.push_back(k);
  compartments::Network o;
  const int K = n.size(), J = static_cast<int>(keep.size());
  for (int k : keep) {
    const auto kk = static_cast<std::size_t>(k);
    o.name.push_back(n.name[kk]);
    o.volume.push_back(n.volume[kk]);
    o.alpha_s.push_back(n.alpha_s[kk]);
    o.beta0.push_back(n.beta0[kk]);
    o.theta.push_back(n.theta[kk]);
    o.beta0_rate.push_back(n.beta0_rate.empty() ? n.beta0[kk] : n.beta0_rate[kk]);
  }
  o.Q.assign(static_cast<std::size_t>(J * J), 0.0);
  for (int a = 0; a < J; ++a)
    for (int b = 0; b < J; ++b) o.Q[static_cast<std::size_t>(a * J + b)] = n.Q[static_cast<std::size_t>(keep[static_cast<std::size_t>(a)] * K + keep[static_cast<std::size_t>(b)])];
  return o;
}

double solids_mean(const compartments::Network& n, const std::vector<double>& v) {
  double s = 0.0, w = 0.0;
  for (int k = 0; k < n.size(); ++k) {
    const auto kk = static_cast<std::size_t>(k);
    s += n.alpha_s[kk] * n.volume[kk] * v[kk];
    w += n.alpha_s[kk] * n.volume[kk];
  }
  return w > 0.0 ? s / w : 0.0;
}

void write_checkpoint(const std::string& path, const Checkpointed& k, const std::string& case_effective) {
  H5::H5File f(path, H5F_ACC_TRUNC);
  H5::Group r = f.openGroup("/");
  h5::write(r, "t", {k.t}, {1}, "s");
  h5::write(r, "stage", {static_cast<double>(k.stage)}, {1});
  h5::write(r, "y", k.y, {static_cast<hsize_t>(k.y.size())}, "1/m3");
  h5::write(r, "parts_s", {k.cfd_s, k.compartments_s, k.pbm_s, static_cast<double>(k.pbm_steps), static_cast<double>(k.pbm_rhs), k.wall_before}, {6}, "s");
  h5::write_text(r, "case_effective", case_effective);
  h5::write_text(r, "timeline", k.timeline);
  h5::write_text(r, "flows_csv", k.flows_csv);
  h5::write(r, "vessel_times", k.times, {static_cast<hsize_t>(k.times.size())}, "s");
  std::vector<double> flat;
  for (const auto& s : k.states) flat.insert(flat.end(), s.begin(), s.end());
  h5::write(r, "vessel_states", flat, {static_cast<hsize_t>(flat.size())}, "1/m3");
  h5::write(r, "vessel_volume", {k.vessel_volume}, {1}, "m3");
  H5::Group g = f.createGroup("/flow");
  const FlowInputs& in = k.flow.in;
  h5::write(g, "index", {static_cast<double>(k.flow.index)}, {1});
  h5::write_text(g, "dir", k.flow.dir);
  h5::write(g, "inputs", {in.speed, in.diameter, in.density, in.restitution, in.specularity, in.mass, in.mean_mass, in.liquid_solid}, {8});
  h5::write(g, "results", {k.flow.torque, k.flow.mean_beta0, k.flow.mean_theta, k.flow.exponent, static_cast<double>(k.flow.stage),
                           k.flow.snapshot ? 1.0 : 0.0}, {6});
  const auto K = static_cast<hsize_t>(k.flow.net.size());
  h5::write(g, "volume", k.flow.net.volume, {K}, "m3");
  h5::write(g, "alpha_s", k.flow.net.alpha_s, {K});
  h5::write(g, "beta0", k.flow.net.beta0, {K}, "m2.5/s");
  h5::write(g, "theta", k.flow.net.theta, {K}, "m2/s2");
  h5::write(g, "beta0_rate", k.flow.net.beta0_rate, {K}, "m2.5/s");
  h5::write(g, "Q", k.flow.net.Q, {K * K}, "m3/s");
  h5::write_strings(g, "name", k.flow.net.name);
}

Checkpointed read_checkpoint(const std::string& path, const std::string& case_effective) {
  Checkpointed k;
  try {
    H5::Exception::dontPrint();
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::Group r = f.openGroup("/");
    if (h5::read_text(r, "case_effective") != case_effective)
      throw InputError(fmt::format("--restart: {} was written by another case (or other --set options); a restart continues the same process", path));
    auto one = [&](const H5::Group& g, const char* n) {
      const auto v = h5::read(g, n);
      if (v.size() != 1 || !std::isfinite(v[0])) throw InputError(fmt::format("{}: dataset {} is not one finite number", path, n));
      return v[0];
    };
    k.t = one(r, "t");
    k.stage = static_cast<int>(one(r, "stage"));
    k.y = h5::read(r, "y");
    const auto parts = h5::read(r, "parts_s");
    if (parts.size() != 6) throw InputError(fmt::format("{}: parts_s has {} values; expected 6", path, parts.size()));
    k.wall_before = parts[5];
    k.cfd_s = parts[0];
    k.compartments_s = parts[1];
    k.pbm_s = parts[2];
    k.pbm_steps = static_cast<long>(parts[3]);
    k.pbm_rhs = static_cast<long>(parts[4]);
    k.timeline = h5::read_text(r, "timeline");
    k.flows_csv = h5::read_text(r, "flows_csv");
    k.times = h5::read(r, "vessel_times");
    const auto flat = h5::read(r, "vessel_states");
    k.vessel_volume = one(r, "vessel_volume");
    H5::Group g = f.openGroup("/flow");
    k.flow.index = static_cast<int>(one(g, "index"));
    k.flow.dir = h5::read_text(g, "dir");
    const auto in = h5::read(g, "inputs");
    const auto res = h5::read(g, "results");
    if (in.size() != 8 || res.size() != 6) throw InputError(fmt::format("{}: /flow/inputs or /flow/results has the wrong size", path));
    k.flow.in = {in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7]};
    k.flow.torque = res[0];
    k.flow.mean_beta0 = res[1];
    k.flow.mean_theta = res[2];
    k.flow.exponent = res[3];
    k.flow.stage = static_cast<int>(res[4]);
    k.flow.snapshot = res[5] != 0.0;
    auto& n = k.flow.net;
    n.volume = h5::read(g, "volume");
    n.alpha_s = h5::read(g, "alpha_s");
    n.beta0 = h5::read(g, "beta0");
    n.theta = h5::read(g, "theta");
    n.beta0_rate = h5::read(g, "beta0_rate");
    n.Q = h5::read(g, "Q");
    n.name = h5::read_strings(g, "name");
    n.validate();
    const std::size_t per = k.times.empty() ? 0 : flat.size() / k.times.size();
    if (k.times.empty() || per * k.times.size() != flat.size()) throw InputError(fmt::format("{}: the vessel record does not fit its times", path));
    for (std::size_t i = 0; i < k.times.size(); ++i) k.states.emplace_back(flat.begin() + static_cast<long>(i * per), flat.begin() + static_cast<long>((i + 1) * per));
    for (double v : k.y)
      if (!std::isfinite(v)) throw InputError(fmt::format("{}: the population state is not finite", path));
  } catch (const H5::Exception& e) {
    throw InputError(fmt::format("--restart: {} cannot be read as a process checkpoint: {} ({})", path, e.getDetailMsg(), e.getFuncName()));
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("--restart: {}: {}", path, e.what()));
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(fmt::format("--restart: {}: {}", path, e.what()));
  }
  return k;
}

std::string num(double v) { return fmt::format("{:.17g}", v); }

// The outputs of the whole run: timeline.csv, beta0_by_flow.csv, pbm.h5 and summary.csv (the
// vessel's population as one well-mixed volume), timeline.png, report.html. Exit code.
int finish_process(const Case& c, const ProcessSpec& P, const pbm::PbmSpec& B, const Checkpointed& st, const std::string& failure,
                   const RunOptions& opt, double wall_s) {
  const fs::path dir(opt.out_dir);
  const bool stopped = failure.empty() && stop_requested();
  const std::string status = !failure.empty() ? "failed: " + failure
                             : stopped       ? fmt::format("interrupted: {} at t = {:.6g} s", stop_text(), st.t)
                                             : "complete";
  if (st.times.empty()) {  // stopped or failed in the first flow: no population yet
    std::fprintf(stderr, "hsgsim: %s before the first flow was solved; no process outputs written (the flow's are in %s)\n",
                 stopped ? stop_text().c_str() : failure.c_str(), (dir / "flows").c_str());
    return stopped ? 130 : 3;
  }
  write_text_atomically(dir / "timeline.csv", st.timeline);
  write_text_atomically(dir / "beta0_by_flow.csv", st.flows_csv);
  // the vessel record
  pbm::PbmSpec v = B;
  v.network = compartments::Network::single(st.vessel_volume);
  v.network.name = {"vessel"};
  if (v.aggregation) v.aggregation->scale = {st.flow.mean_beta0 > 0.0 ? st.flow.mean_beta0 : 1e-30};
  for (auto& g : v.growth) g.factor = {1.0};
  v.nucleation.clear();
  const auto model = pbm::make_model(v);
  pbm::PbmResult r;
  r.time = st.times;
  r.state = st.states;
  r.stats.steps = st.pbm_steps;
  r.stats.rhs_evals = st.pbm_rhs;
  PbmOutputInfo info{c.text(), c.source(),
                     "process: eke beta0 per compartment of each flow (flows/*/network.h5, beta0_by_flow.csv); compartments/kernel_scale here is "
                     "the last flow's solids-weighted mean",
                     status, "process: the vessel's population as one well-mixed volume (the sum over each flow's compartments)", c.effective_text()};
  const auto sums = summarise_outputs(v, *model, r);
  write_atomically((dir / "pbm.h5").string(), [&](const std::string& f) { write_pbm_h5(f, v, *model, r, sums, info); });
  write_atomically((dir / "summary.csv").string(), [&](const std::string& f) { write_summary_csv(f, r, sums); });
  run_plot("plot_timeline.py", {(dir / "timeline.csv").string()}, {(dir / "timeline.png").string()}, opt.quiet);
  {  // every flow's maps (flows/<k>-<stage>/maps.png) in one Python run
    std::vector<std::string> in, out;
    std::vector<fs::path> flows;
    if (fs::exists(dir / "flows"))
      for (const auto& e : fs::directory_iterator(dir / "flows"))
        if (fs::exists(e.path() / "fields.csv") && !fs::exists(e.path() / "maps.png")) flows.push_back(e.path());
    std::sort(flows.begin(), flows.end());
    for (const auto& f : flows) {
      in.push_back((f / "fields.csv").string());
      out.push_back((f / "maps.png").string());
    }
    if (!in.empty()) run_plot("plot_maps.py", in, out, opt.quiet);
  }
  run_plot("plot_psd.py", {(dir / "pbm.h5").string()}, {(dir / "psd.png").string()}, opt.quiet);
  // the report
  std::string body;
  body += fmt::format("<p>Case <code>{}</code>; status: <b>{}</b>; {} stages, {:.6g} s of process, {} flow solves.</p>\n", html::escape(c.source()),
                      html::escape(status), P.stages.size(), st.t, st.flow.index);
  body += "<h2>Granule size and torque over time</h2>\n" + html::image((dir / "timeline.png").string(), "timeline.png");
  body += "<h2>Stages</h2>\n";
  std::string stages = "stage,duration_s,speed_rpm,liquid_rate_kg_s,liquid_as,liquid_to,aggregation,layering\n";
  for (const auto& s : P.stages)
    stages += fmt::format("{},{:.6g},{:.6g},{:.6g},{},{},{},{}\n", s.name, s.duration, s.speed * 60.0 / (2.0 * std::numbers::pi), s.liquid_rate,
                          s.liquid_rate > 0.0 ? (s.nuclei ? "nuclei" : "rewetting") : "-", s.liquid_to, s.aggregation ? "yes" : "no", s.layering ? "yes" : "no");
  body += html::csv_table(stages);
  body += "<h2>The flows (the analogue of the thesis' Table 9.2)</h2>\n" + html::csv_table(st.flows_csv);
  body += "<h2>Timeline</h2>\n" + html::csv_table(st.timeline, 40);
  body += "<h2>Granule size distribution</h2>\n" + html::image((dir / "psd.png").string(), "psd.png");
  const double chain_s = std::max(0.0, wall_s - st.cfd_s - st.compartments_s - st.pbm_s);
  body += "<h2>Wall time per part</h2>\n" +
          html::parts_table({{"flow solves (cfd, with their outputs)", st.cfd_s}, {"compartments (with their outputs)", st.compartments_s},
                             {"population balance", st.pbm_s}, {"the chain itself (setup, mapping, checkpoints, process outputs)", chain_s}}) +
          "<p class=\"note\">The plots (timeline.png, psd.png, the flows' maps) are drawn after these times were taken.</p>\n";
  write_text_atomically(dir / "timing.csv", fmt::format("part,wall_s\ncfd,{:.6f}\ncompartments,{:.6f}\npbm,{:.6f}\nchain,{:.6f}\ntotal,{:.6f}\n", st.cfd_s,
                                                        st.compartments_s, st.pbm_s, chain_s, wall_s));
  body += "<h2>Settings (every key; bold: given by the case)</h2>\n" + html::settings_table(c);
  body += "<h2>The case as it ran (with --set)</h2>\n<pre>" + html::escape(c.effective_text()) + "</pre>\n";
  write_text_atomically(dir / "report.html", html::page("hsgsim process: " + c.source(), body));
  if (!failure.empty()) {
    std::fprintf(stderr, "hsgsim: numerical failure: %s\nhsgsim: the process up to t = %.6g s is in %s; %s holds its last good state\n", failure.c_str(), st.t,
                 opt.out_dir.c_str(), (dir / "process_checkpoint.h5").c_str());
    return 3;
  }
  if (stopped) {
    std::fprintf(stderr, "hsgsim: %s at t = %.6g s; continue with: hsgsim run %s --out %s --restart %s (and the same --set options)\n", stop_text().c_str(), st.t,
                 c.source().c_str(), opt.out_dir.c_str(), opt.out_dir.c_str());
    return 130;
  }
  if (!opt.quiet) {
    const auto& first = sums.front();
    const auto& last = sums.back();
    std::printf("hsgsim: process done: t = %.6g s, d50 %.4g -> %.4g mm, %d flow solves; torque %.5g N m at the end (%.1f s: cfd %.1f, compartments %.1f, pbm %.1f)\n",
                st.t, first.d50 * 1e3, last.d50 * 1e3, st.flow.index, st.flow.torque, wall_s, st.cfd_s, st.compartments_s, st.pbm_s);
    std::printf("hsgsim: outputs in %s (timeline.csv, timeline.png, beta0_by_flow.csv, pbm.h5, summary.csv, report.html, flows/)\n", opt.out_dir.c_str());
  }
  return 0;
}

}  // namespace

int run_process(const Case& c, const RunOptions& opt) {
  const StopGuard stop_guard(opt.max_wall_s);
  const auto t_run = std::chrono::steady_clock::now();
  const ProcessSpec P = process_setup(c);
  const fs::path dir(opt.out_dir);
  fs::create_directories(dir / "flows");
  // the population's setup: the case's grid, material, shape and mechanisms (the network and
  // the times are the process's); the eke kernel's beta0 comes from each flow
  std::vector<std::string> pbm_sets;
  if (c.has("pbm.aggregation") && c.string("pbm.aggregation.kernel") == "eke" && !c.has("pbm.aggregation.rate"))
    pbm_sets.emplace_back("pbm.aggregation.rate=1e-12");  // a placeholder for the single compartment of the setup; replaced below
  // (the case as it runs, --set applied: its effective text, not the file's)
  const Case pc = pbm_sets.empty() ? c : Case::from_string(c.effective_text(), c.source(), pbm_sets);
  const PbmSetup base = pbm_setup(pc);
  const pbm::PbmSpec& B = base.spec;
  const pbm::Grid grid = pbm::make_grid(B);
  const pbm::KernelParams& mat = B.material;
  const bool beta0_mass_given = c.has("beta0.mean_mass");
  const bool by_mass = c.has("cfd.disc_impeller.bed_mass");
  const double R = 0.5 * c.quantity("cfd.disc_impeller.vessel_diameter"), bed_alpha = c.real("cfd.disc_impeller.bed_alpha");
  const double case_e = c.real("material.restitution"), case_spec = c.real("cfd.walls.specularity");

  Checkpointed st;
  // the granules of a population state (layout L, compartment volumes vol)
  auto granules = [&](const pbm::Layout& L, const std::vector<double>& vol, const std::vector<double>& y, double speed) {
    const pbm::VesselSummary s = pbm::summarise(grid, L, vol, mat, y.data());
    FlowInputs in;
    in.speed = speed;
    in.diameter = P.d50 ? s.d50 : s.d32;
    const double solid = s.solid_mass + s.outside_solid, liquid = s.liquid_mass + s.outside_liquid;
    in.mass = solid + liquid;
    in.density = in.mass / s.envelope_volume;
    in.liquid_solid = solid > 0.0 ? liquid / solid : 0.0;
    if (P.stokes.on) {  // at the last flow's Theta (the first flow: dry, or e_dry until a flow has given one)
      const StokesRestitution r = stokes_restitution(P.stokes, case_e, in.diameter, in.density, in.liquid_solid, st.flow.index > 0 ? st.flow.mean_theta : 0.0);
      in.restitution = r.e;
      in.stokes = r.stokes;
      in.critical_stokes = r.critical;
    } else {
      in.restitution = P.restitution.at(in.liquid_solid, case_e);
    }
    in.specularity = P.specularity.at(in.liquid_solid, case_spec);
    // m_n of beta0 (Eq. 8.5): the flow's particle, the granule of diameter d and the envelope
    // density (theta_s = m Theta belongs to the particle whose Theta the flow computes), unless
    // [beta0] mean_mass gives it
    in.mean_mass = beta0_mass_given ? c.quantity("beta0.mean_mass") : in.density * std::numbers::pi * in.diameter * in.diameter * in.diameter / 6.0;
    return std::pair{in, s};
  };

  const std::string case_effective = c.effective_text();
  const fs::path cp_path = dir / "process_checkpoint.h5";
  fs::path flows_from = dir;  // where the last flow's directory is (the restart's directory)
  if (!opt.restart_dir.empty()) {
    st = read_checkpoint((fs::path(opt.restart_dir) / "process_checkpoint.h5").string(), case_effective);
    flows_from = opt.restart_dir;
    if (!opt.quiet) std::printf("hsgsim: restarting the process at t = %.6g s (stage %d of %zu, %d flows solved)\n", st.t, st.stage + 1, P.stages.size(), st.flow.index);
  } else {
    st.timeline = "time_s,stage,d10_m,d50_m,d90_m,liquid_solid_ratio,torque_N_m,mean_beta0_m2_5_s,compartments,flow_solves,d32_m,solid_mass_kg,liquid_mass_kg\n";
    st.flows_csv = "flow,stage,time_s,speed_rpm,diameter_m,density_kg_m3,restitution,stokes_number,critical_stokes_number,specularity,liquid_solid_ratio,bed_mass_kg,mean_mass_kg,torque_N_m,mean_beta0_m2_5_s,mean_theta_m2_s2,compartments,flow_time_s,steady,wall_s\n";
  }
  // the shape of the start on one compartment (number 1 per m3): the first flow's granules
  pbm::PbmSpec shape = B;
  shape.network = compartments::Network::single(1.0);
  shape.initial.number = 1.0;
  shape.initial.solid_mass = pc.quantity("pbm.initial.solid_mass");
  shape.aggregation.reset();
  shape.growth.clear();
  std::vector<double> y_shape;
  try {
    const auto shape_model = pbm::make_model(shape);
    y_shape = pbm::initial_state(shape, *shape_model);
  } catch (const std::invalid_argument& e) {
    throw c.error("pbm.initial", e.what());
  }

  std::vector<double> t_stage_end;
  {
    double t = 0.0;
    for (const auto& s : P.stages) t_stage_end.push_back(t += s.duration);
  }
  double beta0_factor = 1.0;  // beta0 in force / the last flow's (process.beta0_between_flows)
  auto timeline_row = [&](double t, int si, const pbm::VesselSummary& s, const FlowInputs& in) {
    st.timeline += fmt::format("{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g}\n", t, P.stages[static_cast<std::size_t>(si)].name,
                               s.d10, s.d50, s.d90, in.liquid_solid, st.flow.torque, st.flow.mean_beta0 * beta0_factor, st.flow.net.size(), st.flow.index, s.d32,
                               s.solid_mass + s.outside_solid, s.liquid_mass + s.outside_liquid);
  };
  auto record = [&](double t, const pbm::Layout& L, const std::vector<double>& vol, const std::vector<double>& y) {
    if (!st.times.empty() && !(t > st.times.back())) return;
    const pbm::Layout one{L.cells, 1};
    std::vector<double> v(one.size(), 0.0);
    if (st.vessel_volume == 0.0) st.vessel_volume = std::accumulate(vol.begin(), vol.end(), 0.0);
    for (int c2 = 0; c2 < L.cells; ++c2)
      for (int k = 0; k < L.K; ++k) v[one.n(c2, 0)] += y[L.n(c2, k)] * vol[static_cast<std::size_t>(k)] / st.vessel_volume;
    for (int q = 0; q < 3; ++q)
      for (int k = 0; k < L.K; ++k) v[one.out(0, q)] += y[L.out(k, q)] * vol[static_cast<std::size_t>(k)] / st.vessel_volume;
    st.times.push_back(t);
    st.states.push_back(std::move(v));
  };

  // one flow: the case with the granules' properties, solved (warm-started), its compartments
  auto solve_flow = [&](int si, double t, const FlowInputs& in) -> int {
    const StageSpec& S = P.stages[static_cast<std::size_t>(si)];
    FlowState f;
    f.index = st.flow.index + 1;
    f.dir = (fs::path("flows") / stage_dir_name(f.index, S.name)).string();
    f.in = in;
    std::vector<std::string> sets = {"material.diameter=" + num(in.diameter), "material.density=" + num(in.density),
                                     "material.restitution=" + num(in.restitution), "cfd.walls.specularity=" + num(in.specularity),
                                     "cfd.disc_impeller.speed=" + num(in.speed)};
    if (st.flow.index > 0 || by_mass)  // the first flow keeps the case's bed; later ones hold the granules' mass
      sets.push_back(by_mass ? "cfd.disc_impeller.bed_mass=" + num(in.mass)
                             : "cfd.disc_impeller.bed_height=" + num(in.mass / (in.density * bed_alpha * std::numbers::pi * R * R)));
    f.stage = si;
    f.snapshot = !S.snapshot.empty();
    if (f.snapshot) sets.resize(3);  // a snapshot's compartments read the granules' material only
    const fs::path last_checkpoint = flows_from / st.flow.dir / "checkpoint.h5";
    const bool warm = P.warm_start && st.flow.index > 0 && !st.flow.snapshot && !f.snapshot && fs::exists(last_checkpoint);
    const Case fc = Case::from_string(c.effective_text(), c.source(), sets);  // the case as it runs (--set applied), and the granules
    RunOptions fo = opt;
    fo.out_dir = (dir / f.dir).string();
    fo.quiet = true;
    fo.plots = false;  // the maps of all flows are drawn at the end, in one Python run
    fo.restart_dir.clear();
    FlowOutcome outcome;
    outcome.torque = std::numeric_limits<double>::quiet_NaN();
    fo.flow_out = &outcome;
    if (warm) {
      fo.warm_start = last_checkpoint.string();
      fo.warm_windows = P.warm_windows;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!f.snapshot) {
      const int rc = run_cfd_case(fc, fo);
      st.cfd_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (rc != 0) return rc;
    }
    const auto t1 = std::chrono::steady_clock::now();
    CompartmentsCommand cc;
    if (f.snapshot) {
      fs::create_directories(fo.out_dir);
      cc.snapshots = {S.snapshot};
    } else {
      cc.flow = &outcome.field;
    }
    cc.flow_label = fmt::format("flow {} ({}, t = {:.6g} s)", f.index, S.name, t);
    cc.network_out = &f.net;
    const int rc2 = run_compartments(fc, cc, fo);
    st.compartments_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (rc2 != 0) return rc2;
    f.net = holding_solids(f.net);
    f.torque = outcome.torque;
    f.mean_beta0 = solids_mean(f.net, f.net.beta0);
    f.mean_theta = solids_mean(f.net, f.net.theta);
    if (st.flow.index > 0 && st.flow.in.speed == in.speed && std::abs(std::log(in.diameter / st.flow.in.diameter)) > 0.02 && st.flow.mean_beta0 > 0.0 &&
        f.mean_beta0 > 0.0)
      f.exponent = std::log(f.mean_beta0 / st.flow.mean_beta0) / std::log(in.diameter / st.flow.in.diameter);
    for (int k = 0; k < f.net.size(); ++k)
      if (!(f.net.alpha_s[static_cast<std::size_t>(k)] > 0.0) || !std::isfinite(f.net.beta0[static_cast<std::size_t>(k)]))
        throw InputError(fmt::format("{}: compartment {} has alpha_s {} and beta0 {}: no granules can be placed there", cc.flow_label, k,
                                     f.net.alpha_s[static_cast<std::size_t>(k)], f.net.beta0[static_cast<std::size_t>(k)]));
    const double bed = solids_volume(f.net) * in.density;
    st.flows_csv += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{},{:.3f}\n", f.index, S.name, t,
                                in.speed * 60.0 / (2.0 * std::numbers::pi), in.diameter, in.density, in.restitution, in.stokes, in.critical_stokes, in.specularity, in.liquid_solid, bed,
                                in.mean_mass, f.torque, f.mean_beta0, f.mean_theta, f.net.size(), outcome.time, outcome.steady ? 1 : 0, outcome.wall_s);
    if (!opt.quiet)
      std::printf("hsgsim: flow %d (%s, t = %.4g s): %.0f rpm, d %.4g mm, rho %.5g kg/m3, e %.3g, specularity %.3g: torque %.5g N m, mean beta0 %.4g m2.5/s, %d compartments (%.1f s)\n",
                  f.index, S.name.c_str(), t, in.speed * 60.0 / (2.0 * std::numbers::pi), in.diameter * 1e3, in.density, in.restitution, in.specularity, f.torque,
                  f.mean_beta0, f.net.size(), outcome.wall_s);
    // the population into the new compartments
    if (st.flow.index == 0) {
      // the start: the shape, N_k = alpha_k / (envelope volume per m3 of the shape)
      const pbm::Layout one{grid.cells(), 1};
      const pbm::VesselSummary s1 = pbm::summarise(grid, one, {1.0}, mat, y_shape.data());
      std::vector<double> scaled = y_shape;
      const double V = std::accumulate(f.net.volume.begin(), f.net.volume.end(), 0.0);
      for (double& v : scaled) v *= solids_volume(f.net) / V / s1.envelope_volume;  // vessel mean concentration, envelope volume = the flow's solids
      st.y = redistribute(one, {V}, scaled, f.net);
      f.in = granules(pbm::Layout{grid.cells(), f.net.size()}, f.net.volume, st.y, in.speed).first;  // the bed's mass, now known
    } else {
      st.y = redistribute(pbm::Layout{grid.cells(), st.flow.net.size()}, st.flow.net.volume, st.y, f.net);
    }
    st.flow = std::move(f);
    flows_from = dir;  // the next warm start reads this flow, written here
    return 0;
  };

  if (!opt.quiet && opt.restart_dir.empty())
    std::printf("hsgsim: process of %zu stages, %.6g s: %s\n", P.stages.size(), t_stage_end.back(),
                fmt::format("{}", fmt::join([&] {
                  std::vector<std::string> v;
                  for (const auto& s : P.stages) v.push_back(fmt::format("{} {:.4g} s", s.name, s.duration));
                  return v;
                }(), ", ")).c_str());
  const double wall_before = st.wall_before;
  // checkpoints: after every flow solve, at every stage's end, when stopped, and otherwise at
  // most every 10 s of wall time (a restart from any segment boundary gives the same numbers)
  auto last_save = std::chrono::steady_clock::now();
  auto save = [&] {
    last_save = std::chrono::steady_clock::now();
    st.wall_before = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    write_atomically(cp_path.string(), [&](const std::string& p) { write_checkpoint(p, st, case_effective); });
    st.wall_before = wall_before;
  };
  std::string failure;
  // the population's model: assembled for each flow's network and stage, its kernel scale set
  // for every segment (the pair tables stay)
  std::unique_ptr<pbm::Model> model;
  int model_flow = -1, model_stage = -1;
  for (int si = st.stage; si < static_cast<int>(P.stages.size()); ++si) {
    const StageSpec& S = P.stages[static_cast<std::size_t>(si)];
    const double t_end = t_stage_end[static_cast<std::size_t>(si)];
    const double t_begin = si == 0 ? 0.0 : t_stage_end[static_cast<std::size_t>(si) - 1];
    st.stage = si;
    while (st.t < t_end * (1.0 - 1e-12)) {
      // 1. the flow for the granules as they are, when they (or the speed) have moved
      const bool have = st.flow.index > 0;
      const pbm::Layout L0{grid.cells(), have ? st.flow.net.size() : 1};
      const FlowInputs in = (have ? granules(L0, st.flow.net.volume, st.y, S.speed) : granules(L0, {1.0}, y_shape, S.speed)).first;
      bool solved = false;
      const bool need = !have || (S.snapshot.empty() ? st.flow.snapshot || S.speed != st.flow.in.speed || moved(in, st.flow.in, !P.stokes.on) > P.flow_tolerance
                                                     : !(st.flow.snapshot && st.flow.stage == si));  // a snapshot stands for its stage
      if (need) {
        if (stop_requested()) break;
        const int rc = solve_flow(si, st.t, in);
        if (rc == 130) break;  // stopped: the checkpoint of the last segment continues it
        if (rc != 0) {
          failure = fmt::format("the flow of stage '{}' at t = {:.6g} s failed (exit {}); its last state is in {}", S.name, st.t, rc,
                                (dir / "flows" / stage_dir_name(st.flow.index + 1, S.name)).string());
          break;
        }
        solved = true;
      }
      const compartments::Network& net = st.flow.net;
      const int K = net.size();
      const pbm::Layout L{grid.cells(), K};
      // beta0 between flows: held, or carried along the granules' growth by the secant
      // exponent of the last two flows (one output interval at a time)
      beta0_factor = P.extrapolate && !solved ? std::pow(in.diameter / st.flow.in.diameter, st.flow.exponent) : 1.0;
      double seg_end = P.extrapolate ? std::min(t_end, st.t + P.output_interval) : t_end;
      if (t_end - seg_end < 1e-9 * t_end) seg_end = t_end;
      if (st.times.empty() || solved) {
        const auto [in1, s1] = granules(L, net.volume, st.y, S.speed);
        timeline_row(st.t, si, s1, in1);
        record(st.t, L, net.volume, st.y);
      }
      if (solved) save();
      // 2. the population over the rest of the stage, or until the granules have moved
      pbm::PbmSpec s = B;
      s.network = net;
      (void)to_carrier_flows(s.network);
      if (s.aggregation && !S.aggregation) s.aggregation.reset();
      if (s.aggregation) {
        if (s.aggregation->kernel == "eke") {
          s.aggregation->scale = net.beta0_rate;  // the granules follow the solids within a compartment
          for (double& b : s.aggregation->scale) b *= beta0_factor;
        }
        else s.aggregation->scale.assign(static_cast<std::size_t>(K), B.aggregation->scale.front());
      }
      s.growth.clear();
      if (S.layering)
        for (auto g : B.growth) {
          g.factor.assign(static_cast<std::size_t>(K), 1.0);
          s.growth.push_back(g);
        }
      s.nucleation.clear();
      if (S.liquid_rate > 0.0) {
        std::vector<double> factor(static_cast<std::size_t>(K), S.liquid_to == "all" ? 1.0 : 0.0);
        if (S.liquid_to != "all") {
          const auto it = S.liquid_to == "highest-beta0" ? std::max_element(net.beta0.begin(), net.beta0.end()) : std::min_element(net.beta0.begin(), net.beta0.end());
          factor[static_cast<std::size_t>(it - net.beta0.begin())] = 1.0;
        }
        if (S.nuclei) {
          double V = 0.0;
          for (int k = 0; k < K; ++k) V += factor[static_cast<std::size_t>(k)] * net.volume[static_cast<std::size_t>(k)];
          pbm::NucleationSpec nu;
          nu.rate = S.liquid_rate / (S.nucleus_liquid * V);
          nu.solid_mass = S.nucleus_solid;
          nu.liquid_mass = S.nucleus_liquid;
          nu.factor = factor;
          nu.start = t_begin;
          nu.end = t_end;
          s.nucleation.push_back(nu);
        } else {
          // rewetting: the spray wets the granules' surface, dy/dt ~ pi l^2 for every granule,
          // scaled at every evaluation so that exactly liquid_rate kg/s arrives (pbm::GrowthSpec::total)
          pbm::GrowthSpec g;
          g.axis = pbm::GrowthAxis::liquid;
          g.law = pbm::GrowthLaw::surface;
          g.total = S.liquid_rate;
          g.volume = net.volume;
          g.factor = factor;
          g.start = t_begin;
          g.end = t_end;
          g.material = mat;
          s.growth.push_back(g);
        }
      }
      s.t_start = st.t;
      s.t_end = seg_end;
      s.outputs = std::max(2, static_cast<int>(std::ceil((seg_end - st.t) / P.output_interval - 1e-9)) + 1);
      s.y0 = st.y;
      const auto t0 = std::chrono::steady_clock::now();  // the model's assembly counts as the population balance's
      if (!model || model_flow != st.flow.index || model_stage != si) {
        model = pbm::make_model(s);
        model_flow = st.flow.index;
        model_stage = si;
      } else if (s.aggregation) {
        model->set_kernel_scale(s.aggregation->scale);
      }
      // a row per output; the segment ends early at an output where the granules have moved
      // away from the flow's inputs (not at the stage's end, where the next stage looks anyway)
      const pbm::PbmResult r = pbm::integrate(
          s, *model, {}, [&](double) { return stop_requested(); },
          [&](double t, std::span<const double> y) {
            const std::vector<double> yv(y.begin(), y.end());
            const auto [now, sum] = granules(L, net.volume, yv, S.speed);
            timeline_row(t, si, sum, now);
            record(t, L, net.volume, yv);
            return !(S.snapshot.empty() && t < seg_end * (1.0 - 1e-12) && moved(now, st.flow.in, !P.stokes.on) > P.flow_tolerance);
          });
      const double seg_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      st.pbm_s += seg_s;
      if (opt.verbose)
        std::fprintf(stderr, "hsgsim: population %.6g -> %.6g s (%d compartments): %ld steps, %ld rhs, %ld GMRES iterations, %ld preconditioner setups, "
                     "%ld error-test, %ld nonlinear and %ld linear convergence failures, %ld positivity projections, %.2f s\n",
                     s.t_start, r.time.back(), K, r.stats.steps, r.stats.rhs_evals + r.stats.lin_rhs_evals, r.stats.lin_iters, r.stats.prec_setups,
                     r.stats.err_test_fails, r.stats.nonlin_conv_fails, r.stats.lin_conv_fails, r.stats.projections, seg_s);
      st.pbm_steps += r.stats.steps;
      st.pbm_rhs += r.stats.rhs_evals + r.stats.lin_rhs_evals;
      if (r.failed) {
        failure = fmt::format("the population balance failed in stage '{}' at t = {:.6g} s: {}", S.name, r.failure_time, r.failure);
        break;
      }
      // the last output reached (a stop request between outputs continues from there)
      st.t = r.time.back();
      st.y = r.state.back();
      if (st.t >= t_end * (1.0 - 1e-12)) st.t = t_end;
      if (r.stopped || std::chrono::steady_clock::now() - last_save > std::chrono::seconds(10)) save();
      if (r.stopped) break;
    }
    if (!failure.empty() || stop_requested()) break;
    st.stage = si + 1;
    save();
  }
  return finish_process(c, P, B, st, failure, opt, wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count());
}

}  // namespace hsgsim::pipeline
