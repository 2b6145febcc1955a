// terra::dem walls beyond the infinite plane: a finite thin-walled cylinder (a tube), and what the
// force monitors report for any wall. Geometry only: the contact law (contact.hpp) sees a wall
// contact exactly as a plane contact (infinite radius and mass, seed Eqs. 18 and 20 with
// R_j, m_j -> infinity); the engine adds the wall's prescribed velocity to the relative velocity.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "terra/dem/material.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// A finite cylindrical tube of zero wall thickness: the surface of radius `radius` about the
/// axis through `point` along the unit `axis`, for axial coordinates s = (x − point)·axis in
/// [0, length] (so `point` is the centre of the bottom rim when axis points up). It translates at
/// a prescribed velocity (the lifted cylinder of the repose test); the engine moves `point`.
///
/// Contact rule: the sphere touches the tube's surface point closest to its centre. For a centre
/// with 0 <= s <= length that is the face (normal radial; a sphere inside is pushed inward, one
/// outside outward: the tube has two faces, as a thin steel tube does). For s below 0 (or above
/// length) it is the rim, a circular edge of radius `radius`: the normal runs from the nearest
/// rim point to the centre, so a sphere below the rising cylinder's bottom rim is free unless it
/// touches the edge itself, and then the edge pushes it down and aside — never the full face
/// force of a sphere beside the wall. The face and the edge join continuously (same closest
/// point at s = 0), so a contact sliding off the rim keeps its tangential history.
struct CylinderWall {
  Vec3 point;            ///< on the axis: the centre of the rim at s = 0, m
  Vec3 axis{0, 0, 1};    ///< unit
  double radius = 0.0;   ///< inner radius of the tube, m
  double length = 0.0;   ///< axial extent, m
  MaterialId material = 0;
  Vec3 velocity;         ///< prescribed translation, m/s
};

/// The geometry of sphere (x, r) against the tube c: true when they touch, with the unit normal
/// from the wall to the sphere, the overlap δ = r − d and the arm d (centre to contact point).
/// A centre on the axis (no azimuth) or exactly on the surface (no normal) does not touch.
[[nodiscard]] inline auto sphere_cylinder_contact(const Vec3& x, double r, const CylinderWall& c, Vec3& normal,
                                                  double& overlap, double& arm) noexcept -> bool {
  const Vec3 d = x - c.point;
  const double s = dot(d, c.axis);
  const Vec3 q = d - s * c.axis;  // radial part
  const double rho2 = norm2(q);
  // Quick rejections without a square root: the centre is more than r from the surface radially.
  const double inner = c.radius - r;
  if (inner > 0.0 && rho2 < inner * inner) return false;
  const double outer = c.radius + r;
  if (rho2 > outer * outer || !(rho2 > 0.0)) return false;
  const double sc = std::clamp(s, 0.0, c.length);
  if (std::abs(s - sc) >= r) return false;
  const double rho = std::sqrt(rho2);
  const double dr = rho - c.radius;      // radial offset from the surface (< 0: inside)
  const double ds = s - sc;              // axial offset past the rim (0 on the face)
  const double dist2 = dr * dr + ds * ds;
  if (!(dist2 < r * r && dist2 > 0.0)) return false;
  const double dist = std::sqrt(dist2);
  const Vec3 u = (1.0 / rho) * q;        // radial unit vector
  normal = (dr / dist) * u + (ds / dist) * c.axis;
  overlap = r - dist;
  arm = dist;
  return true;
}

/// A rotation matrix (rows), body to world: x_world = point + R x_body.
struct Mat3 {
  Vec3 r0{1, 0, 0};
  Vec3 r1{0, 1, 0};
  Vec3 r2{0, 0, 1};
};
constexpr auto mul(const Mat3& m, const Vec3& v) noexcept -> Vec3 { return {dot(m.r0, v), dot(m.r1, v), dot(m.r2, v)}; }
/// Rᵀ v (world to body).
constexpr auto mul_transposed(const Mat3& m, const Vec3& v) noexcept -> Vec3 {
  return v.x * m.r0 + v.y * m.r1 + v.z * m.r2;
}
constexpr auto mul(const Mat3& a, const Mat3& b) noexcept -> Mat3 {
  const Vec3 c0{b.r0.x, b.r1.x, b.r2.x};
  const Vec3 c1{b.r0.y, b.r1.y, b.r2.y};
  const Vec3 c2{b.r0.z, b.r1.z, b.r2.z};
  return {{dot(a.r0, c0), dot(a.r0, c1), dot(a.r0, c2)},
          {dot(a.r1, c0), dot(a.r1, c1), dot(a.r1, c2)},
          {dot(a.r2, c0), dot(a.r2, c1), dot(a.r2, c2)}};
}
/// The rotation by the vector θ (axis θ/|θ|, angle |θ|; Rodrigues' formula).
inline auto rotation(const Vec3& theta) noexcept -> Mat3 {
  const double a = norm(theta);
  if (!(a > 0.0)) return {};
  const Vec3 k = (1.0 / a) * theta;
  const double s = std::sin(a);
  const double c1 = 1.0 - std::cos(a);
  return {{1.0 - c1 * (k.y * k.y + k.z * k.z), -s * k.z + c1 * k.x * k.y, s * k.y + c1 * k.x * k.z},
          {s * k.z + c1 * k.x * k.y, 1.0 - c1 * (k.x * k.x + k.z * k.z), -s * k.x + c1 * k.y * k.z},
          {-s * k.y + c1 * k.x * k.z, s * k.x + c1 * k.y * k.z, 1.0 - c1 * (k.x * k.x + k.y * k.y)}};
}
/// Gram–Schmidt on the rows: undoes the rounding drift of many small rotations.
inline auto orthonormalized(const Mat3& m) noexcept -> Mat3 {
  const Vec3 a = (1.0 / norm(m.r0)) * m.r0;
  Vec3 b = m.r1 - dot(m.r1, a) * a;
  b *= 1.0 / norm(b);
  return {a, b, cross(a, b)};
}

/// A rigid triangle-mesh wall (mesh.hpp: STL in, the contact rules): the pose and the prescribed
/// motion. The mesh is stored in its body frame (the vertices as given, less `point` at the time
/// it was added); at time t a body point b is at point + rotation · b. Each step `point` advances
/// by velocity · dt and the body turns by angular_velocity · dt about `point` (a tire: point the
/// axle centre, angular_velocity its spin, velocity its travel). A surface point x moves at
/// velocity + angular_velocity × (x − point); the monitor's moment is about `point`.
struct MeshWall {
  Vec3 point;             ///< the reference point, world, m
  Mat3 rotation;          ///< body to world
  Vec3 velocity;          ///< m/s
  Vec3 angular_velocity;  ///< rad/s, world frame
  MaterialId material = 0;
  bool one_sided = false;  ///< a closed body pushes outward only (mesh.hpp)
};

/// What a wall received in the last force pass: the sum of the contact forces on it, their
/// moment about the wall's reference point (a plane's point, a cylinder's rim centre; the
/// rolling couples included, so that sphere + wall conserve angular momentum) and the number of
/// touching spheres.
struct WallLoad {
  Vec3 force;   ///< N
  Vec3 torque;  ///< N m, about the reference point at the end of the step
  std::size_t contacts = 0;
};

}  // namespace terra::dem
