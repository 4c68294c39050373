#pragma once
//! \file cfd/field.hpp
//! FlowField, the contract cfd -> compartments (ARCHITECTURE.md): a finite-volume mesh seen
//! as cells and faces plus named cell fields and the solids volumetric face flux phi_s.
//! SI units; vectors are N x 3 in the mesh's Cartesian frame.
//!
//! The 1D Couette mesh: cell i is the shell (annular, per metre of height) or slab (plane,
//! per square metre of wall) between two faces; centres at (x, 0, 0) with x the radius or
//! the distance from the moving wall; face normals (1, 0, 0); the velocity (0, u, 0) is
//! tangential. phi_s = 0 (fully developed). Boundary faces have neighbour -1 and name their
//! patch in boundary_patch.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "cfd/models/closures.hpp"

namespace hsgsim::cfd {

struct CouetteSpec;
struct CouetteResult;
class TwoFluid2D;
struct FieldAverages;

struct FlowField {
  std::string scene;
  double time = 0.0;  //!< [s]; steady scenes: 0
  std::vector<std::array<double, 3>> cell_centre;  //!< [m]
  std::vector<double> cell_volume;                 //!< [m^3]
  std::vector<int> owner, neighbour;               //!< per face; neighbour -1 on a boundary
  std::vector<std::array<double, 3>> face_centre;  //!< [m]
  std::vector<double> face_area;                   //!< [m^2]
  std::vector<std::array<double, 3>> face_normal;  //!< unit, owner -> neighbour
  std::vector<double> phi_s;                       //!< solids volumetric flux owner -> neighbour [m^3/s]; empty: unknown
  std::vector<std::string> boundary_patch;         //!< per face: "" inside, else the patch name
  std::map<std::string, std::vector<double>> scalars;                 //!< N values
  std::map<std::string, std::vector<std::array<double, 3>>> vectors;  //!< N x 3
  std::map<std::string, std::string> units;        //!< field name -> SI unit
  std::map<std::string, std::string> attributes;   //!< scene, material, models, ...

  [[nodiscard]] std::size_t cells() const { return cell_volume.size(); }
  [[nodiscard]] std::size_t faces() const { return owner.size(); }
  //! Sizes agree, owners/neighbours index cells, volumes and areas > 0, fields finite;
  //! std::invalid_argument naming the first problem.
  void validate() const;
};

//! The continuum monitor (thesis chapter 5; issue: "the cells where the continuum assumption
//! fails"): per cell the mean free path lambda = d / (6 sqrt(2) alpha g0) [m] and the Knudsen
//! number Kn = lambda / L, L the domain's smallest extent (the Couette gap; min(radius, height)
//! of a vessel), as fields `mean_free_path` and `knudsen`; with a mu(I) rheology also
//! `mu_i_ill_posed` (1 where mu(I) carries most of the stress, w < 1/2, at an I outside the
//! well-posed window of Barker et al. 2015). Chapman-Enskog kinetic theory needs Kn << 1:
//! Kn > kKnudsenLimit is reported. Adds the fields and the attribute `continuum_monitor`.
constexpr double kKnudsenLimit = 0.1;
//! The summary's largest mean free path is that of the cells with alpha_s >= this: an empty
//! cell's lambda (up to 1e300 m: no collisions) says nothing about the solids.
constexpr double kMonitorSolids = 1e-3;
void add_continuum_monitor(FlowField& f, const Closures& cl, double length);
struct ContinuumSummary {
  std::size_t cells = 0, rarefied_cells = 0, ill_posed_cells = 0;
  double rarefied_solids = 0.0, ill_posed_solids = 0.0;  //!< solids-volume fractions [-]
  double length = 0.0;                                   //!< [m]
  double max_mean_free_path = 0.0;                       //!< [m], over the cells with alpha_s >= kMonitorSolids (0: none)
  [[nodiscard]] std::string text() const;                //!< one line for the run summary
};
//! From the monitor's fields of `f` (add_continuum_monitor).
[[nodiscard]] ContinuumSummary continuum_summary(const FlowField& f, double length);

//! The Couette profile as a FlowField (fields alpha_s, U_s, Theta, g0, p_s, tau, mu_s,
//! mu_kin, mu_col, mu_fr, mu_ratio = mu_fr / (mu_kin + mu_col), inertial_number, beta0, shear_rate, regularised).
[[nodiscard]] FlowField couette_flow_field(const CouetteSpec& spec, const CouetteResult& r, const Closures& cl);

//! A 2D two-fluid flow (cfd/solver/twofluid2d.hpp) as a FlowField: the mesh of
//! Grid2D::flow_field() with phi_s, fields alpha_s, Theta, U_s and U_g (in-plane u, v and the
//! out-of-plane/swirl w: axisymmetric (u_r, u_z, u_theta) at centres (r, z, 0)), p_g, p_s,
//! mu_s, mu_kin, mu_col, mu_fr, g0, shear_rate, inertial_number, beta0, regularised; the
//! time means when `avg` holds a duration (closures evaluated at the mean alpha, Theta, shear).
[[nodiscard]] FlowField twofluid_flow_field(const TwoFluid2D& solver, const Closures& cl, double psi, double mean_mass,
                                            const FieldAverages* avg = nullptr);

//! One uniform cell of volume 1 m^3 holding a local state (simple shear, homogeneous cooling);
//! beta0 with efficiency psi and mean mass m_n (0: one particle).
[[nodiscard]] FlowField uniform_flow_field(const std::string& scene, const LocalState& s, double time, const Closures& cl,
                                           double psi = 1.0, double mean_mass = 0.0);

}  // namespace hsgsim::cfd
