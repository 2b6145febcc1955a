// terra::dem force pass: contact geometry, the contact loops over candidate pairs, and a
// brute-force candidate search (the engine's cell grid will produce the same candidate lists).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "terra/dem/contact.hpp"
#include "terra/dem/history.hpp"
#include "terra/dem/material.hpp"
#include "terra/dem/particle.hpp"

namespace terra::dem {

/// One contact of the last force pass, for monitors and output.
struct ContactRecord {
  PairKey key;        ///< (i, j) spheres, or (i, plane index) when wall is true
  bool wall = false;
  double overlap = 0.0;
  double normal_force = 0.0;  ///< F_n, N (elastic + damping)
  Vec3 force;                 ///< on sphere i
};

/// Geometry of spheres i and j; false when they do not overlap.
inline auto sphere_sphere_geometry(const ParticleStore& s, std::size_t i, std::size_t j, ContactGeometry& g) -> bool {
  const Vec3 d = s.position[i] - s.position[j];
  const double dist2 = norm2(d);
  const double rsum = s.radius[i] + s.radius[j];
  if (!(dist2 < rsum * rsum)) return false;
  const double dist = std::sqrt(dist2);
  if (!(dist > 0.0)) return false;  // coincident centres: no defined normal
  g.normal = (1.0 / dist) * d;
  g.overlap = rsum - dist;
  g.radius_eff = s.radius[i] * s.radius[j] / rsum;
  g.mass_eff = s.mass[i] * s.mass[j] / (s.mass[i] + s.mass[j]);
  g.arm_i = s.radius[i] - 0.5 * g.overlap;
  g.arm_j = s.radius[j] - 0.5 * g.overlap;
  const Vec3 vi = s.velocity[i] + cross(s.angular_velocity[i], -g.arm_i * g.normal);
  const Vec3 vj = s.velocity[j] + cross(s.angular_velocity[j], g.arm_j * g.normal);
  g.velocity = vi - vj;
  g.spin_i = s.angular_velocity[i];
  g.spin_j = s.angular_velocity[j];
  return true;
}

/// Geometry of sphere i on a plane (R_j = ∞, m_j = ∞); false when it does not touch.
inline auto sphere_plane_geometry(const ParticleStore& s, std::size_t i, const Plane& w, ContactGeometry& g) -> bool {
  const double h = dot(s.position[i] - w.point, w.normal);  // centre height above the plane
  const double delta = s.radius[i] - h;
  if (!(delta > 0.0)) return false;
  g.normal = w.normal;
  g.overlap = delta;
  g.radius_eff = s.radius[i];
  g.mass_eff = s.mass[i];
  g.arm_i = h;
  g.arm_j = 0.0;
  g.velocity = s.velocity[i] + cross(s.angular_velocity[i], -h * w.normal) - w.velocity;
  g.spin_i = s.angular_velocity[i];
  g.spin_j = Vec3{};
  return true;
}

/// All pairs i < j, in increasing key order (O(N²): single contacts and small tests only).
inline auto all_pairs(std::size_t n) -> std::vector<PairKey> {
  std::vector<PairKey> out;
  out.reserve(n * (n - (n > 0 ? 1 : 0)) / 2);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
  return out;
}

/// Sphere–sphere contacts among the candidates: forces and torques added to s.force, s.torque;
/// the history pass is run on hist; each touching contact appended to records (if not null).
template <class Law>
void sphere_contacts(ParticleStore& s, const MaterialTable& mt, const Law& law, std::span<const PairKey> candidates,
                     ContactHistoryMap& hist, double dt, std::vector<ContactRecord>* records) {
  hist.begin_pass();
  ContactGeometry g;
  for (const PairKey& k : candidates) {
    const std::size_t i = k.first;
    const std::size_t j = k.second;
    if (!sphere_sphere_geometry(s, i, j, g)) continue;
    const ContactForce c = law(g, mt.pair(s.material[i], s.material[j]), hist.touch(k), dt);
    s.force[i] += c.force;
    s.force[j] -= c.force;
    s.torque[i] += c.torque_i;
    s.torque[j] += c.torque_j;
    if (records != nullptr) records->push_back({k, false, g.overlap, c.normal_force, c.force});
  }
  hist.end_pass();
}

/// Sphere–plane contacts of every sphere with every plane (same law, same pair table).
template <class Law>
void plane_contacts(ParticleStore& s, std::span<const Plane> planes, const MaterialTable& mt, const Law& law,
                    ContactHistoryMap& hist, double dt, std::vector<ContactRecord>* records) {
  hist.begin_pass();
  ContactGeometry g;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t w = 0; w < planes.size(); ++w) {
      if (!sphere_plane_geometry(s, i, planes[w], g)) continue;
      const PairKey k{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(w)};
      const ContactForce c = law(g, mt.pair(s.material[i], planes[w].material), hist.touch(k), dt);
      s.force[i] += c.force;
      s.torque[i] += c.torque_i;
      if (records != nullptr) records->push_back({k, true, g.overlap, c.normal_force, c.force});
    }
  }
  hist.end_pass();
}

}  // namespace terra::dem
