#pragma once
//! \file cfd/models/closures.hpp
//! The set of constitutive models a case selects (ModelChoice), bundled with the material,
//! and the local state they give at (alpha, Theta, shear rate): the stresses, transport
//! coefficients and derived fields every scene uses.
//!
//!   p     = rho Theta P(a, g0, e) + N_f(a)                   [Pa]
//!   mu    = rho d sqrt(Theta) F(a, g0, e) + mu_f(a, shear)   [Pa s] (kinetic + collisional + frictional)
//!   kappa = rho d sqrt(Theta) K(a, g0, e)                    [kg/(m s)]
//!   gamma = rho Theta^(3/2) D(a, g0, e) / d                  [W/m^3]
//!
//! Local equilibrium (thesis Eq. 7.7) balances the kinetic-theory production mu_kt shear^2
//! against gamma: Theta = F d^2 shear^2 / D, with F of the *selected* viscosity (OpenFOAM's
//! algebraic Theta hard-codes Syamlal's whatever viscosity is selected). Frictional work is
//! dissipated directly and does not feed Theta.

#include <memory>
#include <string>

#include "cfd/material.hpp"
#include "cfd/models/conductivity/conductivity.hpp"
#include "cfd/models/drag/drag.hpp"
#include "cfd/models/friction/friction.hpp"
#include "cfd/models/pressure/collisional.hpp"
#include "cfd/models/radial/radial.hpp"
#include "cfd/models/rheology/rheology.hpp"
#include "cfd/models/viscosity/viscosity.hpp"

namespace hsgsim::cfd {

struct ModelChoice {
  std::string radial = "carnahan-starling";
  RadialParams radial_params;  //!< viscosity-divergence beta (cfd/models/radial/)
  std::string viscosity = "gidaspow";
  ViscosityParams viscosity_params;  //!< bocquet beta, khain-meerson a*max (cfd/models/viscosity/)
  std::string conductivity = "gidaspow";
  std::string pressure = "lun";
  std::string bulk_viscosity = "lun";
  std::string dissipation = "lun";
  std::string friction = "schaeffer";
  std::string temperature = "algebraic";  //!< algebraic (local equilibrium) | transport
  std::string drag = "gidaspow";
  FrictionParams friction_params;
  std::string rheology = "kinetic";  //!< kinetic | mu-i | mu-i+kinetic (cfd/models/rheology/)
  RheologyParams rheology_params;
  double g0_width = 1e-3;  //!< g0 regularisation width below alpha_max [-]
  //! Mean-free-path limiter (Sinclair & Jackson 1989): > 0: the kinetic (streaming) viscosity
  //! and the conductivity are multiplied by 1 / (1 + lambda / L), lambda = d / (6 sqrt(2) alpha g0),
  //! L this length [m]; 0: unbounded (kinetic theory as derived).
  double mean_free_path_length = 0.0;
  //! The solids-pressure force of the 2D solver: full (-grad p_s, with its grad(Theta) part) or
  //! alpha (-(dp_s/dalpha)_Theta grad alpha, the form of OpenFOAM's twoPhaseEulerFoam).
  std::string solids_pressure_gradient = "full";
};

struct LocalState {
  double alpha = 0, theta = 0, shear = 0;
  double g0 = 0;
  double p_kinetic = 0;    //!< kinetic + collisional pressure [Pa]
  double p_friction = 0;   //!< N_f [Pa]
  double mu_kinetic = 0, mu_collisional = 0, mu_friction = 0;  //!< [Pa s]
  double mu_rheology = 0;     //!< the mu(I) viscosity eta [Pa s] (0 when the rheology is kinetic)
  double inertial = 0;        //!< inertial number I = |shear| d / sqrt(p / rho_s) [-] (inf: no pressure)
  double kinetic_weight = 1;  //!< w of the rheology blend: mu = w (mu_kt + mu_f) + (1 - w) eta
  double bulk_viscosity = 0;  //!< [Pa s]
  double conductivity = 0;    //!< [kg/(m s)]
  double dissipation = 0;     //!< [W/m^3]
  bool regularised = false;   //!< alpha in a regularisation band (g0 or N_f)
  [[nodiscard]] double pressure() const { return p_kinetic + p_friction; }
  [[nodiscard]] double mu_kt() const { return mu_kinetic + mu_collisional; }
  double production_weight = 1;  //!< the share of mu_kt shear^2 that feeds Theta (RheologyParams::weighted_production: w)
  //! The viscosity whose shear work feeds the granular temperature [Pa s].
  [[nodiscard]] double mu_production() const { return production_weight * mu_kt(); }
  //! The shear viscosity of the stress [Pa s]; mu_kt() alone produces granular temperature.
  [[nodiscard]] double mu() const {
    return kinetic_weight * (mu_kinetic + mu_collisional + mu_friction) + (1.0 - kinetic_weight) * mu_rheology;
  }
  [[nodiscard]] double tau() const { return mu() * shear; }
};

class Closures {
 public:
  //! Validates the material and builds every model (std::invalid_argument on a bad name or
  //! parameter, naming it and the allowed values).
  Closures(const Material& m, const ModelChoice& c);

  [[nodiscard]] const Material& material() const { return m_; }
  [[nodiscard]] const ModelChoice& choice() const { return c_; }
  [[nodiscard]] const RadialDistribution& radial() const { return *g0_; }
  [[nodiscard]] const ShearViscosity& viscosity() const { return *mu_; }
  [[nodiscard]] const Conductivity& conductivity() const { return *kappa_; }
  [[nodiscard]] const GranularPressure& pressure() const { return *p_; }
  [[nodiscard]] const Dissipation& dissipation() const { return *gamma_; }
  [[nodiscard]] const Friction& friction() const { return *fr_; }
  [[nodiscard]] const Drag& drag() const { return *drag_; }
  [[nodiscard]] const Rheology& rheology() const { return *rheo_; }
  [[nodiscard]] bool algebraic_temperature() const { return c_.temperature == "algebraic"; }

  [[nodiscard]] LocalState at(double alpha, double theta, double shear) const;
  //! at(alpha, theta, shear).pressure() alone (kinetic-collisional + frictional) [Pa].
  [[nodiscard]] double pressure_at(double alpha, double theta) const;
  //! (dp/dalpha) at fixed Theta [Pa]: the forward difference over 1e-7 (below alpha_max), as the
  //! solids-pressure wave speed and OpenFOAM's form of the pressure force take it.
  [[nodiscard]] double pressure_slope(double alpha, double theta) const;
  //! The kinetic part of the solids-pressure wave at (alpha, Theta): the slope d p_kinetic /
  //! d alpha at fixed Theta [Pa] (the forward difference of pressure_slope) and the viscosity
  //! that damps a compression wave, 4/3 mu_kt + the bulk viscosity [Pa s] (the frictional parts
  //! of both left out; 0 with a mu(I) rheology, whose blend may replace mu_kt by less).
  struct KineticWave {
    double slope = 0, viscosity = 0;
  };
  [[nodiscard]] KineticWave kinetic_wave(double alpha, double theta) const;
  //! Local-equilibrium Theta [m^2/s^2] at alpha and |shear rate| [1/s].
  [[nodiscard]] double equilibrium_theta(double alpha, double shear) const;
  //! The mean-free-path limiter's factor 1 / (1 + lambda / L) at (alpha, g0); 1 when off.
  [[nodiscard]] double mean_free_path_factor(double alpha, double g0) const;
  //! Haff's time constant tau [s] of a homogeneously cooling gas at (alpha, Theta0).
  [[nodiscard]] double haff_time(double alpha, double theta0) const;

 private:
  Material m_;
  ModelChoice c_;
  std::unique_ptr<RadialDistribution> g0_;
  std::unique_ptr<ShearViscosity> mu_;
  std::unique_ptr<Conductivity> kappa_;
  std::unique_ptr<GranularPressure> p_;
  std::unique_ptr<BulkViscosity> lambda_;
  std::unique_ptr<Dissipation> gamma_;
  std::unique_ptr<Friction> fr_;
  std::unique_ptr<Drag> drag_;
  std::unique_ptr<Rheology> rheo_;
};

//! Aggregation-rate field of the thesis, Eq. 8.5 with Eq. 8.3 and the g0 of Eq. 8.6:
//! beta0 = psi g0_SJ(alpha) sqrt(3 m_n Theta / rho_s) [m^2.5/s].
[[nodiscard]] double beta0(double alpha, double theta, double alpha_max, double mean_mass, double rho_s, double psi);

//! Inertial number I = shear d / sqrt(p / rho_s) [-] (GDR MiDi 2004).
[[nodiscard]] double inertial_number(double shear, double d, double p, double rho_s);

}  // namespace hsgsim::cfd
