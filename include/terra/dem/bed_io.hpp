// terra::dem bed files: a LAMMPS data file of spheres (atom_style sphere) in, legacy VTK PolyData
// out (ParaView: points with radius, id, velocity, angular velocity).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "terra/dem/particle.hpp"
#include "terra/dem/vec3.hpp"

namespace terra::dem {

struct BedAtom {
  std::uint32_t id = 0;
  int type = 1;
  double diameter = 0.0;  ///< m
  double density = 0.0;   ///< kg/m³
  Vec3 x;
  Vec3 v;  ///< from the Velocities section (zero without one)
  Vec3 w;  ///< angular velocity, rad/s
};

struct BedData {
  Vec3 lo;  ///< xlo ylo zlo
  Vec3 hi;  ///< xhi yhi zhi
  int atom_types = 1;
  std::vector<BedAtom> atoms;
};

/// Read a LAMMPS data file written for atom_style sphere: header counts and box, `Atoms` lines
/// `id type diameter density x y z [ix iy iz]` (image flags ignored: positions are used as
/// written), optional `Velocities` lines `id vx vy vz wx wy wz`; other sections are skipped.
/// Throws terra::error(io) when the file cannot be read, bad_input (naming file:line, the line
/// and the rule) for malformed content.
auto read_lammps_data(const std::string& path) -> BedData;
/// The same from a stream (`name` names it in messages, as the path does).
auto read_lammps_data(std::istream& in, const std::string& name) -> BedData;

/// The bed tiled nx × ny times in x and y (periodic copies); ids renumbered 1..N in tile order.
auto replicate(const BedData& bed, int nx, int ny) -> BedData;

/// Write the spheres as legacy ASCII VTK PolyData (POINTS, VERTICES; point data radius, id,
/// velocity, angular_velocity), atomically: a temporary file beside it, then rename.
/// Throws terra::error(io).
void write_vtk(const std::string& path, const ParticleStore& p, std::span<const std::uint32_t> ids, double time);

}  // namespace terra::dem
