#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/beta0_keys.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cfd/solver/amg.hpp"
#include "cfd/solver/struct_poisson.hpp"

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
// the bed at rest and the wall's shear rate, the initial Theta, the wall speed squared and the
// local-equilibrium Theta), from the scene's own inputs so that any one of them can be
// replaced to find which key makes a derived quantity non-finite.
enum class Domain { none, annulus, plane, vessel };
struct Derived {
  cfd::Material m;
  cfd::ModelChoice mc;
  cfd::Gas gas;
  double psi = 1.0, mean_mass = 0.0;
  double alpha = 0.5;   // [-]
  double theta0 = 0.0;  // the initial Theta [m2/s2] (0: none)
  Domain domain = Domain::none;
  double a = 0.0, b = 0.0;  // annulus: R1, R2; plane: -, gap; vessel: radius, height [m]
  bool outer_rotates = false;
  double speed = 0.0;       // annulus, vessel: angular [1/s]; plane: the wall's [m/s]; none: the shear rate [1/s]
  bool floor_default = false;  // the friction shear floor is 1 % of the scene's shear rate (cfd_setup's rule)
};
struct Scales {
  double length = 0.0, volume = 0.0;  // the domain's smallest extent [m], its volume [m3] (per m or m2 for a Couette cell); 0: none
  double wall_speed = 0.0, shear = 0.0, head = 0.0;  // [m/s], [1/s], the domain's height [m] under gravity (vessel)
  std::string what;  // the extent, for messages
};
Scales scales(const Derived& x) {
  Scales s;
  switch (x.domain) {
    case Domain::annulus:
      s.length = x.b - x.a;
      s.volume = std::numbers::pi * (x.b * x.b - x.a * x.a);
      s.wall_speed = std::abs(x.speed) * (x.outer_rotates ? x.b : x.a);
      s.shear = s.wall_speed / s.length;
      s.what = "the gap, outer_radius - inner_radius";
      break;
    case Domain::plane:
      s.length = x.b;
      s.volume = x.b;
      s.wall_speed = std::abs(x.speed);
      s.shear = s.wall_speed / s.length;
      s.what = "the gap";
      break;
    case Domain::vessel:
      s.length = std::min(x.a, x.b);
      s.volume = std::numbers::pi * x.a * x.a * x.b;
      s.wall_speed = std::abs(x.speed) * x.a;
      s.shear = std::abs(x.speed);
      s.head = x.b;
      s.what = "the vessel's radius and height";
      break;
    case Domain::none: s.shear = std::abs(x.speed); break;
  }
  return s;
}

// What is wrong at the reference state ("" when nothing), and whether it is the particle not
// fitting the domain (else a derived quantity that is not finite).
struct Problem {
  std::string what;
  std::string ok;  // what "allowed" asks for
  bool fit = false;
};
Problem derived_problem(const Derived& x) {
  const auto bad = [](double v) { return !std::isfinite(v); };
  const double tiny = std::numeric_limits<double>::min();
  const Scales sc = scales(x);
  struct Scale {
    const char* name;
    double v;
    bool positive;  // must be a normal positive number (a domain's extent), else only finite
  };
  const bool domain = x.domain != Domain::none;
  for (const Scale& q : {Scale{"the domain's size [m]", sc.length, domain}, Scale{"the domain's volume [m3]", sc.volume, domain},
                         Scale{"the wall speed [m/s]", sc.wall_speed, false}, Scale{"the shear rate [1/s]", sc.shear, false}})
    if (bad(q.v) || (q.positive && !(q.v >= tiny))) return {fmt::format("{} = {:g} is not a finite{} number", q.name, q.v, q.positive ? ", positive" : ""),
              q.positive ? "it is a finite, positive number" : "it is finite"};
  if (x.domain != Domain::none && !(x.m.diameter < sc.length))
    return {fmt::format("a particle of d = {:g} m does not fit in the domain ({}, {:g} m)", x.m.diameter, sc.what, sc.length), "the particle fits", true};
  const double mp = x.m.density * std::numbers::pi * x.m.diameter * x.m.diameter * x.m.diameter / 6.0;
  if (bad(mp) || !(mp >= tiny)) return {fmt::format("the particle mass rho_s pi d^3 / 6 = {:g} kg is not a finite, positive number", mp), "it is"};
  const double mn = x.mean_mass > 0.0 ? x.mean_mass : mp;
  cfd::ModelChoice mc = x.mc;
  if (x.floor_default) {
    mc.friction_params.shear_floor = 1e-2 * sc.shear;
    if (!(mc.friction_params.shear_floor > 0.0)) mc.friction_params.shear_floor = 1e-3;
  }
  std::unique_ptr<cfd::Closures> cl;
  try {
    cl = std::make_unique<cfd::Closures>(x.m, mc);
  } catch (const std::invalid_argument& e) {
    return {e.what(), "the closures accept it"};
  }
  // the linear solves take norms (sums of squares) of stresses and momenta of these sizes
  const auto bad2 = [&](double v) { return bad(v) || bad(v * v); };
  const double u2 = sc.wall_speed * sc.wall_speed;
  const char* sq = "it and its square (in the solvers' norms) are finite";
  if (bad2(x.m.density * u2)) return {fmt::format("the solids momentum flux rho_s U^2 = {:g} Pa, squared in the solvers' norms, is not finite", x.m.density * u2), sq};
  if (bad2(x.gas.density * u2)) return {fmt::format("the gas momentum flux rho_g U^2 = {:g} Pa, squared in the solvers' norms, is not finite", x.gas.density * u2), sq};
  const double head = x.m.density * x.alpha * 9.81 * sc.head;
  if (bad2(head)) return {fmt::format("the bed's weight over the height, rho_s alpha g H = {:g} Pa, squared in the solvers' norms, is not finite", head), sq};
  std::vector<double> thetas;
  if (x.theta0 > 0.0) thetas.push_back(x.theta0);
  if (u2 > 0.0) thetas.push_back(u2);  // Theta cannot much exceed the wall speed squared
  if (sc.shear > 0.0) thetas.push_back(cl->equilibrium_theta(x.alpha, sc.shear));
  for (const double th : thetas) {
    if (bad(th) || !(th > 0.0))
      return {fmt::format("the reference granular temperature (the initial Theta, the wall speed squared, local equilibrium) = {:g} m2/s2 is not a "
                          "finite, positive number",
                          th),
              "it is a finite, positive number"};
    for (const double shear : {0.0, sc.shear}) {  // the bed at rest, and sheared
      const std::string at = fmt::format("at alpha = {:g}, Theta = {:g} m2/s2, shear rate {:g} 1/s", x.alpha, th, shear);
      const cfd::LocalState st = cl->at(x.alpha, th, shear);
      const double b0 = cfd::beta0(x.alpha, th, x.m.packing_limit, mn, x.m.density, x.psi);
      const double drag = cl->drag().coefficient(x.alpha, std::max(sc.wall_speed, std::sqrt(th)), x.m, x.gas);
      const double L3 = sc.length * sc.length * sc.length;
      const std::pair<const char*, double> q[] = {{"g0", st.g0},
                                                  {"the solids pressure p_s [Pa]", st.pressure()},
                                                  {"the solids viscosity mu_s [Pa s]", st.mu()},
                                                  {"the shear stress [Pa]", st.tau()},
                                                  {"the bulk viscosity [Pa s]", st.bulk_viscosity},
                                                  {"the conductivity [kg/(m s)]", st.conductivity},
                                                  {"the collisional dissipation [W/m3]", st.dissipation},
                                                  {"beta0 [m2.5/s]", b0},
                                                  {"the drag coefficient [kg/(m3 s)]", drag},
                                                  {"the stress times the domain's size cubed (a torque) [N m]", (st.pressure() + std::abs(st.tau())) * L3}};
      for (const auto& [name, v] : q)
        if (bad2(v)) return {fmt::format("{} = {:g} {}{} is not finite", name, v, at, bad(v) ? "" : ", squared in the solvers' norms,"), sq};
    }
  }
  return {};
}

// A key that may cause a problem, and its value replaced by a moderate one (the default) in
// the reference state, to find which key it is.
struct Suspect {
  std::string key;
  double moderate;  // SI
  std::function<void(Derived&, double moderate)> apply;
};

// Throws an InputError at the first suspect (given in the case) whose moderate value alone
// removes the problem; at the file when none does.
void check_derived(const Case& c, const Derived& x, const std::vector<Suspect>& suspects) {
  const Problem problem = derived_problem(x);
  if (problem.what.empty()) return;
  for (const auto& sp : suspects) {
    if (!c.has(sp.key)) continue;
    Derived y = x;
    sp.apply(y, sp.moderate);
    if (!derived_problem(y).what.empty()) continue;
    const KeySpec* k = find_key(sp.key);
    const std::string dflt = k && !k->default_text.empty() ? k->default_text
                                                           : fmt::format("{:g}{}{}", sp.moderate, k && !k->unit.empty() ? " " : "", k ? k->unit : "");
    if (problem.fit && sp.key == "material.diameter")
      throw c.error(sp.key, fmt::format("{}; allowed: 0 < d < {:g} m ({})", problem.what, scales(x).length, scales(x).what));
    throw c.error(sp.key, fmt::format("{}; allowed: a value for which {} (the default: {})", problem.what, problem.ok, dflt));
  }
  throw InputError(fmt::format("{}: {}; the material, gas and scene keys together give it", c.source(), problem.what));
}

// Setters of the reference state's entries (Suspect::apply) and a key's default in SI.
double dflt(const char* key, double fallback) {
  const KeySpec* k = find_key(key);
  return k && k->default_value ? *k->default_value : fallback;
}
void set_speed(Derived& y, double m) { y.speed = m; }
void set_a(Derived& y, double m) { y.a = m; }
void set_b(Derived& y, double m) { y.b = m; }
void set_alpha(Derived& y, double m) { y.alpha = m; }

// couette: the reference state of the scene's own keys, and the keys that set it
void reference_couette(const CfdSetup& s, Derived& x, std::vector<Suspect>& suspects) {
  const cfd::CouetteSpec& k = s.couette;
  x.alpha = k.normal_stress ? 0.5 : k.mean_alpha;
  x.speed = k.speed;
  if (k.geometry == cfd::CouetteGeometry::annular) {
    x.domain = Domain::annulus;
    x.a = k.inner_radius;
    x.b = k.outer_radius;
    x.outer_rotates = k.outer_rotates;
    suspects.push_back({"cfd.couette.speed", 10.0, set_speed});
    // a radius of the default gap from the other one (the default radius may not fit it)
    const double gap = dflt("cfd.couette.outer_radius", 0.07) - dflt("cfd.couette.inner_radius", 0.05);
    suspects.push_back({"cfd.couette.inner_radius", gap, [](Derived& y, double g) { y.a = std::max(y.b - g, 0.5 * y.b); }});
    suspects.push_back({"cfd.couette.outer_radius", gap, [](Derived& y, double g) { y.b = y.a + g; }});
  } else {
    x.domain = Domain::plane;
    x.b = k.gap;
    suspects.push_back({"cfd.couette.wall_speed", 1.0, set_speed});
    suspects.push_back({"cfd.couette.gap", dflt("cfd.couette.gap", 0.02), set_b});
  }
  if (s.transient) x.theta0 = s.theta0;
  suspects.push_back({"cfd.couette.mean_alpha", dflt("cfd.couette.mean_alpha", 0.5), set_alpha});
}

// disc_impeller: the reference state of the scene's own keys, and the keys that set it
void reference_disc_impeller(const CfdSetup& s, Derived& x, std::vector<Suspect>& suspects) {
  const cfd::DiscImpellerSpec& d = s.disc;
  x.domain = Domain::vessel;
  x.alpha = d.bed_alpha;
  x.a = 0.5 * d.vessel_diameter;
  x.b = d.vessel_height;
  x.speed = d.angular_speed;
  x.theta0 = s.theta0;
  suspects.push_back({"cfd.disc_impeller.speed", dflt("cfd.disc_impeller.speed", 80.0), set_speed});
  suspects.push_back({"cfd.disc_impeller.vessel_diameter", 0.5 * dflt("cfd.disc_impeller.vessel_diameter", 0.072), set_a});
  suspects.push_back({"cfd.disc_impeller.vessel_height", dflt("cfd.disc_impeller.vessel_height", 0.06), set_b});
  suspects.push_back({"cfd.disc_impeller.bed_alpha", dflt("cfd.disc_impeller.bed_alpha", 0.58), set_alpha});
}

// homogeneous_cooling: the reference state of the scene's own keys, and the keys that set it
void reference_homogeneous_cooling(const CfdSetup& s, Derived& x, std::vector<Suspect>& suspects) {
  x.alpha = s.cooling.alpha;
  x.theta0 = s.cooling.theta0;
  suspects.push_back({"cfd.homogeneous_cooling.theta", dflt("cfd.homogeneous_cooling.theta", 0.01), [](Derived& y, double m) { y.theta0 = m; }});
  suspects.push_back({"cfd.homogeneous_cooling.alpha", dflt("cfd.homogeneous_cooling.alpha", 0.3), set_alpha});
}

// inclined_plane: the reference state of the scene's own keys, and the keys that set it
void reference_inclined_plane(const CfdSetup& s, Derived& x, std::vector<Suspect>& suspects) {
  const cfd::InclinedPlaneSpec& k = s.incline;
  x.domain = Domain::plane;
  x.alpha = k.alpha;
  x.b = k.depth;
  x.speed = std::sqrt(k.gravity * k.depth);  // the velocity scale of a layer falling its depth
  suspects.push_back({"cfd.inclined_plane.depth", dflt("cfd.inclined_plane.depth", 0.02), set_b});
  suspects.push_back({"cfd.inclined_plane.alpha", dflt("cfd.inclined_plane.alpha", 0.6), set_alpha});
}

// simple_shear: the reference state of the scene's own keys, and the keys that set it
void reference_simple_shear(const CfdSetup& s, Derived& x, std::vector<Suspect>& suspects) {
  x.alpha = s.shear.alpha;
  x.speed = s.shear.shear_rate;
  suspects.push_back({"cfd.simple_shear.shear_rate", dflt("cfd.simple_shear.shear_rate", 100.0), set_speed});
  suspects.push_back({"cfd.simple_shear.alpha", dflt("cfd.simple_shear.alpha", 0.5), set_alpha});
}

// couette: its keys into the setup; returns the scene's characteristic shear rate [1/s]
double read_couette(const Case& c, CfdSetup& s) {
  const cfd::Material& m = s.material;
  double shear_scale = 0.0;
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
  return shear_scale;
}

// disc_impeller: its keys into the setup; returns the scene's characteristic shear rate [1/s]
double read_disc_impeller(const Case& c, CfdSetup& s) {
  const cfd::Material& m = s.material;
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
  return d.angular_speed;  // tip speed over the radius
}

// homogeneous_cooling: its keys into the setup; returns the scene's characteristic shear rate [1/s]
double read_homogeneous_cooling(const Case& c, CfdSetup& s) {
  const cfd::ModelChoice& mc = s.models;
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
  return 1.0;
}

// inclined_plane: its keys into the setup; returns the scene's characteristic shear rate [1/s]
double read_inclined_plane(const Case& c, CfdSetup& s) {
  const cfd::Material& m = s.material;
  const cfd::ModelChoice& mc = s.models;
  cfd::InclinedPlaneSpec& k = s.incline;
  k.angle = c.quantity("cfd.inclined_plane.angle");
  k.depth = c.quantity("cfd.inclined_plane.depth");
  k.alpha = c.real("cfd.inclined_plane.alpha");
  k.cells = static_cast<int>(c.integer("cfd.mesh.cells"));
  if (!(k.alpha < m.packing_limit))
    throw c.error("cfd.inclined_plane.alpha", fmt::format("alpha = {:g}; allowed: < packing_limit = {:g}", k.alpha, m.packing_limit));
  if (mc.rheology != "mu-i")
    throw c.error(c.has("cfd.models.rheology") ? "cfd.models.rheology" : "cfd.scene",
                  fmt::format("the inclined plane is solved with the mu(I) rheology of a layer of uniform alpha; cfd.models.rheology = \"{}\"; "
                              "allowed: \"mu-i\"", mc.rheology));
  if (k.depth < 2.0 * m.diameter)
    throw c.error("cfd.inclined_plane.depth", fmt::format("depth = {:g} m; allowed: >= 2 particle diameters ({:g} m): a continuum needs a layer "
                                                          "several grains deep", k.depth, 2.0 * m.diameter));
  if (!s.shear_floor_default) k.shear_floor = c.quantity("cfd.friction.shear_floor");
  return std::sqrt(k.gravity / m.diameter);
}

// simple_shear: its keys into the setup; returns the scene's characteristic shear rate [1/s]
double read_simple_shear(const Case& c, CfdSetup& s) {
  s.shear.alpha = c.real("cfd.simple_shear.alpha");
  s.shear.shear_rate = c.quantity("cfd.simple_shear.shear_rate");
  return s.shear.shear_rate;
}

// A model's parameter table in a case that selects another model of its family (the
// coefficients live beside their model): refused at the table, naming the selection.
void refuse_table_of_another_model(const Case& c, const std::string& table, const std::string& family, const std::string& selector,
                                   const std::string& selected, const std::string& allowed) {
  if (c.has(table))
    throw c.error(table, fmt::format("the parameters of another {}; the case's is {} = \"{}\"; allowed: {}", family, selector, selected, allowed));
}

double length_couette(const CfdSetup& s) {
  return s.couette.geometry == cfd::CouetteGeometry::annular ? s.couette.outer_radius - s.couette.inner_radius : s.couette.gap;
}
double length_disc_impeller(const CfdSetup& s) { return std::min(0.5 * s.disc.vessel_diameter, s.disc.vessel_height); }
double length_inclined_plane(const CfdSetup& s) { return s.incline.depth; }
double no_length(const CfdSetup&) { return 0.0; }

// The scenes by name: adding one is a row here (its keys: read, reference state, length, its
// own table of keys), a runner in run_cfd.cpp and its keys in schema.cpp.
struct SceneEntry {
  const char* name;
  double (*read)(const Case&, CfdSetup&);
  void (*reference)(const CfdSetup&, Derived&, std::vector<Suspect>&);
  double (*length)(const CfdSetup&);  // the flow's length for the mean-free-path limiter (0: none)
  const char* table;                  // the scene's own keys ("cfd.couette."): physics keys only of this scene
};
const SceneEntry kScenes[] = {
    {"couette", read_couette, reference_couette, length_couette, "cfd.couette."},
    {"disc_impeller", read_disc_impeller, reference_disc_impeller, length_disc_impeller, "cfd.disc_impeller."},
    {"homogeneous_cooling", read_homogeneous_cooling, reference_homogeneous_cooling, no_length, "cfd.homogeneous_cooling."},
    {"inclined_plane", read_inclined_plane, reference_inclined_plane, length_inclined_plane, "cfd.inclined_plane."},
    {"simple_shear", read_simple_shear, reference_simple_shear, no_length, "cfd.simple_shear."},
};
const SceneEntry& scene_table(const std::string& name) {
  for (const auto& e : kScenes)
    if (name == e.name) return e;
  throw std::logic_error("scene '" + name + "' is in the schema but not in cfd_case.cpp's table");
}

// The scene's reference state (Derived) and the keys that set it, then check_derived.
void check_scales(const Case& c, const CfdSetup& s) {
  Derived x;
  x.m = s.material;
  x.mc = s.models;
  x.gas = s.gas;
  x.psi = s.psi;
  x.mean_mass = s.mean_mass;
  x.floor_default = s.shear_floor_default;
  std::vector<Suspect> suspects;
  scene_table(s.scene).reference(s, x, suspects);
  if (s.transient) suspects.push_back({"cfd.transient.theta0", dflt("cfd.transient.theta0", 1e-4), [](Derived& y, double m) { y.theta0 = m; }});
  const double floor_moderate = 1e-2 * scales(x).shear;  // shown only as the default's text
  const std::vector<Suspect> common = {
      {"material.diameter", dflt("material.diameter", 1.3e-3), [](Derived& y, double m) { y.m.diameter = m; }},
      {"material.density", dflt("material.density", 2500.0), [](Derived& y, double m) { y.m.density = m; }},
      {"cfd.gas.density", dflt("cfd.gas.density", 1.2), [](Derived& y, double m) { y.gas.density = m; }},
      {"cfd.gas.viscosity", dflt("cfd.gas.viscosity", 1.8e-5), [](Derived& y, double m) { y.gas.viscosity = m; }},
      {"cfd.friction.shear_floor", floor_moderate, [](Derived& y, double) { y.floor_default = true; }},
      {s.models.friction_params.pressure_law == "power" ? "cfd.friction.power.fr" : "cfd.friction.johnson_jackson.fr", -1.0,
       [](Derived& y, double) { y.mc.friction_params.fr = -1.0; }},  // < 0: the law's default
      {"cfd.beta0.mean_mass", 0.0, [](Derived& y, double) { y.mean_mass = 0.0; }}};
  suspects.insert(suspects.begin(), common.begin(), common.end());
  check_derived(c, x, suspects);
}
}  // namespace

CfdSetup cfd_setup(const Case& c) {
  CfdSetup s;
  if (!c.has("cfd.scene")) throw InputError(fmt::format("{}: cfd.scene is missing; allowed: {}", c.source(), fmt::join(scene_names(), ", ")));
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
  mc.radial_params.beta = c.real("cfd.radial.viscosity_divergence.beta");
  if (mc.radial != "viscosity-divergence")
    refuse_table_of_another_model(c, "cfd.radial.viscosity_divergence", "g0", "cfd.models.radial", mc.radial,
                                  "[cfd.radial.viscosity_divergence] only with cfd.models.radial = \"viscosity-divergence\"");
  mc.viscosity = c.string("cfd.models.viscosity");
  mc.viscosity_params.beta = c.real("cfd.viscosity.bocquet.beta");
  mc.viscosity_params.alpha_star_max = c.real("cfd.viscosity.khain_meerson.alpha_star_max");
  if (mc.viscosity == "khain-meerson" && !(mc.viscosity_params.alpha_star_max < m.packing_limit))
    throw c.error(c.has("cfd.viscosity.khain_meerson.alpha_star_max") ? "cfd.viscosity.khain_meerson.alpha_star_max" : "material.packing_limit",
                  fmt::format("alpha_star_max = {:g} must be below packing_limit = {:g} (the shear viscosity diverges first)",
                              mc.viscosity_params.alpha_star_max, m.packing_limit));
  mc.conductivity = c.string("cfd.models.conductivity");
  mc.pressure = c.string("cfd.models.pressure");
  mc.bulk_viscosity = c.string("cfd.models.bulk_viscosity");
  mc.dissipation = c.string("cfd.models.dissipation");
  mc.temperature = c.string("cfd.models.temperature");
  mc.friction = c.string("cfd.models.friction");
  mc.drag = c.string("cfd.models.drag");
  mc.g0_width = c.real("cfd.models.g0_regularisation");
  mc.rheology = c.string("cfd.models.rheology");
  mc.solids_pressure_gradient = c.string("cfd.models.solids_pressure_gradient");
  const bool mfp_limiter = c.string("cfd.models.mean_free_path") == "sinclair-jackson";
  if (c.has("cfd.mean_free_path.length") && !mfp_limiter)
    throw c.error("cfd.mean_free_path.length", "the limiter is off; allowed: this key with cfd.models.mean_free_path = \"sinclair-jackson\"");
  cfd::RheologyParams& rp = mc.rheology_params;
  rp.mu_i.mu_s = c.real("cfd.rheology.mu_i.mu_s");
  rp.mu_i.mu_2 = c.real("cfd.rheology.mu_i.mu_2");
  rp.mu_i.I0 = c.real("cfd.rheology.mu_i.I0");
  if (c.has("cfd.rheology.mu_i.flow_rule")) {
    if (c.has("cfd.rheology.mu_i.I0"))
      throw c.error("cfd.rheology.mu_i.I0", "given twice: as I0 and by [cfd.rheology.mu_i.flow_rule]; allowed: one of them");
    const double L0 = c.has("cfd.rheology.mu_i.flow_rule.L0") ? c.quantity("cfd.rheology.mu_i.flow_rule.L0") : 1.65 * m.diameter;
    rp.mu_i.I0 = cfd::inertial_from_flow_rule(m.diameter, c.real("cfd.rheology.mu_i.flow_rule.beta"), L0,
                                              c.real("cfd.rheology.mu_i.flow_rule.solids_fraction"), c.quantity("cfd.rheology.mu_i.flow_rule.angle"));
    if (!(rp.mu_i.I0 > 0.0 && rp.mu_i.I0 <= 100.0))
      throw c.error("cfd.rheology.mu_i.flow_rule", fmt::format("gives I0 = {:g} (d = {:g} m, L0 = {:g} m); allowed: 0 < I0 <= 100", rp.mu_i.I0, m.diameter, L0));
  }
  rp.blend_inertial = c.real("cfd.rheology.blend.inertial");
  rp.blend_width = c.real("cfd.rheology.blend.width");
  rp.blend_in_alpha = c.string("cfd.rheology.blend.variable") == "alpha";
  rp.weighted_production = c.string("cfd.rheology.theta_production") == "weighted";
  if (rp.weighted_production && mc.temperature != "transport")
    throw c.error("cfd.rheology.theta_production", "\"weighted\" needs cfd.models.temperature = \"transport\" (local equilibrium uses kinetic theory's production)");
  rp.blend_alpha = c.real("cfd.rheology.blend.alpha");
  rp.blend_alpha_width = c.real("cfd.rheology.blend.alpha_width");
  if (!(rp.mu_i.mu_2 > rp.mu_i.mu_s))
    throw c.error(c.has("cfd.rheology.mu_i.mu_2") ? "cfd.rheology.mu_i.mu_2" : "cfd.rheology.mu_i.mu_s",
                  fmt::format("mu_2 = {:g} must exceed mu_s = {:g} (the friction rises with I)", rp.mu_i.mu_2, rp.mu_i.mu_s));
  cfd::FrictionParams& fp = mc.friction_params;
  fp.pressure_law = c.string("cfd.friction.pressure_law");
  const bool power = fp.pressure_law == "power";
  const std::string own = power ? "cfd.friction.power" : "cfd.friction.johnson_jackson";
  refuse_table_of_another_model(c, power ? "cfd.friction.johnson_jackson" : "cfd.friction.power", "pressure law", "cfd.friction.pressure_law",
                                fp.pressure_law, "[" + own + "]");
  fp.fr = power ? c.quantity("cfd.friction.power.fr") : c.quantity("cfd.friction.johnson_jackson.fr");
  fp.n = c.real("cfd.friction.power.n");
  fp.p = c.real("cfd.friction.johnson_jackson.p");
  fp.q = c.real("cfd.friction.johnson_jackson.q");
  fp.width = c.real("cfd.friction.regularisation");
  s.shear_floor_default = !c.has("cfd.friction.shear_floor");
  const Beta0Keys b0 = beta0_keys(c, "cfd.beta0.efficiency", "cfd.beta0.mean_mass");
  s.psi = b0.psi;
  if (b0.mean_mass) s.mean_mass = *b0.mean_mass;

  const double shear_scale = scene_table(s.scene).read(c, s);  // the scene's characteristic shear rate [1/s]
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
    s.dt_min = c.quantity("cfd.transient.dt_min");
    if (!(t.end_time > s.dt_min))
      throw c.error("cfd.transient.end", fmt::format("allowed: > dt_min = {:g} s (a run shorter than the smallest step)", s.dt_min));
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
    if (!(s.dt_min <= s.dt_initial))
      throw c.error("cfd.transient.dt_min", fmt::format("dt_min = {:g} s; allowed: <= dt_initial = {:g} s", s.dt_min, s.dt_initial));
    s.theta0 = c.quantity("cfd.transient.theta0");
    s.disc.theta0 = s.theta0;
    s.checkpoint_every = c.integer("cfd.transient.checkpoint_every");
    s.bdf2 = c.string("cfd.transient.scheme") == "bdf2";
    s.implicit_solids_pressure = c.string("cfd.transient.solids_pressure") == "implicit";
    const std::string ps = c.string("cfd.transient.pressure_solver");
    s.pressure_solver_auto = ps == "auto";
    s.pressure_solver = ps == "multigrid" ? cfd::PressureSolver::multigrid : cfd::PressureSolver::direct;
    if (s.pressure_solver == cfd::PressureSolver::multigrid && !cfd::StructPoisson::available())
      throw c.error("cfd.transient.pressure_solver", "multigrid needs hypre (libhypre-dev) at build time and this build has none; allowed: direct, auto");
    s.pressure_tolerance = c.real("cfd.transient.pressure_tolerance");
    s.linear_tolerance = c.real("cfd.transient.linear_tolerance");
    const std::string vs = c.string("cfd.transient.velocity_solver");
    s.velocity_solver_auto = vs == "auto";
    s.velocity_solver = vs == "amg" ? cfd::LinearSolver::Method::amg : vs == "pfmg" ? cfd::LinearSolver::Method::pfmg : cfd::LinearSolver::Method::ilu;
    if (s.velocity_solver != cfd::LinearSolver::Method::ilu && !cfd::AmgSolver::available())
      throw c.error("cfd.transient.velocity_solver", fmt::format("{} needs hypre (libhypre-dev) at build time and this build has none; allowed: ilu, auto", vs));
  }
  if (mfp_limiter) {
    double L = scene_table(s.scene).length(s);  // the domain's smallest extent
    if (c.has("cfd.mean_free_path.length")) L = c.quantity("cfd.mean_free_path.length");
    if (!(L > 0.0))
      throw c.error("cfd.models.mean_free_path", fmt::format("scene {} has no length of its own; allowed: give cfd.mean_free_path.length", s.scene));
    mc.mean_free_path_length = L;
  }
  if (mc.solids_pressure_gradient == "alpha" && !s.transient)
    throw c.error("cfd.models.solids_pressure_gradient", fmt::format("\"alpha\" is a form of the 2D solver's force; scene {} here has only \"full\"; allowed: \"full\"", s.scene));
  fp.shear_floor = s.shear_floor_default ? 1e-2 * std::abs(shear_scale) : c.quantity("cfd.friction.shear_floor");
  if (!(fp.shear_floor > 0.0)) fp.shear_floor = 1e-3;
  check_scales(c, s);
  s.closures = for_case(c, [&] { return std::make_unique<cfd::Closures>(m, mc); });
  return s;
}

void resolve_solvers(const CfdSetup& s, int cells, cfd::PressureSolver& pressure, cfd::LinearSolver::Method& velocity) {
  const bool fine = cells >= CfdSetup::kAutoCells && cfd::StructPoisson::available() && cfd::StructBlockPreconditioner::available();
  pressure = s.pressure_solver_auto ? (fine ? cfd::PressureSolver::multigrid : cfd::PressureSolver::direct) : s.pressure_solver;
  velocity = s.velocity_solver_auto ? (fine ? cfd::LinearSolver::Method::pfmg : cfd::LinearSolver::Method::ilu) : s.velocity_solver;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> n;
  for (const auto& e : kScenes) n.emplace_back(e.name);
  return n;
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
  for (const auto& e : kScenes)  // another scene's own keys
    if (scene != e.name && starts(e.table)) return false;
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
