#include "cfd/solver/struct_poisson.hpp"

#include "cfd/solver/amg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#ifdef HSGSIM_HAVE_HYPRE
#include <mpi.h>

#include <HYPRE.h>
#include <HYPRE_struct_ls.h>
#endif

namespace hsgsim::cfd {

#ifdef HSGSIM_HAVE_HYPRE
// MPI (and hypre) for a program that has not started them: a singleton, finalised at exit. A
// program under mpirun (hsgsim sweep) has initialised MPI itself and finalises it itself.
void detail::start_hypre() {
  static const bool once = [] {
    int up = 0;
    MPI_Initialized(&up);
    if (!up) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit([] {
        int done = 0;
        MPI_Finalized(&done);
        if (!done) MPI_Finalize();
      });
    }
    HYPRE_Init();
    return true;
  }();
  (void)once;
}

namespace {
// the stencil: centre, west, east, south, north (cell c = i + nx j)
constexpr int kOffsets[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
}  // namespace

struct StructPoisson::Impl {
  HYPRE_StructGrid grid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix A = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr;
  HYPRE_StructSolver pcg = nullptr, mg = nullptr;  // kept between solves with the hierarchy
  detail::HierarchyReuse reuse;
  HYPRE_Int lo[2] = {0, 0}, hi[2] = {0, 0};
  std::vector<double> values, vb, vx;
  void drop() {
    if (mg) HYPRE_StructPFMGDestroy(mg);
    if (pcg) HYPRE_StructPCGDestroy(pcg);
    mg = pcg = nullptr;
  }
  ~Impl() {
    drop();
    if (x) HYPRE_StructVectorDestroy(x);
    if (b) HYPRE_StructVectorDestroy(b);
    if (A) HYPRE_StructMatrixDestroy(A);
    if (stencil) HYPRE_StructStencilDestroy(stencil);
    if (grid) HYPRE_StructGridDestroy(grid);
  }
};

bool StructPoisson::available() { return true; }

StructPoisson::StructPoisson(int nx, int ny) : p_(std::make_unique<Impl>()), nx_(nx), ny_(ny) {
  if (nx < 1 || ny < 1) throw std::invalid_argument(fmt::format("StructPoisson: a {} x {} grid", nx, ny));
  detail::start_hypre();
  Impl& p = *p_;
  p.hi[0] = nx - 1;
  p.hi[1] = ny - 1;
  HYPRE_StructGridCreate(MPI_COMM_SELF, 2, &p.grid);
  HYPRE_StructGridSetExtents(p.grid, p.lo, p.hi);
  HYPRE_StructGridAssemble(p.grid);
  HYPRE_StructStencilCreate(2, 5, &p.stencil);
  for (int k = 0; k < 5; ++k) {
    HYPRE_Int off[2] = {kOffsets[k][0], kOffsets[k][1]};
    HYPRE_StructStencilSetElement(p.stencil, static_cast<HYPRE_Int>(k), off);
  }
  HYPRE_StructMatrixCreate(MPI_COMM_SELF, p.grid, p.stencil, &p.A);
  HYPRE_StructMatrixInitialize(p.A);
  HYPRE_StructVectorCreate(MPI_COMM_SELF, p.grid, &p.b);
  HYPRE_StructVectorCreate(MPI_COMM_SELF, p.grid, &p.x);
  HYPRE_StructVectorInitialize(p.b);
  HYPRE_StructVectorInitialize(p.x);
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  p.values.assign(5 * n, 0.0);
  p.vb.assign(n, 0.0);
  p.vx.assign(n, 0.0);
}

StructPoisson::~StructPoisson() = default;

bool StructPoisson::solve(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& p = *p_;
  const int n = nx_ * ny_;
  if (A.rows() != n || A.cols() != n || b.size() != n || x.size() != n)
    throw std::invalid_argument(fmt::format("StructPoisson::solve: a {} x {} matrix for a {} x {} grid", A.rows(), A.cols(), nx_, ny_));
  std::fill(p.values.begin(), p.values.end(), 0.0);
  for (int r = 0; r < n; ++r) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, r); it; ++it) {
      const int d = static_cast<int>(it.col()) - r;
      int k = -1;
      if (d == 0) k = 0;
      else if (d == -1 && r % nx_ != 0) k = 1;
      else if (d == 1 && r % nx_ != nx_ - 1) k = 2;
      else if (d == -nx_) k = 3;
      else if (d == nx_) k = 4;
      if (k < 0) throw std::invalid_argument(fmt::format("StructPoisson::solve: entry ({}, {}) is off the 5-point stencil", r, it.col()));
      p.values[5 * static_cast<std::size_t>(r) + static_cast<std::size_t>(k)] += it.value();
    }
    p.vb[static_cast<std::size_t>(r)] = b(r);
    p.vx[static_cast<std::size_t>(r)] = x(r);
  }
  HYPRE_Int entries[5] = {0, 1, 2, 3, 4};
  HYPRE_StructMatrixSetBoxValues(p.A, p.lo, p.hi, 5, entries, p.values.data());
  HYPRE_StructMatrixAssemble(p.A);
  HYPRE_StructVectorSetBoxValues(p.b, p.lo, p.hi, p.vb.data());
  HYPRE_StructVectorSetBoxValues(p.x, p.lo, p.hi, p.vx.data());
  HYPRE_StructVectorAssemble(p.b);
  HYPRE_StructVectorAssemble(p.x);

  // the hierarchy of an earlier step's matrix preconditions this one while it works (the
  // coefficients change slowly): set up again after reuse_limit solves, or once the iterations
  // exceed those right after the set-up by half. A stale hierarchy is still symmetric positive
  // definite, so CG stays valid; only its iteration count tells.
  const bool setup = !p.pcg || p.reuse.stale(reuse_limit, 1.5, iterations_);
  if (setup) {
    p.drop();
    make();
  }
  HYPRE_StructPCGSetTol(p.pcg, tolerance);
  HYPRE_StructPCGSetMaxIter(p.pcg, max_iterations);
  HYPRE_StructPCGSolve(p.pcg, p.A, p.b, p.x);
  HYPRE_Int its = 0;
  HYPRE_Real res = 0.0;
  HYPRE_StructPCGGetNumIterations(p.pcg, &its);
  HYPRE_StructPCGGetFinalRelativeResidualNorm(p.pcg, &res);
  iterations_ = static_cast<int>(its);
  residual_ = static_cast<double>(res);
  setups_ += setup;
  p.reuse.count(setup, iterations_);
  HYPRE_ClearAllErrors();
  HYPRE_StructVectorGetBoxValues(p.x, p.lo, p.hi, p.vx.data());
  for (int r = 0; r < n; ++r) x(r) = p.vx[static_cast<std::size_t>(r)];
  const bool ok = residual_ <= tolerance && std::isfinite(residual_);
  if (!ok) p.drop();  // the next solve sets up afresh
  return ok;
}

void StructPoisson::make() {
  Impl& p = *p_;
  HYPRE_StructSolver pcg = nullptr, mg = nullptr;
  HYPRE_StructPCGCreate(MPI_COMM_SELF, &pcg);
  HYPRE_StructPCGSetTwoNorm(pcg, 1);
  HYPRE_StructPFMGCreate(MPI_COMM_SELF, &mg);
  HYPRE_StructPFMGSetMaxIter(mg, 1);
  HYPRE_StructPFMGSetTol(mg, 0.0);
  HYPRE_StructPFMGSetZeroGuess(mg);
  HYPRE_StructPFMGSetRAPType(mg, 0);   // asked for Galerkin, but with the red-black smoother hypre takes its non-Galerkin (averaged 5-point) coarse operators
  HYPRE_StructPFMGSetRelaxType(mg, 2); // symmetric red-black Gauss-Seidel: a symmetric preconditioner for CG
  HYPRE_StructPFMGSetNumPreRelax(mg, 1);
  HYPRE_StructPFMGSetNumPostRelax(mg, 1);
  HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, mg);
  HYPRE_StructPCGSetup(pcg, p.A, p.b, p.x);
  p.pcg = pcg;
  p.mg = mg;
}

#else  // no hypre in this build

void detail::start_hypre() {}

struct StructPoisson::Impl {};
bool StructPoisson::available() { return false; }
StructPoisson::StructPoisson(int nx, int ny) : nx_(nx), ny_(ny) {
  throw std::runtime_error("the multigrid pressure solver needs hypre (libhypre-dev) at build time; this build has none (use the direct solver)");
}
StructPoisson::~StructPoisson() = default;
bool StructPoisson::solve(const Eigen::SparseMatrix<double, Eigen::RowMajor>&, const Eigen::VectorXd&, Eigen::VectorXd&) { return false; }

#endif

}  // namespace hsgsim::cfd
