// What the wall tests share (test_dem_walls.cpp, test_dem_mesh.cpp): sand-like spheres of 2 mm
// (E 2 MPa: a long Rayleigh step), a steel wall material, an engine with a 0.2 r skin.
#pragma once

#include <numbers>

#include "terra/dem/engine.hpp"

namespace wall_support {

namespace dem = terra::dem;

inline constexpr double r0 = 2e-3;
inline constexpr double rho0 = 2650.0;
inline constexpr double g0 = 9.81;

/// Material 0: the spheres; 1: steel, with the sphere–wall pair given.
inline auto table(double e_wall, double mu_wall, double mur_wall = 0.0) -> dem::MaterialTable {
  dem::MaterialTable mt;
  mt.add({2e6, 0.25, rho0});
  mt.add({7e10, 0.3, 7800.0});
  mt.set_pair(0, 0, {0.5, 0.5, 0.0});
  mt.set_pair(0, 1, {e_wall, mu_wall, mur_wall});
  mt.set_pair(1, 1, {0.5, 0.5, 0.0});
  return mt;
}

inline auto engine(const dem::MaterialTable& mt, const dem::Vec3& gravity) -> dem::Engine {
  dem::EngineSettings s;
  s.gravity = gravity;
  s.skin = 0.2 * r0;
  return dem::Engine(mt, s);
}

/// The mass of one sphere, kg.
inline auto mass() -> double { return rho0 * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0; }

}  // namespace wall_support
