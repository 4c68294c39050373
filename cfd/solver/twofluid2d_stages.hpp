#pragma once
//! \file cfd/solver/twofluid2d_stages.hpp
//! Private to the transient two-fluid solver (cfd/solver/twofluid2d*.cpp): the index helpers
//! of the staggered grid, the work arrays reused from step to step (TwoFluidCache), the
//! context of one step (StepContext) and the stages of TwoFluid2D::advance, one file each, in
//! the order of the numbered list of twofluid2d.hpp (its table of contents).

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <memory>
#include <vector>

#include "cfd/solver/energy2d.hpp"
#include "cfd/solver/ldlt.hpp"
#include "cfd/solver/linear.hpp"
#include "cfd/solver/struct_poisson.hpp"
#include "cfd/solver/momentum2d.hpp"
#include "cfd/solver/sparsity.hpp"
#include "cfd/solver/swirl2d.hpp"
#include "cfd/solver/task_graph.hpp"
#include "cfd/solver/twofluid2d.hpp"

namespace hsgsim::cfd::detail {

struct StepContext;

// Index helpers of the staggered grid.
struct Geo {
  const Grid2D& g;
  int nx, ny, n;
  bool axi, axis;
  explicit Geo(const Grid2D& grid)
      : g(grid), nx(grid.nx()), ny(grid.ny()), n(grid.cells()), axi(grid.geometry() == Geometry2D::axisymmetric),
        axis(axi && grid.x_edges().front() == 0.0) {}
  [[nodiscard]] std::size_t ux(int i, int j) const { return static_cast<std::size_t>(j * (nx + 1) + i); }
  [[nodiscard]] std::size_t vy(int i, int j) const { return static_cast<std::size_t>(j * nx + i); }
  [[nodiscard]] std::size_t nxf() const { return static_cast<std::size_t>((nx + 1) * ny); }
  [[nodiscard]] std::size_t nyf() const { return static_cast<std::size_t>(nx * (ny + 1)); }
  [[nodiscard]] std::size_t c(int i, int j) const { return static_cast<std::size_t>(g.cell(i, j)); }
  [[nodiscard]] double xf(int i) const { return g.x_edges()[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double yf(int j) const { return g.y_edges()[static_cast<std::size_t>(j)]; }
  // control volumes of the staggered velocities (interior faces)
  [[nodiscard]] double vol_u(int i, int j) const { return g.y_area_between(g.xc(i - 1), g.xc(i)) * g.dy(j); }
  [[nodiscard]] double vol_v(int i, int j) const { return g.area_y(i, j) * (g.yc(j) - g.yc(j - 1)); }
  // Boundary face k along `side` (Side order; k = j on west/east, i on south/north): its
  // cell, the distance from the cell centre, the area and the face centre.
  struct WallFace {
    int i, j;
    double half, area, x, y;
  };
  [[nodiscard]] WallFace wall_face(int side, int k) const {
    const int i = side == 0 ? 0 : side == 1 ? nx - 1 : k, j = side == 2 ? 0 : side == 3 ? ny - 1 : k;
    switch (side) {
      case 0: return {i, j, g.xc(0) - xf(0), g.area_x(0, j), xf(0), g.yc(j)};
      case 1: return {i, j, xf(nx) - g.xc(nx - 1), g.area_x(nx, j), xf(nx), g.yc(j)};
      case 2: return {i, j, g.yc(0) - yf(0), g.area_y(i, 0), g.xc(i), yf(0)};
      default: return {i, j, yf(ny) - g.yc(ny - 1), g.area_y(i, ny), g.xc(i), yf(ny)};
    }
  }
};

// The coupling c between cells P and N of a cell system (the pressure correction, the implicit
// solids pressure): +c on both diagonals, -c off them, in this order (a SparsityCache pattern).
inline void add_link(SparsityCache& sink, int P, int N, double c) {
  sink.add(P, P, c);
  sink.add(N, N, c);
  sink.add(P, N, -c);
  sink.add(N, P, -c);
}

// A symmetric positive definite system on the cells' 5-point stencil (the pressure
// correction; the implicit solids pressure of the alpha update), solved by the spec's
// pressure_solver: the sparse LDLT (cfd::SparseLdlt: METIS' nested dissection, its symbolic
// part once a pattern) or hypre's PFMG-CG (StructPoisson, a hierarchy for every solve), whose
// solve that misses its tolerance is redone by the LDLT and counted in the report's
// direct_solves (twofluid2d_pressure.cpp). The nested dissection: on a 5-point graph of n x 2n
// cells Eigen's LDLT with it took 0.93x / 0.70x / 0.62x the time it took with Eigen's default
// (AMD) at 2k / 8k / 32k cells; the disc impeller's step 0.99x / 0.94x / 0.95x (2026-12-23).
// SparseLdlt's factorisation then took 0.72x / 0.80x / 0.89x Eigen's (2026-12-24).
struct CellSystem {
  SparseLdlt ldlt;
  std::unique_ptr<StructPoisson> mg;  // made at its first use
  // Solves pattern.matrix() x = b; x the initial guess (multigrid). Returns the multigrid's
  // iterations (0: direct); throws TwoFluidFailure (naming `what`) when the LDLT fails.
  int solve(const SparsityCache& pattern, const Eigen::VectorXd& b, Eigen::VectorXd& x, const StepContext& C, double tolerance, const char* what);
  // The direct solver's factorisation of pattern.matrix() ahead of solve() (which then uses it
  // instead of factorising), so that it can run on another thread; nothing for the multigrid,
  // whose set-up is hypre's and stays in solve() on the calling thread. The matrix must not
  // change between the two.
  void factorize(const SparsityCache& pattern, const StepContext& C, const char* what);

 private:
  bool factorized_ = false;  // factorize() ran for the next solve()
  void factorize_ldlt(const SparsityCache& pattern, const StepContext& C, const char* what);
};

// What a step reuses from the last one: the patterns and symbolic factorisations of its
// sparse systems, the linear solvers' work, and the work arrays (sized by the grid), so that
// a step allocates (almost) nothing. Filled stage by stage: the closures stage writes L .. mug,
// pprime and the wall arrays, the momentum stage ph, the energy stage prod, divu and ea.
struct TwoFluidCache {
  // the pressure Laplacian: its pattern (row-major), the same matrix column-major for the
  // LDLT (symmetric: the same arrays, so later steps copy the values only) and its symbolic
  // factorisation (once)
  SparsityCache pressure_pattern;
  CellSystem pressure;
  SparsityCache swirl, energy;
  std::array<SparsityCache, 2> momentum;  // solids, gas
  LinearSolver swirl_solver, energy_solver;
  std::array<LinearSolver, 2> momentum_solver;
  // work arrays
  TwoFluidState next;  // the state being computed (swapped with the current one)
  std::vector<LocalState> L;
  std::vector<double> K, mus, lam, ps, pprime, mug, zeros, at, Ds, Dg, coef, prod, divu;
  std::vector<double> muk, qmu;  // energy stage: c = rho_s d Theta^(3/2) M per cell, the net mu_kappa heat inflow per cell
  std::array<std::vector<double>, 4> wmu_s, wmu_g, wfrac_s;  // per wall face: swirl wall viscosities; solids mu_w / mu
  // mu(I) rheologies: the cells' swirl shear squared, (r d omega/dr)^2 and (dw/dz)^2 (the
  // face viscosities go into sp.mu_x, sp.mu_y)
  std::vector<double> qx, qy;
  SwirlProblem2D sp, gp;
  SwirlFaces fs, fg;  // the swirl's viscous faces: solids, gas
  Eigen::VectorXd b, w, w_last, rhs, pc, eb, th;  // (w_last: the swirl's x^n, the second first guess)
  struct Phase {
    MomentumProblem2D mp;
    std::vector<double> cen;  // the centrifugal force of the new swirl per cell (axisymmetric)
    Eigen::VectorXd x, x_last, b, diag;  // (x_last: x^n, the second first guess)
    MomentumSolution v;
  };
  std::array<Phase, 2> ph;  // solids, gas
  EnergyAssembly2D ea;
  // the implicit solids pressure of the alpha update (twofluid2d_alpha.cpp)
  SparsityCache ap_pattern;
  CellSystem ap_system;
  std::vector<double> ap_net, ap_slope, ap_coef, ap_flux, ap_in, ap_out;
  std::vector<double> ap_fs, ap_fg;  // this step's transport fluxes: the last step's plus (solids) and minus (gas) the correction
  Eigen::VectorXd ap_b, ap_x;
  std::vector<double> task_seconds;  // the wall time of each of stages 3-5's pieces in the last step (TaskGraph's costs)
};

// One step: the spec, the state before it (o), the state being computed (s), the work
// arrays, the report, dt and the BDF2 coefficients.
struct StepContext {
  StepContext(const TwoFluidSpec& spec, const TwoFluidState& before, TwoFluidState& after, TwoFluidCache& work, StepReport& report, double step)
      : sp(spec), G(*spec.grid), g(*spec.grid), cl(*spec.closures), mat(cl.material()), gas(spec.gas), B(spec.boundary), amax(mat.packing_limit),
        eps(spec.alpha_floor), band(spec.packing_band), rs(mat.density), rg(gas.density), nx(G.nx), ny(G.ny), n(G.n), un(static_cast<std::size_t>(n)),
        off(G.nxf()), nf(G.nxf() + G.nyf()), o(before), s(after), W(work), rep(report), dt(step),
        bdf2(spec.bdf2 && !before.prev_ws.empty() && before.dt > 0.0), om(bdf2 ? dt / before.dt : 0.0),
        a0(bdf2 ? (1.0 + 2.0 * om) / (1.0 + om) : 1.0), a1c(bdf2 ? -(1.0 + om) : -1.0), a2(bdf2 ? om * om / (1.0 + om) : 0.0),
        ex(spec.extrapolate_guess && !before.prev_ws.empty() && before.dt > 0.0 ? dt / before.dt : 0.0),
        alpha_form(cl.choice().solids_pressure_gradient == "alpha"), flux_s(&before.flux_s), flux_g(&before.flux_g) {}

  const TwoFluidSpec& sp;
  const Geo G;
  const Grid2D& g;
  const Closures& cl;
  const Material& mat;
  const Gas& gas;
  const std::array<Boundary2D, 4>& B;
  const double amax, eps, band, rs, rg;
  const int nx, ny, n;
  const std::size_t un, off, nf;  // cells, x-faces (the offset of the y-faces), all faces
  const TwoFluidState& o;         // before the step
  TwoFluidState& s;               // after it (alpha^{n+1} once stage 1 ran)
  TwoFluidCache& W;
  StepReport& rep;
  const double dt;
  // BDF2 (variable step, omega = dt / dt_prev): d/dt y = (a0 y1 + a1c y0 + a2 y_prev) / dt
  const bool bdf2;
  const double om, a0, a1c, a2;
  // the extrapolated first guesses (TwoFluidSpec::extrapolate_guess): x^n + ex (x^n - x^{n-1}),
  // ex = dt / dt_prev; 0 without (off, or no last step's fields). The solve takes it or x^n,
  // whichever has the smaller residual: near a steady state the difference of the last two
  // steps is mostly their solves' own error, which the extrapolation would carry on
  const double ex;
  [[nodiscard]] double guess(const std::vector<double>& now, const std::vector<double>& prev, std::size_t i) const {
    return ex > 0.0 ? now[i] + ex * (now[i] - prev[i]) : now[i];
  }
  const bool alpha_form;  // solids-pressure force -(dp_s/dalpha) grad alpha
  // The volume fluxes [m^3/s] that carry alpha from n to n+1 (x-faces then y-faces): the last
  // step's, and with the implicit solids pressure the limited correction added to the solids'
  // and taken from the gas' (the mixture's volume flux unchanged). The stages whose inertia is
  // conservative, (alpha^{n+1} phi^{n+1} - alpha^n phi^n) / dt (swirl, Theta), convect with
  // these, so that a uniform phi stays uniform. Set by update_alpha.
  const std::vector<double>* flux_s;
  const std::vector<double>* flux_g;
  bool two_threads = false;  // the step runs on two threads (TwoFluid2D::threads())

  // rows(j) for every row j of the cells (cfd::for_rows: the even and the odd rows, so that a
  // bed's dense rows are shared), on two threads where the step has them and the grid has at
  // least min_cells cells (a light loop's rows on two threads cost more than they save on
  // small grids: below)
  template <class Rows> void for_rows(Rows&& rows, int min_cells = 0) const { cfd::for_rows(two_threads && n >= min_cells, ny, rows); }
  // the grids from which a light loop (a few flops a cell: the pressure correction's faces,
  // Theta's production, the step limit's scan) runs on two threads: a two-thread region (a
  // TaskGraph and an OpenMP team) costs microseconds, these loops 25-35 ns a cell at 8k cells
  // (with them on two threads the disc impeller's step at 512 cells measured 1.06x the build
  // before them, with them in turn 1.02x)
  static constexpr int kLightLoopCells = 4096;

  // the side whose face this is: x on the x-edges or y on the y-edges
  [[nodiscard]] const Boundary2D& side_of(double x, double y) const {
    if (y == G.yf(0)) return B[2];
    if (y == G.yf(ny)) return B[3];
    if (x == G.xf(0)) return B[0];
    return B[1];
  }
  [[nodiscard]] double wall_w_gas(double x, double y) const {
    const Boundary2D& b = side_of(x, y);
    return G.axi ? b.angular_speed * x : b.speed;
  }
  // the solids see a torque-fitted wall at (1 - s) of its speed
  [[nodiscard]] double wall_w(double x, double y) const {
    const Boundary2D& b = side_of(x, y);
    const double f = b.solids.kind == WallKind::torque_fitted ? 1.0 - o.slip : 1.0;
    return f * (G.axi ? b.angular_speed * x : b.speed);
  }
  // the fraction mu_w / mu of the solids' wall face k on a side (0 where the side has none)
  [[nodiscard]] double wall_keep(int side, int k) const {
    const auto& v = W.wfrac_s[static_cast<std::size_t>(side)];
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(k)];
  }
  // A derivative across cells along x (y) of the cell values f(i, j): central over the two
  // neighbours; at a wall the wall's value, of which the fraction keep_* is kept (a free wall,
  // keep 0, leaves the cell's own value). The strain rates' stencil (energy stage).
  template <class F>
  [[nodiscard]] double across_x(F&& f, int i, int j, double west_wall, double east_wall, double keep_w, double keep_e) const {
    const double fc = f(i, j);
    const double xw = i > 0 ? g.xc(i - 1) : G.xf(0), xe = i + 1 < nx ? g.xc(i + 1) : G.xf(nx);
    const double vw = i > 0 ? f(i - 1, j) : fc + keep_w * (west_wall - fc);
    const double ve = i + 1 < nx ? f(i + 1, j) : fc + keep_e * (east_wall - fc);
    return (ve - vw) / (xe - xw);
  }
  template <class F>
  [[nodiscard]] double across_y(F&& f, int i, int j, double south_wall, double north_wall, double keep_s, double keep_n) const {
    const double fc = f(i, j);
    const double ys = j > 0 ? g.yc(j - 1) : G.yf(0), yn = j + 1 < ny ? g.yc(j + 1) : G.yf(ny);
    const double vs_ = j > 0 ? f(i, j - 1) : fc + keep_s * (south_wall - fc);
    const double vn = j + 1 < ny ? f(i, j + 1) : fc + keep_n * (north_wall - fc);
    return (vn - vs_) / (yn - ys);
  }
  // The swirl's derivatives in a cell as the shear rate has them: d omega/dr (axisymmetric,
  // omega = w / r; Cartesian dw/dx) and dw/dz, of the swirl ws, with the solids' walls
  struct SwirlDerivatives {
    double radial, axial;
  };
  [[nodiscard]] SwirlDerivatives swirl_derivatives(const std::vector<double>& ws, int i, int j) const {
    auto wcell = [&](int ii, int jj) { return ws[G.c(ii, jj)]; };
    const double keep_w = i == 0 ? wall_keep(0, j) : 0.0, keep_e = i == nx - 1 ? wall_keep(1, j) : 0.0;
    const double keep_s = j == 0 ? wall_keep(2, i) : 0.0, keep_n = j == ny - 1 ? wall_keep(3, i) : 0.0;
    const double wwest = wall_w(G.xf(0), g.yc(j)), weast = wall_w(G.xf(nx), g.yc(j));
    double radial;
    if (G.axi) {
      auto omega_of = [&](int ii, int jj) { return wcell(ii, jj) / g.xc(ii); };
      radial = across_x(omega_of, i, j, G.xf(0) > 0.0 ? wwest / G.xf(0) : 0.0, weast / G.xf(nx), keep_w, keep_e);
    } else {
      radial = across_x(wcell, i, j, wwest, weast, keep_w, keep_e);
    }
    return {radial, across_y(wcell, i, j, wall_w(g.xc(i), G.yf(0)), wall_w(g.xc(i), G.yf(ny)), keep_s, keep_n)};
  }
};

// One linear solve of the step, its iterations and fallback counted in the report. `blocks`:
// the system's structured blocks for method pfmg (the multigrid ones where the viscous
// coupling is strong); none (or an empty block) makes pfmg an ilu solve. `other`: a second
// first guess (LinearSolver::solve takes the one with the smaller residual).
inline bool solve_system(LinearSolver& ls, const RowMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, StepReport& rep,
                         LinearSolver::Method method, const std::vector<GridBlock>& blocks = {}, const Eigen::VectorXd* other = nullptr) {
  if (method == LinearSolver::Method::pfmg) {
    const bool usable = !blocks.empty() && std::all_of(blocks.begin(), blocks.end(), [](const GridBlock& k) { return k.nx > 0 && k.ny > 0; });
    if (usable) ls.blocks.assign(blocks.begin(), blocks.end());
    else method = LinearSolver::Method::ilu;
  }
  ls.method = method;
  const bool ok = ls.solve(A, b, x, other);
  rep.linear_iterations += ls.iterations();
  if (ls.used_direct()) ++rep.direct_solves;
  if (ls.used_fallback()) ++rep.amg_fallbacks;
  return ok;
}

// The stages of one step, in order (twofluid2d.hpp's numbered list).
void update_alpha(StepContext& C);         // 1. twofluid2d_alpha.cpp
void evaluate_closures(StepContext& C);    // 2. twofluid2d_closures.cpp (and the wall viscosities per face)
void solve_swirl(StepContext& C);          // 3. twofluid2d_swirl.cpp (and the torques, the torque-fitted slip)
// 4. twofluid2d_momentum.cpp, in parts: prepare_momentum, then assemble_momentum_phase for
// the solids (0) and the gas (1), which may run beside solve_swirl (they read none of its
// results), then solve_momentum_phase for each (the centrifugal force of the new swirl added),
// which may run beside each other; each phase writes only its own TwoFluidCache::ph, momentum
// and momentum_solver, and solve_momentum_phase counts its solve in `rep` (a report of its own
// when side by side, summed after)
void prepare_momentum(StepContext& C);
void assemble_momentum_phase(StepContext& C, int k);
void solve_momentum_phase(StepContext& C, int k, StepReport& rep);
// 5. twofluid2d_pressure.cpp, in parts: prepare_pressure (the faces' responses D_s, D_g, the
// matrix and, direct, its LDLT factorisation) needs the momentum systems' diagonals and
// alpha^{n+1} only, so it may run beside the swirl's and the momentum solves (it writes only
// the pressure arrays: at, Ds, Dg, coef, pressure_pattern, pressure); then correct_pressure
// (the predicted fluxes' imbalance, the solve, the corrected velocities and fluxes)
void prepare_pressure(StepContext& C);
void correct_pressure(StepContext& C);
void solve_energy_stage(StepContext& C);   // 6. twofluid2d_energy.cpp (strain rates, then Theta)
void check_and_report(StepContext& C);     // 7. twofluid2d_checks.cpp

}  // namespace hsgsim::cfd::detail
