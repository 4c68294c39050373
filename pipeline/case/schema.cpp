#include "pipeline/case/schema.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cfd/models/closures.hpp"
#include "cfd/models/rheology/rheology.hpp"
#include "cfd/models/wall/wall.hpp"
#include "pbm/kernels/kernel.hpp"

namespace hsgsim::pipeline {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

KeySpec num(std::string path, KeyType t, std::string dflt, std::optional<double> v, double min, bool min_open, double max,
            bool max_open, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = t;
  k.default_text = std::move(dflt);
  k.default_value = v;
  k.min = min;
  k.min_open = min_open;
  k.max = max;
  k.max_open = max_open;
  k.doc = std::move(doc);
  return k;
}
KeySpec q(std::string path, std::string unit, std::string dflt, std::optional<double> v, double min, bool min_open,
          std::string doc) {
  KeySpec k = num(std::move(path), KeyType::quantity, std::move(dflt), v, min, min_open, inf, false, std::move(doc));
  k.unit = std::move(unit);
  return k;
}
//! A quantity with an upper bound (closed) as well.
KeySpec qr(std::string path, std::string unit, std::string dflt, std::optional<double> v, double min, bool min_open,
           double max, std::string doc) {
  KeySpec k = q(std::move(path), std::move(unit), std::move(dflt), v, min, min_open, std::move(doc));
  k.max = max;
  return k;
}
KeySpec str(std::string path, std::string dflt, std::vector<std::string> choices, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::string;
  k.default_text = std::move(dflt);
  k.choices = std::move(choices);
  k.doc = std::move(doc);
  return k;
}
KeySpec other(std::string path, KeyType t, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = t;
  k.doc = std::move(doc);
  return k;
}
KeySpec required(KeySpec k) {
  k.required = true;
  return k;
}

// A granulation over its stages (pipeline/run/process.hpp, docs/process.md).
void add_process_keys(std::vector<KeySpec>& s) {
  auto add = [&](KeySpec k) { s.push_back(std::move(k)); };
  add(other("process", KeyType::table, "A granulation over its stages (hsgsim run): each stage's flow solved for the granules as they are, its compartments, and the population balance carried across (docs/process.md). Needs [cfd] scene disc_impeller, [compartments] and [pbm]."));
  add(other("process.stages", KeyType::table_array, "[[process.stages]]: the stages in order (at least one)."));
  add(required(other("process.stages.name", KeyType::string, "Stage name (timeline.csv, flows/<k>-<name>/): letters, digits, '-' and '_'.")));
  add(required(qr("process.stages.duration", "s", "", std::nullopt, 0, true, 1e7, "Duration of the stage.")));
  add(qr("process.stages.speed", "1/s", "cfd.disc_impeller.speed", std::nullopt, 0, false, 1e4, "Impeller speed during the stage (e.g. \"800 rpm\")."));
  add(qr("process.stages.liquid_rate", "kg/s", "0 kg/s", 0.0, 0, false, 1e3, "Binder liquid added per second during the stage."));
  add(str("process.stages.liquid_as", "rewetting", {"rewetting", "nuclei"}, "rewetting: the liquid wets the granules in proportion to their solid mass; nuclei: it forms nuclei of nucleus_solid_mass + nucleus_liquid_mass."));
  add(str("process.stages.liquid_to", "all", {"all", "highest-beta0", "lowest-beta0"}, "The compartments that receive the liquid: all, or the one of the highest (lowest) beta0."));
  add(qr("process.stages.nucleus_solid_mass", "kg", "", std::nullopt, 0, true, 1, "liquid_as = nuclei: solid mass of a nucleus (powder taken up; the bed gains it)."));
  add(qr("process.stages.nucleus_liquid_mass", "kg", "", std::nullopt, 0, true, 1, "liquid_as = nuclei: liquid mass of a nucleus."));
  add(other("process.stages.snapshot", KeyType::string, "A flow snapshot for the stage instead of a solve (hsgsim flow.h5, or VTK of another code as hsgsim compartments reads it; [compartments.fields] maps the names; relative to the case file): its compartments carry the population through the stage; no torque."));
  add(other("process.stages.mechanisms", KeyType::string_list, "Mechanisms of the case that run in the stage, of aggregation, layering (omit: all the case configures; [] for none, e.g. dry mixing)."));
  add(num("process.flow_tolerance", KeyType::real, "0.1", 0.1, 0, true, 10, false, "Within a stage the flow is solved again when one of its inputs (granule diameter, envelope density, restitution, specularity, the bed's mass) has moved by more than this fraction since the last flow (with [process.wetting.stokes] the restitution follows the others and the last Theta: not compared)."));
  add(qr("process.output_interval", "s", "5 s", 5.0, 1e-6, false, 1e7, "Time between the rows of timeline.csv (and the population's outputs)."));
  add(str("process.flow_diameter", "sauter", {"sauter", "d50"}, "The granules' mean diameter that the flow takes as its particle diameter: sauter (d32, the momentum-relevant mean: drag and collision rates per solids volume scale with the surface per volume) or d50 (mass median)."));
  add(str("process.beta0_between_flows", "extrapolated", {"extrapolated", "held"}, "The aggregation rate between two flow solves. held: each compartment keeps the last flow's beta0 (a first-order lag: the granules grow, their beta0 with them); extrapolated: beta0 x (d / d_flow)^q every output interval, q the secant exponent of the mean beta0 over the last two flows at this speed (1.5, the share of m_n ~ d^3, without two), so the flow re-solve corrects a prediction instead of a held value (docs/process.md)."));
  add(str("process.warm_start", "yes", {"yes", "no"}, "yes: each flow after the first starts from the last flow's state (same mesh); no: from rest."));
  add(num("process.warm_windows", KeyType::real, "0.5", 0.5, 0, true, 1, false, "A warm-started flow's cfd.transient steady_window and average_window as this fraction of the case's: it starts within flow_tolerance of its steady state, so the windows that a cold start needs to outlast its spin-up only measure the same state longer (docs/process.md: the measured trade)."));
  add(other("process.wetting", KeyType::table, "Flow properties as functions of the granules' liquid/solid mass ratio, linear between the rows and constant beyond the ends (omit a column: the case's value throughout)."));
  add(other("process.wetting.liquid_solid_ratio", KeyType::quantity_list, "Liquid/solid mass ratios of the rows (ascending, >= 0)."));
  add(num("process.wetting.restitution", KeyType::real_list, "material.restitution", std::nullopt, 0, true, 1, true, "Particle-particle restitution e at each row (wet granules dissipate more: e_wet = e_dry (1 - St*/St), Ennis et al. 1991)."));
  add(other("process.wetting.stokes", KeyType::table, "The wet restitution from the viscous Stokes number instead of the restitution column (Ennis et al. 1991): e = e_dry (1 - St*/St), St = 4 rho d u0 / (9 mu), St* = (1 + 1/e_dry) ln(h/h_a), u0 = 4 sqrt(Theta/pi) of the last flow, h the binder over the granule surface (docs/process.md)."));
  add(qr("process.wetting.stokes.binder_viscosity", "Pa s", "1 mPa s", 1e-3, 0, true, 1e6, "Binder viscosity mu (water: 1 mPa s; HPMC/PVP solutions 10-1000 mPa s)."));
  add(qr("process.wetting.stokes.asperity", "m", "1 um", 1e-6, 0, true, 1, "Asperity height h_a of the granule surface: the squeeze film ends there (order of magnitude; not fitted)."));
  add(num("process.wetting.stokes.floor", KeyType::real, "0.3", 0.3, 0, true, 1, false, "The smooth floor f of the restitution, e = f + w ln(1 + exp((e_wet - f)/w)) >= f with w = f/10 (below material.restitution), where pairs stick (St <= St*: e_wet <= 0) and kinetic theory, which needs e > 0, no longer holds; St and St* are in beta0_by_flow.csv."));
  add(num("process.wetting.specularity", KeyType::real_list, "cfd.walls.specularity", std::nullopt, 0, true, 1, false, "Johnson-Jackson specularity at each row (wet granules adhere to the walls: paper I traces the dry-to-wet torque rise to it)."));
}

// The granular-flow keys: material properties of the flow, the scene, the model families
// (choices from the cfd registries) and the scene parameters.
void add_cfd_keys(std::vector<KeySpec>& s) {
  const double pi = 3.14159265358979323846;
  auto add = [&](KeySpec k) { s.push_back(std::move(k)); };
  add(q("material.diameter", "m", "1.3 mm", 1.3e-3, 0, true, "Particle diameter d (granular flow)."));
  add(num("material.restitution", KeyType::real, "0.9", 0.9, 0, true, 1, true, "Particle-particle restitution coefficient e."));
  add(num("material.friction_angle", KeyType::quantity, "38 deg", 38.0 * pi / 180.0, 0, true, pi / 2, true, "Angle of internal friction phi (thesis Eq. 7.14)."));
  s.back().unit = "rad";
  add(num("material.friction_onset", KeyType::real, "0.5", 0.5, 0, true, 1, true, "alpha_min of the Johnson-Jackson frictional pressure (below packing_limit)."));
  add(other("cfd", KeyType::table, "Granular flow (the embedded Eulerian solver)."));
  add(required(str("cfd.scene", "", {"couette", "disc_impeller", "homogeneous_cooling", "inclined_plane", "simple_shear"}, "couette: shear cell (1D steady, or 2D transient); disc_impeller: the rotating-plate granulator (2D axisymmetric, transient); homogeneous_cooling: Haff's decay; inclined_plane: flow down a rough incline (1D steady, mu-i); simple_shear: the local-equilibrium state.")));
  add(other("cfd.gas", KeyType::table, "The interstitial gas (for drag)."));
  add(q("cfd.gas.density", "kg/m3", "1.2 kg/m3", 1.2, 0, true, "Gas density (air)."));
  add(q("cfd.gas.viscosity", "Pa s", "1.8e-5 Pa s", 1.8e-5, 0, true, "Gas dynamic viscosity (air)."));
  add(other("cfd.models", KeyType::table, "Constitutive models, each by name (cfd/models/)."));
  add(str("cfd.models.radial", "carnahan-starling", cfd::radial_names(), "Radial distribution function g0 (viscosity-divergence: Bocquet's divergence in g0, the thesis' paper VII)."));
  add(str("cfd.models.viscosity", "gidaspow", cfd::viscosity_names(), "Shear viscosity: kinetic theory (syamlal, gidaspow) or viscosity divergence (bocquet, thesis Eq. 7.16; khain-meerson, Eq. 7.17; docs/cfd.md)."));
  add(str("cfd.models.conductivity", "gidaspow", cfd::conductivity_names(), "Conductivity of granular temperature."));
  add(str("cfd.models.pressure", "lun", cfd::pressure_names(), "Granular pressure."));
  add(str("cfd.models.bulk_viscosity", "lun", cfd::bulk_viscosity_names(), "Bulk viscosity (thesis Eq. 7.12)."));
  add(str("cfd.models.dissipation", "lun", cfd::dissipation_names(), "Collisional dissipation (thesis Eq. 7.13)."));
  add(str("cfd.models.temperature", "algebraic", {"algebraic", "transport"}, "algebraic: local equilibrium (thesis Eq. 7.7) with the selected viscosity; transport: the granular energy equation (Eq. 7.6)."));
  add(str("cfd.models.friction", "schaeffer", cfd::friction_names(), "Frictional stresses of dense flow (thesis Eqs. 7.14-7.15)."));
  add(str("cfd.models.drag", "gidaspow", cfd::drag_names(), "Gas-solid drag."));
  add(str("cfd.models.rheology", "kinetic", cfd::rheology_names(), "Shear stress of dense flow: kinetic (kinetic theory + friction), mu-i (Jop et al. 2006: tau = mu(I) p), mu-i+kinetic (mu(I) below cfd.rheology.blend.inertial, kinetic theory above, a smooth tanh blend; paper IV). Theta and the pressure stay kinetic theory's."));
  add(str("cfd.models.solids_pressure_gradient", "full", {"full", "alpha"}, "The solids-pressure force of the 2D solver: full, -grad p_s (with its grad Theta part); alpha, -(dp_s/dalpha) grad alpha at fixed Theta, the form of OpenFOAM's twoPhaseEulerFoam (for comparisons with it). The 1D steady Couette solver has full only."));
  add(str("cfd.models.mean_free_path", "unbounded", {"unbounded", "sinclair-jackson"}, "unbounded: kinetic theory as derived (the dilute viscosity and conductivity stay finite as alpha -> 0); sinclair-jackson: the kinetic viscosity and the conductivity times 1/(1 + lambda/L), lambda = d/(6 sqrt(2) alpha g0), L = cfd.mean_free_path.length (Sinclair & Jackson 1989)."));
  add(other("cfd.mean_free_path", KeyType::table, "The mean-free-path limiter (cfd.models.mean_free_path = \"sinclair-jackson\")."));
  add(q("cfd.mean_free_path.length", "m", "the domain's smallest extent (the gap; min(radius, height) of the vessel)", std::nullopt, 0, true, "L of the limiter."));
  add(num("cfd.models.g0_regularisation", KeyType::real, "1e-3", 1e-3, 0, true, 0.1, true, "Width below packing_limit above which g0 continues along its tangent (C1, reported)."));
  add(other("cfd.radial", KeyType::table, "Parameters of the parametrised g0 laws (cfd.models.radial)."));
  add(other("cfd.radial.viscosity_divergence", KeyType::table, "viscosity-divergence: g0 = (1 - a/packing_limit)^(-beta), Bocquet et al.'s divergence of the shear viscosity put into g0 (paper VII; with garzo-dufty the RET shear viscosity diverges with exponent beta)."));
  add(num("cfd.radial.viscosity_divergence.beta", KeyType::real, "2.58", 2.58, 0, true, 10, true, "Divergence exponent of g0 (2.58: Bocquet's shear-viscosity exponent; 2.5 packing_limit gives lun-savage)."));
  add(other("cfd.viscosity", KeyType::table, "Parameters of the viscosity-divergence models (cfd.models.viscosity = bocquet or khain-meerson; docs/cfd.md)."));
  add(other("cfd.viscosity.bocquet", KeyType::table, "bocquet: mu = rho d sqrt(Theta) F0(e) (1 - a/packing_limit)^(-beta), F0 = 10 sqrt(pi)/(96 (1+e)) (thesis Eq. 7.16; Bocquet et al. 2001)."));
  add(num("cfd.viscosity.bocquet.beta", KeyType::real, "2.58", 2.58, 0, true, 10, true, "Divergence exponent of the shear viscosity (2.58: hard spheres, Barrat et al. 1989; 1: the rate of the other coefficients)."));
  add(other("cfd.viscosity.khain_meerson", KeyType::table, "khain-meerson: mu = rho d sqrt(Theta) F0(e) a*/(a* - a), diverging at a* below packing_limit (thesis Eq. 7.17; Khain & Meerson 2006)."));
  add(num("cfd.viscosity.khain_meerson.alpha_star_max", KeyType::real, "0.6", 0.6, 0, true, 1, true, "a*_max, where the shear viscosity diverges; below material.packing_limit."));
  add(other("cfd.friction", KeyType::table, "Frictional pressure law and its regularisation."));
  add(str("cfd.friction.pressure_law", "johnson-jackson", cfd::friction_pressure_laws(), "johnson-jackson: Fr (a - a_min)^p / (a_max - a)^q; power: Fr / (a_max - a)^n (thesis Eq. 7.15)."));
  add(other("cfd.friction.johnson_jackson", KeyType::table, "pressure_law = johnson-jackson: N_f = Fr (a - a_min)^p / (a_max - a)^q (Johnson & Jackson 1987; cfd/models/friction/johnson_jackson)."));
  add(q("cfd.friction.johnson_jackson.fr", "Pa", "0.05 Pa", 0.05, 0, false, "Fr."));
  add(num("cfd.friction.johnson_jackson.p", KeyType::real, "2", 2.0, 1, false, 20, false, "Exponent p."));
  add(num("cfd.friction.johnson_jackson.q", KeyType::real, "5", 5.0, 0, true, 100, false, "Exponent q."));
  add(other("cfd.friction.power", KeyType::table, "pressure_law = power: N_f = Fr / (a_max - a)^n (thesis Eq. 7.15)."));
  add(q("cfd.friction.power.fr", "Pa", "8e-60 Pa", 8e-60, 0, false, "Fr."));
  add(num("cfd.friction.power.n", KeyType::real, "40", 40.0, 0, true, 100, false, "Exponent n."));
  add(q("cfd.friction.shear_floor", "1/s", "1 % of the scene's shear rate", std::nullopt, 0, true, "Smooth floor in mu_f = N_f sin(phi)/sqrt(shear^2 + floor^2) (reported with the results)."));
  add(num("cfd.friction.regularisation", KeyType::real, "1e-3", 1e-3, 0, true, 0.1, true, "Width below packing_limit above which N_f continues along its tangent (C1, reported)."));
  add(other("cfd.rheology", KeyType::table, "Parameters of the rheologies (cfd/models/rheology/)."));
  add(other("cfd.rheology.mu_i", KeyType::table, "mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1) (thesis Eq. 7.19); defaults: glass beads (Jop et al. 2005)."));
  add(num("cfd.rheology.mu_i.mu_s", KeyType::real, "0.3819", 0.3819, 0, true, 10, false, "Static friction coefficient (tan 20.9 deg)."));
  add(num("cfd.rheology.mu_i.mu_2", KeyType::real, "0.6435", 0.6435, 0, true, 10, false, "Limiting friction coefficient at large I (tan 32.76 deg), > mu_s."));
  add(num("cfd.rheology.mu_i.I0", KeyType::real, "0.279", 0.279, 0, true, 100, false, "Inertial-number scale I0 (or from [cfd.rheology.mu_i.flow_rule], not both)."));
  add(other("cfd.rheology.mu_i.flow_rule", KeyType::table, "I0 from Pouliquen's flow rule instead of I0 (thesis Eq. 7.21): I0 = (5/2) d beta / (L0 sqrt(phi cos theta)); the defaults give the glass beads' 0.279 (Jop et al. 2005)."));
  add(num("cfd.rheology.mu_i.flow_rule.beta", KeyType::real, "0.136", 0.136, 0, true, 10, false, "beta of the flow rule u/sqrt(g h) = beta h/h_stop (Pouliquen 1999: 0.136 for glass beads)."));
  add(q("cfd.rheology.mu_i.flow_rule.L0", "m", "1.65 material.diameter", std::nullopt, 0, true, "L0, the length scale of h_stop(theta) (Jop et al. 2005: 1.65 d for glass beads)."));
  add(num("cfd.rheology.mu_i.flow_rule.solids_fraction", KeyType::real, "0.6", 0.6, 0, true, 1, true, "phi, the flowing layer's solids fraction."));
  add(num("cfd.rheology.mu_i.flow_rule.angle", KeyType::quantity, "25 deg", 25.0 * pi / 180.0, 0, false, pi / 2, true, "theta, the inclination the flow rule was measured at."));
  add(other("cfd.rheology.blend", KeyType::table, "mu-i+kinetic: w = (1 + tanh((I - inertial)/width))/2 of kinetic theory, 1 - w of mu(I)."));
  add(num("cfd.rheology.blend.inertial", KeyType::real, "0.3", 0.3, 0, true, 100, false, "I where the two weigh the same (Pouliquen et al. 2006: mu(I) holds up to I = 0.3)."));
  add(num("cfd.rheology.blend.width", KeyType::real, "0.05", 0.05, 0, true, 100, false, "Width of the blend in I."));
  add(str("cfd.rheology.theta_production", "kinetic", {"kinetic", "weighted"}, "kinetic: Theta is produced by mu_kt shear^2 whatever the rheology; weighted: by w mu_kt shear^2, the part of the stress kinetic theory carries (the mu(I) part is dissipated). Transport Theta only."));
  add(str("cfd.rheology.blend.variable", "inertial", {"inertial", "alpha"}, "inertial: w = (1 + tanh((I - inertial)/width))/2; alpha: w = (1 - tanh((alpha - alpha)/alpha_width))/2, which keeps the stress monotone in the shear rate (a blend in I need not: the steady 1D solver then finds no profile)."));
  add(num("cfd.rheology.blend.alpha", KeyType::real, "0.52", 0.52, 0, true, 1, true, "variable = alpha: the solids fraction where the two weigh the same (I = 0.3 is alpha 0.5-0.55 for glass beads)."));
  add(num("cfd.rheology.blend.alpha_width", KeyType::real, "0.02", 0.02, 0, true, 1, false, "variable = alpha: width of the blend in alpha."));
  add(other("cfd.inclined_plane", KeyType::table, "Steady, fully developed flow down a rough inclined plane under gravity (periodic chute, 1D; mu-i rheology)."));
  add(num("cfd.inclined_plane.angle", KeyType::quantity, "25 deg", 25.0 * pi / 180.0, 0, true, pi / 2, true, "Inclination theta of the plane."));
  s.back().unit = "rad";
  add(q("cfd.inclined_plane.depth", "m", "20 mm", 0.02, 0, true, "Depth h of the flowing layer, normal to the plane."));
  add(num("cfd.inclined_plane.alpha", KeyType::real, "0.6", 0.6, 0, true, 1, true, "Solids fraction of the layer (uniform, below packing_limit; mu(I) holds it constant)."));
  add(other("cfd.homogeneous_cooling", KeyType::table, "A uniform granular gas at rest (needs temperature = transport)."));
  add(num("cfd.homogeneous_cooling.alpha", KeyType::real, "0.3", 0.3, 0, true, 1, true, "Solids volume fraction."));
  add(q("cfd.homogeneous_cooling.theta", "m2/s2", "0.01 m2/s2", 0.01, 0, true, "Initial granular temperature Theta0."));
  add(q("cfd.homogeneous_cooling.end", "s", "0.2 s", 0.2, 0, true, "End time."));
  add(other("cfd.simple_shear", KeyType::table, "Uniform shear at local equilibrium."));
  add(num("cfd.simple_shear.alpha", KeyType::real, "0.5", 0.5, 0, true, 1, true, "Solids volume fraction."));
  add(q("cfd.simple_shear.shear_rate", "1/s", "100 1/s", 100.0, 0, true, "Shear rate."));
  add(other("cfd.couette", KeyType::table, "Steady, fully developed Couette flow (1D Newton solve)."));
  add(str("cfd.couette.geometry", "annular", {"annular", "plane"}, "annular: concentric cylinders; plane: two parallel walls."));
  add(q("cfd.couette.inner_radius", "m", "50 mm", 0.05, 0, true, "Annular: inner radius R1."));
  add(q("cfd.couette.outer_radius", "m", "70 mm", 0.07, 0, true, "Annular: outer radius R2 (> R1)."));
  add(str("cfd.couette.rotating", "inner", {"inner", "outer"}, "Annular: the cylinder that rotates."));
  add(q("cfd.couette.speed", "1/s", "", std::nullopt, 0, true, "Annular: angular speed of the rotating cylinder (e.g. \"120 rpm\")."));
  add(q("cfd.couette.gap", "m", "20 mm", 0.02, 0, true, "Plane: gap between the walls."));
  add(q("cfd.couette.wall_speed", "m/s", "", std::nullopt, 0, true, "Plane: speed of the moving wall."));
  add(num("cfd.couette.mean_alpha", KeyType::real, "0.5", 0.5, 0, true, 1, true, "Mean solids fraction over the gap (below packing_limit)."));
  add(str("cfd.couette.model", "steady", {"steady", "transient"}, "steady: the 1D Newton solve; transient: the 2D two-fluid solver marched to its steady state (cfd.transient; mean_alpha only)."));
  add(other("cfd.disc_impeller", KeyType::table, "The disc-impeller granulator (papers I, II, IV): a vessel with a rotating flat bottom plate, axisymmetric (r, z) with swirl."));
  add(q("cfd.disc_impeller.vessel_diameter", "m", "72 mm", 0.072, 0, true, "Inner diameter of the vessel."));
  add(q("cfd.disc_impeller.vessel_height", "m", "60 mm", 0.06, 0, true, "Height of the modelled vessel above the plate."));
  add(q("cfd.disc_impeller.bed_mass", "kg", "", std::nullopt, 0, true, "Mass of the bed (instead of bed_height)."));
  add(q("cfd.disc_impeller.bed_height", "m", "15 mm", 0.015, 0, true, "Initial height of the settled bed."));
  add(num("cfd.disc_impeller.bed_alpha", KeyType::real, "0.58", 0.58, 0, true, 1, true, "Solids fraction of the settled bed (below packing_limit)."));
  add(q("cfd.disc_impeller.speed", "1/s", "800 rpm", 800.0 * 2.0 * 3.141592653589793 / 60.0, 0, false, "Angular speed of the plate (e.g. \"1500 rpm\")."));
  add(q("cfd.disc_impeller.measured_torque", "N m", "", std::nullopt, 0, true, "Torque-fitted plate: the measured torque on the bed; the plate's slip s (history.csv slip_fraction) is driven until the computed torque matches it (papers I, II)."));
  add(str("cfd.disc_impeller.top", "open", {"open", "lid"}, "open: gas pressure 0 above, no solids through it; lid: a closed, free-slip lid."));
  add(q("cfd.couette.normal_stress", "Pa", "", std::nullopt, 0, true, "Instead of mean_alpha: the normal stress in the cell at the outer wall (plane: the fixed wall)."));
  add(other("cfd.mesh", KeyType::table, "Mesh."));
  add(num("cfd.mesh.cells", KeyType::integer, "200", 200.0, 3, false, 100000, false, "Cells across the gap (uniform)."));
  add(num("cfd.mesh.cells_z", KeyType::integer, "32 (couette transient: 2)", std::nullopt, 2, false, 2000, false, "2D scenes: cells along the axis (height)."));
  add(num("cfd.mesh.cells_r", KeyType::integer, "16", 16.0, 2, false, 2000, false, "disc_impeller: cells along the radius."));
  add(num("cfd.mesh.grading", KeyType::real, "1", 1.0, 1, false, 100, false, "disc_impeller: largest / smallest cell, finer at the plate and the wall."));
  add(other("cfd.walls", KeyType::table, "Solids wall conditions."));
  add(str("cfd.walls.moving", "no-slip", cfd::wall_kind_names(), "Condition on the moving wall."));
  add(str("cfd.walls.fixed", "no-slip", cfd::wall_kind_names(), "Condition on the stationary wall (not torque-fitted)."));
  add(str("cfd.walls.plate", "johnson-jackson", {"no-slip", "free-slip", "johnson-jackson", "torque-fitted"}, "disc_impeller: condition on the rotating plate (torque-fitted: cfd.disc_impeller.measured_torque)."));
  add(str("cfd.walls.wall", "johnson-jackson", {"no-slip", "free-slip", "johnson-jackson"}, "disc_impeller: condition on the vessel wall."));
  add(num("cfd.walls.specularity", KeyType::real, "0.5", 0.5, 0, true, 1, false, "Johnson-Jackson specularity phi'."));
  add(num("cfd.walls.restitution", KeyType::real, "0.9", 0.9, 0, true, 1, false, "Johnson-Jackson particle-wall restitution e_w."));
  add(q("cfd.walls.measured_torque", "N", "", std::nullopt, 0, true, "torque-fitted: the measured torque, N m per m of height (annular) or the wall shear stress in Pa (plane) for \"N\"."));
  add(other("cfd.time", KeyType::table, "Time stepping (homogeneous_cooling)."));
  add(num("cfd.time.steps", KeyType::integer, "2000", 2000.0, 1, false, 1e8, false, "Fixed time steps."));
  add(str("cfd.time.scheme", "bdf2", {"bdf2", "euler"}, "bdf2: second order; euler: backward Euler, first order."));
  add(num("cfd.time.outputs", KeyType::integer, "101", 101.0, 2, false, 1e6, false, "Rows of history.csv."));
  add(other("cfd.transient", KeyType::table, "The transient two-fluid solver (disc_impeller, couette with model = \"transient\")."));
  add(q("cfd.transient.end", "s", "2 s", 2.0, 0, true, "End time (the run stops earlier once steady and averaged, unless stop = \"end\")."));
  add(q("cfd.transient.sample_interval", "s", "1 ms", 1e-3, 0, true, "Rows of history.csv."));
  add(q("cfd.transient.steady_window", "s", "0.1 s", 0.1, 0, true, "Window W: steady when the mean torque and kinetic energy of the last two windows agree."));
  add(num("cfd.transient.steady_tolerance", KeyType::real, "0.01", 0.01, 0, true, 1, true, "Relative agreement of the two windows."));
  add(q("cfd.transient.average_window", "s", "0.1 s", 0.1, 0, false, "Fields averaged over this long after the steady state (flow.h5, flow.vtu); 0: the last state."));
  add(str("cfd.transient.stop", "steady", {"steady", "end"}, "steady: stop once steady and averaged; end: run to the end time."));
  add(num("cfd.transient.cfl", KeyType::real, "0.4", 0.4, 0, true, 0.5, false, "Convective limit of the time step (<= 0.5 keeps alpha bounded)."));
  add(q("cfd.transient.dt_max", "s", "1 ms", 1e-3, 0, true, "Largest time step."));
  add(str("cfd.transient.scheme", "euler", {"euler", "bdf2"}, "euler: backward Euler for the implicit parts; bdf2: BDF2 for the momentum inertia (measured: no gain in order, docs/cfd.md)."));
  add(str("cfd.transient.solids_pressure", "explicit", {"explicit", "implicit"}, "The solids pressure in the alpha update: explicit (the step limited by the solids-pressure wave, dt ~ cell size) or implicit (the alpha flux carries the change of the solids-pressure force, one symmetric solve a step by the pressure's solver, flux-limited to 0 <= alpha_s < alpha_max; only the kinetic pressure's wave, damped by the viscosity, limits the step; the same steady states; 3.7-3.9x fewer steps for the 800 rpm disc impeller from 32 x 96 cells, docs/cfd.md)."));
  add(str("cfd.transient.pressure_solver", "auto", {"auto", "direct", "multigrid"}, "The pressure correction's linear solver: direct (a sparse LDLT, METIS-ordered), multigrid (hypre's PFMG-preconditioned CG: cost per solve ~ cells; needs a build with hypre) or auto: multigrid from 8192 cells in a build with hypre, direct below (the measured cheaper choice, docs/cfd.md)."));
  add(str("cfd.transient.velocity_solver", "auto", {"auto", "ilu", "amg", "pfmg"}, "The swirl, in-plane momentum and granular-energy systems: ilu (BiCGSTAB + ILU(0), hand-written), amg (BiCGSTAB + hypre's BoomerAMG, its hierarchy kept while it works), pfmg (BiCGSTAB + one hypre PFMG V-cycle per structured block: the solids' swirl, u and v faces, Theta; the gas' by ILU or its diagonal) or auto: pfmg from 8192 cells in a build with hypre, ilu below (the measured cheaper choice, docs/cfd.md); amg and pfmg keep the iterations flat with the mesh and need a build with hypre."));
  add(num("cfd.transient.pressure_tolerance", KeyType::real, "1e-10", 1e-10, 0, true, 1e-3, false, "multigrid: the relative residual |b - A x|/|b| of the pressure correction (a solve that misses it is redone by the direct solver, counted in history.csv's direct_solves)."));
  add(num("cfd.transient.linear_tolerance", KeyType::real, "1e-6", 1e-6, 1e-14, true, 1e-3, false, "The relative residual |b - A x|/|b| of the swirl, in-plane momentum and granular-energy solves (BiCGSTAB; their first guesses extrapolated from the last two steps). Speed against accuracy: at 1e-6 the disc impeller's spin-up differs by up to 7e-4 (of the largest swirl) from its flow solved to 1e-11, with 3.4x fewer iterations (docs/cfd.md)."));
  add(q("cfd.transient.dt_initial", "s", "10 us", 1e-5, 0, true, "First time step."));
  add(q("cfd.transient.dt_min", "s", "1e-10 s", 1e-10, 0, true, "Smallest time step: a step limit below it ends the run with exit code 3 (cell, field, time; the last good state kept)."));
  add(q("cfd.transient.theta0", "m2/s2", "1e-4 m2/s2", 1e-4, 0, true, "Initial granular temperature."));
  add(num("cfd.transient.checkpoint_every", KeyType::integer, "2000", 2000.0, 0, false, 1e9, false, "Steps between checkpoints (DIR/checkpoint.h5; 0: only at the end and on SIGINT/SIGTERM)."));
  add(q("cfd.transient.snapshot_interval", "s", "0.05 s", 0.05, 0, true, "Time between the VTK snapshots of the flow_series.pvd series."));
  add(other("cfd.solver", KeyType::table, "Newton solver of steady scenes."));
  add(num("cfd.solver.tolerance", KeyType::real, "1e-9", 1e-9, 1e-14, false, 1e-3, false, "Converged when every scaled residual is below this."));
  add(num("cfd.solver.max_iterations", KeyType::integer, "60", 60.0, 1, false, 1e6, false, "Newton iterations per solve (it stops earlier when the residual stagnates)."));
  add(num("cfd.solver.continuation_steps", KeyType::integer, "400", 400.0, 0, false, 1e6, false, "Continuation steps allowed when Newton from the initial guess fails (0: none)."));
  add(other("beta0", KeyType::table, "The aggregation-rate field beta0 = psi g0 sqrt(3 m_n Theta / rho_s) (thesis Eq. 8.5), one owner: the flow's beta0 field, the compartments and the eke kernel all use these (the module keys cfd.beta0.*, compartments.efficiency/mean_mass, pbm.aggregation.efficiency/mean_mass set it for one module; not both)."));
  add(num("beta0.efficiency", KeyType::real, "1", 1.0, 0, false, 1, false, "psi."));
  add(q("beta0.mean_mass", "kg", "each module's default (one particle; the PBM: the initial mean granule mass)", std::nullopt, 0, true, "m_n (theta_s = m_n Theta)."));
  add(other("cfd.beta0", KeyType::table, "The flow's beta0 field only (prefer [beta0], read by every module)."));
  add(num("cfd.beta0.efficiency", KeyType::real, "1", 1.0, 0, false, 1, false, "psi."));
  add(q("cfd.beta0.mean_mass", "kg", "one particle, rho_s pi d^3 / 6", std::nullopt, 0, true, "m_n."));

  // hsgsim compartments: flow snapshot -> network
  add(other("compartments", KeyType::table, "Compartments from flow snapshots (hsgsim compartments)."));
  add(str("compartments.method", "threshold", {"threshold", "metis", "auto"}, "threshold: bins in log beta0 and alpha; metis: K-way graph partition; auto: K chosen by the beta0 spread and fast exchange merged (docs/compartments.md)."));
  KeySpec be = other("compartments.beta0_edges", KeyType::quantity_list, "threshold: bin edges of beta0 (ascending; omit: quantiles).");
  be.unit = "m2.5/s";
  add(be);
  add(other("compartments.alpha_edges", KeyType::quantity_list, "threshold: bin edges of alpha_s (ascending; omit: quantiles)."));
  add(num("compartments.beta0_bins", KeyType::integer, "3", 3.0, 1, false, 1000, false, "threshold: quantile bins in log10 beta0 (without edges)."));
  add(num("compartments.alpha_bins", KeyType::integer, "2", 2.0, 1, false, 1000, false, "threshold: quantile bins in alpha_s (without edges)."));
  add(num("compartments.min_volume_fraction", KeyType::real, "0.01", 0.01, 0, false, 1, true, "Contiguous pieces smaller than this fraction of the volume are merged."));
  add(num("compartments.parts", KeyType::integer, "8", 8.0, 1, false, 1e6, false, "metis: K."));
  add(num("compartments.imbalance", KeyType::real, "1.5", 1.5, 1, false, 100, false, "metis: allowed part volume / mean part volume."));
  add(num("compartments.spread_tolerance", KeyType::real, "0.15", 0.15, 0, false, 10, false, "auto: allowed solids-weighted std of log10 beta0 within a compartment [decades]."));
  add(num("compartments.da_merge", KeyType::real, "0.01", 0.01, 0, false, 1e6, false, "auto: merge neighbours whose exchange Damkoehler number is below this."));
  add(q("compartments.granule_diameter", "m", "material.diameter", std::nullopt, 0, true, "l of the EKE collision rate in Da."));
  add(str("compartments.dispersion", "none", {"none", "self-diffusion"}, "Add a dispersive exchange from granular self-diffusion to the advective flows."));
  add(str("compartments.reconcile", "yes", {"yes", "no"}, "Make every compartment balance (the smallest weighted change of Q >= 0)."));
  add(num("compartments.efficiency", KeyType::real, "1", 1.0, 0, false, 1, false, "psi of beta0 (Eq. 8.5). Given (or mean_mass given), beta0 is derived from Theta even when the snapshot has a beta0 field."));
  add(q("compartments.mean_mass", "kg", "one particle, rho_s pi d^3 / 6", std::nullopt, 0, true, "m_n of beta0 (Eq. 8.5) when derived."));
  add(other("compartments.fields", KeyType::table, "Field names in the snapshots (--field on the command line overrides)."));
  for (const char* t : {"alpha_s", "U_s", "Theta", "beta0"})
    add(other(std::string("compartments.fields.") + t, KeyType::string,
              fmt::format("Name of {} in the files (tried without it: {}).", t,
                          std::string(t) == "alpha_s" ? "alpha_s, alpha.particles, alpha.solids"
                          : std::string(t) == "U_s"   ? "U_s, U.particles, U.solids"
                          : std::string(t) == "Theta" ? "Theta, Theta.particles, Theta.solids"
                                                      : "beta0")));
}

std::vector<KeySpec> build() {
  const std::vector<std::string> laws = {"constant", "mass", "surface"};
  std::vector<KeySpec> s = {
      other("title", KeyType::string, "Free text naming the case."),
      other("material", KeyType::table, "Granule material."),
      qr("material.density", "kg/m3", "1500 kg/m3", 1500.0, 0, true, 1e5, "Primary particle (solid) density rho_s (at most 1e5 kg/m3: denser than any solid)."),
      qr("material.liquid_density", "kg/m3", "1000 kg/m3", 1000.0, 0, true, 1e5, "Binder liquid density rho_l (at most 1e5 kg/m3)."),
      num("material.porosity", KeyType::real, "0", 0.0, 0, false, 1, true, "Intragranular porosity: granule volume = (m_s/rho_s + m_l/rho_l)/(1 - porosity)."),
      num("material.packing_limit", KeyType::real, "0.63", 0.63, 0, true, 1, true, "alpha_max in g0 = [1 - (alpha/alpha_max)^(1/3)]^-1 (thesis Eq. 8.6)."),
      other("pbm", KeyType::table, "Population balance."),
      other("pbm.grid", KeyType::table, "Sectional grid."),
      other("pbm.grid.solid_mass", KeyType::table, "Geometric solid-mass sections."),
      required(q("pbm.grid.solid_mass.min", "kg", "", std::nullopt, 0, true, "Lower edge of the first solid section.")),
      num("pbm.grid.solid_mass.ratio", KeyType::real, "2", 2.0, 1, true, 16, false, "Edge ratio of consecutive sections."),
      required(num("pbm.grid.solid_mass.sections", KeyType::integer, "", std::nullopt, 2, false, 1024, false, "Number of solid sections.")),
      other("pbm.grid.liquid_mass", KeyType::table, "Liquid-mass sections; the first is [0, min) with its pivot at 0 (dry granules). Omit for a 1D model."),
      required(q("pbm.grid.liquid_mass.min", "kg", "", std::nullopt, 0, true, "Upper edge of the dry section.")),
      num("pbm.grid.liquid_mass.ratio", KeyType::real, "2", 2.0, 1, true, 16, false, "Edge ratio of consecutive sections."),
      required(num("pbm.grid.liquid_mass.sections", KeyType::integer, "", std::nullopt, 2, false, 512, false, "Number of liquid sections, the dry one included.")),
      other("pbm.initial", KeyType::table, "Initial distribution, the same in every compartment."),
      str("pbm.initial.distribution", "exponential", {"exponential", "monodisperse", "lognormal", "table"},
          "exponential: f0 = N0/(x0 y0) exp(-x/x0 - y/y0); lognormal in solid mass with liquid/solid = y0/x0."),
      q("pbm.initial.number", "1/m3", "0", 0.0, 0, false, "N0: granules per m3 of compartment."),
      q("pbm.initial.solid_mass", "kg", "", std::nullopt, 0, true, "x0: mean (median for lognormal) solid mass per granule."),
      q("pbm.initial.liquid_mass", "kg", "0 kg", 0.0, 0, false, "y0: mean liquid mass per granule."),
      num("pbm.initial.sigma_g", KeyType::real, "1.5", 1.5, 1, true, 10, false, "Geometric standard deviation (lognormal)."),
      other("pbm.initial.rows", KeyType::row_list, "table: [[solid_mass, liquid_mass, number], ...] in kg, kg, 1/m3 (numbers or unit strings)."),
      other("pbm.time", KeyType::table, "Time span."),
      required(q("pbm.time.end", "s", "", std::nullopt, 1e-6, false, "End of the simulated granulation (>= 1 us: shorter is below what the integrator can resolve from t = 0, and no granulation).")),
      num("pbm.time.outputs", KeyType::integer, "61", 61.0, 2, false, 100000, false, "Evenly spaced output times including 0 and end."),
      other("pbm.solver", KeyType::table, "CVODE (BDF, Newton-GMRES)."),
      num("pbm.solver.rtol", KeyType::real, "1e-6", 1e-6, 1e-14, false, 1e-2, false, "Relative tolerance."),
      q("pbm.solver.atol", "1/m3", "1e-10 x reference number", std::nullopt, 0, true, "Absolute tolerance on section numbers (reference: the largest initial or nucleated number)."),
      num("pbm.solver.linear_tolerance", KeyType::real, "0.05", 0.05, 1e-10, false, 0.5, false, "GMRES tolerance factor (CVodeSetEpsLin). Mass and number are kept to round-off whatever its value (every Newton correction is projected onto the invariants)."),
      str("pbm.solver.positivity", "rates", {"rates", "constraints"}, "rates: the rates see max(N, 0), so the exact solution stays >= 0 and the numerical one within the absolute tolerance of it (mass kept to round-off); constraints: CVODE's N >= 0 constraints, which zero small negatives and so create mass (measured 1e-9 to 2e-5 relative)."),
      num("pbm.solver.max_outside_fraction", KeyType::real, "0.5", 0.5, 0, true, 1, false, "The run fails (exit 3, pbm.failed.h5) once more than this fraction of the solid mass has left the grid through its largest sections: its d50 would lie beyond the grid. 1: never."),
      num("pbm.solver.max_steps", KeyType::integer, "200000", 2e5, 10, false, 1e9, false, "Internal steps allowed between two outputs."),
      other("pbm.aggregation", KeyType::table, "Aggregation (omit: none)."),
      []{ KeySpec k = str("pbm.aggregation.kernel", "", pbm::kernel_names(), "constant: rate m3/s; sum: m3/(kg s) on total mass; product: m3/(kg2 s); eke: each compartment's beta0 (m2.5/s)."); k.required = true; return k; }(),
      q("pbm.aggregation.rate", "", "", std::nullopt, 0, false, "Kernel rate of constant (m3/s), sum (m3/(kg s)), product (m3/(kg2 s)); eke: a beta0 (m2.5/s) for compartments without one."),
      num("pbm.aggregation.efficiency", KeyType::real, "1", 1.0, 0, false, 1, false, "psi in beta0 = psi g0 sqrt(3 m_n Theta / rho_s) (thesis Eq. 8.5), for compartments given by alpha and theta."),
      q("pbm.aggregation.mean_mass", "kg", "initial number-mean granule mass", std::nullopt, 0, true, "m_n in Eq. 8.5 (theta_s = m_n Theta)."),
      other("pbm.compartments", KeyType::table_array, "[[pbm.compartments]]: well-mixed zones (omit: one of 1 m3)."),
      other("pbm.compartments.name", KeyType::string, "Unique name (used by exchange flows)."),
      q("pbm.compartments.volume", "m3", "", std::nullopt, 0, true, "Compartment volume V_k."),
      q("pbm.compartments.beta0", "m2.5/s", "", std::nullopt, 0, false, "Aggregation-rate prefactor beta0 of the eke kernel."),
      num("pbm.compartments.alpha", KeyType::real, "", std::nullopt, 0, true, 1, true, "Solids volume fraction (with theta: beta0 by Eq. 8.5)."),
      q("pbm.compartments.theta", "m2/s2", "", std::nullopt, 0, false, "Granular temperature Theta (with alpha: beta0 by Eq. 8.5)."),
      other("pbm.exchange", KeyType::table, "Exchange between compartments."),
      other("pbm.exchange.flows", KeyType::flow_list, "[[from, to, flow], ...]: volumetric flows (m3/s) between named compartments."),
      other("pbm.exchange.network", KeyType::string, "Path of a network.h5 (compartments' output) to take V, beta0 and Q from; relative to the case file."),
  };
  for (const char* mech : {"layering", "rewetting"}) {
    const std::string m = std::string("pbm.") + mech;
    s.push_back(other(m, KeyType::table, std::string(mech) == std::string("layering") ? "Layering: solid mass growth of every granule (omit: none)." : "Rewetting: liquid uptake of every granule (omit: none)."));
    s.push_back(str(m + ".law", "constant", laws, "constant: dm/dt = rate (kg/s); mass: rate * solid mass (1/s); surface: rate * pi l^2 (kg/(m2 s))."));
    s.push_back(required(q(m + ".rate", "", "", std::nullopt, 0, false, "Rate in the law's unit.")));
    s.push_back(q(m + ".start", "s", "0 s", 0.0, 0, false, "Active from this time."));
    s.push_back(q(m + ".end", "s", "end of run", std::nullopt, 0, false, "Active until this time."));
    s.push_back(other(m + ".compartments", KeyType::string_list, "Names of the compartments where it acts (omit: all)."));
  }
  s.push_back(other("pbm.nucleation", KeyType::table, "Nucleation: liquid addition forming nuclei (omit: none)."));
  s.push_back(required(q("pbm.nucleation.rate", "1/(m3 s)", "", std::nullopt, 0, false, "B0: nuclei per m3 of compartment per second.")));
  s.push_back(required(q("pbm.nucleation.solid_mass", "kg", "", std::nullopt, 0, true, "Solid mass of a nucleus.")));
  s.push_back(q("pbm.nucleation.liquid_mass", "kg", "0 kg", 0.0, 0, false, "Liquid mass of a nucleus."));
  s.push_back(q("pbm.nucleation.start", "s", "0 s", 0.0, 0, false, "Liquid addition starts."));
  s.push_back(q("pbm.nucleation.end", "s", "end of run", std::nullopt, 0, false, "Liquid addition ends."));
  s.push_back(other("pbm.nucleation.compartments", KeyType::string_list, "Names of the compartments with nucleation (omit: all)."));
  add_process_keys(s);
  add_cfd_keys(s);
  return s;
}
}  // namespace

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> s = build();
  return s;
}

const KeySpec* find_key(const std::string& path) {
  for (const auto& k : schema())
    if (k.path == path) return &k;
  return nullptr;
}

namespace {
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}
}  // namespace

std::string nearest_key(const std::string& path_in) {
  // the edit distance costs |a| |b|: a key longer than any in the schema by far is compared
  // by its beginning (a hostile 5 MB key must not take minutes)
  const std::string path = path_in.substr(0, 128);
  std::string best;
  std::size_t bd = std::string::npos;
  for (const auto& k : schema()) {
    const std::size_t d = distance(path, k.path);
    if (d < bd) { bd = d; best = k.path; }
  }
  return best;
}

std::string renamed_key(const std::string& path) {
  // keys that moved to their model's table (issue 12: a model's parameters beside its file)
  static const std::pair<const char*, const char*> moved[] = {
      {"cfd.friction.fr", "cfd.friction.johnson_jackson.fr or cfd.friction.power.fr (the case's pressure_law's)"},
      {"cfd.friction.p", "cfd.friction.johnson_jackson.p"},
      {"cfd.friction.q", "cfd.friction.johnson_jackson.q"},
      {"cfd.friction.n", "cfd.friction.power.n"}};
  for (const auto& [from, to] : moved)
    if (path == from) return to;
  return {};
}

std::string range_text(const KeySpec& k) {
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  if (lo && hi) return fmt::format("{}{:g}, {:g}{}", k.min_open ? "(" : "[", k.min, k.max, k.max_open ? ")" : "]");
  if (lo) return fmt::format("{} {:g}", k.min_open ? ">" : ">=", k.min);
  if (hi) return fmt::format("{} {:g}", k.max_open ? "<" : "<=", k.max);
  return "any";
}

std::string schema_markdown() {
  static const char* tn[] = {"quantity", "number", "integer", "string", "boolean", "table", "array of tables",
                             "flow list", "row list", "string list", "quantity list", "number list"};
  std::string out = "# hsgsim case-file keys\n\nQuantities are SI numbers or strings with a unit of the same dimension "
                    "(\"1.3 mm\", \"2 min\", \"1e-5 m3/s\").\n\n| key | type | unit | default | allowed | description |\n|---|---|---|---|---|---|\n";
  for (const auto& k : schema()) {
    std::string allowed;
    if (!k.choices.empty()) allowed = fmt::format("{}", fmt::join(k.choices, " \\| "));
    else if (k.type == KeyType::quantity || k.type == KeyType::real || k.type == KeyType::integer || k.type == KeyType::real_list)
      allowed = range_text(k);
    std::string dflt = k.required ? "required" : k.default_text;
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.path, tn[static_cast<int>(k.type)], k.unit, dflt, allowed, k.doc);
  }
  return out;
}

}  // namespace hsgsim::pipeline
