// Granular-flow benchmarks (Google Benchmark; run by hand: build/release/bench/bench_cfd).
//  - steady annular Couette, 200 cells: a dilute profile (mean alpha 0.3, Newton from the
//    initial guess) and the Savage-Sayed case (mean alpha 0.5, dense frictional plug,
//    continuation), and the Savage-Sayed case at 50 .. 400 cells; counters give the Newton
//    iterations, continuation steps and the torque.
//  - the transient two-fluid solver: one time step of the disc impeller at 800 rpm and of the
//    2D annular Couette cell (after 50 untimed steps from rest), each at six mesh sizes from
//    512 to 200k cells, with the direct and the multigrid pressure solver side by side;
//    counters us_per_cell_step, BiCGSTAB and pressure iterations, peak RSS per cell.
//    The step's cost at a size: --benchmark_filter='DiscImpellerStep/64/'.
#include <numbers>

#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "cfd/scenes/couette.hpp"
#include "cfd/scenes/disc_impeller.hpp"
#include "cfd/solver/struct_poisson.hpp"
#include "cfd/solver/twofluid2d.hpp"

using namespace hsgsim::cfd;

namespace {
Material beads() {
  Material m;
  m.diameter = 1.8e-3;
  m.density = 2500;
  m.restitution = 0.9;
  m.friction_angle = 28.0 * std::numbers::pi / 180.0;
  return m;
}
// cases/couette_savage_sayed.toml
CouetteSpec savage_sayed(double mean_alpha, int cells) {
  CouetteSpec s;
  s.inner_radius = 0.1;
  s.outer_radius = 0.125;
  s.speed = 60.0 * 2.0 * std::numbers::pi / 60.0;
  s.mean_alpha = mean_alpha;
  s.cells = cells;
  return s;
}
void run(benchmark::State& st, double mean_alpha, int cells) {
  ModelChoice c;
  c.temperature = "transport";
  c.friction_params.shear_floor = 0.01 * 2.0 * std::numbers::pi * 0.1 / 0.025;  // the case's default: 1 % of U/gap
  const Closures cl(beads(), c);
  const CouetteSpec s = savage_sayed(mean_alpha, cells);
  CouetteResult r;
  for (auto _ : st) {
    r = solve_couette(s, cl);
    benchmark::DoNotOptimize(r);  // the whole result: DoNotOptimize(r.torque) corrupts the double (GCC 12, "+m,r")
  }
  st.counters["newton_iterations"] = r.newton.iterations;
  st.counters["continuation_steps"] = r.continuation_steps;
  st.counters["torque_N_m_per_m"] = benchmark::Counter(r.torque);
}
void BM_CouetteAnnular200Dilute(benchmark::State& st) { run(st, 0.3, 200); }
void BM_CouetteAnnularSavageSayed(benchmark::State& st) { run(st, 0.5, static_cast<int>(st.range(0))); }
}  // namespace

BENCHMARK(BM_CouetteAnnular200Dilute)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CouetteAnnularSavageSayed)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);

namespace {
// peak resident memory of the process so far [bytes] (Linux: ru_maxrss in kB)
double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);
}

// times solver steps after kWarmSteps untimed ones (the same count at every size: a 0.1 s
// spin-up, as before, would take hours at 200k cells); argument 1 picks the pressure solver
constexpr int kWarmSteps = 50, kUntimedSteps = 2;
void time_steps(benchmark::State& st, TwoFluidSpec sp, const TwoFluidState& s0, int cells) {
  // 0 direct + ilu, 1 multigrid + ilu, 2 multigrid + amg; 3, 4: 0, 2 with the implicit solids
  // pressure; 5, 6: multigrid + pfmg, explicit and implicit
  const auto set = st.range(1);
  sp.pressure_solver = set == 1 || set == 2 || set == 4 || set >= 5 ? PressureSolver::multigrid : PressureSolver::direct;
  sp.velocity_solver = set == 2 || set == 4 ? LinearSolver::Method::amg : set >= 5 ? LinearSolver::Method::pfmg : LinearSolver::Method::ilu;
  sp.implicit_solids_pressure = set == 3 || set == 4 || set == 6;
  if (sp.pressure_solver == PressureSolver::multigrid && !StructPoisson::available()) {
    st.SkipWithError("this build has no hypre");
    return;
  }
  TwoFluidState started;
  {  // the warm-up's solver is gone before the timed one is made (one solver's memory at a time)
    TwoFluid2D warm(sp, s0);
    for (int k = 0; k < kWarmSteps; ++k) (void)warm.step(1e9);
    started = warm.state();
  }
  TwoFluid2D solver(sp, started);
  // and two untimed steps of the timed solver: its first step analyses the patterns (the
  // sparsity caches, ILU's symbolic part, the LDLT's ordering) and sets up the hypre objects,
  // a one-off that at 131k cells costs more than a step (a timed run of one step there counted it)
  for (int k = 0; k < kUntimedSteps; ++k) (void)solver.step(1e9);
  double iterations = 0.0, pressure = 0.0, alpha = 0.0, fallbacks = 0.0;
  for (auto _ : st) {
    const StepReport r = solver.step(1e9);
    iterations += r.linear_iterations;
    pressure += r.pressure_iterations;
    alpha += r.alpha_iterations;
    fallbacks += r.direct_solves;
    benchmark::DoNotOptimize(r);
  }
  st.counters["linear_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  st.counters["pressure_iterations"] = benchmark::Counter(pressure, benchmark::Counter::kAvgIterations);
  st.counters["alpha_iterations"] = benchmark::Counter(alpha, benchmark::Counter::kAvgIterations);  // the implicit solids pressure's multigrid-CG
  st.counters["direct_fallbacks"] = fallbacks;
  st.counters["us_per_cell_step"] = benchmark::Counter(static_cast<double>(st.iterations()) * cells * 1e-6,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["cells"] = cells;
  st.counters["peak_rss_B_per_cell"] = peak_rss_bytes() / cells;  // the process's peak: meaningful for the largest size run so far
}
}  // namespace

void BM_DiscImpellerStep(benchmark::State& st) {
  Material m;  // 1.3 mm glass beads
  m.friction_angle = 28.0 * std::numbers::pi / 180.0;
  ModelChoice c;
  c.temperature = "transport";
  c.friction_params.shear_floor = 0.84;
  const Closures cl(m, c);
  DiscImpellerSpec d;
  d.cells_r = static_cast<int>(st.range(0));
  d.cells_z = 2 * d.cells_r;
  d.grading = 2.0;
  d.plate.kind = WallKind::johnson_jackson;
  d.wall.kind = WallKind::johnson_jackson;
  const DiscImpellerSetup s = make_disc_impeller(d, cl, Gas{});
  time_steps(st, s.flow, s.initial, s.grid->cells());
}

void BM_Couette2DStep(benchmark::State& st) {
  const Closures cl(beads(), [] {
    ModelChoice c;
    c.temperature = "transport";
    c.friction_params.shear_floor = 0.3;
    return c;
  }());
  const int nr = static_cast<int>(st.range(0));
  const Grid2D g(Geometry2D::axisymmetric, graded_edges(0.05, 0.07, nr), graded_edges(0.0, 0.01, nr / 4));
  TwoFluidSpec sp;
  sp.grid = &g;
  sp.closures = &cl;
  sp.boundary[0].angular_speed = 120.0 * 2.0 * std::numbers::pi / 60.0;
  for (int k : {2, 3}) {
    sp.boundary[static_cast<std::size_t>(k)].solids.kind = WallKind::free_slip;
    sp.boundary[static_cast<std::size_t>(k)].gas_free_slip = true;
  }
  time_steps(st, sp, TwoFluid2D::at_rest(sp, std::vector<double>(static_cast<std::size_t>(g.cells()), 0.3), 1e-3), g.cells());
}

// six sizes from 512 to 200k cells (disc: cells_r x 2 cells_r; Couette: nr x nr/4), each with
// the solvers side by side: 0 the direct pressure and ILU(0) for the rest, 1 the multigrid
// pressure (PFMG) and ILU(0), 2 the multigrid pressure and BoomerAMG for the rest; 3 and 4 are
// 0 and 2 with the implicit solids pressure (its steps larger: a step's cost, not a run's;
// bench/time_to_steady.py times whole runs)
// (wall-clock time: a step runs on two threads where OMP_NUM_THREADS allows; the per-cell
// counter, a rate, then follows it too, not the calling thread's CPU time)
BENCHMARK(BM_DiscImpellerStep)->ArgsProduct({{16, 32, 64, 128, 256, 316}, {0, 1, 2, 3, 4, 5, 6}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Couette2DStep)->ArgsProduct({{45, 90, 180, 360, 720, 894}, {0, 1, 2, 3, 4, 5, 6}})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
