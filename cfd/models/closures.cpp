#include "cfd/models/closures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace hsgsim::cfd {

Closures::Closures(const Material& m, const ModelChoice& c) : m_(m), c_(c) {
  m_.validate();
  if (c.temperature != "algebraic" && c.temperature != "transport")
    throw std::invalid_argument(fmt::format("unknown temperature model '{}'; allowed: algebraic, transport", c.temperature));
  if (!(c.g0_width > 0.0 && c.g0_width < 0.1))
    throw std::invalid_argument(fmt::format("g0 regularisation width = {:g}; allowed: 0 < width < 0.1", c.g0_width));
  g0_ = make_radial(c.radial, m.packing_limit, c.g0_width, c.radial_params);
  mu_ = make_viscosity(c.viscosity, m.packing_limit, c.g0_width, c.viscosity_params);
  kappa_ = make_conductivity(c.conductivity);
  p_ = make_pressure(c.pressure);
  lambda_ = make_bulk_viscosity(c.bulk_viscosity);
  gamma_ = make_dissipation(c.dissipation);
  fr_ = make_friction(c.friction, m_, c.friction_params);
  drag_ = make_drag(c.drag);
  if (c.solids_pressure_gradient != "full" && c.solids_pressure_gradient != "alpha")
    throw std::invalid_argument(fmt::format("unknown solids-pressure gradient '{}'; allowed: full, alpha", c.solids_pressure_gradient));
  if (!(c.mean_free_path_length >= 0.0) || !std::isfinite(c.mean_free_path_length))
    throw std::invalid_argument(fmt::format("mean-free-path length = {:g} m; allowed: >= 0 (0: no limiter)", c.mean_free_path_length));
  rheo_ = make_rheology(c.rheology, c.rheology_params);
}

LocalState Closures::at(double a, double theta, double shear) const {
  LocalState s;
  s.alpha = a;
  s.theta = theta;
  s.shear = shear;
  const double e = m_.restitution, rho = m_.density, d = m_.diameter;
  s.g0 = g0_->value(a);
  const double st = std::sqrt(std::max(theta, 0.0));
  const ViscosityParts F = mu_->reduced(a, s.g0, e);
  s.p_kinetic = rho * theta * p_->reduced(a, s.g0, e);
  s.p_friction = fr_->pressure(a);
  const double fl = mean_free_path_factor(a, s.g0);
  s.mu_kinetic = rho * d * st * F.kinetic * fl;
  s.mu_collisional = rho * d * st * F.collisional;
  s.mu_friction = fr_->viscosity(a, shear);
  s.bulk_viscosity = rho * d * st * lambda_->reduced(a, s.g0, e);
  s.conductivity = rho * d * st * kappa_->reduced(a, s.g0, e) * fl;
  s.dissipation = rho * theta * st * gamma_->reduced(a, s.g0, e) / d;
  s.regularised = fr_->regularised(a) || mu_->regularised(a) || a > m_.packing_limit - c_.g0_width;
  const double p = s.pressure();
  s.inertial = inertial_number(shear, d, p, rho);
  s.kinetic_weight = rheo_->kinetic_weight(s.inertial, a);
  if (s.kinetic_weight < 1.0) s.mu_rheology = rheo_->mu_i_viscosity(shear, p, s.inertial, c_.friction_params.shear_floor);
  if (c_.rheology_params.weighted_production) s.production_weight = s.kinetic_weight;
  return s;
}

double Closures::pressure_at(double a, double theta) const {
  return m_.density * theta * p_->reduced(a, g0_->value(a), m_.restitution) + fr_->pressure(a);
}

double Closures::pressure_slope(double a, double theta) const {
  const double h = 1e-7;
  return (pressure_at(std::min(a + h, m_.packing_limit - 1e-12), theta) - pressure_at(a, theta)) / h;
}

Closures::KineticWave Closures::kinetic_wave(double a, double theta) const {
  const double h = 1e-7, e = m_.restitution, rho = m_.density, d = m_.diameter;
  const double a1 = std::min(a + h, m_.packing_limit - 1e-12);
  const double g0 = g0_->value(a);
  KineticWave w;
  w.slope = rho * theta * (p_->reduced(a1, g0_->value(a1), e) - p_->reduced(a, g0, e)) / h;
  if (c_.rheology != "kinetic") return w;  // a mu(I) rheology replaces mu_kt by a blend: no damping is counted on
  const ViscosityParts F = mu_->reduced(a, g0, e);
  w.viscosity = rho * d * std::sqrt(std::max(theta, 0.0)) *
                (4.0 / 3.0 * (F.kinetic * mean_free_path_factor(a, g0) + F.collisional) + lambda_->reduced(a, g0, e));
  return w;
}

double Closures::equilibrium_theta(double a, double shear) const {
  const double e = m_.restitution, d = m_.diameter;
  const double g0 = g0_->value(a);
  const ViscosityParts F = mu_->reduced(a, g0, e);
  return (F.kinetic * mean_free_path_factor(a, g0) + F.collisional) * d * d * shear * shear / gamma_->reduced(a, g0, e);
}

double Closures::mean_free_path_factor(double a, double g0) const {
  if (!(c_.mean_free_path_length > 0.0)) return 1.0;
  // 1 / (1 + lambda/L) = 6 sqrt(2) a g0 L / (6 sqrt(2) a g0 L + d): finite (-> 0) as a -> 0
  const double x = 6.0 * std::sqrt(2.0) * std::max(a, 0.0) * g0 * c_.mean_free_path_length;
  return x / (x + m_.diameter);
}

double Closures::haff_time(double a, double theta0) const {
  // (3/2) rho a dTheta/dt = -rho Theta^(3/2) D / d  =>  Theta = Theta0 / (1 + t/tau)^2,
  // tau = 3 a d / (D sqrt(Theta0))
  const double D = gamma_->reduced(a, g0_->value(a), m_.restitution);
  return 3.0 * a * m_.diameter / (D * std::sqrt(theta0));
}

double beta0(double alpha, double theta, double alpha_max, double mean_mass, double rho_s, double psi) {
  const double g0 = 1.0 / (1.0 - std::cbrt(alpha / alpha_max));
  return psi * g0 * std::sqrt(3.0 * mean_mass * theta / rho_s);
}

double inertial_number(double shear, double d, double p, double rho_s) {
  return p > 0.0 ? std::abs(shear) * d / std::sqrt(p / rho_s) : std::numeric_limits<double>::infinity();
}

}  // namespace hsgsim::cfd
