// terra::dem force pass for a few spheres: geometry.hpp's contact geometry on a particle store,
// the contact loops over candidate pairs, and a brute-force candidate search (the engine's cell
// grid produces the same candidate lists).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "terra/dem/contact.hpp"
#include "terra/dem/geometry.hpp"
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

/// Geometry of spheres i and j (geometry.hpp); false when they do not overlap.
inline auto sphere_sphere_geometry(const ParticleStore& s, std::size_t i, std::size_t j, ContactGeometry& g) -> bool {
  const Vec3 d = s.position[i] - s.position[j];
  const double dist2 = norm2(d);
  const double rsum = s.radius[i] + s.radius[j];
  if (!(dist2 < rsum * rsum && dist2 > 0.0)) return false;  // apart, or coincident centres (no normal)
  sphere_sphere_geometry(d, dist2, s.radius[i], s.radius[j], s.mass[i], s.mass[j], s.velocity[i], s.velocity[j],
                         s.angular_velocity[i], s.angular_velocity[j], g);
  return true;
}

/// Geometry of sphere i on a plane (geometry.hpp's wall); false when it does not touch.
inline auto sphere_plane_geometry(const ParticleStore& s, std::size_t i, const Plane& w, ContactGeometry& g) -> bool {
  const double h = dot(s.position[i] - w.point, w.normal);  // centre height above the plane
  const double delta = s.radius[i] - h;
  if (!(delta > 0.0)) return false;
  sphere_wall_geometry(w.normal, delta, h, s.radius[i], s.mass[i], s.velocity[i], s.angular_velocity[i], w.velocity, g);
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
