// CFD case files: the issue's example case reads into SI structs, and each bad input of
// the physics issue (mean alpha >= alpha_max, e > 1 or <= 0, unknown model, inner radius
// >= outer radius, negative diameter) gets one message naming the line and key; values whose
// derived quantities overflow and intervals that would never end are refused at their key;
// the keys a restart compares; a stop during a steady scene writes nothing.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "helpers.hpp"

#include "cfd/solver/struct_poisson.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/case/schema.hpp"
#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/run_cfd.hpp"
#include "pipeline/run/stop.hpp"

using namespace hsgsim::pipeline;

namespace {
const char* kCouette = R"([material]
diameter = "1.3 mm"
density = "2500 kg/m3"
restitution = 0.9
friction_angle = "38 deg"
packing_limit = 0.63
friction_onset = 0.5
[cfd]
scene = "couette"
[cfd.models]
radial = "carnahan-starling"
viscosity = "gidaspow"
conductivity = "gidaspow"
temperature = "algebraic"
friction = "schaeffer"
[cfd.couette]
geometry = "annular"
inner_radius = "50 mm"
outer_radius = "70 mm"
speed = "120 rpm"
mean_alpha = 0.5
)";

std::string message(const std::string& text, const std::vector<std::string>& sets = {}) {
  return test::message_of([](const Case& c) { return cfd_setup(c); }, text, "cell.toml", sets);
}
using test::expect_has;
}  // namespace

TEST(CfdCase, TheIssueExampleReadsInSI) {
  const CfdSetup s = cfd_setup(Case::from_string(kCouette, "cell.toml"));
  EXPECT_EQ(s.scene, "couette");
  EXPECT_DOUBLE_EQ(s.material.diameter, 1.3e-3);
  EXPECT_NEAR(s.material.friction_angle, 38.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(s.couette.speed, 120.0 * 2.0 * std::numbers::pi / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.couette.inner_radius, 0.05);
  EXPECT_EQ(s.couette.cells, 200);
  EXPECT_EQ(s.models.temperature, "algebraic");
  // the default shear floor: 1 % of the wall speed over the gap
  EXPECT_NEAR(s.models.friction_params.shear_floor, 0.01 * s.couette.speed * 0.05 / 0.02, 1e-12);
}

TEST(CfdCase, MeanAlphaAtOrAbovePackingLimit) {
  const std::string m = message(kCouette, {"cfd.couette.mean_alpha=0.63"});
  expect_has(m, "cfd.couette.mean_alpha");
  expect_has(m, "packing_limit");
}

TEST(CfdCase, RestitutionOutOfRange) {
  for (const char* e : {"1.2", "0", "-0.3"}) {
    std::string t = kCouette;
    t.replace(t.find("restitution = 0.9"), 17, std::string("restitution = ") + e);
    const std::string m = message(t);
    expect_has(m, "cell.toml:4:");
    expect_has(m, "material.restitution");
    expect_has(m, "(0, 1)");
  }
  // and from the command line, located as --set
  expect_has(message(kCouette, {"material.restitution=1.5"}), "--set: material.restitution = 1.5");
}

TEST(CfdCase, UnknownModelName) {
  std::string t = kCouette;
  t.replace(t.find("\"gidaspow\"\nconductivity"), 10, "\"gidaspw\"");
  const std::string m = message(t);
  expect_has(m, "cell.toml:12:");
  expect_has(m, "cfd.models.viscosity");
  expect_has(m, "gidaspow");
}

// A model's coefficients live in its table: a key that moved says where to, at its line; the
// table of a pressure law the case does not use is refused; the power law's own Fr is read.
TEST(CfdCase, FrictionCoefficientsAreScopedUnderTheirLaw) {
  std::string m = message(std::string(kCouette) + "[cfd.friction]\nfr = \"0.1 Pa\"\n");
  expect_has(m, "cell.toml:23:6: cfd.friction.fr");
  expect_has(m, "moved to its model's table; allowed: cfd.friction.johnson_jackson.fr or cfd.friction.power.fr");
  m = message(std::string(kCouette) + "[cfd.friction]\nq = 4\n");
  expect_has(m, "allowed: cfd.friction.johnson_jackson.q");
  m = message(std::string(kCouette) + "[cfd.friction.power]\nn = 30\n");
  expect_has(m, "cfd.friction.power");
  expect_has(m, "the case's is cfd.friction.pressure_law = \"johnson-jackson\"; allowed: [cfd.friction.johnson_jackson]");
  const Case jj = Case::from_string(std::string(kCouette) + "[cfd.friction.johnson_jackson]\nfr = \"0.1 Pa\"\nq = 4\n", "cell.toml");
  const CfdSetup a = cfd_setup(jj);
  EXPECT_EQ(a.models.friction_params.fr, 0.1);
  EXPECT_EQ(a.models.friction_params.q, 4.0);
  EXPECT_EQ(a.models.friction_params.p, 2.0);
  const Case pw = Case::from_string(std::string(kCouette) + "[cfd.friction]\npressure_law = \"power\"\n[cfd.friction.power]\nn = 30\n", "cell.toml");
  const CfdSetup b = cfd_setup(pw);
  EXPECT_EQ(b.models.friction_params.fr, 8e-60);  // the power law's default
  EXPECT_EQ(b.models.friction_params.n, 30.0);
}

// The viscosity-divergence g0's exponent: read from its table, which is refused (at its line)
// for another g0; out of range names the key and the range.
TEST(CfdCase, ViscosityDivergenceG0TakesItsExponentFromItsTable) {
  const std::string vd = std::string(kCouette) + "[cfd.radial.viscosity_divergence]\nbeta = 1.5\n";
  std::string m = message(vd);
  expect_has(m, "cell.toml:22:1: cfd.radial.viscosity_divergence");
  expect_has(m, "cfd.radial.viscosity_divergence");
  expect_has(m, "the case's is cfd.models.radial = \"carnahan-starling\"");
  const CfdSetup s = cfd_setup(Case::from_string(vd, "cell.toml", {"cfd.models.radial=viscosity-divergence"}));
  EXPECT_EQ(s.models.radial, "viscosity-divergence");
  EXPECT_EQ(s.models.radial_params.beta, 1.5);
  EXPECT_EQ(cfd_setup(Case::from_string(kCouette, "cell.toml", {"cfd.models.radial=viscosity-divergence"})).models.radial_params.beta, 2.58);
  m = message(kCouette, {"cfd.models.radial=viscosity-divergence", "cfd.radial.viscosity_divergence.beta=12"});
  expect_has(m, "cfd.radial.viscosity_divergence.beta");
  expect_has(m, "12");
}

// I0 from the flow rule (thesis Eq. 7.21): the defaults are Jop et al.'s glass beads (beta
// 0.136, L0 = 1.65 d, phi 0.6, 25 deg: 0.68 / (3.3 sqrt(0.6 cos 25 deg)) = 0.2794, their 0.279);
// I0 given as well is refused.
TEST(CfdCase, MuIScaleFromTheFlowRule) {
  const double want = 2.5 * 0.136 / (1.65 * std::sqrt(0.6 * std::cos(25.0 * std::numbers::pi / 180.0)));
  const CfdSetup s = cfd_setup(Case::from_string(std::string(kCouette) + "[cfd.rheology.mu_i.flow_rule]\n", "cell.toml"));
  EXPECT_NEAR(s.models.rheology_params.mu_i.I0, want, 1e-12);
  EXPECT_NEAR(want, 0.2794, 1e-4);
  const CfdSetup t = cfd_setup(Case::from_string(std::string(kCouette) + "[cfd.rheology.mu_i.flow_rule]\nL0 = \"2 mm\"\nangle = \"0 deg\"\n", "cell.toml"));
  EXPECT_NEAR(t.models.rheology_params.mu_i.I0, 2.5 * 1.3e-3 * 0.136 / (2e-3 * std::sqrt(0.6)), 1e-12);
  const std::string m = message(std::string(kCouette) + "[cfd.rheology.mu_i]\nI0 = 0.3\n[cfd.rheology.mu_i.flow_rule]\nbeta = 0.2\n");
  expect_has(m, "cfd.rheology.mu_i.I0");
  expect_has(m, "given twice");
  const std::string r = message(std::string(kCouette) + "[cfd.rheology.mu_i.flow_rule]\nL0 = \"1e-9 m\"\n");
  expect_has(r, "cfd.rheology.mu_i.flow_rule");
  expect_has(r, "allowed: 0 < I0 <= 100");
}

TEST(CfdCase, InnerRadiusNotBelowOuter) {
  const std::string m = message(kCouette, {"cfd.couette.inner_radius=\"80 mm\""});
  expect_has(m, "cfd.couette.outer_radius");
  expect_has(m, "inner_radius");
}

TEST(CfdCase, NegativeDiameter) {
  std::string t = kCouette;
  t.replace(t.find("\"1.3 mm\""), 8, "\"-1.3 mm\"");
  const std::string m = message(t);
  expect_has(m, "cell.toml:2:");
  expect_has(m, "material.diameter");
}

TEST(CfdCase, CoolingNeedsTheTransportTemperature) {
  const std::string m = message("[cfd]\nscene = \"homogeneous_cooling\"\n");
  expect_has(m, "transport");
}

// The disc impeller's keys: a bed too high for its vessel is located at the bed's key (file:line)
// and says what is allowed; a torque-fitted plate needs its measured torque.
TEST(CfdCase, DiscImpellerBedAndPlateAreChecked) {
  const std::string disc = "[material]\ndiameter = \"1.3 mm\"\n[cfd]\nscene = \"disc_impeller\"\n[cfd.disc_impeller]\n"
                           "vessel_height = \"60 mm\"\nbed_height = \"50 mm\"\n";
  const std::string m = message(disc);
  expect_has(m, "cell.toml:7:");
  expect_has(m, "cfd.disc_impeller.bed_height");
  expect_has(m, "allowed: below 0.8 vessel_height = 0.048 m");
  expect_has(message(disc, {"cfd.disc_impeller.bed_height=\"20 mm\"", "cfd.walls.plate=\"torque-fitted\""}), "cfd.disc_impeller.measured_torque");
  EXPECT_EQ(message(disc, {"cfd.disc_impeller.bed_height=\"20 mm\""}), "");
}

// A value finite but absurd that makes a derived quantity non-finite is an InputError at its
// key, before any work: d = 1e300 m (the particle mass and beta0 overflow; it does not fit the
// gap either), an initial Theta whose dissipation Theta^1.5 overflows, a plate speed whose
// square does, a gas viscosity that makes the drag infinite.
TEST(CfdCase, DerivedQuantitiesMustBeFinite) {
  std::string m = message(kCouette, {"material.diameter=\"1e300 m\""});
  expect_has(m, "--set: material.diameter = \"1e300 m\"");
  expect_has(m, "allowed: 0 < d < 0.02 m (the gap, outer_radius - inner_radius)");
  // a uniform scene has no domain: the derived quantities themselves
  m = message("[material]\ndiameter = \"1e300 m\"\n[cfd]\nscene = \"simple_shear\"\n");
  expect_has(m, "cell.toml:2:");
  expect_has(m, "material.diameter");
  expect_has(m, "the particle mass rho_s pi d^3 / 6 = inf kg is not a finite, positive number; allowed: a value for which it is (the default: 1.3 mm)");
  m = message("[cfd]\nscene = \"homogeneous_cooling\"\n[cfd.models]\ntemperature = \"transport\"\n[cfd.homogeneous_cooling]\ntheta = \"1e300 m2/s2\"\n");
  expect_has(m, "cell.toml:6:");
  expect_has(m, "cfd.homogeneous_cooling.theta");
  expect_has(m, "the solids pressure p_s [Pa] = 1.72128e+303 at alpha = 0.3, Theta = 1e+300 m2/s2, shear rate 0 1/s, squared in the solvers' norms, is not finite");
  expect_has(m, "allowed: a value for which it and its square (in the solvers' norms) are finite (the default: 0.01 m2/s2)");
  const std::string disc = "[cfd]\nscene = \"disc_impeller\"\n[cfd.disc_impeller]\nspeed = \"1e300 rpm\"\n";
  m = message(disc);
  expect_has(m, "cell.toml:4:");
  expect_has(m, "cfd.disc_impeller.speed");
  expect_has(m, "is not finite; allowed: a value for which it and its square (in the solvers' norms) are finite (the default: 800 rpm)");
  m = message(disc, {"cfd.disc_impeller.speed=\"800 rpm\"", "cfd.transient.theta0=\"1e250 m2/s2\""});
  expect_has(m, "cfd.transient.theta0");
  m = message(disc, {"cfd.disc_impeller.speed=\"800 rpm\"", "cfd.gas.viscosity=\"1e306 Pa s\""});
  expect_has(m, "cfd.gas.viscosity");
  expect_has(m, "the drag coefficient [kg/(m3 s)] = inf");
  // a shear floor that makes the frictional viscosity of the bed at rest infinite (was exit 1
  // after the first snapshot), a friction coefficient whose stress overflows, a vessel too big
  m = message(disc, {"cfd.disc_impeller.speed=\"800 rpm\"", "cfd.friction.shear_floor=\"1e-300 1/s\""});
  expect_has(m, "--set: cfd.friction.shear_floor = \"1e-300 1/s\": the solids viscosity mu_s [Pa s] = inf at alpha = 0.58, Theta = 0.0001 m2/s2, shear rate 0 1/s");
  m = message(disc, {"cfd.disc_impeller.speed=\"800 rpm\"", "cfd.friction.johnson_jackson.fr=\"1e300 Pa\""});
  expect_has(m, "--set: cfd.friction.johnson_jackson.fr = \"1e300 Pa\": the solids pressure p_s [Pa] = 2.048e+304");
  m = message(disc, {"cfd.disc_impeller.speed=\"800 rpm\"", "cfd.disc_impeller.vessel_diameter=\"1e300 m\""});
  expect_has(m, "--set: cfd.disc_impeller.vessel_diameter = \"1e300 m\": the domain's volume [m3] = inf is not a finite, positive number");
  m = message(kCouette, {"cfd.couette.mean_alpha=1e-300"});
  expect_has(m, "--set: cfd.couette.mean_alpha = 1e-300: the reference granular temperature");
  EXPECT_EQ(message(disc, {"cfd.disc_impeller.speed=\"800 rpm\""}), "");
}

// Intervals far below the run's length (the issue's 1e-300 s spun forever): rejected at the
// key with the allowed range; a run of more than 1e12 steps too.
TEST(CfdCase, TransientIntervalsAreBoundedByTheRun) {
  const std::string disc = "[cfd]\nscene = \"disc_impeller\"\n[cfd.transient]\nend = \"2 s\"\n";
  std::string m = message(disc, {"cfd.transient.snapshot_interval=\"1e-300 s\""});
  expect_has(m, "--set: cfd.transient.snapshot_interval = \"1e-300 s\": allowed: >= end / 100000 = 2e-05 s (at most 100000 snapshots; end = 2 s)");
  m = message(disc, {"cfd.transient.sample_interval=\"1e-300 s\""});
  expect_has(m, "cfd.transient.sample_interval = \"1e-300 s\": allowed: >= end / 1e+06 = 2e-06 s (at most 1e+06 history rows; end = 2 s)");
  m = message(disc, {"cfd.transient.dt_max=\"1e-300 s\""});
  expect_has(m, "cfd.transient.dt_max = \"1e-300 s\": allowed: >= end / 1e+12 = 2e-12 s");
  m = message(disc, {"cfd.transient.end=\"1e300 s\""});
  expect_has(m, "cfd.transient.end = \"1e300 s\": allowed: <= 1e+12 dt_max = 1e+09 s");
  EXPECT_EQ(message(disc, {"cfd.transient.snapshot_interval=\"2e-5 s\"", "cfd.transient.sample_interval=\"2e-6 s\""}), "");
}

// The keys a restart compares: the physics (speed, restitution, mesh, models), not when the run
// stops or what it writes; numbers in SI, so the same speed in other units is the same.
TEST(CfdCase, PhysicsDifferencesNameTheKeysAndBothValues) {
  const std::string disc = "[material]\nrestitution = 0.9\n[cfd]\nscene = \"disc_impeller\"\n[cfd.disc_impeller]\nspeed = \"800 rpm\"\n";
  const Case a = Case::from_string(disc, "a.toml");
  const Case b = Case::from_string(disc, "b.toml", {"material.restitution=0.8", "cfd.disc_impeller.speed=\"1500 rpm\"", "cfd.mesh.cells_r=9"});
  const auto d = physics_differences(a, b, "disc_impeller");
  ASSERT_EQ(d.size(), 3U);
  EXPECT_EQ(d[0], "material.restitution: 0.9 in the checkpoint, 0.8 in the case");
  EXPECT_EQ(d[1], "cfd.disc_impeller.speed: \"800 rpm\" in the checkpoint, \"1500 rpm\" in the case");
  EXPECT_EQ(d[2], "cfd.mesh.cells_r: (not given: 16) in the checkpoint, 9 in the case");
  // run control, outputs, beta0 and the other scenes' keys may change
  const Case c = Case::from_string(disc, "c.toml",
                                   {"cfd.transient.end=\"9 s\"", "cfd.transient.snapshot_interval=\"0.1 s\"", "cfd.transient.sample_interval=\"2 ms\"",
                                    "cfd.transient.checkpoint_every=10", "cfd.transient.stop=\"end\"", "cfd.transient.average_window=\"1 s\"",
                                    "cfd.beta0.efficiency=0.5", "cfd.couette.mean_alpha=0.3", "material.porosity=0.2"});
  EXPECT_EQ(physics_differences(a, c, "disc_impeller"), std::vector<std::string>{});
  // the same speed in another unit; a default written out is the default
  const Case e = Case::from_string(disc, "e.toml", {"cfd.disc_impeller.speed=\"83.77580409572781 1/s\"", "cfd.walls.plate=\"johnson-jackson\""});
  EXPECT_EQ(physics_differences(a, e, "disc_impeller"), std::vector<std::string>{});
  // the step control and the models do count
  const Case f = Case::from_string(disc, "f.toml", {"cfd.transient.cfl=0.3", "cfd.models.viscosity=\"syamlal\""});
  const auto df = physics_differences(a, f, "disc_impeller");
  ASSERT_EQ(df.size(), 2U);
  expect_has(df[0], "cfd.models.viscosity: (not given: gidaspow) in the checkpoint, \"syamlal\" in the case");
  expect_has(df[1], "cfd.transient.cfl: (not given: 0.4) in the checkpoint, 0.3 in the case");
  EXPECT_FALSE(physics_key("cfd.transient.end", "disc_impeller"));
  EXPECT_TRUE(physics_key("cfd.transient.dt_max", "disc_impeller"));
  EXPECT_FALSE(physics_key("cfd.couette.speed", "disc_impeller"));
  EXPECT_TRUE(physics_key("cfd.couette.speed", "couette"));
  EXPECT_FALSE(physics_key("pbm.kernel.model", "couette"));
}

// A stop (signal or wall-clock limit) during a steady scene: exit code 130 and no outputs, for
// the Couette Newton solve and the uniform scenes alike.
TEST(CfdCase, AStopDuringASteadySceneWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "hsgsim_cfd_case_stop";
  std::string couette = kCouette;  // with conduction: the annulus has a steady profile
  couette.replace(couette.find("temperature = \"algebraic\""), 25, "temperature = \"transport\"");
  for (const std::string& text : {couette, std::string("[cfd]\nscene = \"simple_shear\"\n")}) {
    std::filesystem::remove_all(dir);
    RunOptions opt;
    opt.out_dir = dir.string();
    opt.quiet = true;
    int rc = -1;
    {
      const StopGuard guard;  // the CLI's guard; run_cfd_case's own is then nested
      request_stop_for_testing(true);
      rc = run_cfd_case(Case::from_string(text, "cell.toml"), opt);
      request_stop_for_testing(false);
    }
    EXPECT_EQ(rc, 130) << text;
    EXPECT_FALSE(std::filesystem::exists(dir / "flow.h5")) << text;
    EXPECT_FALSE(std::filesystem::exists(dir / "history.csv")) << text;
  }
  // and without a stop the same cases write their outputs
  for (const std::string& text : {couette, std::string("[cfd]\nscene = \"simple_shear\"\n")}) {
    std::filesystem::remove_all(dir);
    RunOptions opt;
    opt.out_dir = dir.string();
    opt.quiet = true;
    EXPECT_EQ(run_cfd_case(Case::from_string(text, "cell.toml"), opt), 0) << text;
    EXPECT_TRUE(std::filesystem::exists(dir / "flow.h5")) << text;
  }
}

// The scene name table of cfd_case.cpp is the schema's list of cfd.scene choices: a scene
// added to one and not the other is caught here, not by a user.
TEST(CfdCase, SceneTableIsTheSchemasChoices) {
  const hsgsim::pipeline::KeySpec* k = hsgsim::pipeline::find_key("cfd.scene");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(hsgsim::pipeline::scene_names(), k->choices);
}

// "auto", the default of both transient solver keys, resolves by the cells: direct + ilu
// below 8192, multigrid + pfmg from there (in a build with hypre); a key set by hand is kept.
TEST(CfdCase, AutoSolversFollowTheCells) {
  const std::string disc = "[cfd]\nscene = \"disc_impeller\"\n";
  const CfdSetup s = cfd_setup(Case::from_string(disc, "disc.toml"));
  EXPECT_TRUE(s.pressure_solver_auto);
  EXPECT_TRUE(s.velocity_solver_auto);
  hsgsim::cfd::PressureSolver p{};
  hsgsim::cfd::LinearSolver::Method v{};
  resolve_solvers(s, CfdSetup::kAutoCells - 1, p, v);
  EXPECT_EQ(p, hsgsim::cfd::PressureSolver::direct);
  EXPECT_EQ(v, hsgsim::cfd::LinearSolver::Method::ilu);
  resolve_solvers(s, CfdSetup::kAutoCells, p, v);
  const bool hypre = hsgsim::cfd::StructPoisson::available();
  EXPECT_EQ(p, hypre ? hsgsim::cfd::PressureSolver::multigrid : hsgsim::cfd::PressureSolver::direct);
  EXPECT_EQ(v, hypre ? hsgsim::cfd::LinearSolver::Method::pfmg : hsgsim::cfd::LinearSolver::Method::ilu);
  const CfdSetup set = cfd_setup(Case::from_string(disc, "disc.toml", {"cfd.transient.pressure_solver=\"direct\"", "cfd.transient.velocity_solver=\"ilu\""}));
  EXPECT_FALSE(set.pressure_solver_auto || set.velocity_solver_auto);
  resolve_solvers(set, 10 * CfdSetup::kAutoCells, p, v);
  EXPECT_EQ(p, hsgsim::cfd::PressureSolver::direct);
  EXPECT_EQ(v, hsgsim::cfd::LinearSolver::Method::ilu);
}

// cfd.transient.linear_tolerance: read into the setup (1e-6 by default), a value out of
// (1e-14, 1e-3] refused with the key and the range
TEST(CfdCase, LinearToleranceIsReadAndChecked) {
  const std::string disc = "[cfd]\nscene = \"disc_impeller\"\n";
  EXPECT_DOUBLE_EQ(cfd_setup(Case::from_string(disc, "disc.toml")).linear_tolerance, 1e-6);
  EXPECT_DOUBLE_EQ(cfd_setup(Case::from_string(disc, "disc.toml", {"cfd.transient.linear_tolerance=1e-9"})).linear_tolerance, 1e-9);
  for (const char* v : {"0", "1e-15", "0.01"}) {
    const std::string m = message(disc, {std::string("cfd.transient.linear_tolerance=") + v});
    expect_has(m, "cfd.transient.linear_tolerance");
    expect_has(m, "(1e-14, 0.001]");
  }
}
