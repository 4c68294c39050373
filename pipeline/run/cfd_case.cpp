#include "pipeline/run/cfd_case.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::pipeline {

namespace {
cfd::Wall wall(const Case& c, const std::string& key) {
  cfd::Wall w;
  w.kind = cfd::wall_kind(c.string(key));
  w.specularity = c.real("cfd.walls.specularity");
  w.restitution = c.real("cfd.walls.restitution");
  if (w.kind == cfd::WallKind::torque_fitted) {
    if (!c.has("cfd.walls.measured_torque"))
      throw c.error(key, "torque-fitted needs cfd.walls.measured_torque (N m per m of height, or Pa for a plane cell)");
    w.measured_torque = c.quantity("cfd.walls.measured_torque");
  }
  return w;
}

// ---- What the keys derive, checked before any work ----
// The scene's reference state: the values a run meets (the settled or mean solids fraction,
// the wall's speed and shear rate, the initial Theta and the wall speed squared, the domain).
struct Derived {
  cfd::Material m;
  cfd::ModelChoice mc;
  cfd::Gas gas;
  double psi = 1.0, mean_mass = 0.0;
  double alpha = 0.5;   // [-]
  double shear = 0.0;   // [1/s]
  double speed = 0.0;   // the moving wall [m/s] (0: none)
  double length = 0.0;  // the domain's smallest extent [m] (0: none, a uniform scene)
  double volume = 0.0;  // the domain's volume [m3] (0: none); per m of height or per m2 for a Couette cell
  double theta0 = 0.0;  // the initial Theta [m2/s2] (0: none)
};

// "" when every quantity the scene derives at its reference state is finite (and positive
// where it must be); else which one is not, with the state.
std::string derived_problem(const Derived& x) {
  const auto bad = [](double v) { return !std::isfinite(v); };
  const double tiny = std::numeric_limits<double>::min();
  const double mp = x.m.density * std::numbers::pi * x.m.diameter * x.m.diameter * x.m.diameter / 6.0;
  if (bad(mp) || !(mp >= tiny)) return fmt::format("the particle mass rho_s pi d^3 / 6 = {:g} kg", mp);
  const double mn = x.mean_mass > 0.0 ? x.mean_mass : mp;
  if (x.volume != 0.0 && (bad(x.volume) || !(x.volume >= tiny))) return fmt::format("the domain's volume = {:g} m3", x.volume);
  if (x.length > 0.0 && bad(x.length * x.length * x.length)) return fmt::format("the domain's size cubed = {:g} m3", x.length * x.length * x.length);
  std::unique_ptr<cfd::Closures> cl;
  try {
    cl = std::make_unique<cfd::Closures>(x.m, x.mc);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  std::vector<double> thetas;
  if (x.theta0 > 0.0) thetas.push_back(x.theta0);
  if (x.speed > 0.0) thetas.push_back(x.speed * x.speed);  // Theta cannot much exceed the wall speed squared
  if (x.shear > 0.0) thetas.push_back(cl->equilibrium_theta(x.alpha, x.shear));
  for (const double th : thetas) {
    const std::string at = fmt::format("at alpha = {:g}, Theta = {:g} m2/s2, shear rate {:g} 1/s", x.alpha, th, x.shear);
    if (bad(th) || !(th > 0.0)) return fmt::format("the reference granular temperature (the initial Theta, the wall speed squared, local equilibrium) = {:g} m2/s2", th);
    const cfd::LocalState st = cl->at(x.alpha, th, x.shear);
    const double b0 = cfd::beta0(x.alpha, th, x.m.packing_limit, mn, x.m.density, x.psi);
    const double drag = cl->drag().coefficient(x.alpha, std::max(x.speed, std::sqrt(th)), x.m, x.gas);
    const double stress = st.pressure() + std::abs(st.tau());
    const std::pair<const char*, double> q[] = {{"g0", st.g0},
                                                {"the solids pressure p_s [Pa]", st.pressure()},
                                                {"the solids viscosity mu_s [Pa s]", st.mu()},
                                                {"the shear stress [Pa]", st.tau()},
                                                {"the bulk viscosity [Pa s]", st.bulk_viscosity},
                                                {"the conductivity [kg/(m s)]", st.conductivity},
                                                {"the collisional dissipation [W/m3]", st.dissipation},
                                                {"beta0 [m2.5/s]", b0},
                                                {"the drag coefficient [kg/(m3 s)]", drag},
                                                {"the stress times the domain's size cubed (a torque) [N m]", stress * x.length * x.length * x.length}};
    for (const auto& [name, v] : q)
      if (bad(v)) return fmt::format("{} = {:g} {}", name, v, at);
  }
  return "";
}

// A key that may cause a derived quantity to be non-finite, and its value replaced by a
// moderate one (the default) in the reference state, to find which key it is.
struct Suspect {
  std::string key;
  double moderate;  // SI
  std::function<void(Derived&, double given, double moderate)> apply;
};

// Throws an InputError at the first suspect (given in the case) whose moderate value alone
// makes every derived quantity finite; at the file when none does.
void check_derived(const Case& c, const Derived& x, const std::vector<Suspect>& suspects) {
  const std::string problem = derived_problem(x);
  if (problem.empty()) return;
  for (const auto& sp : suspects) {
    if (!c.has(sp.key)) continue;
    const KeySpec* k = find_key(sp.key);
    double given = 0.0;
    try {
      given = k && k->type == KeyType::quantity ? c.quantity(sp.key) : c.real(sp.key);
    } catch (const InputError&) {
      continue;
    }
    Derived y = x;
    sp.apply(y, given, sp.moderate);
    if (derived_problem(y).empty())
      throw c.error(sp.key, fmt::format("{} is not finite; allowed: a value for which it is (the default: {})", problem,
                                        k && !k->default_text.empty() ? k->default_text
                                                                      : fmt::format("{:g}{}{}", sp.moderate, k && !k->unit.empty() ? " " : "", k ? k->unit : "")));
  }
  throw InputError(fmt::format("{}: {} is not finite; the material, gas and scene keys together give it", c.source(), problem));
}

// The scene's reference state (Derived) and the keys that set it, then check_derived; first
// the particle against the domain it must fit in.
void check_scales(const Case& c, const CfdSetup& s, double shear_scale) {
  Derived x;
  x.m = s.material;
  x.mc = s.models;
  x.gas = s.gas;
  x.psi = s.psi;
  x.mean_mass = s.mean_mass;
  x.shear = std::abs(shear_scale);
  std::string domain;  // what the particle must fit in
  std::vector<Suspect> suspects;
  const auto scale_speed = [](Derived& y, double given, double moderate) {
    const double f = moderate / given;
    y.speed *= f;
    y.shear *= f;
  };
  const auto scale_length = [](Derived& y, double given, double moderate) {
    const double f = moderate / given;
    y.length *= f;
    y.volume *= f * f * f;
    y.speed *= f;
  };
  const auto set_default = [](const char* key, double fallback) {
    const KeySpec* k = find_key(key);
    return k && k->default_value ? *k->default_value : fallback;
  };
  if (s.scene == "couette") {
    const cfd::CouetteSpec& k = s.couette;
    x.alpha = k.normal_stress ? 0.5 : k.mean_alpha;
    if (k.geometry == cfd::CouetteGeometry::annular) {
      x.length = k.outer_radius - k.inner_radius;
      x.speed = std::abs(k.speed) * (k.outer_rotates ? k.outer_radius : k.inner_radius);
      x.volume = std::numbers::pi * (k.outer_radius * k.outer_radius - k.inner_radius * k.inner_radius);
      domain = "the gap, outer_radius - inner_radius";
      suspects.push_back({"cfd.couette.speed", 10.0, scale_speed});
      for (const char* key : {"cfd.couette.outer_radius", "cfd.couette.inner_radius"}) suspects.push_back({key, set_default(key, 0.05), scale_length});
    } else {
      x.length = k.gap;
      x.speed = std::abs(k.speed);
      x.volume = k.gap;
      domain = "the gap";
      suspects.push_back({"cfd.couette.wall_speed", 1.0, scale_speed});
      suspects.push_back({"cfd.couette.gap", set_default("cfd.couette.gap", 0.02), scale_length});
    }
    if (s.transient) x.theta0 = s.theta0;
  } else if (s.scene == "disc_impeller") {
    const cfd::DiscImpellerSpec& d = s.disc;
    const double R = 0.5 * d.vessel_diameter;
    x.alpha = d.bed_alpha;
    x.length = std::min(R, d.vessel_height);
    x.speed = std::abs(d.angular_speed) * R;
    x.volume = std::numbers::pi * R * R * d.vessel_height;
    x.theta0 = s.theta0;
    domain = "the vessel's radius and height";
    suspects.push_back({"cfd.disc_impeller.speed", set_default("cfd.disc_impeller.speed", 80.0), scale_speed});
    for (const char* key : {"cfd.disc_impeller.vessel_diameter", "cfd.disc_impeller.vessel_height"})
      suspects.push_back({key, set_default(key, 0.06), scale_length});
  } else if (s.scene == "homogeneous_cooling") {
    x.alpha = s.cooling.alpha;
    x.theta0 = s.cooling.theta0;
    x.shear = 0.0;
    suspects.push_back({"cfd.homogeneous_cooling.theta", set_default("cfd.homogeneous_cooling.theta", 0.01),
                        [](Derived& y, double, double m) { y.theta0 = m; }});
  } else {
    x.alpha = s.shear.alpha;
    suspects.push_back({"cfd.simple_shear.shear_rate", set_default("cfd.simple_shear.shear_rate", 100.0), scale_speed});
  }
  if (x.length > 0.0 && !(s.material.diameter < x.length))
    throw c.error("material.diameter", fmt::format("a particle of d = {:g} m does not fit in the domain; allowed: 0 < d < {:g} m ({})", s.material.diameter,
                                                   x.length, domain));
  if (s.transient)
    suspects.insert(suspects.begin(), {"cfd.transient.theta0", set_default("cfd.transient.theta0", 1e-4), [](Derived& y, double, double m) { y.theta0 = m; }});
  const std::vector<Suspect> material = {
      {"material.diameter", set_default("material.diameter", 1.3e-3), [](Derived& y, double, double m) { y.m.diameter = m; }},
      {"material.density", set_default("material.density", 2500.0), [](Derived& y, double, double m) { y.m.density = m; }},
      {"cfd.gas.density", set_default("cfd.gas.density", 1.2), [](Derived& y, double, double m) { y.gas.density = m; }},
      {"cfd.gas.viscosity", set_default("cfd.gas.viscosity", 1.8e-5), [](Derived& y, double, double m) { y.gas.viscosity = m; }},
      {"cfd.beta0.mean_mass", 0.0, [](Derived& y, double, double) { y.mean_mass = 0.0; }}};
  suspects.insert(suspects.begin(), material.begin(), material.end());
  check_derived(c, x, suspects);
}
}  // namespace

CfdSetup cfd_setup(const Case& c) {
  CfdSetup s;
  if (!c.has("cfd.scene")) throw InputError(fmt::format("{}: cfd.scene is missing; allowed: couette, disc_impeller, homogeneous_cooling, simple_shear", c.source()));
  s.scene = c.string("cfd.scene");
  cfd::Material& m = s.material;
  m.diameter = c.quantity("material.diameter");
  m.density = c.quantity("material.density");
  m.restitution = c.real("material.restitution");
  m.friction_angle = c.quantity("material.friction_angle");
  m.packing_limit = c.real("material.packing_limit");
  m.friction_onset = c.real("material.friction_onset");
  if (!(m.friction_onset < m.packing_limit))
    throw c.error(c.has("material.friction_onset") ? "material.friction_onset" : "material.packing_limit",
                  fmt::format("friction_onset = {:g} must be below packing_limit = {:g}", m.friction_onset, m.packing_limit));
  s.gas.density = c.quantity("cfd.gas.density");
  s.gas.viscosity = c.quantity("cfd.gas.viscosity");
  cfd::ModelChoice& mc = s.models;
  mc.radial = c.string("cfd.models.radial");
  mc.viscosity = c.string("cfd.models.viscosity");
  mc.conductivity = c.string("cfd.models.conductivity");
  mc.pressure = c.string("cfd.models.pressure");
  mc.bulk_viscosity = c.string("cfd.models.bulk_viscosity");
  mc.dissipation = c.string("cfd.models.dissipation");
  mc.temperature = c.string("cfd.models.temperature");
  mc.friction = c.string("cfd.models.friction");
  mc.drag = c.string("cfd.models.drag");
  mc.g0_width = c.real("cfd.models.g0_regularisation");
  cfd::FrictionParams& fp = mc.friction_params;
  fp.pressure_law = c.string("cfd.friction.pressure_law");
  if (c.has("cfd.friction.fr")) fp.fr = c.quantity("cfd.friction.fr");
  fp.n = c.real("cfd.friction.n");
  fp.p = c.real("cfd.friction.p");
  fp.q = c.real("cfd.friction.q");
  fp.width = c.real("cfd.friction.regularisation");
  s.shear_floor_default = !c.has("cfd.friction.shear_floor");
  s.psi = c.real("cfd.beta0.efficiency");
  if (c.has("cfd.beta0.mean_mass")) s.mean_mass = c.quantity("cfd.beta0.mean_mass");

  double shear_scale = 0.0;  // the scene's characteristic shear rate [1/s]
  if (s.scene == "couette") {
    cfd::CouetteSpec& k = s.couette;
    const std::string geom = c.string("cfd.couette.geometry");
    k.geometry = geom == "plane" ? cfd::CouetteGeometry::plane : cfd::CouetteGeometry::annular;
    if (k.geometry == cfd::CouetteGeometry::annular) {
      k.inner_radius = c.quantity("cfd.couette.inner_radius");
      k.outer_radius = c.quantity("cfd.couette.outer_radius");
      if (!(k.outer_radius > k.inner_radius))
        throw c.error("cfd.couette.outer_radius", fmt::format("outer_radius = {:g} m must exceed inner_radius = {:g} m", k.outer_radius, k.inner_radius));
      k.outer_rotates = c.string("cfd.couette.rotating") == "outer";
      if (!c.has("cfd.couette.speed")) throw c.error("cfd.couette", "an annular cell needs cfd.couette.speed (e.g. \"120 rpm\")");
      k.speed = c.quantity("cfd.couette.speed");
      shear_scale = k.speed * (k.outer_rotates ? k.outer_radius : k.inner_radius) / (k.outer_radius - k.inner_radius);
    } else {
      k.gap = c.quantity("cfd.couette.gap");
      if (!c.has("cfd.couette.wall_speed")) throw c.error("cfd.couette", "a plane cell needs cfd.couette.wall_speed (e.g. \"1 m/s\")");
      k.speed = c.quantity("cfd.couette.wall_speed");
      shear_scale = k.speed / k.gap;
    }
    k.mean_alpha = c.real("cfd.couette.mean_alpha");
    if (c.has("cfd.couette.normal_stress")) k.normal_stress = c.quantity("cfd.couette.normal_stress");
    else if (!(k.mean_alpha < m.packing_limit))
      throw c.error(c.has("cfd.couette.mean_alpha") ? "cfd.couette.mean_alpha" : "material.packing_limit",
                    fmt::format("mean_alpha = {:g}; allowed: below packing_limit = {:g}", k.mean_alpha, m.packing_limit));
    k.cells = static_cast<int>(c.integer("cfd.mesh.cells"));
    k.moving = wall(c, "cfd.walls.moving");
    k.fixed = wall(c, "cfd.walls.fixed");
    k.newton.tolerance = c.real("cfd.solver.tolerance");
    k.newton.max_iterations = static_cast<int>(c.integer("cfd.solver.max_iterations"));
    k.max_continuation_steps = static_cast<int>(c.integer("cfd.solver.continuation_steps"));
    k.psi = s.psi;
    k.mean_mass = s.mean_mass;
    s.transient = c.string("cfd.couette.model") == "transient";
    if (s.transient) {
      if (k.normal_stress) throw c.error("cfd.couette.normal_stress", "the transient Couette cell keeps its solids mass: give mean_alpha, not normal_stress");
      for (const cfd::Wall* w : {&k.moving, &k.fixed})
        if (w->kind == cfd::WallKind::torque_fitted)
          throw c.error(w == &k.moving ? "cfd.walls.moving" : "cfd.walls.fixed", "torque-fitted is a 1D steady condition; allowed with model = \"transient\": no-slip, free-slip, johnson-jackson");
      s.cells_z = c.has("cfd.mesh.cells_z") ? static_cast<int>(c.integer("cfd.mesh.cells_z")) : 2;
      s.control.drive = k.geometry == cfd::CouetteGeometry::annular && k.outer_rotates ? cfd::Side::east : cfd::Side::west;
    }
  } else if (s.scene == "disc_impeller") {
    s.transient = true;
    cfd::DiscImpellerSpec& d = s.disc;
    d.vessel_diameter = c.quantity("cfd.disc_impeller.vessel_diameter");
    d.vessel_height = c.quantity("cfd.disc_impeller.vessel_height");
    if (c.has("cfd.disc_impeller.bed_mass")) {
      if (c.has("cfd.disc_impeller.bed_height")) throw c.error("cfd.disc_impeller.bed_mass", "give bed_mass or bed_height, not both");
      d.bed_mass = c.quantity("cfd.disc_impeller.bed_mass");
    }
    d.bed_height = c.quantity("cfd.disc_impeller.bed_height");
    d.bed_alpha = c.real("cfd.disc_impeller.bed_alpha");
    if (!(d.bed_alpha < m.packing_limit))
      throw c.error("cfd.disc_impeller.bed_alpha", fmt::format("bed_alpha = {:g}; allowed: below packing_limit = {:g}", d.bed_alpha, m.packing_limit));
    d.angular_speed = c.quantity("cfd.disc_impeller.speed");
    d.lid = c.string("cfd.disc_impeller.top") == "lid";
    if (c.string("cfd.walls.plate") == "torque-fitted") {
      if (!c.has("cfd.disc_impeller.measured_torque"))
        throw c.error("cfd.walls.plate", "a torque-fitted plate needs cfd.disc_impeller.measured_torque (e.g. \"0.01 N m\")");
      d.plate.kind = cfd::WallKind::torque_fitted;
      d.plate.measured_torque = c.quantity("cfd.disc_impeller.measured_torque");
    } else {
      d.plate = wall(c, "cfd.walls.plate");
    }
    d.wall = wall(c, "cfd.walls.wall");
    d.cells_r = static_cast<int>(c.integer("cfd.mesh.cells_r"));
    d.cells_z = c.has("cfd.mesh.cells_z") ? static_cast<int>(c.integer("cfd.mesh.cells_z")) : 32;
    d.grading = c.real("cfd.mesh.grading");
    {  // the cross-key bound of make_disc_impeller, located at the key that sets the bed
      const double R = 0.5 * d.vessel_diameter;
      const double h = d.bed_mass ? *d.bed_mass / (m.density * d.bed_alpha * std::numbers::pi * R * R) : d.bed_height;
      if (!(h < 0.8 * d.vessel_height))
        throw c.error(d.bed_mass ? "cfd.disc_impeller.bed_mass" : "cfd.disc_impeller.bed_height",
                      fmt::format("the bed is {:.4g} m high at alpha {:g}; allowed: below 0.8 vessel_height = {:.4g} m (the bed climbs the wall)", h,
                                  d.bed_alpha, 0.8 * d.vessel_height));
    }
    s.control.drive = cfd::Side::south;
    shear_scale = d.angular_speed;  // tip speed over the radius
  } else if (s.scene == "homogeneous_cooling") {
    cfd::CoolingSpec& h = s.cooling;
    h.alpha = c.real("cfd.homogeneous_cooling.alpha");
    h.theta0 = c.quantity("cfd.homogeneous_cooling.theta");
    h.end = c.quantity("cfd.homogeneous_cooling.end");
    h.steps = static_cast<int>(c.integer("cfd.time.steps"));
    h.scheme = c.string("cfd.time.scheme") == "euler" ? cfd::TimeScheme::euler : cfd::TimeScheme::bdf2;
    h.outputs = static_cast<int>(c.integer("cfd.time.outputs"));
    if (mc.temperature != "transport")
      throw c.error(c.has("cfd.models.temperature") ? "cfd.models.temperature" : "cfd.scene",
                    "homogeneous_cooling has no shear, so local equilibrium (temperature = \"algebraic\", the default) gives "
                    "Theta = 0; allowed: temperature = \"transport\"");
    shear_scale = 1.0;
  } else {
    s.shear.alpha = c.real("cfd.simple_shear.alpha");
    s.shear.shear_rate = c.quantity("cfd.simple_shear.shear_rate");
    shear_scale = s.shear.shear_rate;
  }
  if (s.transient) {
    cfd::TransientControl& t = s.control;
    t.end_time = c.quantity("cfd.transient.end");
    t.sample_interval = c.quantity("cfd.transient.sample_interval");
    t.steady_window = c.quantity("cfd.transient.steady_window");
    t.steady_tolerance = c.real("cfd.transient.steady_tolerance");
    t.average_window = c.quantity("cfd.transient.average_window");
    t.stop_when_steady = c.string("cfd.transient.stop") == "steady";
    s.dt_max = c.quantity("cfd.transient.dt_max");
    s.snapshot_interval = c.quantity("cfd.transient.snapshot_interval");
    // Bounds that keep a run finite (each loop of a run does O(1) work per step, and at most
    // one sample and one snapshot a step, but an interval far below the step asks for no
    // more detail and a step far below the end time for a run that cannot end): at most
    // 1e12 steps at dt_max, kMaxSamples history rows, kMaxSnapshots snapshots.
    constexpr double kMaxSteps = 1e12, kMaxSnapshots = 1e5;
    if (t.end_time > kMaxSteps * s.dt_max) {
      const bool at_end = !c.has("cfd.transient.dt_max") || t.end_time > kMaxSteps * 1e-3;
      throw c.error(at_end ? "cfd.transient.end" : "cfd.transient.dt_max",
                    at_end ? fmt::format("allowed: <= {:g} dt_max = {:g} s (more steps than that cannot finish)", kMaxSteps, kMaxSteps * s.dt_max)
                           : fmt::format("allowed: >= end / {:g} = {:g} s (more steps than that cannot finish)", kMaxSteps, t.end_time / kMaxSteps));
    }
    if (t.sample_interval < t.end_time / cfd::TransientControl::kMaxSamples)
      throw c.error("cfd.transient.sample_interval", fmt::format("allowed: >= end / {:g} = {:g} s (at most {:g} history rows; end = {:g} s)",
                                                                 cfd::TransientControl::kMaxSamples, t.end_time / cfd::TransientControl::kMaxSamples,
                                                                 cfd::TransientControl::kMaxSamples, t.end_time));
    if (s.snapshot_interval < t.end_time / kMaxSnapshots)
      throw c.error("cfd.transient.snapshot_interval", fmt::format("allowed: >= end / {:g} = {:g} s (at most {:g} snapshots; end = {:g} s)", kMaxSnapshots,
                                                                   t.end_time / kMaxSnapshots, kMaxSnapshots, t.end_time));
    try {
      t.validate();
    } catch (const std::invalid_argument& e) {
      throw c.error("cfd.transient", e.what());
    }
    s.cfl = c.real("cfd.transient.cfl");
    s.dt_initial = std::min(c.quantity("cfd.transient.dt_initial"), s.dt_max);
    s.dt_min = c.quantity("cfd.transient.dt_min");
    if (!(s.dt_min <= s.dt_initial))
      throw c.error("cfd.transient.dt_min", fmt::format("dt_min = {:g} s; allowed: <= dt_initial = {:g} s", s.dt_min, s.dt_initial));
    s.theta0 = c.quantity("cfd.transient.theta0");
    s.disc.theta0 = s.theta0;
    s.checkpoint_every = c.integer("cfd.transient.checkpoint_every");
    s.bdf2 = c.string("cfd.transient.scheme") == "bdf2";
  }
  fp.shear_floor = s.shear_floor_default ? 1e-2 * std::abs(shear_scale) : c.quantity("cfd.friction.shear_floor");
  if (!(fp.shear_floor > 0.0)) fp.shear_floor = 1e-3;
  check_scales(c, s, shear_scale);
  try {
    s.closures = std::make_unique<cfd::Closures>(m, mc);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", c.source(), e.what()));
  }
  return s;
}

bool physics_key(const std::string& path, const std::string& scene) {
  const auto starts = [&](const char* p) { return path.rfind(p, 0) == 0; };
  if (!starts("material.") && !starts("cfd.")) return false;
  // exact keys, and whole tables (ending in '.'), that do not change the flow (cfd_case.hpp)
  static const char* const kNot[] = {"material.liquid_density",     "material.porosity",       "cfd.transient.end",
                                     "cfd.transient.sample_interval", "cfd.transient.snapshot_interval", "cfd.transient.checkpoint_every",
                                     "cfd.transient.stop",          "cfd.transient.average_window", "cfd.beta0.",
                                     "cfd.solver.",                 "cfd.time.",                "cfd.homogeneous_cooling.",
                                     "cfd.simple_shear."};
  for (const char* n : kNot) {
    const std::string k = n;
    if (k.back() == '.' ? starts(n) : path == k) return false;
  }
  if (scene != "couette" && starts("cfd.couette.")) return false;
  if (scene != "disc_impeller" && starts("cfd.disc_impeller.")) return false;
  return true;
}

namespace {
// A key's value in a case: as written (or its default), and in SI for a number.
struct KeyValue {
  std::string shown;              // for the message
  std::optional<double> number;   // SI
  std::optional<std::string> text;  // a string key's value (given or the default)
  bool given = false;
};
KeyValue key_value(const Case& c, const KeySpec& k) {
  KeyValue v;
  const toml::node* n = c.root().at_path(k.path).node();
  v.given = n != nullptr;
  v.shown = n ? show(*n) : k.default_text.empty() ? std::string("(not given)") : fmt::format("(not given: {})", k.default_text);
  try {
    switch (k.type) {
      case KeyType::quantity: v.number = c.quantity_opt(k.path); break;
      case KeyType::real: v.number = c.real_opt(k.path); break;
      case KeyType::integer:
        if (n || k.default_value) v.number = static_cast<double>(c.integer(k.path));
        break;
      case KeyType::string:
        if (n || !k.default_text.empty()) v.text = c.string(k.path);
        break;
      default: break;
    }
  } catch (const InputError&) {
    // a value that does not read is compared as written
  }
  return v;
}
}  // namespace

std::vector<std::string> physics_differences(const Case& checkpoint_case, const Case& now, const std::string& scene) {
  std::vector<std::string> out;
  for (const KeySpec& k : schema()) {
    if (k.type == KeyType::table || k.type == KeyType::table_array || !physics_key(k.path, scene)) continue;
    const KeyValue a = key_value(checkpoint_case, k), b = key_value(now, k);
    bool same = false;
    if (a.number && b.number) same = std::abs(*a.number - *b.number) <= 1e-12 * std::max(std::abs(*a.number), std::abs(*b.number));
    else if (a.number || b.number) same = false;
    else if (a.text || b.text) same = a.text == b.text;
    else same = a.given == b.given && a.shown == b.shown;
    if (!same) out.push_back(fmt::format("{}: {} in the checkpoint, {} in the case", k.path, a.shown, b.shown));
  }
  return out;
}

}  // namespace hsgsim::pipeline
