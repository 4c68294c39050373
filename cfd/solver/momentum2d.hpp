#pragma once
//! \file cfd/solver/momentum2d.hpp
//! The in-plane solids momentum operator on a staggered structured 2D grid (issue 4): u at
//! the x (or r) faces, v at the y (or z) faces, pressure and the viscosities at the cells. At
//! given viscosities mu, bulk viscosity lambda, solids pressure p and swirl w it solves the
//! steady balance (a Stokes-like linear system; the transient solver adds inertia, drag and
//! the pressure correction):
//!
//!   Cartesian:    d(s_xx)/dx + d(s_xy)/dy - dp/dx + S_x = 0,  d(s_xy)/dx + d(s_yy)/dy - dp/dy + S_y = 0
//!   axisymmetric: (1/r) d(r s_rr)/dr + d(s_rz)/dz - s_tt/r - dp/dr + rho alpha w^2/r + S_r = 0,
//!                 (1/r) d(r s_rz)/dr + d(s_zz)/dz - dp/dz + S_z = 0
//!   s_ii = 2 mu d(u_i)/dx_i + (lambda - 2 mu/3) div u,  s_tt = 2 mu u/r + (lambda - 2 mu/3) div u,
//!   s_xy = mu (du/dy + dv/dx),  div u = (1/r) d(r u)/dr + dv/dz (Cartesian: du/dx + dv/dy)
//!
//! Finite volumes on the staggered control volumes (each face's half cells); normal stresses at
//! the cell centres, shear stresses at the cell corners (mu the mean of the four cells); the
//! boundary velocities Dirichlet (a wall: u = v = 0, or given). The centrifugal term
//! rho alpha w^2 / r is where the swirl drives the secondary flow of the disc impeller.

#include <array>
#include <functional>
#include <vector>

#include <Eigen/SparseCore>

#include "cfd/mesh/grid2d.hpp"
#include "cfd/solver/sparsity.hpp"

namespace hsgsim::cfd {

struct MomentumProblem2D {
  const Grid2D* grid = nullptr;
  std::vector<double> mu, lambda, p;                     //!< per cell [Pa s], [Pa s], [Pa]
  std::vector<double> centrifugal;                       //!< per cell rho alpha w^2 / r [N/m^3] (axisymmetric; empty: none)
  std::function<double(double, double)> source_x, source_y;  //!< S at a point [N/m^3]
  std::function<double(double, double)> wall_u, wall_v;      //!< boundary velocities at a point [m/s]
  //! The transient solver's terms per u / v location (the arrays of MomentumSolution; empty:
  //! none; boundary entries unused): an implicit coefficient c [N s/m] adding -c u to the
  //! balance (inertia, drag), and a force [N] (explicit terms: convection, gravity, the gas
  //! pressure, drag towards the other phase).
  std::vector<double> diag_u, diag_v, force_u, force_v;
  //! Per side (Side order): the fraction of the wall's tangential shear kept, 1 no slip
  //! (the wall's tangential velocity over half a cell), 0 free slip (zero shear).
  std::array<double, 4> wall_shear{1.0, 1.0, 1.0, 1.0};
  //! Per side, per corner along it (y-edges 0..ny on west/east, x-edges 0..nx on south/north):
  //! the fraction at each corner instead of the side's constant (a slip law, e.g.
  //! Johnson-Jackson's mu_w / mu); an empty side uses wall_shear.
  std::array<std::vector<double>, 4> wall_shear_at;
};

struct MomentumSolution {
  std::vector<double> u;  //!< (nx + 1) x ny, u(i, j) at x-face i of row j: index j (nx + 1) + i
  std::vector<double> v;  //!< nx x (ny + 1), v(i, j) at y-face j of column i: index j nx + i
};

//! The linear system A x = b of the interior velocities: x the u at x-faces 1..nx-1 of each
//! row (index j (nx - 1) + i - 1), then the v at y-faces 1..ny-1 of each column
//! ((nx - 1) ny + (j - 1) nx + i). Rows are force balances [N].
struct MomentumSystem {
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;  //!< row-major: the iterative solvers' layout
  Eigen::VectorXd b;
};

//! Throws std::invalid_argument for inconsistent sizes or a viscosity that is not > 0.
[[nodiscard]] MomentumSystem assemble_momentum(const MomentumProblem2D& p);
//! The same system into a cache that keeps the pattern between calls (the transient solver's
//! steps): the matrix is the cache's (returned, not copied), the right side goes to b.
const SparsityCache::Matrix& assemble_momentum(const MomentumProblem2D& p, SparsityCache& cache, Eigen::VectorXd& b);
//! The same system from the residual by unit differences (exact: the balance is affine),
//! coloured 3 x 3 per component: 18 residual evaluations. The reference the direct assembly
//! above is tested against.
[[nodiscard]] MomentumSystem assemble_momentum_by_differences(const MomentumProblem2D& p);
//! Adds a centrifugal force (per cell rho alpha w^2 / r [N/m^3], axisymmetric) to the right
//! side b of a system assembled above: on each u row the mean of its two cells times its
//! control volume. The one place of that term: the assemblies above add
//! MomentumProblem2D::centrifugal with it, and the transient solver adds the new swirl's to a
//! system assembled before the swirl was solved.
void add_centrifugal(const Grid2D& g, const std::vector<double>& centrifugal, Eigen::VectorXd& b);
//! The velocities of a solution x of the system, with the boundary values of `p`.
[[nodiscard]] MomentumSolution momentum_velocities(const MomentumProblem2D& p, const Eigen::VectorXd& x);
//! The same into `out` (its storage reused).
void momentum_velocities(const MomentumProblem2D& p, const Eigen::VectorXd& x, MomentumSolution& out);

//! Throws std::invalid_argument for inconsistent sizes or a viscosity that is not > 0.
[[nodiscard]] MomentumSolution solve_momentum(const MomentumProblem2D& p);

}  // namespace hsgsim::cfd
