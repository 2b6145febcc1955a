// terra::dem random fill: spheres placed at random without overlap (random sequential addition)
// inside a vertical cylinder, deterministic per seed (std::mt19937_64).
#pragma once

#include <cstdint>
#include <vector>

#include "terra/dem/vec3.hpp"

namespace terra::dem {

struct FillSphere {
  Vec3 x;
  double radius = 0.0;
};

/// The region of a cylinder fill: centres at distance <= radius − r from the z axis through
/// (cx, cy) and with r <= z − z_lo <= height − r.
struct CylinderRegion {
  double cx = 0.0;
  double cy = 0.0;
  double radius = 0.0;
  double z_lo = 0.0;
  double height = 0.0;
};

/// `count` spheres with radii uniform in mean_radius (1 ± spread), drawn first, then placed in
/// the drawn order, each at the first of up to max_attempts uniform random positions (uniform in
/// the disc and in z) that overlaps neither a sphere placed before nor the region's boundary.
/// Random sequential addition jams near a solid fraction of 0.38 (Torquato et al. 2006): ask
/// well below it. Throws terra::error(no_convergence) naming the sphere that found no place,
/// bad_input for a region that cannot hold one sphere.
auto fill_cylinder(const CylinderRegion& region, std::size_t count, double mean_radius, double spread,
                   std::uint64_t seed, int max_attempts = 200000) -> std::vector<FillSphere>;

}  // namespace terra::dem

namespace terra::dem {

/// A box region: centres with lo + r <= x <= hi − r on each axis.
struct BoxRegion {
  Vec3 lo;
  Vec3 hi;
};

/// `count` spheres with radii uniform in mean_radius (1 ± spread) placed by random sequential
/// addition in the box (as fill_cylinder: uniform positions, no overlap with a sphere placed
/// before or with the box's faces). Ask for a solid fraction well below 0.38. Deterministic per
/// seed. Throws terra::error(bad_input) for a box that cannot hold one sphere, no_convergence
/// naming the sphere that found no place.
auto fill_box(const BoxRegion& region, std::size_t count, double mean_radius, double spread, std::uint64_t seed,
              int max_attempts = 200000) -> std::vector<FillSphere>;

}  // namespace terra::dem
