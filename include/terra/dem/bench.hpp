// terra::dem bench scenario: the many-sphere engine on a settled bed (a LAMMPS data file, tiled
// NX × NY), one material per atom type with one pair law for all, a frictional floor, timed over a
// fixed number of steps. `terra dem bench` parses and prints it; tests/dem/bench.sh runs it beside
// LAMMPS and LIGGGHTS on the same bed.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "terra/dem/contact.hpp"
#include "terra/dem/fields.hpp"

namespace terra::dem {

struct BenchSettings {
  std::string data;      ///< LAMMPS data file (atom_style sphere)
  long long steps = 2000;
  int threads = 1;
  double dt = 5e-6;      ///< s
  double skin = 4e-4;    ///< neighbour-list skin, m
  int replicate_x = 1;   ///< tiles of the bed along x and y (periodic)
  int replicate_y = 1;
  bool buffers = false;  ///< the per-thread buffers force scheme instead of gather
  bool batch = true;     ///< the contacts in batches (EngineSettings::batch); false: one pair after the other
  std::string vtk;       ///< write the final state here (legacy VTK) when not empty
  double youngs_modulus = 2e8;
  double poisson = 0.3;
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0.1;
  double gravity = 9.81;  ///< m/s², along −z
  ContactChoice contact;  ///< the contact law's choices (contact.hpp: --rolling-law, --rolling-torsion, --tangential-cap)
};
/// The bench's numbers and their own rules (fields.hpp); validate() adds the data file, the steps,
/// threads and tiles, and the VTK's directory.
template <>
struct SettingTable<BenchSettings> {
  using S = BenchSettings;
  static constexpr std::array rows{
      Setting<S>{"dt", &S::dt, rule::above(0.0, "must be > 0 (s)")},
      Setting<S>{"skin", &S::skin, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"youngs_modulus", &S::youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"poisson", &S::poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"restitution", &S::restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"friction", &S::friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rolling_friction", &S::rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"gravity", &S::gravity, rule::finite("must be finite (m/s^2)")},
  };
};


struct BenchResult {
  std::size_t particles = 0;
  double rayleigh_step_s = 0.0;  ///< the bed's Rayleigh time step (dt / it: the fraction)
  double seconds = 0.0;          ///< wall time of the steps
  double cpu_seconds = 0.0;      ///< CPU time of the steps, all threads (spin-waits included)
  double setup_seconds = 0.0;    ///< the first neighbour build
  double particle_steps_per_second = 0.0;
  double contacts_per_particle = 0.0;  ///< sphere–sphere contacts × 2 / N at the end
  std::size_t floor_contacts = 0;
  double neighbor_entries_per_particle = 0.0;
  std::size_t neighbor_builds = 0;
  double kinetic_energy_J = 0.0;
};

/// Called every 64 steps with the steps done, the wall seconds since the first and the spheres.
using BenchProgress = std::function<void(long long step, double seconds, std::size_t particles)>;

/// Throws terra::error(bad_input) naming the first field out of its range, its value and the rule:
/// data empty; steps outside [1, 1e9]; threads outside [1, 1024]; replicate_x, replicate_y
/// outside [1, 64]; a row of the table (dt, skin, youngs_modulus, ...) out of its rule; vtk in a
/// directory that does not exist.
void validate(const BenchSettings& s);

/// validate(s), then read the bed, build the engine and time `steps` steps. Throws
/// terra::error(bad_input) naming the data file when two atoms of one type have different
/// densities (and what read_lammps_data throws).
auto run_bench(const BenchSettings& s, const BenchProgress& progress = {}) -> BenchResult;

/// The reports of `terra dem bench`: one JSON object and the table.
auto bench_json(const BenchSettings& s, const BenchResult& r) -> std::string;
auto bench_text(const BenchSettings& s, const BenchResult& r) -> std::string;

}  // namespace terra::dem
