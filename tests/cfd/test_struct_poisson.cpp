// The multigrid pressure solver (hypre Struct PFMG + CG): the same solution as the sparse LDLT
// on a 5-point system with coefficient jumps of 1e4 (the dense bed against the freeboard), a
// pinned cell like the closed domain's, an iteration count independent of the grid, bad
// patterns refused; and the two-fluid solver with it keeping the solids volume to round-off
// and giving the direct solver's flow.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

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
  Material m;
  m.diameter = 1.8e-3;
  m.density = 2500;
  m.restitution = 0.9;
  ModelChoice mc;
  mc.temperature = "transport";
  mc.friction_params.shear_floor = 0.3;
  const Closures cl(m, mc);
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
