// terra::dem::Vec3 — a 3-vector value type with the few operations the contact laws need.
#pragma once

#include <cmath>

namespace terra::dem {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr auto operator+=(const Vec3& b) noexcept -> Vec3& {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  constexpr auto operator-=(const Vec3& b) noexcept -> Vec3& {
    x -= b.x;
    y -= b.y;
    z -= b.z;
    return *this;
  }
  constexpr auto operator*=(double s) noexcept -> Vec3& {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr auto operator==(const Vec3&, const Vec3&) noexcept -> bool = default;
};

constexpr auto operator+(const Vec3& a, const Vec3& b) noexcept -> Vec3 { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr auto operator-(const Vec3& a, const Vec3& b) noexcept -> Vec3 { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr auto operator-(const Vec3& a) noexcept -> Vec3 { return {-a.x, -a.y, -a.z}; }
constexpr auto operator*(double s, const Vec3& a) noexcept -> Vec3 { return {s * a.x, s * a.y, s * a.z}; }
constexpr auto operator*(const Vec3& a, double s) noexcept -> Vec3 { return s * a; }
constexpr auto dot(const Vec3& a, const Vec3& b) noexcept -> double { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr auto cross(const Vec3& a, const Vec3& b) noexcept -> Vec3 {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr auto norm2(const Vec3& a) noexcept -> double { return dot(a, a); }
inline auto norm(const Vec3& a) noexcept -> double { return std::sqrt(dot(a, a)); }

/// The part of a in the plane normal to the unit vector n.
constexpr auto project_to_plane(const Vec3& a, const Vec3& n) noexcept -> Vec3 { return a - dot(a, n) * n; }

}  // namespace terra::dem
