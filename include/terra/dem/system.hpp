// terra::dem::BasicSystem — spheres, planes, a material table and one contact law, stepped by
// velocity Verlet. The force pass (forces.hpp), the candidate search and the integrator
// (integrator.hpp) are separate; this class only sequences them. Candidates are all pairs for
// now (single contacts, small tests); the engine's cell grid will replace candidates().
#pragma once

#include <span>
#include <vector>

#include "terra/dem/contact.hpp"
#include "terra/dem/forces.hpp"
#include "terra/dem/history.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/material.hpp"
#include "terra/dem/particle.hpp"

namespace terra::dem {

template <class Law>
class BasicSystem {
 public:
  explicit BasicSystem(MaterialTable materials, Law law = {}) : materials_(std::move(materials)), law_(law) {}

  /// Add a solid sphere of material m (its density from the table); returns its index.
  auto add_sphere(const Vec3& x, double radius, MaterialId m, const Vec3& v = {}, const Vec3& w = {}) -> std::size_t {
    forces_valid_ = false;
    return particles_.add(x, radius, materials_.material(m).density, m, v, w);
  }
  /// Add an infinite rigid plane through point with the given unit normal; returns its index.
  auto add_plane(const Vec3& point, const Vec3& normal, MaterialId m, const Vec3& velocity = {}) -> std::size_t {
    forces_valid_ = false;
    planes_.push_back({point, (1.0 / norm(normal)) * normal, m, velocity});
    return planes_.size() - 1;
  }
  void set_gravity(const Vec3& g) noexcept {
    gravity_ = g;
    forces_valid_ = false;
  }

  /// One velocity-Verlet step of dt.
  void step(double dt) {
    if (!forces_valid_) compute_forces(0.0);  // forces at t for the first half kick (no history advance)
    kick(particles_, 0.5 * dt);
    drift(particles_, dt);
    compute_forces(dt);
    kick(particles_, 0.5 * dt);
    time_ += dt;
  }

  /// Gravity plus every contact at the current positions and velocities; the histories advance by
  /// v_τ dt (dt = 0: evaluate only).
  void compute_forces(double dt) {
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      particles_.force[i] = particles_.mass[i] * gravity_;
      particles_.torque[i] = {};
    }
    records_.clear();
    if (candidates_for_ != particles_.size()) {
      candidates_ = all_pairs(particles_.size());
      candidates_for_ = particles_.size();
    }
    if (dt > 0.0) {
      sphere_contacts(particles_, materials_, law_, candidates_, sphere_history_, dt, &records_);
      plane_contacts(particles_, planes_, materials_, law_, plane_history_, dt, &records_);
    } else {  // evaluate on copies: a zero-length step must not clear or advance any history
      ContactHistoryMap s = sphere_history_;
      ContactHistoryMap p = plane_history_;
      sphere_contacts(particles_, materials_, law_, candidates_, s, dt, &records_);
      plane_contacts(particles_, planes_, materials_, law_, p, dt, &records_);
    }
    forces_valid_ = true;
  }

  [[nodiscard]] auto particles() noexcept -> ParticleStore& { return particles_; }
  [[nodiscard]] auto particles() const noexcept -> const ParticleStore& { return particles_; }
  [[nodiscard]] auto planes() const noexcept -> std::span<const Plane> { return planes_; }
  [[nodiscard]] auto materials() const noexcept -> const MaterialTable& { return materials_; }
  [[nodiscard]] auto time() const noexcept -> double { return time_; }
  /// The contacts of the last force pass.
  [[nodiscard]] auto contacts() const noexcept -> std::span<const ContactRecord> { return records_; }
  [[nodiscard]] auto sphere_history() const noexcept -> const ContactHistoryMap& { return sphere_history_; }
  [[nodiscard]] auto plane_history() const noexcept -> const ContactHistoryMap& { return plane_history_; }

 private:
  MaterialTable materials_;
  Law law_;
  ParticleStore particles_;
  std::vector<Plane> planes_;
  Vec3 gravity_{};
  double time_ = 0.0;
  bool forces_valid_ = false;
  std::vector<PairKey> candidates_;
  std::size_t candidates_for_ = 0;
  ContactHistoryMap sphere_history_;
  ContactHistoryMap plane_history_;
  std::vector<ContactRecord> records_;
};

/// The seed's model.
using System = BasicSystem<HertzMindlin>;

}  // namespace terra::dem
