// terra::dem particle storage: spheres as a structure of arrays (one array per field, like
// LAMMPS atom->x, v, omega, f, torque), and rigid planes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "terra/dem/material.hpp"
#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// Spheres, structure of arrays. Index i is the particle id of the contact-history keys.
struct ParticleStore {
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  std::vector<Vec3> force;   ///< accumulated this step
  std::vector<Vec3> torque;  ///< accumulated this step
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;     ///< 0 for a fixed sphere
  std::vector<double> inv_inertia;  ///< 1/I, I = (2/5) m R² (solid sphere); 0 for a fixed sphere
  std::vector<MaterialId> material;

  [[nodiscard]] auto size() const noexcept -> std::size_t { return position.size(); }

  /// Append a solid sphere of the given density; returns its index.
  auto add(const Vec3& x, double r, double density, MaterialId m, const Vec3& v = {}, const Vec3& w = {})
      -> std::size_t {
    const double mm = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back(w);
    force.push_back({});
    torque.push_back({});
    radius.push_back(r);
    mass.push_back(mm);
    inv_mass.push_back(1.0 / mm);
    inv_inertia.push_back(1.0 / (0.4 * mm * r * r));
    material.push_back(m);
    return position.size() - 1;
  }
};

/// An infinite rigid plane (infinite mass and radius); spheres touch it from the side its normal
/// points to. It may translate at a constant velocity (not integrated).
struct Plane {
  Vec3 point;
  Vec3 normal;  ///< unit
  MaterialId material = 0;
  Vec3 velocity;
};

}  // namespace terra::dem
