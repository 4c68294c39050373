#pragma once
//! \file cfd/solver/struct_mg.hpp
//! A preconditioner for the transient solver's staggered-grid systems (the swirl of both
//! phases, the solids' in-plane momentum, the granular energy) that treats each structured
//! block of unknowns by geometric multigrid: one V(1,1) cycle of hypre's PFMG (Ashby & Falgout
//! 1996) per block on its own Struct grid, the blocks visited in order as a block
//! Gauss-Seidel sweep (the couplings to earlier blocks, e.g. the solids' v to their u through
//! the shear stress, or the gas' swirl to the solids' through drag, moved to the right side),
//! BiCGSTAB around it (cfd::LinearSolver, Method::pfmg).
//!
//! Why: in a dense bed the frictional viscosity makes the solids' systems elliptic, with a
//! viscous part that outgrows the inertia as 1/h^2 at a fixed step; ILU(0)'s iterations grow
//! as the square root of that ratio (5 -> 60 a step from 512 to 200k cells, docs/cfd.md) while a
//! multigrid's do not. PFMG works on the structured blocks directly (its set-up builds coarse
//! stencils, no graph coarsening as BoomerAMG's does), so a V-cycle costs a few stencil sweeps.
//!
//! A block is the unknowns offset + i + nx j, 0 <= i < nx, 0 <= j < ny (the u faces, the v faces,
//! the cells of one phase). Each block either gets the multigrid or, where its own coupling is
//! weak against the diagonal (the gas' swirl: inertia and drag), one Jacobi step (its
//! diagonal). The entries of a block inside itself must lie on the 9-point stencil; the blocks
//! must tile the unknowns in order. The hierarchies are set up afresh for every matrix: PFMG's
//! set-up costs about a V-cycle, and keeping them for 5 or 20 steps measured the same to within
//! this machine's scatter (5 %, 8k-131k cells), so a solve is a function of its matrix alone and
//! a restart repeats the run bit for bit (the multigrid pressure, too, sets its hierarchy up for
//! every solve).
//!
//! Without hypre at build time `available()` is false and the constructor throws.

#include <memory>
#include <vector>

#include <Eigen/SparseCore>

namespace hsgsim::cfd {

//! Unknowns offset + i + nx j of a system, a structured nx x ny block.
struct GridBlock {
  int offset = 0, nx = 0, ny = 0;
  bool multigrid = true;  //!< false: the block's diagonal only (one Jacobi step)
  bool operator==(const GridBlock&) const = default;
};

class StructBlockPreconditioner {
 public:
  [[nodiscard]] static bool available();

  //! The blocks in order; they must tile [0, n) (std::invalid_argument otherwise).
  explicit StructBlockPreconditioner(std::vector<GridBlock> blocks);
  ~StructBlockPreconditioner();
  StructBlockPreconditioner(const StructBlockPreconditioner&) = delete;
  StructBlockPreconditioner& operator=(const StructBlockPreconditioner&) = delete;

  //! Takes A's values (n x n, row-major, compressed; the blocks' own entries on the 9-point
  //! stencil, std::invalid_argument otherwise) and sets the hierarchies up. False when a
  //! diagonal entry is zero or not finite (the preconditioner is then unusable).
  bool setup(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A);
  //! x <- M^{-1} x, with the A of the last setup().
  void apply(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A, Eigen::VectorXd& x);

  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] const std::vector<GridBlock>& blocks() const { return blocks_; }
  [[nodiscard]] int setups() const { return setups_; }  //!< multigrid hierarchies built so far (all blocks)

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
  std::vector<GridBlock> blocks_;
  int n_ = 0, setups_ = 0;
};

}  // namespace hsgsim::cfd
