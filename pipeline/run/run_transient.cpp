#include "pipeline/run/run_transient.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "cfd/field.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/io/checkpoint_h5.hpp"
#include "pipeline/io/flow_output.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/run/run_cfd.hpp"
#include "pipeline/run/stop.hpp"

namespace hsgsim::pipeline {

namespace {
struct Scene {
  std::unique_ptr<cfd::Grid2D> grid;
  cfd::TwoFluidSpec flow;
  cfd::TwoFluidState initial;
  double alpha_bed = 0.5;
  std::string what;        // for the messages
  double wall_area = 0.0;  // Couette: torque / this = per m of height (annular) or wall stress [Pa] (plane)
  bool annular = false;
};

Scene couette_scene(const CfdSetup& s, const cfd::Closures& cl) {
  const cfd::CouetteSpec& k = s.couette;
  const bool annular = k.geometry == cfd::CouetteGeometry::annular;
  Scene sc;
  const double a = annular ? k.inner_radius : 0.0, b = annular ? k.outer_radius : k.gap;
  const double H = 0.5 * (b - a);  // the cell's height (annular) or length along the flow (plane); results per m are scaled
  sc.grid = std::make_unique<cfd::Grid2D>(annular ? cfd::Geometry2D::axisymmetric : cfd::Geometry2D::cartesian, cfd::graded_edges(a, b, k.cells),
                                          cfd::graded_edges(0.0, H, s.cells_z), 1.0);
  cfd::TwoFluidSpec& f = sc.flow;
  f.grid = sc.grid.get();
  f.closures = &cl;
  f.gas = s.gas;
  const bool outer = annular && k.outer_rotates;
  cfd::Boundary2D& mv = f.boundary[outer ? 1 : 0];
  cfd::Boundary2D& fx = f.boundary[outer ? 0 : 1];
  mv.solids = k.moving;
  fx.solids = k.fixed;
  if (annular) mv.angular_speed = k.speed;
  else mv.speed = k.speed;
  for (int side : {2, 3}) {
    f.boundary[static_cast<std::size_t>(side)].solids.kind = cfd::WallKind::free_slip;
    f.boundary[static_cast<std::size_t>(side)].gas_free_slip = true;
  }
  sc.initial = cfd::TwoFluid2D::at_rest(f, std::vector<double>(static_cast<std::size_t>(sc.grid->cells()), k.mean_alpha), s.theta0);
  sc.alpha_bed = k.mean_alpha;
  sc.annular = annular;
  sc.wall_area = annular ? H : H * sc.grid->depth();
  sc.what = fmt::format("{} Couette (2D transient, {} x {} cells, {:.4g} m {})", annular ? "annular" : "plane", k.cells, s.cells_z, H,
                        annular ? "high" : "long");
  return sc;
}

Scene disc_impeller_scene(const CfdSetup& s, const cfd::Closures& cl) {
  cfd::DiscImpellerSetup d = cfd::make_disc_impeller(s.disc, cl, s.gas);
  Scene sc;
  sc.grid = std::move(d.grid);
  sc.flow = d.flow;
  sc.flow.grid = sc.grid.get();
  sc.initial = std::move(d.initial);
  sc.alpha_bed = s.disc.bed_alpha;
  sc.what = fmt::format("disc impeller ({:.4g} mm vessel, {:.0f} rpm, bed {:.4g} mm, {} x {} cells)", s.disc.vessel_diameter * 1e3,
                        s.disc.angular_speed * 60.0 / (2.0 * std::numbers::pi), d.bed_height * 1e3, s.disc.cells_r, s.disc.cells_z);
  return sc;
}

// The disc impeller's own output: the bed surface's velocities (thesis Figure 9.8)
std::string surface_velocity_csv(const cfd::Grid2D& g, const cfd::TwoFluidState& s, double alpha_bed) {
  std::string t = "r_m,z_surface_m,alpha_s,u_theta_m_s,u_r_m_s,u_z_m_s,theta_m2_s2,velocity_fluctuation_m_s\n";
  for (const auto& p : cfd::surface_velocity(g, s, 0.5 * alpha_bed))
    t += fmt::format("{:.9g},{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", p.r, p.z, p.alpha, p.u_theta, p.u_r, p.u_z, p.theta,
                     std::sqrt(std::max(p.theta, 0.0)));
  return t;
}

// The transient scenes: how each is built and which files of its own it writes (the name is
// the schema's cfd.scene; the steady scenes are run_cfd.cpp's kRunners)
struct TransientScene {
  const char* name;
  Scene (*build)(const CfdSetup&, const cfd::Closures&);
  const char* own_file;  // nullptr: none
  std::string (*own)(const cfd::Grid2D&, const cfd::TwoFluidState&, double alpha_bed);
};
constexpr TransientScene kTransientScenes[] = {
    {"couette", couette_scene, nullptr, nullptr},
    {"disc_impeller", disc_impeller_scene, "surface_velocity.csv", surface_velocity_csv},
};
const TransientScene& transient_scene(const std::string& name) {
  for (const auto& t : kTransientScenes)
    if (name == t.name) return t;
  throw std::logic_error("scene '" + name + "' is not a transient scene of run_transient.cpp");
}

std::string history_csv(const std::vector<cfd::HistoryRow>& h, cfd::Side drive, double volume) {
  std::string t = "time_s,dt_s,torque_N_m,torque_walls_N_m,mean_alpha_s,mean_theta_m2_s2,kinetic_energy_J,bed_height_m,wall_height_m,max_alpha_s,solids_volume_m3,packing_cells,slip_fraction,dt_limit,linear_iterations,direct_solves\n";
  for (const auto& r : h) {
    double other = 0.0;
    for (int s = 0; s < 4; ++s)
      if (s != static_cast<int>(drive)) other += r.torque[static_cast<std::size_t>(s)];
    t += fmt::format("{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.12g},{},{:.6g},{},{:.0f},{:.0f}\n", r.time, r.dt,
                     r.torque[static_cast<std::size_t>(drive)], other, r.solids_volume / volume, r.mean_theta, r.kinetic_energy, r.bed_height, r.wall_height, r.max_alpha,
                     r.solids_volume, r.packing_cells, r.slip, r.limit.empty() ? "start" : r.limit, r.linear_iterations, r.direct_solves);
  }
  return t;
}

std::string fields_csv(const cfd::Grid2D& g, const cfd::FlowField& f) {
  std::string t = "i,j,x0_m,x1_m,y0_m,y1_m,alpha_s,theta_m2_s2,speed_m_s,u_x_m_s,u_y_m_s,u_out_of_plane_m_s,p_s_Pa,beta0_m2.5_s\n";
  const auto& U = f.vectors.at("U_s");
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const auto c = static_cast<std::size_t>(g.cell(i, j));
      const auto& u = U[c];
      t += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", i, j, g.x_edges()[static_cast<std::size_t>(i)],
                       g.x_edges()[static_cast<std::size_t>(i) + 1], g.y_edges()[static_cast<std::size_t>(j)], g.y_edges()[static_cast<std::size_t>(j) + 1],
                       f.scalars.at("alpha_s")[c], f.scalars.at("Theta")[c], std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), u[0], u[1], u[2],
                       f.scalars.at("p_s")[c], f.scalars.at("beta0")[c]);
    }
  return t;
}

std::string pvd(const std::filesystem::path& snaps) {
  std::vector<std::pair<double, std::string>> items;
  if (std::filesystem::exists(snaps))
    for (const auto& e : std::filesystem::directory_iterator(snaps)) {
      const std::string n = e.path().filename().string();
      double t = 0.0;
      if (n.size() > 9 && n.rfind("flow_", 0) == 0 && n.substr(n.size() - 5) == "s.vtu" && std::sscanf(n.c_str() + 5, "%lf", &t) == 1)
        items.emplace_back(t, n);
    }
  std::sort(items.begin(), items.end());
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, n] : items) x += fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"snapshots/{}\"/>\n", t, n);
  return x + "  </Collection>\n</VTKFile>\n";
}

// A restart continues the same flow: the checkpoint must be of this scene, grid and physics
// (physics_differences), within the packing limit, and not past the end time.
void check_restart(const Case& c, const CfdSetup& setup, const Scene& sc, const Checkpoint& k, const std::string& cp, const RunOptions& opt) {
  const cfd::Grid2D& g = *sc.grid;
  std::vector<std::string> problems;
  if (k.scene != setup.scene || k.nx != g.nx() || k.ny != g.ny())
    problems.push_back(fmt::format("the checkpoint is of scene {} on {} x {} cells; the case {} has scene {} on {} x {} cells", k.scene, k.nx, k.ny,
                                   c.source(), setup.scene, g.nx(), g.ny()));
  // the case it was written by: with its --set overrides; a checkpoint of the earlier format
  // holds only the case file's text, compared with this case's file text (no --set on either)
  const bool earlier = k.case_effective.empty();
  std::optional<Case> then, file_now;
  try {
    if (!earlier) then = Case::from_string(k.case_effective, cp + ": /case_effective");
    else if (!k.case_text.empty()) then = Case::from_string(k.case_text, cp + ": /case");
  } catch (const InputError& e) {
    throw InputError(fmt::format("--restart {}: the case that {} holds does not read: {}", opt.restart_dir, cp, e.what()));
  }
  if (then) {
    const Case* now = &c;
    if (earlier) {
      try {
        file_now = Case::from_string(c.text(), c.source());
        now = &*file_now;
      } catch (const InputError&) {
        // the file needs its --set options to be valid: compare with the case as given
      }
    }
    for (auto& d : physics_differences(*then, *now, setup.scene)) problems.push_back(std::move(d));
  } else if (!opt.quiet) {
    std::fprintf(stderr, "hsgsim: warning: %s holds no case text; its case cannot be compared with %s\n", cp.c_str(), c.source().c_str());
  }
  if (!problems.empty())
    throw InputError(fmt::format("--restart {}: {} is of another case{}: {}. A restart continues the same flow: of the material and cfd keys only "
                                 "cfd.transient.end, sample_interval, snapshot_interval, checkpoint_every, stop, average_window and cfd.beta0 "
                                 "may change (docs/cfd.md)",
                                 opt.restart_dir, cp, earlier ? " (a checkpoint of the earlier format: its case file's text, without --set)" : "",
                                 fmt::join(problems, "; ")));
  try {
    check_checkpoint_packing(k, cp, setup.material.packing_limit);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--restart {}: {}", opt.restart_dir, e.what()));
  }
  if (k.progress.flow.time > setup.control.end_time * (1.0 + 1e-12))
    throw c.error("cfd.transient.end", fmt::format("the checkpoint {} is at t = {:.9g} s; allowed: an end at or after it (a restart continues a run)", cp,
                                                   k.progress.flow.time));
  try {  // the solver's own checks of a state (cfd::TwoFluid2D)
    const cfd::TwoFluid2D probe(sc.flow, k.progress.flow);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("--restart {}: {}: {}", opt.restart_dir, cp, e.what()));
  }
}
// A warm start (a process's next flow): the last state of an earlier flow of this scene and
// grid, of another material or speed, as the initial state; the clock, the history, the
// averages and the steady-state detection start afresh. The solids inventory is the earlier
// flow's scaled to this bed's (a granulation's bed gains the liquid's mass and changes its
// envelope density), so that the flow's solids volume is the granules' envelope volume.
bool warm_start(const CfdSetup& setup, const Scene& sc, const std::string& path, cfd::TransientProgress& prog) {
  Checkpoint k;
  try {
    k = read_checkpoint_h5(path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("warm start {}: {}", path, e.what()));
  }
  const cfd::Grid2D& g = *sc.grid;
  if (k.scene != setup.scene || k.nx != g.nx() || k.ny != g.ny())
    throw InputError(fmt::format("warm start {}: a flow of scene {} on {} x {} cells; this one is {} on {} x {}", path, k.scene, k.nx, k.ny,
                                 setup.scene, g.nx(), g.ny()));
  cfd::TwoFluidState s = std::move(k.progress.flow);
  double want = 0.0, have = 0.0;
  for (int c = 0; c < g.cells(); ++c) {
    const double v = g.volume(c % g.nx(), c / g.nx());
    want += prog.flow.alpha[static_cast<std::size_t>(c)] * v;
    have += s.alpha[static_cast<std::size_t>(c)] * v;
  }
  // scale the solids fraction where it is below the packing limit's headroom; the scaled
  // state must stay below packing_limit, else the bed of the new case starts from rest
  const double f = have > 0.0 ? want / have : 1.0;
  double amax = 0.0;
  for (double a : s.alpha) amax = std::max(amax, a * f);
  if (!(amax < setup.material.packing_limit)) return false;
  for (double& a : s.alpha) a *= f;  // the velocities stay; the solids fluxes scale with alpha
  for (double& v : s.flux_s) v *= f;
  s.time = 0.0;
  s.step = 0;
  for (auto* v : {&s.prev_alpha, &s.prev_ws, &s.prev_wg, &s.prev_us, &s.prev_ug, &s.prev_vs, &s.prev_vg}) v->clear();
  prog.flow = std::move(s);
  return true;
}
}  // namespace

int run_transient_case(const Case& c, CfdSetup& setup, const RunOptions& opt) {
  const StopGuard stop_guard(opt.max_wall_s);  // for direct callers; inside the CLI's guard a no-op
  const cfd::Closures& cl = *setup.closures;
  const std::filesystem::path dir(opt.out_dir);
  const TransientScene& scene = transient_scene(setup.scene);
  Scene sc = for_case(c, [&] {
    Scene b = scene.build(setup, cl);
    b.flow.cfl = setup.cfl;
    b.flow.dt_max = setup.dt_max;
    b.flow.dt_initial = setup.dt_initial;
    b.flow.bdf2 = setup.bdf2;
    resolve_solvers(setup, b.grid->cells(), b.flow.pressure_solver, b.flow.velocity_solver);
    b.flow.pressure_tolerance = setup.pressure_tolerance;
    b.flow.linear_tolerance = setup.linear_tolerance;
    b.flow.implicit_solids_pressure = setup.implicit_solids_pressure;
    b.flow.dt_min = setup.dt_min;
    b.flow.validate();
    return b;
  });
  const cfd::Grid2D& g = *sc.grid;
  double domain_volume = 0.0;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) domain_volume += g.volume(i, j);
  const bool restart = !opt.restart_dir.empty();
  cfd::TransientProgress prog;
  if (restart) {
    const std::string cp = (std::filesystem::path(opt.restart_dir) / "checkpoint.h5").string();
    Checkpoint k;
    try {
      k = read_checkpoint_h5(cp);
    } catch (const InputError& e) {
      throw InputError(fmt::format("--restart {}: {}", opt.restart_dir, e.what()));
    }
    check_restart(c, setup, sc, k, cp, opt);
    prog = std::move(k.progress);
    if (!opt.quiet) std::printf("hsgsim: restarting from %s at t = %.6g s (step %ld)\n", cp.c_str(), prog.flow.time, prog.flow.step);
  } else {
    prog.flow = sc.initial;
    prog.alpha_bed = sc.alpha_bed;
    if (!opt.warm_start.empty() && warm_start(setup, sc, opt.warm_start, prog) && opt.warm_windows < 1.0) {
      // it starts near its steady state: shorter windows of the steady-state test (the
      // sampling kept at four or more samples a window)
      cfd::TransientControl& tc = setup.control;
      tc.steady_window *= opt.warm_windows;
      tc.average_window *= opt.warm_windows;
      tc.sample_interval = std::min(tc.sample_interval, 0.25 * tc.steady_window);
      tc.validate();
    }
  }
  std::filesystem::create_directories(dir / "snapshots");
  const std::string case_text = c.text(), case_effective = c.effective_text();
  auto checkpoint = [&](const cfd::TransientProgress& p) {
    write_atomically((dir / "checkpoint.h5").string(),
                     [&](const std::string& path) { write_checkpoint_h5(path, p, case_text, case_effective, setup.scene, g.nx(), g.ny()); });
  };
  const cfd::Side drive = setup.control.drive;
  // The snapshots belong to the case: at the first sample at or after each k snapshot_interval
  // from t = 0 (k = 0: the initial state), so a restarted run writes the series of one that
  // was not interrupted. After each sample the next is due at the first k interval after it.
  auto snapshot = [&](double t, const cfd::TwoFluid2D& solver) {
    cfd::FlowField ff;
    try {
      ff = cfd::twofluid_flow_field(solver, cl, setup.psi, setup.mean_mass);
    } catch (const std::invalid_argument& e) {
      throw cfd::TwoFluidFailure(fmt::format("at t = {:.6g} s the snapshot's fields are not finite: {}", t, e.what()));
    }
    write_atomically((dir / "snapshots" / fmt::format("flow_{:010.6f}s.vtu", t)).string(), [&](const std::string& p) { write_grid2d_vtu(p, g, ff); });
  };
  // A numerical failure: the checkpoint and flow.failed.h5 hold the last good state, history.csv
  // and flow_series.pvd what was reached; no flow.h5.
  auto failed = [&](const std::string& why) {
    checkpoint(prog);
    try {
      const cfd::TwoFluid2D last(sc.flow, prog.flow);
      const cfd::FlowField ff = cfd::twofluid_flow_field(last, cl, setup.psi, setup.mean_mass);
      write_atomically((dir / "flow.failed.h5").string(), [&](const std::string& p) { write_flow_h5(p, ff, case_text, case_effective, "failed: " + why); });
    } catch (const std::invalid_argument&) {
      // a state whose derived fields are not finite is no FlowField; the checkpoint keeps it
    }
    write_text_atomically(dir / "history.csv", history_csv(prog.history, drive, domain_volume));
    write_text_atomically(dir / "flow_series.pvd", pvd(dir / "snapshots"));
    std::fprintf(stderr, "hsgsim: numerical failure: %s\nhsgsim: the last good state (t = %.6g s) is in %s and %s\n", why.c_str(), prog.flow.time,
                 (dir / "flow.failed.h5").c_str(), (dir / "checkpoint.h5").c_str());
    return 3;
  };
  double next_snapshot = 0.0;
  if (!restart) {
    try {
      snapshot(prog.flow.time, cfd::TwoFluid2D(sc.flow, prog.flow));
    } catch (const cfd::TwoFluidFailure& f) {
      return failed(f.what());
    }
    next_snapshot = cfd::next_on_schedule(prog.flow.time, setup.snapshot_interval);
  } else if (!prog.history.empty()) {
    next_snapshot = cfd::next_on_schedule(prog.history.back().time, setup.snapshot_interval);
  }
  double next_print = prog.flow.time;
  const auto t0 = std::chrono::steady_clock::now();
  cfd::TransientHooks hooks;
  hooks.checkpoint = checkpoint;
  hooks.checkpoint_every = setup.checkpoint_every;
  hooks.stop_requested = [] { return stop_requested(); };
  hooks.on_sample = [&](const cfd::HistoryRow& r, const cfd::TwoFluid2D& solver) {
    if (r.time >= next_snapshot) snapshot(r.time, solver);
    next_snapshot = cfd::next_on_schedule(r.time, setup.snapshot_interval);
    if (!opt.quiet && r.time >= next_print) {
      std::printf("hsgsim: t = %8.4f s  dt %.2e s (%s)  torque %.5g N m  mean Theta %.3g m2/s2  bed %.4g mm  max alpha %.4f\n", r.time, r.dt,
                  r.limit.c_str(), r.torque[static_cast<std::size_t>(drive)], r.mean_theta, r.bed_height * 1e3, r.max_alpha);
      std::fflush(stdout);
      next_print = r.time + setup.control.end_time / 20.0;
    }
  };
  if (!opt.quiet) {
    std::printf("hsgsim: %s, to t = %.4g s\n", sc.what.c_str(), setup.control.end_time);
    const auto vs = sc.flow.velocity_solver;
    std::printf("hsgsim: linear solvers: pressure %s, velocity %s%s\n", sc.flow.pressure_solver == cfd::PressureSolver::multigrid ? "multigrid" : "direct",
                vs == cfd::LinearSolver::Method::pfmg ? "pfmg" : vs == cfd::LinearSolver::Method::amg ? "amg" : "ilu",
                setup.pressure_solver_auto || setup.velocity_solver_auto ? fmt::format(" (auto, for {} cells)", g.cells()).c_str() : "");
  }
  cfd::TransientEnd end;
  try {
    end = cfd::run_transient(sc.flow, prog, setup.control, hooks);
  } catch (const cfd::TwoFluidFailure& f) {
    return failed(f.what());
  }
  write_text_atomically(dir / "history.csv", history_csv(prog.history, drive, domain_volume));
  write_text_atomically(dir / "flow_series.pvd", pvd(dir / "snapshots"));
  if (end == cfd::TransientEnd::interrupted) {
    // a signal or the wall-clock limit: the checkpoint (written by run_transient) continues it
    const bool wall = stop_reason() == StopReason::wall_limit;
    if (opt.flow_out) return 130;  // a process's flow: the process says how to continue
    std::fprintf(stderr, "hsgsim: %s at t = %.6g s (step %ld); the checkpoint %s holds the state; continue with: hsgsim %s %s --out %s --restart %s%s\n",
                 stop_text().c_str(), prog.flow.time, prog.flow.step, (dir / "checkpoint.h5").c_str(), opt.command.c_str(), c.source().c_str(),
                 opt.out_dir.c_str(), opt.out_dir.c_str(), wall ? " (with a longer --max-wall, or none, and the same --set options)" : " (with the same --set options)");
    return 130;
  }
  checkpoint(prog);
  const cfd::TwoFluid2D solver(sc.flow, prog.flow);
  const bool averaged = prog.averages.duration > 0.0;
  cfd::FlowField ff;
  try {
    ff = cfd::twofluid_flow_field(solver, cl, setup.psi, setup.mean_mass, averaged ? &prog.averages : nullptr);
  } catch (const std::invalid_argument& e) {
    return failed(fmt::format("at t = {:.6g} s the final fields are not finite: {}", prog.flow.time, e.what()));
  }
  const std::string status = end == cfd::TransientEnd::steady ? fmt::format("complete: steady from t = {:.6g} s", prog.steady_time)
                                                               : "complete: end time reached, no steady state detected";
  write_atomically((dir / "flow.h5").string(), [&](const std::string& p) { write_flow_h5(p, ff, case_text, case_effective, status); });
  write_atomically((dir / "flow.vtu").string(), [&](const std::string& p) { write_grid2d_vtu(p, g, ff); });
  write_text_atomically(dir / "fields.csv", fields_csv(g, ff));
  std::vector<std::string> outs = {"flow.h5", "flow.vtu", "flow_series.pvd", "history.csv", "fields.csv", "checkpoint.h5"};
  if (scene.own) {
    write_text_atomically(dir / scene.own_file, scene.own(g, prog.flow, sc.alpha_bed));
    outs.emplace_back(scene.own_file);
  }
  if (opt.plots && run_plot("plot_maps.py", {(dir / "fields.csv").string()}, {(dir / "maps.png").string()}, opt.quiet)) outs.emplace_back("maps.png");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double tq = 0.0;
  int k = 0;
  for (const auto& h : prog.history)
    if (h.time > prog.history.back().time - setup.control.steady_window) {
      tq += h.torque[static_cast<std::size_t>(drive)];
      ++k;
    }
  if (opt.flow_out) {
    FlowOutcome& o = *opt.flow_out;
    o.field = ff;
    o.torque = k > 0 ? tq / k : 0.0;
    o.steady = end == cfd::TransientEnd::steady;
    o.time = prog.flow.time;
    o.steps = prog.flow.step;
    o.wall_s = wall_s;
    o.mean_theta = prog.history.empty() ? 0.0 : prog.history.back().mean_theta;
  }
  if (!opt.quiet) {
    const double s = wall_s;
    std::printf("hsgsim: %s at t = %.5g s after %ld steps (%.1f s wall, %.2f us/cell/step); torque %.6g N m (mean of the last %.3g s); %d thread%s a step\n",
                end == cfd::TransientEnd::steady ? "steady" : "end time, NOT steady", prog.flow.time, prog.flow.step, s,
                prog.flow.step > 0 ? 1e6 * s / (static_cast<double>(prog.flow.step) * g.cells()) : 0.0, tq / k, setup.control.steady_window,
                solver.threads(), solver.threads() == 1 ? "" : "s");
    std::printf("hsgsim: linear solves: %.0f BiCGSTAB iterations (%.2f a step), %.0f sparse-LU fallbacks\n", prog.linear_iterations,
                prog.flow.step > 0 ? prog.linear_iterations / static_cast<double>(prog.flow.step) : 0.0, prog.direct_solves);
    if (sc.wall_area > 0.0)
      std::printf("hsgsim: that is %.6g %s, comparable with the 1D steady solver (model = \"steady\")\n", tq / k / sc.wall_area,
                  sc.annular ? "N m per m of height" : "Pa of wall shear stress");
    if (averaged) std::printf("hsgsim: flow.h5 holds the time average over %.4g s\n", prog.averages.duration);
    if (const auto m = ff.attributes.find("continuum_monitor"); m != ff.attributes.end())
      std::printf("hsgsim: continuum monitor: %s\n", m->second.c_str());
    std::printf("hsgsim: outputs in %s (%s)\n", opt.out_dir.c_str(), fmt::format("{}", fmt::join(outs, ", ")).c_str());
  }
  return 0;
}

}  // namespace hsgsim::pipeline
