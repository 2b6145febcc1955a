// terra::dem the soil bin's sand bed (seed §3.4 and §5.1 stage 1): a steel bin filled with the
// seed's Table 5 sand, settled under gravity to the kinetic-energy criterion (seed Fig. 9), kept
// as a checkpoint so that every slip point of a sweep, and the virtual bevameter, start from the
// same bed. The tire (bin.hpp) and the bevameter plates are added on top of it.
//
// Scales (what each preset changes from the seed's bin is stated with it; README "Soil bin"):
//  - paper_scale(): the seed's bin, 5 × 0.4 × 0.15 m of R = 2 mm spheres (~4.5 million): for
//    larger machines.
//  - default_scale(): 1.5 × 0.4 × 0.15 m of R = 6 mm (±10 %) spheres (~60 000): minutes per slip
//    point on 2 cores. Coarser grains make the bed stiffer and more dilatant per unit sinkage and
//    the tire's 20 mm sinkage only ~2 grain diameters; the shorter bin shortens the steady phase.
//  - smoke(): 0.8 × 0.3 × 0.08 m of R = 10 mm spheres with E = 2e7 Pa (~2 700): the CI check.
// The radius spread (uniform ±10 % at the coarse scales) keeps the spheres from settling into
// crystalline patches on the flat floor; the seed's spheres are monodisperse.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <array>
#include <string_view>

#include "terra/dem/engine.hpp"
#include "terra/dem/fields.hpp"
#include "terra/dem/paper_materials.hpp"

namespace terra::dem {

struct SandBedSettings {
  // Sand, seed Table 5 (the calibrated contact parameters 0.638 / 1.89 / 0.283).
  double radius = 0.006;          ///< mean particle radius R, m
  double radius_spread = 0.1;     ///< relative half-width of the uniform radius distribution
  double density = paper::sand_density;                ///< kg/m³
  double youngs_modulus = paper::sand_youngs_modulus;  ///< Pa
  double poisson = paper::sand_poisson;
  double restitution = paper::sand_restitution;
  double static_friction = paper::sand_static_friction;
  double rolling_friction = paper::sand_rolling_friction;
  // Steel bin, seed Table 6; sand–steel 0.6 / 0.5 / 0.05 (seed §3.4, its ref. 23).
  double wall_youngs_modulus = paper::steel_youngs_modulus;
  double wall_poisson = paper::steel_poisson;
  double wall_density = paper::steel_density;
  double wall_restitution = paper::sand_steel_restitution;
  double wall_static_friction = paper::sand_steel_static_friction;
  double wall_rolling_friction = paper::sand_steel_rolling_friction;
  // Rubber tire, seed Table 6 (caoutchouc). The seed gives no sand–rubber contact parameters:
  // the static friction 0.20 is calibrated to the seed's slick-tire pull (73 N at 30 % slip,
  // W 1000 N; 84.5 ± 10.7 N at the default scale, validation/dem/bin §6); restitution and
  // rolling friction are the sand–steel ones (chosen). `terra dem bin/sweep --rubber-friction`,
  // `--rubber-restitution`, `--rubber-rolling-friction` set them. The bed does not depend on them
  // (no rubber in it).
  double rubber_youngs_modulus = 2e6;
  double rubber_poisson = 0.49;
  double rubber_density = 1800.0;
  double rubber_restitution = 0.6;
  double rubber_static_friction = 0.2;
  double rubber_rolling_friction = 0.05;
  // The bin: x along the track from 0 to length, y across (centred), z up from the floor.
  double length = 1.5;  ///< m
  double width = 0.4;   ///< m
  double depth = 0.15;  ///< the sand's depth the count is made for, m
  double bulk_fraction = 0.6;  ///< φ: N = length · width · depth · φ / V̄ (seed: ρ_bulk / m)
  // Numerics.
  double rayleigh_fraction = 0.2;     ///< dt = fraction × the smallest sphere's Rayleigh time
  double settle_energy_ratio = 1e-4;  ///< rest: kinetic energy per sphere < ratio × m̄ g R̄
  double max_settle_time = 4.0;       ///< s; past it the settling fails (never a silent answer)
  int threads = 1;
  /// The contact law's choices (contact.hpp: --rolling-law, --rolling-torsion, --tangential-cap);
  /// other choices settle another bed.
  ContactChoice contact;

  static auto smoke() -> SandBedSettings;
  static auto default_scale() -> SandBedSettings;
  static auto paper_scale() -> SandBedSettings;
};

/// The sand bed's numbers and their own rules (fields.hpp); validate() adds the bin's size against
/// the grain, the sphere count and the threads.
template <>
struct SettingTable<SandBedSettings> {
  using S = SandBedSettings;
  static constexpr std::array rows{
      Setting<S>{"radius", &S::radius, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"radius_spread", &S::radius_spread, rule::range(0.0, false, 0.5, true, "must satisfy 0 <= spread < 0.5")},
      Setting<S>{"density", &S::density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"youngs_modulus", &S::youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"poisson", &S::poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"restitution", &S::restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"static_friction", &S::static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rolling_friction", &S::rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"wall_youngs_modulus", &S::wall_youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"wall_poisson", &S::wall_poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"wall_density", &S::wall_density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"wall_restitution", &S::wall_restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"wall_static_friction", &S::wall_static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"wall_rolling_friction", &S::wall_rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rubber_youngs_modulus", &S::rubber_youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"rubber_poisson", &S::rubber_poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"rubber_density", &S::rubber_density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"rubber_restitution", &S::rubber_restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"rubber_static_friction", &S::rubber_static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rubber_rolling_friction", &S::rubber_rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"length", &S::length, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"width", &S::width, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"depth", &S::depth, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"bulk_fraction", &S::bulk_fraction, rule::range(0.1, true, 0.74, true, "must satisfy 0.1 < phi < 0.74")},
      Setting<S>{"rayleigh_fraction", &S::rayleigh_fraction, rule::range(0.0, true, 0.5, false, "must satisfy 0 < fraction <= 0.5")},
      Setting<S>{"settle_energy_ratio", &S::settle_energy_ratio, rule::above(0.0, "must be > 0")},
      Setting<S>{"max_settle_time", &S::max_settle_time, rule::above(0.0, "must be > 0 (s)")},
  };
};

inline constexpr MaterialId sand_material = 0;
inline constexpr MaterialId steel_material = 1;
inline constexpr MaterialId rubber_material = 2;

/// Check every field; throws terra::error(bad_input) naming the first bad one.
void validate(const SandBedSettings& s);
/// N = length · width · depth · φ / V̄, V̄ = (4/3) π R³ (1 + s²).
auto sand_bed_count(const SandBedSettings& s) -> std::size_t;
/// The fill of settle_bed: random sequential addition at this solid fraction in a column over the
/// whole bin, of height sand_fill_column (m).
inline constexpr double sand_fill_fraction = 0.3;
auto sand_fill_column(const SandBedSettings& s) -> double;
/// Sand (0), steel (1), rubber (2) and their pairs.
auto sand_materials(const SandBedSettings& s) -> MaterialTable;
/// An engine with the materials and the bin's five steel planes (floor, two ends, two sides), no
/// spheres yet. Planes 0..4: floor, x = 0, x = length, y = −width/2, y = +width/2.
auto make_bin_engine(const SandBedSettings& s) -> Engine;
/// The mean height of the sand's free surface: the highest sphere top in each cell (edge one mean
/// diameter) of the bin's central region (10 % of the length and 4 radii of the width left out at
/// the walls), averaged over the cells.
auto sand_surface_height(const ParticleStore& p, const SandBedSettings& s) -> double;

/// What settle_bed reports.
struct SettledBed {
  std::string checkpoint;        ///< the settled state (engine checkpoint of make_bin_engine's walls)
  std::size_t particles = 0;
  double surface_z_m = 0.0;      ///< sand_surface_height of the settled bed
  double time_step_s = 0.0;
  double settle_time_s = 0.0;    ///< simulated
  double wall_seconds = 0.0;
  bool from_cache = false;       ///< an existing checkpoint of the same settings and seed was used
  double resumed_at_s = 0.0;     ///< > 0: an interrupted settling resumed from its partial checkpoint at this time
};

/// Simulated time between the partial checkpoints of a settling (checkpoint_path + ".partial").
inline constexpr double partial_checkpoint_interval_s = 0.05;

/// Progress: a stage name and the simulated time.
using BedProgress = std::function<void(std::string_view stage, double time_s)>;

/// The settled bed of (settings, seed) at checkpoint_path: reused when the file exists and its
/// key file (checkpoint_path + ".key") names the same settings and seed, else filled (fill_box:
/// random sequential addition at solid fraction 0.3 in a column over the bin), settled until the kinetic-energy
/// criterion holds, and written atomically (the checkpoint, then the key). Every
/// partial_checkpoint_interval_s of simulated time the state goes to checkpoint_path + ".partial"
/// (its key beside it); a call that finds one of the same key resumes from it, and the bed it ends
/// with is the uninterrupted one bit for bit. Throws
/// terra::error(no_convergence) when the bed is not at rest by max_settle_time.
auto settle_bed(const SandBedSettings& s, std::uint64_t seed, const std::string& checkpoint_path,
                const BedProgress& progress = {}) -> SettledBed;

/// The text that identifies a bed: every setting that changes it, and the seed.
auto bed_key(const SandBedSettings& s, std::uint64_t seed) -> std::string;

}  // namespace terra::dem
