// The linear solves of the transient solver (cfd/solver/linear.hpp): ILU(0) + BiCGSTAB with the
// sparse LU fallback, checked against exact solutions and the direct solver; and the sparse
// LDLT of the cell systems (cfd/solver/ldlt.hpp).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include "cfd/solver/ldlt.hpp"
#include "cfd/solver/linear.hpp"
#include "cfd/solver/sparsity.hpp"

namespace hsgsim::cfd {
namespace {

// The 5-point upwind convection-diffusion operator on an m x m grid (non-symmetric, an
// M-matrix like the Theta and swirl systems), diffusion d, convection c along x.
RowMatrix convection_diffusion(int m, double d, double c) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return j * m + i; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int k = id(i, j);
      double diag = 4.0 * d + c + 0.01;
      if (i > 0) t.emplace_back(k, id(i - 1, j), -d - c);
      if (i + 1 < m) t.emplace_back(k, id(i + 1, j), -d);
      if (j > 0) t.emplace_back(k, id(i, j - 1), -d);
      if (j + 1 < m) t.emplace_back(k, id(i, j + 1), -d);
      t.emplace_back(k, k, diag);
    }
  RowMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Eigen::VectorXd direct(const RowMatrix& A, const Eigen::VectorXd& b) {
  const Eigen::SparseMatrix<double> C = A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(C);
  return lu.solve(b);
}

TEST(LinearSolver, Ilu0OfATridiagonalMatrixIsItsExactLu) {
  // no fill for a tridiagonal matrix: the preconditioned iteration converges at once
  const int n = 50;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.5 + 0.1 * i);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.2);
  }
  RowMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd exact = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), b = A * exact, x = Eigen::VectorXd::Zero(n);
  LinearSolver ls;
  ls.tolerance = 1e-12;
  ASSERT_TRUE(ls.solve(A, b, x));
  EXPECT_FALSE(ls.used_direct());
  EXPECT_EQ(ls.iterations(), 1);
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-12);
}

TEST(LinearSolver, ConvectionDiffusionAgreesWithTheSparseLu) {
  const RowMatrix A = convection_diffusion(30, 1.0, 3.0);
  Eigen::VectorXd b(A.rows());
  for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = std::sin(0.1 * static_cast<double>(i)) + 0.5;
  const Eigen::VectorXd ref = direct(A, b);
  for (double tol : {1e-6, 1e-10}) {
    LinearSolver ls;
    ls.tolerance = tol;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
    ASSERT_TRUE(ls.solve(A, b, x));
    EXPECT_FALSE(ls.used_direct());
    EXPECT_GT(ls.iterations(), 1);
    EXPECT_LT(ls.iterations(), 60);
    Eigen::VectorXd r(b.size());
    spmv(A, x, r);
    EXPECT_LE((b - r).norm(), tol * b.norm());  // the residual the tolerance promises
    EXPECT_LT((x - ref).norm() / ref.norm(), 100.0 * tol);
  }
}

TEST(LinearSolver, ReusesThePatternAndRecomputesItWhenItChanges) {
  RowMatrix A = convection_diffusion(12, 1.0, 1.0);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows()), x = Eigen::VectorXd::Zero(A.rows());
  LinearSolver ls;
  ls.tolerance = 1e-10;
  ASSERT_TRUE(ls.solve(A, b, x));
  // new values, same pattern: no new analysis, and the new solution
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) A.valuePtr()[k] *= 1.0 + 0.3 * std::cos(static_cast<double>(k));
  ASSERT_TRUE(ls.solve(A, b, x));
  EXPECT_EQ(ls.preconditioner().analyses(), 1);
  EXPECT_LT((x - direct(A, b)).norm() / x.norm(), 1e-8);
  // another pattern
  const RowMatrix B = convection_diffusion(13, 1.0, 1.0);
  Eigen::VectorXd bb = Eigen::VectorXd::Ones(B.rows()), y = Eigen::VectorXd::Zero(B.rows());
  ASSERT_TRUE(ls.solve(B, bb, y));
  EXPECT_EQ(ls.preconditioner().analyses(), 2);
  EXPECT_LT((y - direct(B, bb)).norm() / y.norm(), 1e-8);
}

TEST(LinearSolver, RunningOutOfIterationsFallsBackAndCountsTheIterationsDone) {
  const RowMatrix A = convection_diffusion(30, 1.0, 3.0);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  LinearSolver ls;
  ls.tolerance = 1e-12;
  ls.max_iterations = 2;
  ASSERT_TRUE(ls.solve(A, b, x));
  EXPECT_TRUE(ls.used_direct());
  EXPECT_EQ(ls.iterations(), 2);
  EXPECT_LT((x - direct(A, b)).norm() / x.norm(), 1e-12);
}

TEST(LinearSolver, FallsBackToTheSparseLuWhereIlu0HasNoPivot) {
  // a permutation-like matrix: zero diagonal, ILU(0) impossible, the LU solves it exactly
  std::vector<Eigen::Triplet<double>> t{{0, 1, 2.0}, {1, 0, 3.0}, {2, 2, 1.0}, {1, 1, 0.0}, {0, 0, 0.0}};
  RowMatrix A(3, 3);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd b(3), x = Eigen::VectorXd::Zero(3);
  b << 4.0, 9.0, -1.0;
  LinearSolver ls;
  ASSERT_TRUE(ls.solve(A, b, x));
  EXPECT_TRUE(ls.used_direct());
  EXPECT_NEAR(x(0), 3.0, 1e-14);
  EXPECT_NEAR(x(1), 2.0, 1e-14);
  EXPECT_NEAR(x(2), -1.0, 1e-14);
}

TEST(LinearSolver, ASingularSystemIsReportedAndAZeroRightSideGivesZero) {
  std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}};
  RowMatrix A(2, 2);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd b(2), x = Eigen::VectorXd::Zero(2);
  b << 1.0, 2.0;  // inconsistent
  LinearSolver ls;
  EXPECT_FALSE(ls.solve(A, b, x));
  const RowMatrix C = convection_diffusion(5, 1.0, 0.0);
  Eigen::VectorXd z = Eigen::VectorXd::Ones(C.rows());
  ASSERT_TRUE(ls.solve(C, Eigen::VectorXd::Zero(C.rows()), z));
  EXPECT_EQ(z.norm(), 0.0);
}

// the terms of a small matrix with repeats: (row, col, value)
using Terms = std::vector<Eigen::Triplet<double>>;
Eigen::MatrixXd dense(const Terms& t, int n) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (const auto& e : t) d(e.row(), e.col()) += e.value();
  return d;
}
Terms terms(double scale) {
  return {{0, 0, 1.0 * scale}, {0, 1, 2.0}, {1, 1, 3.0}, {0, 0, 0.5 * scale}, {2, 0, -1.0}, {2, 2, 4.0 * scale}, {1, 1, -0.25}};
}

TEST(SparsityCache, RefillsTheCachedPatternAndRebuildsANewOne) {
  SparsityCache c;
  const Terms a = terms(1.0), b = terms(3.0);
  EXPECT_EQ(Eigen::MatrixXd(c.build(a, 3)), dense(a, 3));
  EXPECT_TRUE(c.rebuilt());
  EXPECT_EQ(Eigen::MatrixXd(c.build(b, 3)), dense(b, 3));  // same positions: refilled
  EXPECT_FALSE(c.rebuilt());
  Terms d = b;
  d[4] = {2, 1, -1.0};  // a position moves
  EXPECT_EQ(Eigen::MatrixXd(c.build(d, 3)), dense(d, 3));
  EXPECT_TRUE(c.rebuilt());
}

TEST(SparsityCache, StreamingBuildAssemblesAgainWhenThePositionsDepart) {
  SparsityCache c;
  int passes = 0;
  auto assemble = [&](const Terms& t) {
    passes = 0;
    return Eigen::MatrixXd(c.assemble(3, [&](SparsityCache& sink) {
      ++passes;
      for (const auto& e : t) sink.add(e.row(), e.col(), e.value());
    }));
  };
  const Terms a = terms(1.0), b = terms(-2.0);
  EXPECT_EQ(assemble(a), dense(a, 3));  // no pattern yet: recorded in one pass
  EXPECT_EQ(passes, 1);
  EXPECT_TRUE(c.rebuilt());
  EXPECT_EQ(assemble(b), dense(b, 3));  // streamed into the slots
  EXPECT_EQ(passes, 1);
  EXPECT_FALSE(c.rebuilt());
  Terms moved = b;
  moved[2] = {1, 2, 3.0};
  EXPECT_EQ(assemble(moved), dense(moved, 3));  // departs: assembled again, recorded
  EXPECT_EQ(passes, 2);
  EXPECT_TRUE(c.rebuilt());
  Terms fewer(moved.begin(), moved.end() - 1);
  EXPECT_EQ(assemble(fewer), dense(fewer, 3));  // a missing term departs too
  EXPECT_EQ(passes, 2);
  Terms more = fewer;
  more.emplace_back(2, 2, 1.0);
  EXPECT_EQ(assemble(more), dense(more, 3));
  EXPECT_EQ(passes, 2);
}

// A second first guess (the two-fluid solver's x^n beside its extrapolation): the one with the
// smaller residual is taken, and a non-finite guess loses to a finite one.
TEST(LinearSolver, TakesTheFirstGuessWithTheSmallerResidual) {
  const RowMatrix A = convection_diffusion(30, 1.0, 3.0);
  const auto n = A.rows();
  const Eigen::VectorXd exact = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), b = A * exact;
  LinearSolver ls;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), other = exact;
  ASSERT_TRUE(ls.solve(A, b, x, &other));
  EXPECT_TRUE(ls.used_other());
  EXPECT_EQ(ls.iterations(), 0);  // the exact guess: solved before the first iteration
  EXPECT_EQ(x, exact);
  x = exact;
  other.setZero();
  ASSERT_TRUE(ls.solve(A, b, x, &other));
  EXPECT_FALSE(ls.used_other());
  EXPECT_EQ(ls.iterations(), 0);
  // the zero guess needs iterations; a non-finite first guess loses to it
  x.setConstant(std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(ls.solve(A, b, x, &other));
  EXPECT_TRUE(ls.used_other());
  EXPECT_GT(ls.iterations(), 3);
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-5);
  // a guess of another size is ignored
  x.setZero();
  const Eigen::VectorXd shorter = Eigen::VectorXd::Zero(n - 1);
  ASSERT_TRUE(ls.solve(A, b, x, &shorter));
  EXPECT_FALSE(ls.used_other());
}

// The pressure correction's kind of matrix: the 5-point graph Laplacian of an m x 2m grid with
// face coefficients over `contrast` decades (a dense bed under a dilute freeboard), cell 0
// pinned; symmetric positive definite.
RowMatrix graded_laplacian(int m, double contrast, double phase) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return j * m + i; };
  auto link = [&](int a, int b, double c) {
    t.emplace_back(a, a, c);
    t.emplace_back(b, b, c);
    t.emplace_back(a, b, -c);
    t.emplace_back(b, a, -c);
  };
  for (int j = 0; j < 2 * m; ++j)
    for (int i = 0; i < m; ++i) {
      const double c = std::pow(10.0, contrast * (0.5 + 0.5 * std::sin(phase + 0.3 * i + 0.7 * j)));
      if (i + 1 < m) link(id(i, j), id(i + 1, j), c);
      if (j + 1 < 2 * m) link(id(i, j), id(i, j + 1), 1.3 * c);
    }
  t.emplace_back(0, 0, 1.0);
  RowMatrix A(2 * m * m, 2 * m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// The factorisation is exact: it solves the system to rounding (against the known solution and
// Eigen's LDLT of the same matrix), again after new values on the same pattern without a new
// analysis; a zero pivot is reported.
TEST(SparseLdlt, SolvesTheGradedLaplacianToRoundingAndRefactorisesOnItsPattern) {
  for (int m : {1, 2, 24}) {
    SparseLdlt ldlt;
    for (double phase : {0.0, 1.0}) {
      const RowMatrix A = graded_laplacian(m, 4.0, phase);
      const auto n = A.rows();
      const Eigen::VectorXd exact = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin(), b = A * exact;
      if (phase == 0.0) ldlt.analyse(A);
      ASSERT_TRUE(ldlt.analysed(A));
      ASSERT_TRUE(ldlt.factorize(A));
      Eigen::VectorXd x;
      ldlt.solve(b, x);
      const Eigen::SparseMatrix<double> Ac = A;
      const Eigen::VectorXd ref = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(Ac).solve(b);
      // the condition number is up to ~1e7 here: the error bound is that times rounding
      EXPECT_LT((x - exact).norm() / exact.norm(), 1e-8) << m << " " << phase;
      EXPECT_LT((x - ref).norm() / ref.norm(), 1e-8) << m << " " << phase;
      EXPECT_LT((A * x - b).norm() / b.norm(), 1e-13) << m << " " << phase;
    }
    if (m == 24) EXPECT_GT(ldlt.fill(), static_cast<std::size_t>(graded_laplacian(m, 4.0, 0.0).nonZeros()));
  }
  // another pattern is not the analysed one
  SparseLdlt ldlt;
  ldlt.analyse(graded_laplacian(8, 1.0, 0.0));
  EXPECT_FALSE(ldlt.analysed(graded_laplacian(9, 1.0, 0.0)));
  // a zero pivot (exactly: the unpinned Laplacian of two cells, whichever comes first) and a
  // value that is not finite are reported
  {
    RowMatrix S(3, 3);
    const std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {0, 1, -1.0}, {1, 0, -1.0}, {1, 1, 1.0}, {2, 2, 2.0}};
    S.setFromTriplets(t.begin(), t.end());
    SparseLdlt s;
    s.analyse(S);
    EXPECT_FALSE(s.factorize(S));
    S.coeffRef(2, 2) = std::numeric_limits<double>::quiet_NaN();
    S.coeffRef(1, 1) = 2.0;
    EXPECT_FALSE(s.factorize(S));
  }
  RowMatrix A = graded_laplacian(8, 1.0, 0.0);
  A.coeffRef(0, 0) = std::numeric_limits<double>::infinity();
  ldlt.analyse(A);
  EXPECT_FALSE(ldlt.factorize(A));
  // and the pinned one factorises again afterwards
  const RowMatrix B = graded_laplacian(8, 1.0, 0.0);
  ASSERT_TRUE(ldlt.analysed(B));
  ASSERT_TRUE(ldlt.factorize(B));
  const Eigen::VectorXd exact = Eigen::VectorXd::Ones(B.rows());
  Eigen::VectorXd x;
  ldlt.solve(B * exact, x);
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-10);
}

}  // namespace
}  // namespace hsgsim::cfd
