// terra::dem contact geometry: what a contact law sees of a sphere on a sphere and of a sphere on a
// wall (plane, cylinder, mesh). One statement, used by the engine's force pass (engine.cpp, with
// the periodic image and its structure-of-arrays rows) and by the unit tests of the laws. Pure
// functions on values; the callers test contact first, because each clears its own history on
// separation.
#pragma once

#include <cmath>

#include "terra/dem/contact.hpp"
#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// Sphere i on sphere j, centres d = x_i − x_j apart (a periodic image's shift included), with
/// 0 < dist2 = |d|² < (r_i + r_j)²: the callers test that (coincident centres have no normal). Seed Eqs. 18 and 20: R* = r_i r_j / (r_i + r_j) and
/// m* = m_i m_j / (m_i + m_j), both from one division; the contact point halfway through the
/// overlap (arms r − δ/2). The relative velocity at the contact point,
/// v_i + ω_i × (−a_i n) − (v_j + ω_j × (a_j n)) = v_i − v_j − (a_i ω_i + a_j ω_j) × n, takes one cross product.
[[gnu::always_inline]] inline void sphere_sphere_geometry(const Vec3& d, double dist2, double ri, double rj, double mi,
                                                          double mj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                                          const Vec3& wj, ContactGeometry& g) noexcept {
  const double rsum = ri + rj;
  const double dist = std::sqrt(dist2);
  g.normal = (1.0 / dist) * d;
  g.overlap = rsum - dist;
  const double inv = 1.0 / (rsum * (mi + mj));
  g.radius_eff = ri * rj * (mi + mj) * inv;
  g.mass_eff = mi * mj * rsum * inv;
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = rj - 0.5 * g.overlap;
  g.velocity = (vi - vj) - cross(g.arm_i * wi + g.arm_j * wj, g.normal);
  g.spin_i = wi;
  g.spin_j = wj;
}

/// Sphere i on a wall: R_j = m_j = ∞, and the wall flat for the law (a cylinder's curvature is
/// neglected). normal: unit, from the wall to the centre; overlap δ > 0; arm: the distance from
/// the centre to the contact point (along −normal); wall_velocity: the wall's velocity there.
[[gnu::always_inline]] inline void sphere_wall_geometry(const Vec3& normal, double overlap, double arm, double ri,
                                                        double mi, const Vec3& vi, const Vec3& wi,
                                                        const Vec3& wall_velocity, ContactGeometry& g) noexcept {
  g.normal = normal;
  g.overlap = overlap;
  g.radius_eff = ri;
  g.mass_eff = mi;
  g.arm_i = arm;
  g.arm_j = 0.0;
  g.velocity = vi + cross(wi, -arm * normal) - wall_velocity;
  g.spin_i = wi;
  g.spin_j = Vec3{};
}

}  // namespace terra::dem
