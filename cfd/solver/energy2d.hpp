#pragma once
//! \file cfd/solver/energy2d.hpp
//! The granular-energy operator on a structured 2D grid (Cartesian or axisymmetric): one
//! assembly, used by the transient two-fluid solver every step and by the steady problem
//! below, which the manufactured-solution test verifies (issue 4).
//!
//! assemble_energy() builds the linear system of one linearisation, per cell
//!
//!   sum over faces of kappa_f (Theta_c - Theta_nb) A_f / d_f           (conduction)
//!   + sum over outflow faces of C_f Theta_c - sum over inflow faces of C_f Theta_nb (upwind convection)
//!   + diag_c Theta_c = rhs_c,
//!
//! kappa_f the mean of the two cells' conductivities, d_f the centre distance; walls: zero
//! flux, or (wall_theta given) Theta at the face over half a cell; on the axis (r = 0) there
//! is no face. With diag >= 0, rhs >= 0 and C_f >= 0 this is an M-matrix with a positive
//! right side: Theta > 0.
//!
//! solve_energy() solves the steady balance
//!   div(kappa grad Theta) + production - gamma(alpha, Theta) + S = 0
//! (kappa and gamma from the closures at the cell's alpha, Dirichlet walls) by Picard
//! iterations of that assembly: kappa at the last iterate, gamma linearised about it,
//! gamma ~ (3/2) gamma(Theta_k) Theta / Theta_k - gamma(Theta_k) / 2 (the transient solver's
//! linearisation), until the relative change is below `tolerance`.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "cfd/mesh/grid2d.hpp"
#include "cfd/models/closures.hpp"
#include "cfd/solver/sparsity.hpp"

namespace hsgsim::cfd {

struct EnergyAssembly2D {
  const Grid2D* grid = nullptr;
  std::vector<double> kappa;        //!< per cell [kg/(m s)]
  std::vector<double> diag, rhs;    //!< per cell [W/(m^2/s^2)], [W]
  std::vector<double> convection;   //!< per face (x-faces then y-faces, TwoFluidState order): C_f = (3/2) rho_s F_s [kg/s], signed along +x/+y; empty: none
  std::function<double(double, double)> wall_theta;  //!< Theta on the walls at the face centre; empty: zero flux
};

struct EnergySystem2D {
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;  //!< row-major: the iterative solvers' layout
  Eigen::VectorXd b;
};

//! Throws std::invalid_argument for inconsistent sizes.
[[nodiscard]] EnergySystem2D assemble_energy(const EnergyAssembly2D& e);
//! The same into a cache that keeps the pattern between calls: the matrix is the cache's
//! (returned, not copied), the right side goes to b.
const SparsityCache::Matrix& assemble_energy(const EnergyAssembly2D& e, SparsityCache& cache, Eigen::VectorXd& b);

struct EnergyProblem2D {
  const Grid2D* grid = nullptr;
  const Closures* closures = nullptr;
  std::vector<double> alpha;       //!< per cell
  std::vector<double> production;  //!< per cell [W/m^3] (mu_kt shear^2)
  std::vector<double> source;      //!< per cell [W/m^3] (0, or a manufactured source)
  //! Theta on the walls [m^2/s^2] as a function of the face centre (x, y).
  std::function<double(double, double)> wall_theta;
  double tolerance = 1e-12;        //!< on max |Theta_k+1 / Theta_k - 1|
  int max_iterations = 500;
};

struct EnergySolution {
  std::vector<double> theta;  //!< per cell
  int iterations = 0;
  bool converged = false;
  std::string message;
};

//! Throws std::invalid_argument for inconsistent sizes or alpha outside (0, alpha_max).
[[nodiscard]] EnergySolution solve_energy(const EnergyProblem2D& p, double theta_guess);

}  // namespace hsgsim::cfd
