#include "cfd/field.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "cfd/scenes/couette.hpp"
#include "cfd/scenes/transient.hpp"
#include "cfd/solver/twofluid2d.hpp"

namespace hsgsim::cfd {

void FlowField::validate() const {
  const std::size_t n = cells(), f = faces();
  auto fail = [](const std::string& m) { throw std::invalid_argument("FlowField: " + m); };
  if (cell_centre.size() != n) fail(fmt::format("{} cell centres for {} cells", cell_centre.size(), n));
  if (neighbour.size() != f || face_centre.size() != f || face_area.size() != f || face_normal.size() != f ||
      (!phi_s.empty() && phi_s.size() != f))
    fail("face arrays differ in length");
  for (std::size_t i = 0; i < n; ++i)
    if (!(cell_volume[i] > 0.0) || !std::isfinite(cell_volume[i])) fail(fmt::format("cell {} has volume {}", i, cell_volume[i]));
  for (std::size_t k = 0; k < f; ++k) {
    if (owner[k] < 0 || static_cast<std::size_t>(owner[k]) >= n) fail(fmt::format("face {} has owner {}", k, owner[k]));
    if (neighbour[k] < -1 || neighbour[k] >= static_cast<int>(n)) fail(fmt::format("face {} has neighbour {}", k, neighbour[k]));
    if (!(face_area[k] > 0.0)) fail(fmt::format("face {} has area {}", k, face_area[k]));
  }
  for (const auto& [name, v] : scalars) {
    if (v.size() != n) fail(fmt::format("field {} has {} values for {} cells", name, v.size(), n));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) fail(fmt::format("field {} is {} in cell {}", name, v[i], i));
  }
  for (const auto& [name, v] : vectors)
    if (v.size() != n) fail(fmt::format("field {} has {} values for {} cells", name, v.size(), n));
}

namespace {
void describe(FlowField& f, const Closures& cl) {
  const Material& m = cl.material();
  const ModelChoice& c = cl.choice();
  f.attributes["material"] = fmt::format("d = {:g} m, rho_s = {:g} kg/m3, e = {:g}, phi = {:g} deg, alpha_max = {:g}, alpha_min = {:g}",
                                         m.diameter, m.density, m.restitution, m.friction_angle * 180.0 / std::numbers::pi,
                                         m.packing_limit, m.friction_onset);
  f.attributes["models"] = fmt::format("radial {}, viscosity {}, conductivity {}, pressure {}, dissipation {}, temperature {}, "
                                       "friction {} ({}, shear floor {:g} 1/s, regularisation width {:g}), g0 regularisation width {:g}",
                                       c.radial, c.viscosity, c.conductivity, c.pressure, c.dissipation, c.temperature, c.friction,
                                       c.friction_params.pressure_law, c.friction_params.shear_floor, c.friction_params.width,
                                       c.g0_width);
  f.units = {{"alpha_s", "1"}, {"U_s", "m/s"}, {"Theta", "m2/s2"}, {"g0", "1"}, {"p_s", "Pa"}, {"tau", "Pa"},
             {"mu_s", "Pa s"}, {"mu_kin", "Pa s"}, {"mu_col", "Pa s"}, {"mu_fr", "Pa s"}, {"mu_ratio", "1"}, {"inertial_number", "1"},
             {"beta0", "m2.5/s"}, {"shear_rate", "1/s"}, {"regularised", "1"}};
  if (c.rheology != "kinetic") {
    const RheologyParams& r = c.rheology_params;
    f.attributes["rheology"] = fmt::format("{}: mu_s = {:g}, mu_2 = {:g}, I0 = {:g}{}", c.rheology, r.mu_i.mu_s, r.mu_i.mu_2, r.mu_i.I0,
                                           c.rheology == "mu-i+kinetic" ? fmt::format(", blend at I = {:g}, width {:g}", r.blend_inertial, r.blend_width) : "");
    f.units["mu_rheology"] = "Pa s";
    f.units["kinetic_weight"] = "1";
  }
}
}  // namespace

ContinuumSummary continuum_summary(const FlowField& f, double length) {
  ContinuumSummary r;
  r.length = length;
  const auto& a = f.scalars.at("alpha_s");
  const auto& lambda = f.scalars.at("mean_free_path");
  const auto ill = f.scalars.find("mu_i_ill_posed");
  double solids = 0.0;
  r.cells = f.cells();
  for (std::size_t i = 0; i < r.cells; ++i) {
    const double s = a[i] * f.cell_volume[i];
    solids += s;
    if (a[i] >= kMonitorSolids) r.max_mean_free_path = std::max(r.max_mean_free_path, lambda[i]);
    if (lambda[i] > kKnudsenLimit * length) ++r.rarefied_cells, r.rarefied_solids += s;
    if (ill != f.scalars.end() && ill->second[i] > 0.0) ++r.ill_posed_cells, r.ill_posed_solids += s;
  }
  if (solids > 0.0) r.rarefied_solids /= solids, r.ill_posed_solids /= solids;
  return r;
}

std::string ContinuumSummary::text() const {
  const std::string largest = max_mean_free_path > 0.0 ? fmt::format("{:.3g} m", max_mean_free_path) : std::string("none");
  std::string t = fmt::format("{} of {} cells ({:.3g} % of the solids) have a mean free path over {:g} of L = {:.4g} m (Kn > {:g}; "
                              "the largest where alpha_s >= {:g}: {}): kinetic theory needs Kn << 1 there",
                              rarefied_cells, cells, 100.0 * rarefied_solids, kKnudsenLimit, length, kKnudsenLimit, kMonitorSolids, largest);
  if (ill_posed_cells > 0)
    t += fmt::format("; {} cells ({:.3g} % of the solids) where mu(I) carries the stress lie outside its well-posed range of I", ill_posed_cells,
                     100.0 * ill_posed_solids);
  return t;
}

void add_continuum_monitor(FlowField& f, const Closures& cl, double length) {
  const auto& a = f.scalars.at("alpha_s");
  const auto& g0 = f.scalars.at("g0");
  const double d = cl.material().diameter;
  std::vector<double> lambda(f.cells()), kn(f.cells());
  for (std::size_t i = 0; i < f.cells(); ++i) {
    lambda[i] = std::min(d / (6.0 * std::sqrt(2.0) * std::max(a[i] * g0[i], 1e-300)), 1e300);  // finite where alpha = 0
    kn[i] = lambda[i] / length;
  }
  if (f.scalars.count("kinetic_weight")) {
    const auto& wk = f.scalars.at("kinetic_weight");
    const auto& I = f.scalars.at("inertial_number");
    std::vector<double> ill(f.cells());
    for (std::size_t i = 0; i < f.cells(); ++i) ill[i] = wk[i] < 0.5 && !well_posed(cl.choice().rheology_params.mu_i, I[i]) ? 1.0 : 0.0;
    f.scalars["mu_i_ill_posed"] = std::move(ill);
    f.units["mu_i_ill_posed"] = "1";
  }
  f.scalars["mean_free_path"] = std::move(lambda);
  f.scalars["knudsen"] = std::move(kn);
  f.units["mean_free_path"] = "m";
  f.units["knudsen"] = "1";
  f.attributes["continuum_monitor"] = continuum_summary(f, length).text();
}

FlowField couette_flow_field(const CouetteSpec& spec, const CouetteResult& r, const Closures& cl) {
  FlowField f;
  f.scene = "couette";
  describe(f, cl);
  const CouetteProfile& P = r.profile;
  const bool annular = spec.geometry == CouetteGeometry::annular;
  const std::size_t n = P.x.size();
  f.attributes["geometry"] = annular ? "annular, per metre of height" : "plane, per square metre of wall";
  for (std::size_t i = 0; i < n; ++i) {
    f.cell_centre.push_back({P.x[i], 0.0, 0.0});
    f.cell_volume.push_back(P.volume[i]);
  }
  auto area = [&](double x) { return annular ? 2.0 * std::numbers::pi * x : 1.0; };
  for (std::size_t k = 0; k <= n; ++k) {
    const bool first = k == 0, last = k == n;
    f.owner.push_back(static_cast<int>(first ? 0 : k - 1));
    f.neighbour.push_back(first || last ? -1 : static_cast<int>(k));
    f.face_centre.push_back({P.x_face[k], 0.0, 0.0});
    f.face_area.push_back(area(P.x_face[k]));
    f.face_normal.push_back({first ? -1.0 : 1.0, 0.0, 0.0});  // outward on boundaries
    f.phi_s.push_back(0.0);
    const bool inner_moving = !(annular && spec.outer_rotates);
    f.boundary_patch.push_back(first ? (inner_moving ? "moving_wall" : "fixed_wall") : last ? (inner_moving ? "fixed_wall" : "moving_wall") : "");
  }
  std::vector<double> mu(n), reg(n), ratio(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = P.kinetic_weight.empty() ? 1.0 : P.kinetic_weight[i];
    mu[i] = w * (P.mu_kinetic[i] + P.mu_collisional[i] + P.mu_friction[i]) + (1.0 - w) * (P.mu_rheology.empty() ? 0.0 : P.mu_rheology[i]);
    ratio[i] = P.mu_friction[i] / (P.mu_kinetic[i] + P.mu_collisional[i]);
    reg[i] = P.regularised[i];
  }
  f.scalars = {{"alpha_s", P.alpha}, {"Theta", P.theta}, {"g0", P.g0}, {"p_s", P.p}, {"tau", P.tau}, {"mu_s", mu},
               {"mu_kin", P.mu_kinetic}, {"mu_col", P.mu_collisional}, {"mu_fr", P.mu_friction},
               {"mu_ratio", ratio}, {"inertial_number", P.inertial_number}, {"beta0", P.beta0}, {"shear_rate", P.shear},
               {"regularised", reg}};
  if (cl.choice().rheology != "kinetic") {
    f.scalars["mu_rheology"] = P.mu_rheology;
    f.scalars["kinetic_weight"] = P.kinetic_weight;
  }
  std::vector<std::array<double, 3>> U(n);
  for (std::size_t i = 0; i < n; ++i) U[i] = {0.0, P.u[i], 0.0};
  f.vectors["U_s"] = U;
  add_continuum_monitor(f, cl, annular ? spec.outer_radius - spec.inner_radius : spec.gap);
  f.validate();
  return f;
}

FlowField twofluid_flow_field(const TwoFluid2D& solver, const Closures& cl, double psi, double mean_mass, const FieldAverages* avg) {
  const TwoFluidSpec& sp = solver.spec();
  const Grid2D& g = *sp.grid;
  const TwoFluidState& s = solver.state();
  const bool mean = avg && avg->duration > 0.0;
  FlowField f = g.flow_field();
  f.scene = "twofluid2d";
  f.time = s.time;
  describe(f, cl);
  f.attributes["geometry"] = g.geometry() == Geometry2D::axisymmetric ? "2D axisymmetric (r, z), one full revolution; vectors (u_r, u_z, u_theta)"
                                                                     : fmt::format("2D Cartesian, {:g} m deep; vectors (u_x, u_y, u_z)", g.depth());
  if (mean) f.attributes["time_average"] = fmt::format("over {:.6g} s ending at t = {:.6g} s", avg->duration, s.time);
  const Material& m = cl.material();
  const double mn = mean_mass > 0.0 ? mean_mass : m.density * std::numbers::pi * std::pow(m.diameter, 3) / 6.0;
  auto pick = [&](const std::vector<double>& integral, const std::vector<double>& now) {
    if (!mean) return now;
    std::vector<double> mean_of(integral);
    for (double& x : mean_of) x /= avg->duration;
    return mean_of;
  };
  const std::vector<double> A = pick(avg ? avg->alpha : s.alpha, s.alpha), T = pick(avg ? avg->theta : s.theta, s.theta),
                            W = pick(avg ? avg->ws : s.ws, s.ws), P = pick(avg ? avg->p : s.p, s.p),
                            S = pick(avg ? avg->shear : s.shear, s.shear), us = pick(avg ? avg->us : s.us, s.us),
                            vs = pick(avg ? avg->vs : s.vs, s.vs), flux = pick(avg ? avg->flux_s : s.flux_s, s.flux_s);
  f.phi_s = TwoFluid2D::in_flow_field_order(g, flux);
  const int nx = g.nx(), ny = g.ny();
  const std::size_t n = static_cast<std::size_t>(g.cells());
  std::vector<double> g0(n), ps(n), mus(n), mk(n), mc(n), mf(n), mr(n), wk(n), I(n), b0(n), reg(n);
  std::vector<std::array<double, 3>> Us(n), Ug(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto c = static_cast<std::size_t>(g.cell(i, j));
      const LocalState L = cl.at(A[c] + sp.alpha_floor, T[c], S[c]);
      g0[c] = L.g0;
      ps[c] = L.pressure();
      mus[c] = L.mu();
      mk[c] = L.mu_kinetic;
      mc[c] = L.mu_collisional;
      mf[c] = L.mu_friction;
      mr[c] = L.mu_rheology;
      wk[c] = L.kinetic_weight;
      I[c] = L.inertial;
      b0[c] = beta0(A[c], T[c], m.packing_limit, mn, m.density, psi);
      reg[c] = L.regularised ? 1.0 : 0.0;
      const auto vs_c = cell_velocity(g, us, vs, i, j), vg_c = cell_velocity(g, s.ug, s.vg, i, j);
      Us[c] = {vs_c[0], vs_c[1], W[c]};
      Ug[c] = {vg_c[0], vg_c[1], s.wg[c]};
    }
  f.scalars = {{"alpha_s", A}, {"Theta", T}, {"g0", g0}, {"p_s", ps}, {"p_g", P}, {"mu_s", mus}, {"mu_kin", mk}, {"mu_col", mc},
               {"mu_fr", mf}, {"inertial_number", I}, {"beta0", b0}, {"shear_rate", S}, {"regularised", reg}};
  if (cl.choice().rheology != "kinetic") {
    f.scalars["mu_rheology"] = mr;
    f.scalars["kinetic_weight"] = wk;
  }
  f.vectors["U_s"] = Us;
  f.vectors["U_g"] = Ug;
  f.units["p_g"] = "Pa";
  f.units["U_g"] = "m/s";
  add_continuum_monitor(f, cl, std::min(g.x_edges().back() - g.x_edges().front(), g.y_edges().back() - g.y_edges().front()));
  f.validate();
  return f;
}

FlowField uniform_flow_field(const std::string& scene, const LocalState& s, double time, const Closures& cl, double psi,
                             double mean_mass) {
  FlowField f;
  f.scene = scene;
  f.time = time;
  describe(f, cl);
  f.cell_centre = {{0.5, 0.5, 0.5}};
  f.cell_volume = {1.0};
  const Material& m = cl.material();
  const double mn = mean_mass > 0.0 ? mean_mass : m.density * std::numbers::pi * std::pow(m.diameter, 3) / 6.0;
  f.scalars = {{"alpha_s", {s.alpha}}, {"Theta", {s.theta}}, {"g0", {s.g0}}, {"p_s", {s.pressure()}}, {"tau", {s.tau()}},
               {"mu_s", {s.mu()}}, {"mu_kin", {s.mu_kinetic}}, {"mu_col", {s.mu_collisional}}, {"mu_fr", {s.mu_friction}},
               {"inertial_number", {s.inertial}},
               {"beta0", {beta0(s.alpha, s.theta, m.packing_limit, mn, m.density, psi)}}, {"shear_rate", {s.shear}},
               {"regularised", {s.regularised ? 1.0 : 0.0}}};
  f.vectors["U_s"] = {{0.0, 0.0, 0.0}};
  f.validate();
  return f;
}

}  // namespace hsgsim::cfd
