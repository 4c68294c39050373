// The multigrid pressure solver (hypre Struct PFMG + CG): the same solution as the sparse LDLT
// on a 5-point system with coefficient jumps of 1e4 (the dense bed against the freeboard), a
// pinned cell like the closed domain's, an iteration count independent of the grid, bad
// patterns refused; and the two-fluid solver with it keeping the solids volume to round-off
// and giving the direct solver's flow. The algebraic multigrid of the other systems
// (BoomerAMG + BiCGSTAB) likewise, and the structured-block PFMG preconditioner; a step's two
// threads give the answers of one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "beads.hpp"
#include "coarse_disc.hpp"
#include "cfd/scenes/disc_impeller.hpp"
#include "cfd/solver/amg.hpp"
#include "cfd/solver/linear.hpp"
#include "cfd/solver/momentum2d.hpp"
#include "cfd/solver/struct_mg.hpp"
#include "cfd/solver/struct_poisson.hpp"
#include "cfd/solver/twofluid2d.hpp"

using namespace hsgsim::cfd;

// LeakSanitizer's hook: no leak check at exit for this binary. hypre starts MPI, and Open MPI
// keeps allocations past MPI_Finalize (in plugins it has unloaded by then, so they cannot be
// suppressed by name); the leak check of hsgsim's own code is the other unit tests'.
extern "C" int __lsan_is_turned_off() { return 1; }

namespace {
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// the pressure correction's pattern: face coefficients c between neighbours (a bed of high
// coefficients below, 1e4 times lower above... like D_s against D_g), cell 0 pinned
RowMatrix laplacian(int nx, int ny) {
  std::vector<Eigen::Triplet<double>> t;
  auto coef = [&](int i, int j) { return (j < ny / 2 ? 1e-4 : 1.0) * (1.0 + 0.5 * std::sin(0.7 * i + 1.3 * j)); };
  auto link = [&](int p, int q, double c) {
    t.emplace_back(p, p, c);
    t.emplace_back(q, q, c);
    t.emplace_back(p, q, -c);
    t.emplace_back(q, p, -c);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = i + nx * j;
      if (i + 1 < nx) link(c, c + 1, 4.0 * coef(i, j));  // stretched cells: a stronger x coupling
      if (j + 1 < ny) link(c, c + nx, coef(i, j));
    }
  t.emplace_back(0, 0, 1.0);
  RowMatrix A(nx * ny, nx * ny);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}
}  // namespace

TEST(StructPoisson, SolvesAsTheDirectSolverWithGridIndependentIterations) {
  if (!StructPoisson::available()) GTEST_SKIP() << "no hypre in this build";
  std::vector<int> its;
  for (int k : {1, 2, 4}) {
    const int nx = 12 * k, ny = 20 * k;
    const RowMatrix A = laplacian(nx, ny);
    Eigen::VectorXd b(nx * ny);
    for (int c = 0; c < nx * ny; ++c) b(c) = std::cos(0.37 * c);
    const Eigen::SparseMatrix<double> Ac = A;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Ac);
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    const Eigen::VectorXd x_direct = ldlt.solve(b);
    StructPoisson mg(nx, ny);
    mg.tolerance = 1e-12;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nx * ny);
    ASSERT_TRUE(mg.solve(A, b, x)) << "residual " << mg.residual();
    EXPECT_LE((A * x - b).norm() / b.norm(), 1e-10);  // the true residual: CG's recursive one drifts from it by round-off (condition ~1e8)
    EXPECT_LE((x - x_direct).norm() / x_direct.norm(), 1e-6);  // the system's condition (~1e8 with the jump) times the residual
    its.push_back(mg.iterations());
    // a second solve with other values on the same solver (every time step's)
    const RowMatrix A2 = 2.0 * A;
    Eigen::VectorXd x2 = Eigen::VectorXd::Zero(nx * ny);
    ASSERT_TRUE(mg.solve(A2, b, x2));
    EXPECT_LE((x2 - 0.5 * x_direct).norm() / x_direct.norm(), 1e-6);
    EXPECT_EQ(mg.setups(), 1);  // the first hierarchy preconditions the scaled matrix as well
  }
  std::printf("StructPoisson: iterations %d, %d, %d at 240, 960, 3840 cells\n", its[0], its[1], its[2]);
  // multigrid: the iterations do not grow with the grid (16x the cells: at most a few more)
  EXPECT_LE(its.back(), its.front() + 6) << its.front() << " -> " << its.back();
  EXPECT_LE(its.back(), 40);
}

TEST(StructPoisson, RefusesWhatIsNotItsStencil) {
  if (!StructPoisson::available()) GTEST_SKIP() << "no hypre in this build";
  StructPoisson mg(4, 3);
  RowMatrix A = laplacian(4, 3);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(12), x = Eigen::VectorXd::Zero(12);
  RowMatrix wrap(12, 12);  // cell 3 (east end of row 0) to cell 4 (west end of row 1): not a neighbour
  std::vector<Eigen::Triplet<double>> t = {{3, 3, 1.0}, {4, 4, 1.0}, {3, 4, -0.5}, {4, 3, -0.5}};
  for (int c = 0; c < 12; ++c)
    if (c != 3 && c != 4) t.emplace_back(c, c, 1.0);
  wrap.setFromTriplets(t.begin(), t.end());
  EXPECT_THROW((void)mg.solve(wrap, b, x), std::invalid_argument);
  EXPECT_THROW((void)mg.solve(laplacian(5, 3), Eigen::VectorXd::Ones(15).eval(), x), std::invalid_argument);
  EXPECT_THROW(StructPoisson(0, 3), std::invalid_argument);
  EXPECT_TRUE(mg.solve(A, b, x));
}

// The closed box of settling beads (test_twofluid2d.cpp) with the multigrid pressure solver:
// the solids volume to round-off, and the direct solver's fields to the pressure tolerance's
// effect
TEST(StructPoisson, TwoFluidFlowEqualsTheDirectSolversFlow) {
  if (!StructPoisson::available()) GTEST_SKIP() << "no hypre in this build";
  const Closures cl = test::glass_beads();
  const Grid2D g(Geometry2D::cartesian, graded_edges(0.0, 0.02, 8), graded_edges(0.0, 0.04, 16), 0.01);
  TwoFluidSpec sp;
  sp.grid = &g;
  sp.closures = &cl;
  std::vector<double> a(static_cast<std::size_t>(g.cells()), 0.0);
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i)
      if (g.yc(j) > 0.01 && g.yc(j) < 0.03) a[static_cast<std::size_t>(g.cell(i, j))] = i < 4 ? 0.55 : 0.45;
  TwoFluid2D direct(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
  sp.pressure_solver = PressureSolver::multigrid;
  sp.pressure_tolerance = 1e-12;
  TwoFluid2D mg(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
  const double V0 = mg.last().solids_volume;
  double worst = 0.0;
  int its = 0, fallbacks = 0;
  for (int k = 0; k < 300; ++k) {
    (void)direct.step(1.0);
    const StepReport r = mg.step(1.0);
    worst = std::max(worst, std::abs(r.solids_volume / V0 - 1));
    its = std::max(its, r.pressure_iterations);
    fallbacks += r.direct_solves;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(its, 0);
  EXPECT_EQ(fallbacks, 0);
  EXPECT_EQ(mg.state().time, direct.state().time);  // the same steps
  double da = 0.0, dv = 0.0, vmax = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) da = std::max(da, std::abs(mg.state().alpha[c] - direct.state().alpha[c]));
  for (std::size_t f = 0; f < mg.state().vs.size(); ++f) {
    dv = std::max(dv, std::abs(mg.state().vs[f] - direct.state().vs[f]));
    vmax = std::max(vmax, std::abs(direct.state().vs[f]));
  }
  EXPECT_LT(da, 1e-8);
  EXPECT_LT(dv, 1e-7 * vmax);
}

// The algebraic multigrid of the velocity and energy systems (cfd/solver/amg.hpp): a
// nonsymmetric convection-diffusion system with an inertia term (the swirl's form: upwind
// convection, a viscosity jumping 1e3 between bed and freeboard, rho/dt on the diagonal) solved
// to the tolerance, the same solution as the sparse LU, and BiCGSTAB's iterations flat with the
// mesh where ILU(0)'s grow; a kept hierarchy preconditions the next (changed) system.
namespace {
RowMatrix convection_diffusion(int nx, int ny, double scale) {
  std::vector<Eigen::Triplet<double>> t;
  const double h = 1.0 / nx, inertia = 1e-2 / (h * h) * h;  // dt ~ h: the inertia falls behind the viscous part as h -> 0
  auto mu = [&](int i, int j) { return (j < ny / 2 ? 1e3 : 1.0) * (1.0 + 0.3 * std::sin(0.9 * i + 0.4 * j)) * scale; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = i + nx * j;
      double diag = inertia * mu(i, j) * 1e-3 + 1.0;
      auto link = [&](int q, double k, double conv_out) {  // diffusion k, upwind outflow
        t.emplace_back(c, q, -k);
        diag += k + conv_out;
      };
      const double u = 0.5 / h;  // convection to +x: the west neighbour feeds
      if (i > 0) {
        link(c - 1, 2.0 * mu(i, j) * mu(i - 1, j) / (mu(i, j) + mu(i - 1, j)), 0.0);
        t.emplace_back(c, c - 1, -u);
      }
      if (i + 1 < nx) link(c + 1, 2.0 * mu(i, j) * mu(i + 1, j) / (mu(i, j) + mu(i + 1, j)), u);
      if (j > 0) link(c - nx, 2.0 * mu(i, j) * mu(i, j - 1) / (mu(i, j) + mu(i, j - 1)), 0.0);
      if (j + 1 < ny) link(c + nx, 2.0 * mu(i, j) * mu(i, j + 1) / (mu(i, j) + mu(i, j + 1)), 0.0);
      if (i == 0) diag += 2.0 * mu(i, j);  // a wall
      t.emplace_back(c, c, diag);
    }
  RowMatrix A(nx * ny, nx * ny);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}
}  // namespace

namespace {
// the sparse LU's solution of A x = b, the reference of the iterative solves (empty when the
// LU fails)
Eigen::VectorXd lu_solution(const RowMatrix& A, const Eigen::VectorXd& b) {
  const Eigen::SparseMatrix<double> Ac = A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Ac);
  if (lu.info() != Eigen::Success) return {};
  return lu.solve(b);
}
// ILU(0)-BiCGSTAB's iterations to 1e-10 from zero (-1 when it failed or the LU took over)
int ilu_iterations(const RowMatrix& A, const Eigen::VectorXd& b) {
  LinearSolver ilu;
  ilu.tolerance = 1e-10;
  ilu.max_iterations = 2000;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(A.rows());
  return ilu.solve(A, b, y) && !ilu.used_direct() ? ilu.iterations() : -1;
}
}  // namespace

TEST(AmgSolver, SolvesTheNonsymmetricSystemsWithIterationsFlatInTheMesh) {
  if (!AmgSolver::available()) GTEST_SKIP() << "no hypre in this build";
  std::vector<int> amg_its, ilu_its;
  for (int k : {1, 2, 4}) {
    const int nx = 16 * k, ny = 32 * k, n = nx * ny;
    const RowMatrix A = convection_diffusion(nx, ny, 1.0);
    Eigen::VectorXd b(n);
    for (int c = 0; c < n; ++c) b(c) = std::cos(0.37 * c) + 1.0;
    const Eigen::VectorXd x_direct = lu_solution(A, b);
    ASSERT_EQ(x_direct.size(), n);  // the LU succeeded
    AmgSolver amg(n);
    amg.tolerance = 1e-10;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    ASSERT_TRUE(amg.solve(A, b, x)) << "residual " << amg.residual();
    EXPECT_LE((A * x - b).norm() / b.norm(), 1e-9);
    EXPECT_LE((x - x_direct).norm() / x_direct.norm(), 1e-7);
    amg_its.push_back(amg.iterations());
    const int its = ilu_iterations(A, b);
    ASSERT_GE(its, 0);  // ILU-BiCGSTAB's own count, not the LU's
    ilu_its.push_back(its);
    // the next step's system (values changed by 1 %): solved with the kept hierarchy
    const RowMatrix A2 = convection_diffusion(nx, ny, 1.01);
    Eigen::VectorXd x2 = x;
    ASSERT_TRUE(amg.solve(A2, b, x2));
    EXPECT_LE((A2 * x2 - b).norm() / b.norm(), 1e-9);
    EXPECT_EQ(amg.setups(), 1);
  }
  std::printf("AmgSolver: BiCGSTAB + BoomerAMG %d, %d, %d iterations; + ILU(0) %d, %d, %d at 512, 2048, 8192 cells\n", amg_its[0], amg_its[1],
              amg_its[2], ilu_its[0], ilu_its[1], ilu_its[2]);
  EXPECT_LE(amg_its.back(), amg_its.front() + 3);
  EXPECT_GT(ilu_its.back(), 2 * ilu_its.front());  // what AMG is for
}

namespace {
// The closed box of settling beads with a rotating inner wall (the swirl system has work to
// do), run with the default ILU solvers and, beside it, with `method` for the velocity and
// energy systems: the solids volume's drift and the fallbacks of the latter, and the largest
// differences between the two (swirl and Theta relative to their largest values).
// `rows`: the grid's rows (16; 2 is the thinnest, a 2D Couette cell's cells_z = 2: the v faces'
// block then has one row)
struct BesideIlu {
  Closures cl = test::glass_beads();
  Grid2D g;
  TwoFluidSpec sp;
  std::vector<double> a;
  std::unique_ptr<TwoFluid2D> ilu, other;
  double drift = 0.0, dw = 0.0, da = 0.0, dtheta = 0.0;
  int fallbacks = 0;
  BesideIlu(LinearSolver::Method method, int steps, int rows = 16)
      : g(Geometry2D::axisymmetric, graded_edges(0.01, 0.03, 8), graded_edges(0.0, 0.04, rows)), a(static_cast<std::size_t>(g.cells()), 0.0) {
    sp.grid = &g;
    sp.closures = &cl;
    sp.boundary[0].angular_speed = 20.0;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        if (g.yc(j) < 0.02) a[static_cast<std::size_t>(g.cell(i, j))] = 0.5;
    ilu = std::make_unique<TwoFluid2D>(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
    sp.velocity_solver = method;
    other = std::make_unique<TwoFluid2D>(sp, TwoFluid2D::at_rest(sp, a, 1e-4));
    const double V0 = other->last().solids_volume;
    for (int k = 0; k < steps; ++k) {
      (void)ilu->step(1.0);
      const StepReport r = other->step(1.0);
      drift = std::max(drift, std::abs(r.solids_volume / V0 - 1));
      fallbacks += r.direct_solves + r.amg_fallbacks;
    }
    double wmax = 0.0, tmax = 0.0;
    const TwoFluidState &x = other->state(), &y = ilu->state();
    for (std::size_t c = 0; c < a.size(); ++c) {
      dw = std::max(dw, std::abs(x.ws[c] - y.ws[c]));
      wmax = std::max(wmax, std::abs(y.ws[c]));
      da = std::max(da, std::abs(x.alpha[c] - y.alpha[c]));
      dtheta = std::max(dtheta, std::abs(x.theta[c] - y.theta[c]));
      tmax = std::max(tmax, y.theta[c]);
    }
    dw /= wmax;
    dtheta /= tmax;
  }
};
}  // namespace

// The closed box with every system through AMG: the ILU solvers' flow to their tolerance, the
// solids volume to round-off, no fallback.
TEST(AmgSolver, TwoFluidFlowEqualsTheIluSolversFlow) {
  if (!AmgSolver::available()) GTEST_SKIP() << "no hypre in this build";
  const BesideIlu r(LinearSolver::Method::amg, 200);
  std::printf("AMG against ILU after %.4g s: swirl %.3g of its largest, alpha %.3g\n", r.other->state().time, r.dw, r.da);
  EXPECT_LT(r.drift, 1e-12);
  EXPECT_EQ(r.fallbacks, 0);  // every solve by AMG itself
  EXPECT_LT(r.dw, 2e-5);      // both to 1e-6 a solve: their difference, carried over 200 steps (measured 2.1e-6)
  EXPECT_LT(r.da, 1e-5);
}

// The structured-block multigrid preconditioner of the velocity and energy systems
// (cfd/solver/struct_mg.hpp, LinearSolver::Method::pfmg) on the transient solver's own
// in-plane momentum system (cfd::assemble_momentum: the full stress tensor on the staggered
// grid, axisymmetric and graded, u faces (nx-1) x ny and v faces nx x (ny-1) coupled through
// the shear and bulk stresses), a dense bed's viscosity 1e3 times the freeboard's, the inertia
// at a step ~ h: solved to the tolerance, the LU's solution, and BiCGSTAB's iterations flat with
// the mesh where ILU(0)'s grow.
namespace {
RowMatrix staggered(int nx, int ny) {
  const Grid2D g(Geometry2D::axisymmetric, graded_edges(0.0, 0.036, nx, 2.0), graded_edges(0.0, 0.072, ny, 2.0));
  MomentumProblem2D p;
  p.grid = &g;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double m = (g.yc(j) < 0.03 ? 10.0 : 1e-2) * (1.0 + 0.3 * std::sin(0.9 * i + 0.4 * j));
      p.mu.push_back(m);
      p.lambda.push_back(0.5 * m);
      p.p.push_back(0.0);
    }
  p.source_x = p.source_y = [](double, double) { return 0.0; };
  p.wall_u = p.wall_v = [](double, double) { return 0.0; };
  const double h = 0.036 / nx, dt = 2e-4 * h / 1e-3, rho_alpha = 1500.0;
  p.diag_u.assign(static_cast<std::size_t>((nx + 1) * ny), 0.0);
  p.force_u = p.diag_u;
  p.diag_v.assign(static_cast<std::size_t>(nx * (ny + 1)), 0.0);
  p.force_v = p.diag_v;
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) p.diag_u[static_cast<std::size_t>(j * (nx + 1) + i)] = rho_alpha / dt * g.x_edges()[static_cast<std::size_t>(i)] * g.dx(i) * g.dy(j);
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) p.diag_v[static_cast<std::size_t>(j * nx + i)] = rho_alpha / dt * g.xc(i) * g.dx(i) * g.dy(j);
  MomentumSystem s = assemble_momentum(p);
  s.A.makeCompressed();
  return s.A;
}
}  // namespace

TEST(PfmgBlocks, SolvesTheStaggeredSystemWithIterationsFlatInTheMesh) {
  if (!StructBlockPreconditioner::available()) GTEST_SKIP() << "no hypre in this build";
  std::vector<int> mg_its, ilu_its;
  for (int k : {1, 2, 4}) {
    const int nx = 16 * k, ny = 32 * k;
    const RowMatrix A = staggered(nx, ny);
    const auto n = static_cast<int>(A.rows());
    Eigen::VectorXd b(n);
    for (int c = 0; c < n; ++c) b(c) = std::cos(0.37 * c) + 1.0;
    const Eigen::VectorXd x_direct = lu_solution(A, b);
    ASSERT_EQ(x_direct.size(), n);  // the LU succeeded
    LinearSolver mg;
    mg.method = LinearSolver::Method::pfmg;
    mg.blocks = {GridBlock{0, nx - 1, ny, true}, GridBlock{(nx - 1) * ny, nx, ny - 1, true}};
    mg.tolerance = 1e-10;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    ASSERT_TRUE(mg.solve(A, b, x));
    ASSERT_FALSE(mg.used_fallback());
    ASSERT_FALSE(mg.used_direct());
    EXPECT_LE((A * x - b).norm() / b.norm(), 1e-9);
    EXPECT_LE((x - x_direct).norm() / x_direct.norm(), 1e-7);
    mg_its.push_back(mg.iterations());
    const int its = ilu_iterations(A, b);
    ASSERT_GE(its, 0);  // ILU-BiCGSTAB's own count, not the LU's
    ilu_its.push_back(its);
  }
  std::printf("PfmgBlocks: BiCGSTAB + block PFMG %d, %d, %d iterations; + ILU(0) %d, %d, %d at 1k, 4k, 16k unknowns\n", mg_its[0], mg_its[1],
              mg_its[2], ilu_its[0], ilu_its[1], ilu_its[2]);
  EXPECT_LE(mg_its.back(), mg_its.front() + 3);
  EXPECT_GT(ilu_its.back(), 2 * ilu_its.front());
  EXPECT_LT(mg_its.back(), ilu_its.back() / 3);
}

// A block with corner entries (the 9-point stencil; hypre's red-black smoother has 5 points
// only, so it gets weighted Jacobi) next to a 5-point one: the LU's solution.
TEST(PfmgBlocks, NinePointBlockSolvesToTheTolerance) {
  if (!StructBlockPreconditioner::available()) GTEST_SKIP() << "no hypre in this build";
  const int nx = 24, ny = 20, m = nx * ny, n = 2 * m;
  std::vector<Eigen::Triplet<double>> t;
  for (int blk = 0; blk < 2; ++blk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = blk * m + i + nx * j;
        double diag = 0.1;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if ((di == 0 && dj == 0) || (blk == 0 && di != 0 && dj != 0)) continue;
            const double w = di != 0 && dj != 0 ? 0.25 : 1.0;
            diag += w;  // a wall past the edge keeps the weight
            if (i + di < 0 || i + di >= nx || j + dj < 0 || j + dj >= ny) continue;
            t.emplace_back(c, c + di + nx * dj, -w);
          }
        t.emplace_back(c, c, diag);
        t.emplace_back(c, (c + m) % n, -0.05);  // the two blocks coupled both ways
      }
  RowMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  Eigen::VectorXd b(n);
  for (int c = 0; c < n; ++c) b(c) = std::sin(0.11 * c) + 0.5;
  const Eigen::VectorXd x_direct = lu_solution(A, b);
  ASSERT_EQ(x_direct.size(), n);
  // the LU's solution with the second block by multigrid (at most 30 iterations) or by its
  // diagonal alone (more iterations)
  auto solve = [&](bool second_multigrid) {
    LinearSolver ls;
    ls.method = LinearSolver::Method::pfmg;
    ls.blocks = {GridBlock{0, nx, ny, true}, GridBlock{m, nx, ny, second_multigrid}};
    ls.tolerance = 1e-10;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    EXPECT_TRUE(ls.solve(A, b, x));
    EXPECT_FALSE(ls.used_fallback());
    EXPECT_LE((x - x_direct).norm() / x_direct.norm(), 1e-8);
    return ls.iterations();
  };
  const int both = solve(true), jacobi = solve(false);
  EXPECT_LE(both, 30);
  std::printf("PfmgBlocks 9-point: %d iterations with both blocks by multigrid, %d with the second by its diagonal\n", both, jacobi);
}

TEST(PfmgBlocks, RefusesWhatIsNotItsLayout) {
  if (!StructBlockPreconditioner::available()) GTEST_SKIP() << "no hypre in this build";
  EXPECT_THROW(StructBlockPreconditioner({GridBlock{0, 4, 4, true}, GridBlock{17, 4, 4, true}}), std::invalid_argument);  // a gap
  EXPECT_THROW(StructBlockPreconditioner({GridBlock{0, 0, 4, true}}), std::invalid_argument);
  StructBlockPreconditioner p({GridBlock{0, 4, 4, true}});
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < 16; ++c) t.emplace_back(c, c, 4.0);
  t.emplace_back(0, 2, -1.0);  // two cells to the east: off the 9-point stencil
  RowMatrix A(16, 16);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  EXPECT_THROW((void)p.setup(A), std::invalid_argument);
  EXPECT_THROW((void)p.setup(A), std::invalid_argument);  // again: a failed analysis is not kept as done
  Eigen::VectorXd r = Eigen::VectorXd::Ones(16);
  EXPECT_THROW(p.apply(A, r), std::logic_error);  // no successful setup
  RowMatrix B(17, 17);  // not its size
  B.makeCompressed();
  EXPECT_THROW((void)p.setup(B), std::invalid_argument);
  // a zero on the diagonal: refused by setup, and LinearSolver's ILU/LU fallback takes over
  RowMatrix Z(16, 16);
  std::vector<Eigen::Triplet<double>> tz;
  for (int c = 0; c < 16; ++c) tz.emplace_back(c, c, c == 5 ? 0.0 : 2.0);
  tz.emplace_back(5, 6, 1.0);
  tz.emplace_back(6, 5, 1.0);
  Z.setFromTriplets(tz.begin(), tz.end());
  Z.makeCompressed();
  EXPECT_FALSE(p.setup(Z));
}

// The closed box of settling beads with the swirl, the solids' momentum and Theta through the
// block PFMG: the ILU solvers' flow to their tolerance, the solids volume to round-off, no
// fallback; and a solver restarted from the state mid-run carries on bit for bit (the
// hierarchies are set up afresh for every matrix, with the direct pressure).
TEST(PfmgBlocks, TwoFluidFlowEqualsTheIluSolversFlowAndRestartsBitForBit) {
  if (!StructBlockPreconditioner::available()) GTEST_SKIP() << "no hypre in this build";
  const BesideIlu r(LinearSolver::Method::pfmg, 200);
  std::printf("PFMG blocks against ILU after %.4g s: swirl %.3g of its largest, alpha %.3g, Theta %.3g of its largest\n", r.other->state().time, r.dw,
              r.da, r.dtheta);
  EXPECT_LT(r.drift, 1e-12);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_LT(r.dw, 2e-5);  // both to 1e-6 a solve, carried over 200 steps (as AMG's)
  EXPECT_LT(r.da, 1e-5);
  EXPECT_LT(r.dtheta, 1e-4);
  TwoFluid2D& mg = *r.other;
  TwoFluid2D again(r.sp, mg.state());
  for (int k = 0; k < 30; ++k) {
    (void)mg.step(1.0);
    (void)again.step(1.0);
  }
  EXPECT_EQ(again.state().time, mg.state().time);
  EXPECT_EQ(again.state().alpha, mg.state().alpha);
  EXPECT_EQ(again.state().ws, mg.state().ws);
  EXPECT_EQ(again.state().us, mg.state().us);
  EXPECT_EQ(again.state().theta, mg.state().theta);
}

// The thinnest grid, two rows (a transient 2D Couette cell with cells_z = 2 takes pfmg from
// 8192 cells under "auto"): the v faces' block has one row, legal for PFMG; the flow is the
// ILU solvers' to their tolerance, without a fallback.
TEST(PfmgBlocks, TwoRowGridEqualsTheIluSolversFlow) {
  if (!StructBlockPreconditioner::available()) GTEST_SKIP() << "no hypre in this build";
  const BesideIlu r(LinearSolver::Method::pfmg, 100, 2);
  std::printf("PFMG blocks on two rows against ILU after %.4g s: swirl %.3g of its largest, alpha %.3g, Theta %.3g of its largest\n",
              r.other->state().time, r.dw, r.da, r.dtheta);
  EXPECT_LT(r.drift, 1e-12);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_LT(r.dw, 2e-5);
  EXPECT_LT(r.da, 1e-5);
  EXPECT_LT(r.dtheta, 1e-4);
  EXPECT_GT(*std::max_element(r.other->state().ws.begin(), r.other->state().ws.end()), 0.01);  // the wall drives a swirl (m/s)
}

// A step's two threads (TwoFluidSpec::threads = 2: stages 3-5 as a task graph, the closures'
// rows shared) do the work of one thread in another order only: with each velocity solver
// (hypre's on the calling thread), the disc impeller's steps, reports and state bit for bit
// those of one thread.
namespace {
// the 800 rpm disc impeller of 1.3 mm beads on a 10 x 20 mesh (coarse_disc.hpp)
struct CoarseDisc {
  Closures cl = test::disc_closures();
  DiscImpellerSetup s = make_disc_impeller(test::coarse_disc(800), cl, Gas{});
};
// two steps' reports: the same limit, iterations, fallbacks and torques
void expect_same_step(const StepReport& a, const StepReport& b) {
  EXPECT_EQ(a.limit, b.limit);
  EXPECT_EQ(a.linear_iterations, b.linear_iterations);
  EXPECT_EQ(a.pressure_iterations, b.pressure_iterations);
  EXPECT_EQ(a.direct_solves + a.amg_fallbacks, b.direct_solves + b.amg_fallbacks);
  EXPECT_EQ(a.torque, b.torque);
}
// every field of two states, bit for bit
void expect_same_fields(const TwoFluidState& x, const TwoFluidState& y) {
  EXPECT_EQ(x.alpha, y.alpha);
  EXPECT_EQ(x.theta, y.theta);
  EXPECT_EQ(x.shear, y.shear);
  EXPECT_EQ(x.ws, y.ws);
  EXPECT_EQ(x.wg, y.wg);
  EXPECT_EQ(x.us, y.us);
  EXPECT_EQ(x.vs, y.vs);
  EXPECT_EQ(x.ug, y.ug);
  EXPECT_EQ(x.vg, y.vg);
  EXPECT_EQ(x.flux_s, y.flux_s);
  EXPECT_EQ(x.flux_g, y.flux_g);
  EXPECT_EQ(x.p, y.p);
}
}  // namespace

// (velocity solver, pressure solver): the LDLT's factorisation on the second thread while hypre
// solves the swirl on the first (pfmg + direct), the multigrid pressure with ILU elsewhere
class TwoThreads : public ::testing::TestWithParam<std::pair<LinearSolver::Method, PressureSolver>> {};
TEST_P(TwoThreads, GiveTheAnswersOfOneBitForBit) {
  const auto [velocity, pressure] = GetParam();
  if ((velocity != LinearSolver::Method::ilu || pressure == PressureSolver::multigrid) && !StructBlockPreconditioner::available())
    GTEST_SKIP() << "no hypre in this build";
  CoarseDisc disc;
  DiscImpellerSetup& s = disc.s;
  s.flow.velocity_solver = velocity;
  s.flow.pressure_solver = pressure;
  s.flow.threads = 1;
  TwoFluid2D one(s.flow, s.initial);
  s.flow.threads = 2;
  TwoFluid2D two(s.flow, s.initial);
  if (two.threads() == 1) GTEST_SKIP() << "a build without OpenMP: one thread";
  EXPECT_EQ(one.threads(), 1);
  long iterations = 0;
  for (int k = 0; k < 80; ++k) {
    const StepReport a = one.step(1.0), b = two.step(1.0);
    ASSERT_EQ(a.dt, b.dt) << "step " << k;
    expect_same_step(a, b);
    iterations += b.linear_iterations;
  }
  EXPECT_GT(iterations, 80);  // the velocity systems were solved iteratively (not a trivial flow)
  EXPECT_GT(*std::max_element(two.state().ws.begin(), two.state().ws.end()), 0.1);  // the bed turns (m/s)
  expect_same_fields(one.state(), two.state());
}
INSTANTIATE_TEST_SUITE_P(Solvers, TwoThreads,
                         ::testing::Values(std::pair{LinearSolver::Method::ilu, PressureSolver::direct},
                                           std::pair{LinearSolver::Method::pfmg, PressureSolver::multigrid},
                                           std::pair{LinearSolver::Method::amg, PressureSolver::multigrid},
                                           std::pair{LinearSolver::Method::pfmg, PressureSolver::direct},
                                           std::pair{LinearSolver::Method::ilu, PressureSolver::multigrid}),
                         [](const auto& i) {
                           const LinearSolver::Method v = i.param.first;
                           return std::string(v == LinearSolver::Method::ilu ? "ilu" : v == LinearSolver::Method::pfmg ? "pfmg" : "amg") +
                                  (i.param.second == PressureSolver::direct ? "_direct" : "_multigrid");
                         });

// The light row loops (the step limit's scan, the pressure correction's faces, Theta's
// production) go to two threads from StepContext::kLightLoopCells = 4096 cells: at 46 x 92 cells
// the disc impeller's steps, their limits and the fields are bit for bit those of one thread.
TEST(TwoThreads, LightLoopsFromTheirThresholdGiveTheAnswersOfOneBitForBit) {
  const Closures cl = test::disc_closures();
  DiscImpellerSpec d = test::coarse_disc(800);
  d.cells_r = 46;
  d.cells_z = 92;
  DiscImpellerSetup s = make_disc_impeller(d, cl, Gas{});
  ASSERT_GE(s.grid->cells(), 4096);
  s.flow.threads = 1;
  TwoFluid2D one(s.flow, s.initial);
  s.flow.threads = 2;
  TwoFluid2D two(s.flow, s.initial);
  if (two.threads() == 1) GTEST_SKIP() << "a build without OpenMP: one thread";
  std::set<std::string> limits;
  for (int k = 0; k < 30; ++k) {
    const StepReport a = one.step(1.0), b = two.step(1.0);
    ASSERT_EQ(a.dt, b.dt) << "step " << k;
    expect_same_step(a, b);
    limits.insert(b.limit);
  }
  EXPECT_GE(limits.size(), 2U);  // the scan chose among cells' limits, not only the growth one
  expect_same_fields(one.state(), two.state());
}

// The multigrid pressure sets its hierarchy up for every solve, as the block PFMG does, so a
// solve is a function of its matrix alone: a run restarted from its state mid-run (what a
// checkpoint holds) carries on bit for bit with the multigrid pressure and pfmg ("auto" from
// 8192 cells). With the hierarchy kept for 20 solves it did not (the restart's first solves
// had a younger hierarchy).
TEST(StructPoisson, MultigridRunRestartsBitForBit) {
  if (!StructPoisson::available()) GTEST_SKIP() << "no hypre in this build";
  CoarseDisc disc;
  TwoFluidSpec& sp = disc.s.flow;
  sp.pressure_solver = PressureSolver::multigrid;
  sp.velocity_solver = LinearSolver::Method::pfmg;
  TwoFluid2D run(sp, disc.s.initial);
  for (int k = 0; k < 45; ++k) (void)run.step(1.0);
  TwoFluid2D again(sp, run.state());
  int pressure_iterations = 0;
  for (int k = 0; k < 45; ++k) {
    const StepReport a = run.step(1.0), b = again.step(1.0);
    ASSERT_EQ(a.dt, b.dt) << "step " << k;
    EXPECT_EQ(a.pressure_iterations, b.pressure_iterations);
    pressure_iterations += a.pressure_iterations;
  }
  EXPECT_GT(pressure_iterations, 45);  // solved by the multigrid (not by the LDLT fallback)
  EXPECT_EQ(again.state().time, run.state().time);
  EXPECT_EQ(again.state().alpha, run.state().alpha);
  EXPECT_EQ(again.state().p, run.state().p);
  EXPECT_EQ(again.state().ws, run.state().ws);
  EXPECT_EQ(again.state().us, run.state().us);
  EXPECT_EQ(again.state().theta, run.state().theta);
}
