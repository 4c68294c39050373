#include "cfd/solver/twofluid2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cfd/solver/amg.hpp"
#include "cfd/solver/struct_poisson.hpp"
#include "cfd/solver/task_graph.hpp"
#include "cfd/solver/twofluid2d_stages.hpp"

namespace hsgsim::cfd {

namespace {

constexpr std::array<const char*, 4> kSide{"west", "east", "south", "north"};
using detail::Geo;

}  // namespace

void TwoFluidSpec::validate() const {
  if (!grid || !closures) throw std::invalid_argument("two-fluid solver: grid and closures are required");
  auto range = [](const char* what, double v, double lo, double hi) {
    if (!(v > lo && v <= hi) || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("two-fluid solver: {} = {}; allowed: {} < value <= {}", what, v, lo, hi));
  };
  range("cfl", cfl, 0.0, 0.5);
  range("acoustic_cfl", acoustic_cfl, 0.0, 1.0);
  range("kinetic_acoustic_cfl", kinetic_acoustic_cfl, 0.0, 1.0);
  range("dt_max", dt_max, 0.0, 1e3);
  range("dt_initial", dt_initial, 0.0, dt_max);
  range("dt_min", dt_min, 0.0, dt_initial);
  range("dt_growth", dt_growth, 1.0 - 1e-15, 10.0);
  range("alpha_floor", alpha_floor, 0.0, 1e-2);
  range("packing_band", packing_band, 0.0, 0.1);
  range("pressure_tolerance", pressure_tolerance, 0.0, 1e-3);
  range("linear_tolerance", linear_tolerance, 1e-14, 1e-3);
  if (threads < 0) throw std::invalid_argument(fmt::format("two-fluid solver: threads = {}; allowed: 0 (OpenMP's default) or more", threads));
  if (velocity_solver == LinearSolver::Method::amg && !AmgSolver::available())
    throw std::invalid_argument("two-fluid solver: the algebraic multigrid needs hypre (libhypre-dev) at build time; this build has none; allowed: ilu");
  if (velocity_solver == LinearSolver::Method::pfmg && !StructBlockPreconditioner::available())
    throw std::invalid_argument("two-fluid solver: the pfmg velocity solver needs hypre (libhypre-dev) at build time; this build has none; allowed: ilu");
  if (pressure_solver == PressureSolver::multigrid && !StructPoisson::available())
    throw std::invalid_argument("two-fluid solver: the multigrid pressure solver needs hypre (libhypre-dev) at build time; this build has none; allowed: direct");
  if (!(gravity >= 0.0) || !std::isfinite(gravity))
    throw std::invalid_argument(fmt::format("two-fluid solver: gravity = {} m/s2; allowed: >= 0 (along -y)", gravity));
  if (!(gas.density > 0.0) || !(gas.viscosity > 0.0))
    throw std::invalid_argument(fmt::format("two-fluid solver: gas density {} kg/m3, viscosity {} Pa s; allowed: > 0", gas.density, gas.viscosity));
  const Geo G(*grid);
  for (int s = 0; s < 4; ++s) {
    const Boundary2D& b = boundary[static_cast<std::size_t>(s)];
    const bool on_axis = s == 0 && G.axis;
    if (on_axis != (b.kind == BoundaryKind::axis))
      throw std::invalid_argument(fmt::format("two-fluid solver: the {} side {} the axis r = 0; its kind must {}be axis", kSide[static_cast<std::size_t>(s)],
                                              on_axis ? "is" : "is not", on_axis ? "" : "not "));
    if (b.kind == BoundaryKind::wall && b.solids.kind == WallKind::torque_fitted) {
      if (b.angular_speed == 0.0 && b.speed == 0.0)
        throw std::invalid_argument(fmt::format("two-fluid solver: the {} wall is torque-fitted but does not move; allowed on a moving wall only",
                                                kSide[static_cast<std::size_t>(s)]));
      if (!(b.solids.measured_torque != 0.0) || !std::isfinite(b.solids.measured_torque))
        throw std::invalid_argument(fmt::format("two-fluid solver: the torque-fitted {} wall needs a measured torque (nonzero, N m); got {}",
                                                kSide[static_cast<std::size_t>(s)], b.solids.measured_torque));
    }
    if (b.kind == BoundaryKind::open && s != 3)
      throw std::invalid_argument(fmt::format("two-fluid solver: the {} side is open; only the north side (the top) may be open", kSide[static_cast<std::size_t>(s)]));
  }
  if (grid->nx() < 2 || grid->ny() < 2) throw std::invalid_argument("two-fluid solver: the grid needs at least 2 x 2 cells");
  int fitted = 0;
  for (const auto& b : boundary) fitted += b.kind == BoundaryKind::wall && b.solids.kind == WallKind::torque_fitted;
  if (fitted > 1) throw std::invalid_argument("two-fluid solver: more than one torque-fitted wall; allowed: one");
  if (!(slip_response > 0.0) || !std::isfinite(slip_response))
    throw std::invalid_argument(fmt::format("two-fluid solver: slip_response = {} s; allowed: > 0", slip_response));
}

TwoFluidState TwoFluid2D::at_rest(const TwoFluidSpec& spec, std::vector<double> alpha, double theta) {
  const Geo G(*spec.grid);
  TwoFluidState s;
  s.alpha = std::move(alpha);
  const auto n = static_cast<std::size_t>(G.n);
  s.theta.assign(n, theta);
  s.ws.assign(n, 0.0);
  s.wg.assign(n, 0.0);
  s.shear.assign(n, 0.0);
  s.p.resize(n);
  const double top = G.yf(G.ny);
  for (int j = 0; j < G.ny; ++j)
    for (int i = 0; i < G.nx; ++i) s.p[G.c(i, j)] = spec.gas.density * spec.gravity * (top - spec.grid->yc(j));
  s.us.assign(G.nxf(), 0.0);
  s.ug.assign(G.nxf(), 0.0);
  s.vs.assign(G.nyf(), 0.0);
  s.vg.assign(G.nyf(), 0.0);
  s.flux_s.assign(G.nxf() + G.nyf(), 0.0);
  s.flux_g.assign(G.nxf() + G.nyf(), 0.0);
  return s;
}


TwoFluid2D::~TwoFluid2D() = default;
TwoFluid2D::TwoFluid2D(TwoFluid2D&&) noexcept = default;
TwoFluid2D& TwoFluid2D::operator=(TwoFluid2D&&) noexcept = default;
TwoFluid2D::TwoFluid2D(const TwoFluid2D& o) : spec_(o.spec_), s_(o.s_), last_(o.last_), cache_(std::make_unique<detail::TwoFluidCache>()) {}
TwoFluid2D& TwoFluid2D::operator=(const TwoFluid2D& o) {
  if (this != &o) {
    spec_ = o.spec_;
    s_ = o.s_;
    last_ = o.last_;
    cache_ = std::make_unique<detail::TwoFluidCache>();
  }
  return *this;
}

TwoFluid2D::TwoFluid2D(const TwoFluidSpec& spec, TwoFluidState initial)
    : spec_(spec), s_(std::move(initial)), cache_(std::make_unique<detail::TwoFluidCache>()) {
  spec_.validate();
  const Geo G(*spec_.grid);
  const auto n = static_cast<std::size_t>(G.n);
  auto size = [](const char* what, std::size_t have, std::size_t want) {
    if (have != want) throw std::invalid_argument(fmt::format("two-fluid state: {} has {} values, the grid needs {}", what, have, want));
  };
  size("alpha", s_.alpha.size(), n);
  size("theta", s_.theta.size(), n);
  size("ws", s_.ws.size(), n);
  size("wg", s_.wg.size(), n);
  size("p", s_.p.size(), n);
  size("shear", s_.shear.size(), n);
  size("us", s_.us.size(), G.nxf());
  size("ug", s_.ug.size(), G.nxf());
  size("vs", s_.vs.size(), G.nyf());
  size("vg", s_.vg.size(), G.nyf());
  size("flux_s", s_.flux_s.size(), G.nxf() + G.nyf());
  size("flux_g", s_.flux_g.size(), G.nxf() + G.nyf());
  if (!s_.prev_ws.empty()) {
    size("prev_alpha", s_.prev_alpha.size(), n);
    size("prev_ws", s_.prev_ws.size(), n);
    size("prev_wg", s_.prev_wg.size(), n);
    size("prev_us", s_.prev_us.size(), G.nxf());
    size("prev_ug", s_.prev_ug.size(), G.nxf());
    size("prev_vs", s_.prev_vs.size(), G.nyf());
    size("prev_vg", s_.prev_vg.size(), G.nyf());
  }
  const double amax = spec_.closures->material().packing_limit;
  for (std::size_t c = 0; c < n; ++c) {
    if (!(s_.alpha[c] >= 0.0 && s_.alpha[c] < amax))
      throw std::invalid_argument(fmt::format("two-fluid state: alpha_s = {} in cell {}; allowed: 0 <= alpha_s < alpha_max = {}", s_.alpha[c], c, amax));
    if (!(s_.theta[c] > 0.0) || !std::isfinite(s_.theta[c]))
      throw std::invalid_argument(fmt::format("two-fluid state: Theta = {} m2/s2 in cell {}; allowed: > 0", s_.theta[c], c));
  }
  last_.time = s_.time;
  double vs = 0.0, vol = 0.0;
  for (int j = 0; j < G.ny; ++j)
    for (int i = 0; i < G.nx; ++i) {
      vs += s_.alpha[G.c(i, j)] * spec_.grid->volume(i, j);
      vol += spec_.grid->volume(i, j);
    }
  last_.solids_volume = vs;
  last_.mean_alpha = vs / vol;
}

double TwoFluid2D::choose_step(double t_stop, std::string& limit, int& cell) const {
  const Geo G(*spec_.grid);
  const Closures& cl = *spec_.closures;
  const Material& m = cl.material();
  const double amax = m.packing_limit;
  double dt = spec_.dt_max;
  limit = "dt_max";
  cell = -1;
  if (s_.dt > 0.0) {
    if (spec_.dt_growth * s_.dt < dt) {
      dt = spec_.dt_growth * s_.dt;
      limit = "growth";
    }
  } else if (spec_.dt_initial < dt) {
    dt = spec_.dt_initial;
    limit = "dt_initial";
  }
  // each row's smallest limit below dt (the first in the scan order: strictly smaller wins),
  // the rows on two threads; then the rows in order, so that the answer is the scan's
  struct Limit {
    double dt;
    const char* why = nullptr;  // none below dt
    int cell = -1;
  };
  std::vector<Limit> rows(static_cast<std::size_t>(G.ny), Limit{dt});
  const std::size_t off = G.nxf();
  for_rows(threads() > 1 && G.n >= detail::StepContext::kLightLoopCells, G.ny, [&](int j) {
    Limit row = rows[static_cast<std::size_t>(j)];  // (stored at the row's end: no false sharing)
    int here = -1;  // the cell being looked at
    auto take = [&](double v, const char* why) {
      if (v < row.dt) row = Limit{v, why, here};
    };
    for (int i = 0; i < G.nx; ++i) {
      const std::size_t c = G.c(i, j);
      here = static_cast<int>(c);
      const double V = spec_.grid->volume(i, j);
      // outgoing velocity fluxes u A of each phase, and the solids volume fluxes
      double out_s = 0.0, out_g = 0.0, outF = 0.0, net = 0.0;
      auto face = [&](double u, double area, double F, double sign) {
        out_s += std::max(sign * u, 0.0) * area;
        outF += std::max(sign * F, 0.0);
        net += sign * F;
      };
      face(s_.us[G.ux(i + 1, j)], spec_.grid->area_x(i + 1, j), s_.flux_s[G.ux(i + 1, j)], 1.0);
      face(s_.us[G.ux(i, j)], spec_.grid->area_x(i, j), s_.flux_s[G.ux(i, j)], -1.0);
      face(s_.vs[G.vy(i, j + 1)], spec_.grid->area_y(i, j + 1), s_.flux_s[off + G.vy(i, j + 1)], 1.0);
      face(s_.vs[G.vy(i, j)], spec_.grid->area_y(i, j), s_.flux_s[off + G.vy(i, j)], -1.0);
      out_g += std::max(s_.ug[G.ux(i + 1, j)], 0.0) * spec_.grid->area_x(i + 1, j) + std::max(-s_.ug[G.ux(i, j)], 0.0) * spec_.grid->area_x(i, j);
      out_g += std::max(s_.vg[G.vy(i, j + 1)], 0.0) * spec_.grid->area_y(i, j + 1) + std::max(-s_.vg[G.vy(i, j)], 0.0) * spec_.grid->area_y(i, j);
      if (out_s > 0.0) take(spec_.cfl * V / out_s, "cfl");
      if (out_g > 0.0) take(2.0 * spec_.cfl * V / out_g, "cfl_gas");
      const double a = s_.alpha[c];
      if (net < 0.0) take(0.9 * (amax - a) * V / -net, "packing");
      if (outF > 0.0) take(0.9 * a * V / outF, "positivity");
      // the solids-pressure wave speed; with the implicit solids pressure only that of the
      // kinetic part (Theta's share, lagged a step), not the frictional pressure's
      const double h = std::min(spec_.grid->dx(i), spec_.grid->dy(j));
      if (spec_.implicit_solids_pressure) {
        // the wave of the kinetic pressure, damped by the viscosity (implicit): stable for
        // dt <= tau + sqrt(tau^2 + (2 h / (pi c))^2), tau = nu / c^2 (the grid-scale wave,
        // k = pi / h, of alpha_t = -alpha u_x, u_t = -(c^2 / alpha) alpha_x + nu u_xx with the
        // pressure lagged and the viscosity implicit); nu = (4/3 mu_kt + lambda) / (rho_s alpha)
        const Closures::KineticWave kw = cl.kinetic_wave(a + spec_.alpha_floor, s_.theta[c]);
        const double c2 = std::max(kw.slope, 0.0) / m.density;
        if (c2 > 0.0) {
          const double tau = kw.viscosity / (m.density * (a + spec_.alpha_floor)) / c2, wave = 2.0 * h / (std::numbers::pi * std::sqrt(c2));
          take(spec_.kinetic_acoustic_cfl * (tau + std::sqrt(tau * tau + wave * wave)), "acoustic_kinetic");
        }
      } else {
        const double c2 = std::max(cl.pressure_slope(a + spec_.alpha_floor, s_.theta[c]), 0.0) / m.density;
        if (c2 > 0.0) take(spec_.acoustic_cfl * h / std::sqrt(c2), "acoustic");
      }
    }
    rows[static_cast<std::size_t>(j)] = row;
  });
  for (const Limit& row : rows)
    if (row.why && row.dt < dt) {
      dt = row.dt;
      limit = row.why;
      cell = row.cell;
    }
  if (t_stop - s_.time < dt) {
    dt = t_stop - s_.time;
    limit = "end";
    cell = -1;
  }
  return dt;
}

int TwoFluid2D::threads() const {
#ifdef _OPENMP
  return std::min({spec_.threads > 0 ? spec_.threads : omp_get_max_threads(), omp_get_thread_limit(), 2});
#else
  return 1;
#endif
}

// One step: the stages of twofluid2d.hpp's numbered list, one file each (twofluid2d_stages.hpp);
// stages 3 to 5's pieces as a task graph on two threads where there are two
// (TwoFluidSpec::threads): the swirl's solve, each phase's momentum assembly, then each phase's
// solve (it needs the swirl) and the pressure matrix (it needs both assemblies' diagonals);
// which thread takes which piece follows the pieces' times in the last step (at 2k cells the
// assemblies first, at 8k the swirl and the solids' solve: the longest chains first).
void TwoFluid2D::advance(double dt, TwoFluidState& nx_state, StepReport& rep) const {
  nx_state = s_;
  detail::StepContext C(spec_, s_, nx_state, *cache_, rep, dt);
  C.two_threads = threads() > 1;
  for (LinearSolver* ls : {&cache_->swirl_solver, &cache_->energy_solver, &cache_->momentum_solver[0], &cache_->momentum_solver[1]})
    ls->tolerance = spec_.linear_tolerance;
  detail::update_alpha(C);       // 1.
  detail::evaluate_closures(C);  // 2.
  detail::prepare_momentum(C);
  // hypre (the calling thread's only): the swirl's and the solids' systems with pfmg or amg,
  // the gas' with amg
  const bool hypre = spec_.velocity_solver != LinearSolver::Method::ilu, hypre_gas = spec_.velocity_solver == LinearSolver::Method::amg;
  StepReport gas;  // the gas' solve counted apart, then summed
  TaskGraph tasks;
  const int swirl = tasks.add([&] { detail::solve_swirl(C); }, {}, hypre);  // 3.
  const int solids = tasks.add([&] { detail::assemble_momentum_phase(C, 0); });
  const int gas_phase = tasks.add([&] { detail::assemble_momentum_phase(C, 1); });
  tasks.add([&] { detail::prepare_pressure(C); }, {solids, gas_phase});
  tasks.add([&] { detail::solve_momentum_phase(C, 0, rep); }, {swirl, solids}, hypre);  // 4.
  tasks.add([&] { detail::solve_momentum_phase(C, 1, gas); }, {swirl, gas_phase}, hypre_gas);
  tasks.run(C.two_threads, cache_->task_seconds);  // who takes what: by the last step's times
  cache_->task_seconds = tasks.seconds();
  rep.linear_iterations += gas.linear_iterations;
  rep.direct_solves += gas.direct_solves;
  rep.amg_fallbacks += gas.amg_fallbacks;
  detail::correct_pressure(C);    // 5.
  detail::solve_energy_stage(C);  // 6.
  detail::check_and_report(C);    // 7.
}

StepReport TwoFluid2D::step(double t_stop) {
  if (!(t_stop > s_.time)) throw std::invalid_argument(fmt::format("two-fluid solver: stop time {} s is not after the current time {} s", t_stop, s_.time));
  std::string limit;
  int cell = -1;
  const double dt = choose_step(t_stop, limit, cell);
  if (!(dt >= spec_.dt_min) && !(limit == "end" && dt > 0.0)) {
    std::string where;
    if (cell >= 0) {
      const Grid2D& g = *spec_.grid;
      const int i = cell % g.nx(), j = cell / g.nx();
      const auto c = static_cast<std::size_t>(cell);
      where = fmt::format(" in cell {} (i {}, j {}; x {:.4g} m, y {:.4g} m) with alpha_s = {:.6g}, Theta = {:.4g} m2/s2", cell, i, j, g.xc(i), g.yc(j),
                          s_.alpha[c], s_.theta[c]);
    }
    throw TwoFluidFailure(fmt::format("time step {:.3g} s below dt_min {:.3g} s at t = {:.6g} s, limited by the {} limit{}", dt, spec_.dt_min, s_.time,
                                      limit, where));
  }
  StepReport rep;
  advance(dt, cache_->next, rep);
  rep.limit = limit;
  std::swap(s_, cache_->next);
  last_ = rep;
  return rep;
}

std::vector<double> TwoFluid2D::in_flow_field_order(const Grid2D& g, const std::vector<double>& faces) {
  const Geo G(g);
  if (faces.size() != G.nxf() + G.nyf())
    throw std::invalid_argument(fmt::format("two-fluid solver: {} face values for {} faces", faces.size(), G.nxf() + G.nyf()));
  std::vector<double> phi;
  for (int j = 0; j < G.ny; ++j)
    for (int i = 0; i <= G.nx; ++i)
      if (!(i == 0 && G.axis)) phi.push_back(faces[G.ux(i, j)]);
  for (int j = 0; j <= G.ny; ++j)
    for (int i = 0; i < G.nx; ++i) phi.push_back(faces[G.nxf() + G.vy(i, j)]);
  return phi;
}

}  // namespace hsgsim::cfd
