#pragma once
//! \file cfd/solver/swirl2d.hpp
//! The viscous operator of the out-of-plane velocity w on a structured 2D grid - the swirl
//! u_theta of an axisymmetric (r, z) flow, or the z-velocity of a Cartesian (x, y) one - at
//! a given viscosity field, the piece of the solids momentum that carries the impeller's
//! torque (issue 4):
//!
//!   axisymmetric: (1/r^2) d/dr(r^2 tau_rt) + d/dz(tau_zt) + S = 0,  tau_rt = mu r d(w/r)/dr,  tau_zt = mu dw/dz
//!   Cartesian:    d/dx(mu dw/dx) + d/dy(mu dw/dy) + S = 0
//!
//! Finite volumes on the angular-momentum (torque) balance of each cell, so the torques on
//! the walls balance the sources exactly: sum over r-faces of r_f tau_rt,f A_f, over z-faces
//! of r_c tau_zt,f A_f, plus r_c V S = 0 (Cartesian: r = 1). Face viscosity the harmonic mean of
//! the cells (a jump in mu, as at a dense layer, stays sharp); walls Dirichlet over half a
//! cell, or with a wall viscosity (a slip law: Johnson-Jackson's tau = c u_slip in series
//! with the half cell gives mu_wall = mu / (1 + mu / (c d)); free slip mu_wall = 0); on the
//! axis w = 0 is implied and there is no face. Linear in w: one sparse solve.
//!
//! swirl_faces() gives the operator face by face, for the transient solver to assemble row by
//! row with its inertia, drag and convection; swirl_viscous() the assembled operator (rows:
//! torque balances, A w = b); solve_swirl() is the steady problem the manufactured-solution test
//! verifies.

#include <array>
#include <functional>
#include <vector>

#include <Eigen/SparseCore>

#include "cfd/mesh/grid2d.hpp"

namespace hsgsim::cfd {

struct SwirlProblem2D {
  const Grid2D* grid = nullptr;
  std::vector<double> mu;      //!< per cell [Pa s], > 0
  //! Optional interior-face viscosities [Pa s] (both empty, or both sized): r-faces
  //! (nx + 1) x ny at j (nx + 1) + i, z-faces nx x (ny + 1) at j nx + i (the boundary entries
  //! unused); empty: the harmonic mean of the two cells' mu.
  std::vector<double> mu_x, mu_y;
  std::vector<double> source;  //!< per cell [N/m^3]
  std::function<double(double, double)> wall_w;  //!< w on the walls at the face centre (x, y) [m/s]
  //! Per side (Side order), per boundary face along it (ny on west/east, nx on south/north):
  //! the wall viscosity [Pa s]; an empty side uses the cell's mu (no slip).
  std::array<std::vector<double>, 4> wall_mu;
};

//! One wall face's torque on the flow [N m] (Cartesian: force [N]): k_cell w_cell + k_wall.
struct SwirlWallTerm {
  Side side;
  int cell;
  double k_cell, k_wall;
};

//! The viscous operator face by face (swirl_faces): the torque each face puts on its cells.
//! An interior r-face between the inner cell a = (i - 1, j) and the outer c = (i, j) puts
//! to_outer w_c - to_inner w_a on a and the opposite on c (axisymmetric k / r_c and k / r_a,
//! Cartesian both k: the torque rf tau_rt A); a z-face between the cell below a = (i, j - 1) and
//! above c = (i, j) puts z (w_c - w_a) on a and the opposite on c; a wall face k_cell w + k_wall
//! on its cell (walls, and per side the k_cell).
struct SwirlFaces {
  std::vector<double> to_inner, to_outer;  //!< r-faces, (nx + 1) x ny at j (nx + 1) + i (i = 1 .. nx - 1 set)
  std::vector<double> z;                   //!< z-faces, nx x (ny + 1) at j nx + i (j = 1 .. ny - 1 set)
  //! Per side, per boundary face along it: the wall's k_cell (empty: no wall faces, the axis).
  std::array<std::vector<double>, 4> wall;
  Eigen::VectorXd b;                       //!< per cell: -sum of the walls' k_wall
  std::vector<SwirlWallTerm> walls;        //!< per row west and east, then per column south and north
};

//! The faces of `p` (mu, mu_x, mu_y, wall_w, wall_mu; source unused) into `f`, its storage
//! reused. Throws std::invalid_argument for inconsistent sizes or mu not > 0.
void swirl_faces(const SwirlProblem2D& p, SwirlFaces& f);

//! The assembled viscous operator: A w = b is the torque balance without sources.
struct SwirlOperator {
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b;                 //!< per cell
  std::vector<SwirlWallTerm> walls;
};

//! The operator of `p` (mu, mu_x, mu_y, wall_w, wall_mu; source unused), from swirl_faces.
//! Throws std::invalid_argument for inconsistent sizes or mu not > 0.
[[nodiscard]] SwirlOperator swirl_viscous(const SwirlProblem2D& p);

//! The lever arm of a cell's torque row: r_c (axisymmetric) or 1 (Cartesian).
[[nodiscard]] double swirl_lever(const Grid2D& g, int i);

struct SwirlSolution {
  std::vector<double> w;                       //!< per cell [m/s]
  double torque_walls = 0.0;                   //!< sum of the wall torques [N m] (Cartesian: forces [N])
  double torque_sources = 0.0;                 //!< sum of r_c V S [N m]
};

//! Throws std::invalid_argument for inconsistent sizes or a viscosity that is not > 0.
[[nodiscard]] SwirlSolution solve_swirl(const SwirlProblem2D& p);

}  // namespace hsgsim::cfd
