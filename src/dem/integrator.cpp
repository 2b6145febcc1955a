// Velocity Verlet kicks and drifts, and the Hertz and Rayleigh time scales.
#include "terra/dem/integrator.hpp"

#include <cmath>
#include <numbers>

namespace terra::dem {

void kick(ParticleStore& s, double h) noexcept {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    s.velocity[i] += (h * s.inv_mass[i]) * s.force[i];
    s.angular_velocity[i] += (h * s.inv_inertia[i]) * s.torque[i];
  }
}

void drift(ParticleStore& s, double dt) noexcept {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) s.position[i] += dt * s.velocity[i];
}

auto hertz_max_overlap(double mass_eff, double radius_eff, double youngs_eff, double v) -> double {
  return std::pow(15.0 * mass_eff * v * v / (16.0 * youngs_eff * std::sqrt(radius_eff)), 0.4);
}

auto hertz_max_force(double mass_eff, double radius_eff, double youngs_eff, double v) -> double {
  const double d = hertz_max_overlap(mass_eff, radius_eff, youngs_eff, v);
  return 4.0 / 3.0 * youngs_eff * std::sqrt(radius_eff) * d * std::sqrt(d);
}

auto hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double v) -> double {
  return 2.868 * std::pow(mass_eff * mass_eff / (radius_eff * youngs_eff * youngs_eff * v), 0.2);
}

auto rayleigh_time(double radius, double density, double youngs_modulus, double poisson) -> double {
  const double shear = youngs_modulus / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius * std::sqrt(density / shear) / (0.1631 * poisson + 0.8766);
}

}  // namespace terra::dem
