#include "cfd/solver/struct_mg.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "cfd/solver/amg.hpp"

#ifdef HSGSIM_HAVE_HYPRE
#include <mpi.h>

#include <HYPRE.h>
#include <HYPRE_struct_ls.h>
#endif

namespace hsgsim::cfd {

using RowMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

namespace {
void check_tiling(const std::vector<GridBlock>& blocks, int& n) {
  n = 0;
  for (const GridBlock& b : blocks) {
    if (b.nx < 1 || b.ny < 1 || b.offset != n)
      throw std::invalid_argument(fmt::format("StructBlockPreconditioner: a {} x {} block at {} does not follow the last one (which ended at {})", b.nx, b.ny, b.offset, n));
    n += b.nx * b.ny;
  }
  if (n == 0) throw std::invalid_argument("StructBlockPreconditioner: no unknowns");
}
}  // namespace

#ifdef HSGSIM_HAVE_HYPRE

namespace {
// the 9-point stencil: entry k = (di + 1) + 3 (dj + 1); the 5-point one is its entries 4 (centre),
// 3, 5 (west, east), 1, 7 (south, north)
constexpr int kFive[5] = {4, 3, 5, 1, 7};

struct Block {
  GridBlock g;
  int points = 0;  // 5 or 9 (0: not yet made)
  HYPRE_StructGrid grid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix A = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr;
  HYPRE_StructSolver mg = nullptr;
  HYPRE_Int lo[2] = {0, 0}, hi[2] = {0, 0};
  std::vector<double> values, v;
  std::vector<double> inv_diag;  // Jacobi blocks
  Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;
  void drop_solver() {
    if (mg) HYPRE_StructPFMGDestroy(mg);
    mg = nullptr;
  }
  void drop() {
    drop_solver();
    if (x) HYPRE_StructVectorDestroy(x);
    if (b) HYPRE_StructVectorDestroy(b);
    if (A) HYPRE_StructMatrixDestroy(A);
    if (stencil) HYPRE_StructStencilDestroy(stencil);
    if (grid) HYPRE_StructGridDestroy(grid);
    x = b = nullptr;
    A = nullptr;
    stencil = nullptr;
    grid = nullptr;
    points = 0;
  }
  ~Block() { drop(); }
  // the Struct objects for a stencil of `pts` points
  void make(int pts) {
    drop();
    points = pts;
    hi[0] = g.nx - 1;
    hi[1] = g.ny - 1;
    HYPRE_StructGridCreate(MPI_COMM_SELF, 2, &grid);
    HYPRE_StructGridSetExtents(grid, lo, hi);
    HYPRE_StructGridAssemble(grid);
    HYPRE_StructStencilCreate(2, pts, &stencil);
    for (int e = 0; e < pts; ++e) {
      const int k = pts == 5 ? kFive[e] : e;
      HYPRE_Int off[2] = {k % 3 - 1, k / 3 - 1};
      HYPRE_StructStencilSetElement(stencil, static_cast<HYPRE_Int>(e), off);
    }
    HYPRE_StructMatrixCreate(MPI_COMM_SELF, grid, stencil, &A);
    HYPRE_StructMatrixInitialize(A);
    HYPRE_StructVectorCreate(MPI_COMM_SELF, grid, &b);
    HYPRE_StructVectorCreate(MPI_COMM_SELF, grid, &x);
    HYPRE_StructVectorInitialize(b);
    HYPRE_StructVectorInitialize(x);
    const auto n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
    values.assign(static_cast<std::size_t>(pts) * n, 0.0);
    v.assign(n, 0.0);
  }
  // hypre's error flag of the set-up (0: none)
  HYPRE_Int make_solver() {
    drop_solver();
    HYPRE_StructPFMGCreate(MPI_COMM_SELF, &mg);
    HYPRE_StructPFMGSetMaxIter(mg, 1);
    HYPRE_StructPFMGSetTol(mg, 0.0);
    HYPRE_StructPFMGSetZeroGuess(mg);
    // Galerkin coarse operators asked for; with the red-black smoother hypre's PFMG takes its
    // non-Galerkin (averaged 5-point) coarse operators instead, the only ones red-black
    // Gauss-Seidel can sweep (it has the 5-point stencil only). A 9-point block gets weighted
    // Jacobi and so Galerkin coarse operators. (Measured on the 5-point blocks: the iterations
    // above, flat with the mesh.)
    HYPRE_StructPFMGSetRAPType(mg, 0);
    HYPRE_StructPFMGSetRelaxType(mg, points == 5 ? 2 : 1);
    // relax on every level: hypre's default skips some, right for isotropic problems only; with
    // the bed's 1e3 viscosity jump the skipping took 18 / 88 / 50 iterations at 1k / 4k / 16k
    // unknowns, relaxing everywhere 18 / 17 / 22 (the disc impeller's step cost the same)
    HYPRE_StructPFMGSetSkipRelax(mg, 0);
    HYPRE_StructPFMGSetNumPreRelax(mg, 1);
    HYPRE_StructPFMGSetNumPostRelax(mg, 1);
    return HYPRE_StructPFMGSetup(mg, A, b, x);
  }
};
}  // namespace

struct StructBlockPreconditioner::Impl {
  std::vector<std::unique_ptr<Block>> blocks;
  std::vector<int> block_of;  // per row
  // the pattern the slots were computed for, and per nonzero its slot in its block's values
  // (-1: a coupling to an earlier block, -2: to a later one)
  std::vector<int> outer, inner, slot;
  bool analysed = false, ready = false;  // the slots are the pattern's; the last setup() succeeded
};

bool StructBlockPreconditioner::available() { return true; }

StructBlockPreconditioner::StructBlockPreconditioner(std::vector<GridBlock> blocks) : p_(std::make_unique<Impl>()), blocks_(std::move(blocks)) {
  check_tiling(blocks_, n_);
  detail::start_hypre();
  p_->block_of.resize(static_cast<std::size_t>(n_));
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    auto blk = std::make_unique<Block>();
    blk->g = blocks_[k];
    if (!blk->g.multigrid) blk->inv_diag.assign(static_cast<std::size_t>(blk->g.nx * blk->g.ny), 0.0);
    std::fill_n(p_->block_of.begin() + blk->g.offset, blk->g.nx * blk->g.ny, static_cast<int>(k));
    p_->blocks.push_back(std::move(blk));
  }
}

StructBlockPreconditioner::~StructBlockPreconditioner() = default;

bool StructBlockPreconditioner::setup(const RowMat& A) {
  Impl& p = *p_;
  if (A.rows() != n_ || A.cols() != n_ || !A.isCompressed())
    throw std::invalid_argument(fmt::format("StructBlockPreconditioner::setup: a {} x {} matrix for {} unknowns", A.rows(), A.cols(), n_));
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  const auto nnz = static_cast<std::size_t>(A.nonZeros());
  const bool same = p.inner.size() == nnz && std::equal(p.outer.begin(), p.outer.end(), outer) && std::equal(p.inner.begin(), p.inner.end(), inner);
  p.ready = false;
  if (!same || p.slot.size() != nnz || !p.analysed) {  // the slots of the new pattern, and each block's stencil (5 points where they suffice)
    p.analysed = false;  // until the analysis below has succeeded (it throws for an entry off the stencil)
    p.outer.clear();
    p.inner.clear();
    p.slot.assign(nnz, -2);
    std::vector<int> nine(p.blocks.size(), 0);
    std::vector<int> kk(nnz, -1);
    for (int r = 0; r < n_; ++r) {
      const int bk = p.block_of[static_cast<std::size_t>(r)];
      const GridBlock& g = p.blocks[static_cast<std::size_t>(bk)]->g;
      const int rl = r - g.offset, i = rl % g.nx, j = rl / g.nx;
      for (int q = outer[r]; q < outer[r + 1]; ++q) {
        const int c = inner[q];
        if (c < g.offset) {
          p.slot[static_cast<std::size_t>(q)] = -1;
          continue;
        }
        if (c >= g.offset + g.nx * g.ny) continue;
        const int cl = c - g.offset, di = cl % g.nx - i, dj = cl / g.nx - j;
        if (std::abs(di) > 1 || std::abs(dj) > 1)
          throw std::invalid_argument(fmt::format("StructBlockPreconditioner: entry ({}, {}) is off the 9-point stencil of its {} x {} block", r, c, g.nx, g.ny));
        const int k = (di + 1) + 3 * (dj + 1);
        kk[static_cast<std::size_t>(q)] = k;
        if (di != 0 && dj != 0) nine[static_cast<std::size_t>(bk)] = 1;
      }
    }
    for (std::size_t bk = 0; bk < p.blocks.size(); ++bk) {
      Block& b = *p.blocks[bk];
      if (b.g.multigrid) b.make(nine[bk] ? 9 : 5);
    }
    for (int r = 0; r < n_; ++r) {
      const Block& b = *p.blocks[static_cast<std::size_t>(p.block_of[static_cast<std::size_t>(r)])];
      const int rl = r - b.g.offset;
      for (int q = outer[r]; q < outer[r + 1]; ++q) {
        const int k = kk[static_cast<std::size_t>(q)];
        if (k < 0) continue;
        int e = k;
        if (b.points == 5) e = static_cast<int>(std::find(kFive, kFive + 5, k) - kFive);
        if (!b.g.multigrid) e = k == 4 ? 0 : -3;  // a Jacobi block keeps its diagonal only
        p.slot[static_cast<std::size_t>(q)] = e < 0 ? -3 : rl * std::max(b.points, 1) + e;
      }
    }
    p.outer.assign(outer, outer + n_ + 1);
    p.inner.assign(inner, inner + nnz);
    p.analysed = true;
  }
  // the values
  for (auto& bp : p.blocks) {
    if (bp->g.multigrid) std::fill(bp->values.begin(), bp->values.end(), 0.0);
    else std::fill(bp->inv_diag.begin(), bp->inv_diag.end(), 0.0);
  }
  for (int r = 0; r < n_; ++r) {
    Block& b = *p.blocks[static_cast<std::size_t>(p.block_of[static_cast<std::size_t>(r)])];
    for (int q = outer[r]; q < outer[r + 1]; ++q) {
      const int s = p.slot[static_cast<std::size_t>(q)];
      if (s < 0) continue;
      if (b.g.multigrid) b.values[static_cast<std::size_t>(s)] += val[q];
      else b.inv_diag[static_cast<std::size_t>(s / std::max(b.points, 1))] = val[q];
    }
  }
  for (auto& bp : p.blocks) {
    Block& b = *bp;
    if (!b.g.multigrid) {
      for (double& d : b.inv_diag) {
        if (d == 0.0 || !std::isfinite(d)) return false;
        d = 1.0 / d;
      }
      continue;
    }
    const std::size_t centre = b.points == 5 ? 0 : 4;
    for (std::size_t c = centre; c < b.values.size(); c += static_cast<std::size_t>(b.points))
      if (b.values[c] == 0.0 || !std::isfinite(b.values[c])) return false;
    std::vector<HYPRE_Int> entries(static_cast<std::size_t>(b.points));
    for (int e = 0; e < b.points; ++e) entries[static_cast<std::size_t>(e)] = e;
    HYPRE_StructMatrixSetBoxValues(b.A, b.lo, b.hi, b.points, entries.data(), b.values.data());
    HYPRE_StructMatrixAssemble(b.A);
  }
  // the hierarchies, afresh (the header says why)
  for (auto& bp : p.blocks)
    if (bp->g.multigrid) {
      std::fill(bp->v.begin(), bp->v.end(), 0.0);
      HYPRE_StructVectorSetBoxValues(bp->b, bp->lo, bp->hi, bp->v.data());
      HYPRE_StructVectorSetBoxValues(bp->x, bp->lo, bp->hi, bp->v.data());
      HYPRE_StructVectorAssemble(bp->b);
      HYPRE_StructVectorAssemble(bp->x);
      if (bp->make_solver() != 0) {  // hypre's set-up reported an error: unusable
        HYPRE_ClearAllErrors();
        return false;
      }
      ++setups_;
    }
  HYPRE_ClearAllErrors();
  p.ready = true;
  return true;
}

void StructBlockPreconditioner::apply(const RowMat& A, Eigen::VectorXd& x) {
  Impl& p = *p_;
  if (!p.ready) throw std::logic_error("StructBlockPreconditioner::apply without a successful setup()");
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  for (auto& bp : p.blocks) {
    Block& b = *bp;
    const int off = b.g.offset, m = b.g.nx * b.g.ny;
    // the couplings to the earlier blocks' new values to the right side (their columns come
    // first in a sorted row)
    if (off > 0)
      for (int r = off; r < off + m; ++r) {
        double s = x(r);
        for (int q = outer[r]; q < outer[r + 1] && inner[q] < off; ++q) s -= val[q] * x(inner[q]);
        x(r) = s;
      }
    if (!b.g.multigrid) {
      for (int l = 0; l < m; ++l) x(off + l) *= b.inv_diag[static_cast<std::size_t>(l)];
      continue;
    }
    std::copy(x.data() + off, x.data() + off + m, b.v.begin());
    HYPRE_StructVectorSetBoxValues(b.b, b.lo, b.hi, b.v.data());
    HYPRE_StructVectorAssemble(b.b);
    HYPRE_StructPFMGSolve(b.mg, b.A, b.b, b.x);
    HYPRE_StructVectorGetBoxValues(b.x, b.lo, b.hi, b.v.data());
    std::copy(b.v.begin(), b.v.end(), x.data() + off);
  }
  HYPRE_ClearAllErrors();
}

#else  // no hypre in this build

struct StructBlockPreconditioner::Impl {};
bool StructBlockPreconditioner::available() { return false; }
StructBlockPreconditioner::StructBlockPreconditioner(std::vector<GridBlock> blocks) : blocks_(std::move(blocks)) {
  check_tiling(blocks_, n_);
  throw std::runtime_error("the pfmg velocity solver needs hypre (libhypre-dev) at build time; this build has none (use ilu)");
}
StructBlockPreconditioner::~StructBlockPreconditioner() = default;
bool StructBlockPreconditioner::setup(const RowMat&) { return false; }
void StructBlockPreconditioner::apply(const RowMat&, Eigen::VectorXd&) {}

#endif

}  // namespace hsgsim::cfd
