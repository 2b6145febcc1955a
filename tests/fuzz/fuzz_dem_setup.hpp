// The two engines the DEM checkpoint fuzz target loads its inputs into, and which the seed
// generator (make_seeds.cpp) writes its checkpoints from: a checkpoint is only read into an engine
// of the same materials and walls.
#pragma once

#include "terra/dem/engine.hpp"

namespace terra::fuzz {

/// 0: an open box over a floor; 1: periodic in x and y, a floor and a tube standing on it.
inline constexpr int dem_configs = 2;

inline auto make_dem_engine(int config) -> dem::Engine {
  dem::MaterialTable mt;
  mt.add({2e6, 0.3, 2500.0});    // soft sand: a long time step
  mt.add({2e8, 0.3, 7800.0});    // the walls
  mt.set_pair(0, 0, {0.5, 0.5, 0.1});
  mt.set_pair(0, 1, {0.6, 0.5, 0.05});
  mt.set_pair(1, 1, {0.6, 0.5, 0.05});
  dem::EngineSettings s;
  const bool periodic = config == 1;
  s.box = {{0.0, 0.0, 0.0}, {0.05, 0.05, 0.1}, periodic, periodic};
  s.gravity = {0.0, 0.0, -9.81};
  s.skin = 5e-4;
  dem::Engine e(std::move(mt), s);
  e.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1);
  if (config == 1) {
    dem::CylinderWall c;
    c.point = {0.025, 0.025, 0.0};
    c.radius = 0.02;
    c.length = 0.05;
    c.material = 1;
    e.add_cylinder(c);
  }
  return e;
}

}  // namespace terra::fuzz
