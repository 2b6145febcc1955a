// terra::dem angle of repose by the cylinder method (seed §3.3.1, Fig. 6): a steel cylinder of
// 50 mm inner diameter and 250 mm height standing on a floor (of the same sand, or steel: the seed
// names none; ReposeSettings::floor_contact) is filled with sand to 150 mm
// by random insertion, the sand settles (kinetic-energy criterion, seed Fig. 9), the cylinder is
// lifted at 0.5 m/s, the heap is left to come to rest, and the angle is measured from the heap's
// free surface.
//
// This header is the contract between the repose workflow (repose.cpp, `terra dem repose`) and
// its users (the calibration loop of src/calibrate, `terra calibrate repose`). One run is a pure
// function of (settings, seed): with one thread the result is bit-for-bit repeatable.
#pragma once

#include <array>

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/fill.hpp"
#include "terra/dem/contact.hpp"
#include "terra/dem/fields.hpp"
#include "terra/dem/material.hpp"
#include "terra/dem/paper_materials.hpp"

namespace terra::dem {

/// Everything one repose run depends on. Defaults are the seed's test (§3.3.1, Table 5 sand at
/// the calibrated point 0.638 / 1.89 / 0.283); coarse() is the CI-sized variant.
struct ReposeSettings {
  // The three calibrated sand–sand contact parameters (seed Table 2/3 factors A, B, C).
  double restitution = paper::sand_restitution;          ///< e, sand–sand, 0 < e <= 1
  double static_friction = paper::sand_static_friction;  ///< μs, sand–sand, >= 0
  double rolling_friction = paper::sand_rolling_friction;  ///< μr, sand–sand, >= 0

  // Sand (seed §3.3.1 / Table 5).
  double radius = paper::sand_radius;                    ///< particle radius R, m
  double radius_spread = 0.0;       ///< relative half-width of a uniform radius distribution (0: monodisperse)
  double density = paper::sand_density;                  ///< particle density ρ, kg/m³
  double youngs_modulus = paper::sand_youngs_modulus;    ///< E, Pa
  double poisson = paper::sand_poisson;                  ///< ν

  // Cylinder: steel (sand–steel contact per the seed: e 0.6, μs 0.5, μr 0.05).
  double cylinder_diameter = 0.050;  ///< inner diameter, m
  double cylinder_height = 0.250;    ///< m
  double fill_height = 0.150;        ///< m
  double lift_speed = 0.5;           ///< m/s
  double wall_restitution = paper::sand_steel_restitution;
  double wall_static_friction = paper::sand_steel_static_friction;
  double wall_rolling_friction = paper::sand_steel_rolling_friction;
  double wall_youngs_modulus = paper::steel_youngs_modulus;  ///< steel, seed Table 6, Pa
  double wall_poisson = paper::steel_poisson;                ///< steel, seed Table 6
  double wall_density = paper::steel_density;                ///< steel, seed Table 6, kg/m³
  // The floor: steel like the cylinder, with friction of its own (the seed names no material for
  // either); a floor with the sand's own friction stands for a base as rough as the sand.
  double floor_static_friction = paper::sand_steel_static_friction;    ///< sand–floor μs, >= 0
  double floor_rolling_friction = paper::sand_steel_rolling_friction;  ///< sand–floor μr, >= 0
  /// What the heap lies on. `steel`: the wall's restitution with floor_static_friction and
  /// floor_rolling_friction. `sand`: a base covered with the same sand, so the sand–floor contact
  /// is the sand's own (restitution, static_friction, rolling_friction, whatever they are: it moves
  /// with a calibration's factors); the floor_* frictions are then unused. The seed names no floor;
  /// each scale takes the one of the two whose Table 2 levels and calibrated point lie nearer the
  /// seed's (rms over the seven points, validation/dem/repose, "A floor of the same sand"): sand at
  /// full size (2.6° against steel's 4.8°), steel in coarse() (3.3° against sand's 5.1°).
  enum class Floor { steel, sand };
  Floor floor_contact = Floor::sand;

  // Fill (repose.cpp): N = π r² h φ ρ / m (seed: "ρ_bulk / m", ρ_bulk = φ ρ) spheres inserted at
  // random without overlap, at solid fraction insert_fraction of the space their centres may
  // take, in a column above the floor; they settle into the cylinder under gravity.
  double bulk_fraction = 0.58;       ///< φ: solid fraction of the poured sand (ρ_bulk = φ ρ)
  double insert_fraction = 0.32;     ///< solid fraction of the random insertion (< 0.38, the RSA jamming limit)
  /// Count from the settled height instead (the seed fills the tube "up to a height of 150 mm"):
  /// a first fill of N spheres settles to h₁; the run is then made with N · fill_height / h₁
  /// spheres (their settled height is reported as fill_height_m; one settle more of CPU).
  bool fill_from_settled = false;
  /// The column's preparation: sand–sand static and rolling friction while it fills and settles
  /// (< 0: the sand's own), switched to the sand's own before the lift. A lower friction packs
  /// the column denser, as grains rained in from a factory above pack denser than a loose column
  /// settling at once; the fill height counted by fill_from_settled is the one so prepared.
  double fill_static_friction = -1.0;
  double fill_rolling_friction = -1.0;

  // Angle measurement (repose.cpp): the line z(r) is fitted over r in [fit_inner, fit_outer] ×
  // the heap's foot radius.
  double fit_inner = 0.3;
  double fit_outer = 0.85;

  // Numerics.
  double rayleigh_fraction = 0.2;    ///< dt = fraction × Rayleigh time of the smallest sphere
  double settle_energy_ratio = 1e-4; ///< rest when the kinetic energy per particle < ratio × m g R
  /// The lift starts when the kinetic energy per particle < ratio × m g R (and t >= √(2 H / g));
  /// above settle_energy_ratio the column is lifted before it has come to rest, as EDEM lifts
  /// "after the particle generation is finished" (the seed states no settling).
  double lift_energy_ratio = 1e-4;
  /// >= 0: the lift starts at this simulated time instead, whatever the column's state (0: at once,
  /// the spheres still falling from their insertion, as a factory's last grains are when its
  /// generation finishes); < 0: by lift_energy_ratio.
  double lift_time = -1.0;
  double max_time = 5.0;             ///< simulated-time cap, s (past it the run fails, never a silent answer)
  int threads = 1;                   ///< OpenMP threads inside one run
  ContactChoice contact;  ///< the contact law's choices (contact.hpp: --rolling-law, --rolling-torsion, --tangential-cap)

  /// The CI-sized test: fewer, larger particles in a proportionally scaled cylinder.
  static auto coarse() -> ReposeSettings;
};
/// The repose test's numbers and their own rules (fields.hpp); validate() adds the cylinder against
/// the grain, the fill against the cylinder, the fit range's order, the lift against the time cap,
/// the preparation frictions' meaning, the floor and the threads.
template <>
struct SettingTable<ReposeSettings> {
  using S = ReposeSettings;
  static constexpr std::array rows{
      Setting<S>{"restitution", &S::restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"static_friction", &S::static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rolling_friction", &S::rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"radius", &S::radius, rule::range(0.0, true, 0.01, false, "must satisfy 0 < R <= 0.01 (m)")},
      Setting<S>{"radius_spread", &S::radius_spread,
                 rule::range(0.0, false, 0.5, true, "must satisfy 0 <= s < 0.5 (radii uniform in R (1 +- s))")},
      Setting<S>{"density", &S::density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"youngs_modulus", &S::youngs_modulus, rule::range(1e5, false, 1e12, false, "must satisfy 1e5 <= E <= 1e12 (Pa)")},
      Setting<S>{"poisson", &S::poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"cylinder_diameter", &S::cylinder_diameter, rule::in_code("must be > 4 sphere radii (m)")},
      Setting<S>{"cylinder_height", &S::cylinder_height, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"fill_height", &S::fill_height, rule::in_code("must be > 4 sphere radii and below the cylinder's top (m)")},
      Setting<S>{"lift_speed", &S::lift_speed, rule::range(0.01, false, 10.0, false, "must satisfy 0.01 <= v <= 10 (m/s)")},
      Setting<S>{"wall_restitution", &S::wall_restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"wall_static_friction", &S::wall_static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"wall_rolling_friction", &S::wall_rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"wall_youngs_modulus", &S::wall_youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"wall_poisson", &S::wall_poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"wall_density", &S::wall_density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"floor_static_friction", &S::floor_static_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"floor_rolling_friction", &S::floor_rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"bulk_fraction", &S::bulk_fraction, rule::range(0.0, true, 0.74, true, "must satisfy 0 < phi < 0.74")},
      Setting<S>{"insert_fraction", &S::insert_fraction,
                 rule::range(0.0, true, 0.35, false, "must satisfy 0 < phi <= 0.35 (random sequential addition jams near 0.38)")},
      Setting<S>{"fit_inner", &S::fit_inner, rule::in_code("must satisfy 0 <= fit_inner < fit_outer <= 1")},
      Setting<S>{"fit_outer", &S::fit_outer, rule::in_code("must satisfy 0 <= fit_inner < fit_outer <= 1")},
      Setting<S>{"rayleigh_fraction", &S::rayleigh_fraction,
                 rule::range(0.0, true, 0.5, false, "must satisfy 0 < f <= 0.5 (of the Rayleigh time)")},
      Setting<S>{"settle_energy_ratio", &S::settle_energy_ratio, rule::above(0.0, "must be > 0")},
      Setting<S>{"lift_energy_ratio", &S::lift_energy_ratio,
                 rule::range(0.0, true, 1e3, false, "must satisfy 0 < r <= 1000 (kinetic energy per sphere / (m g R))")},
      Setting<S>{"fill_static_friction", &S::fill_static_friction, rule::in_code("must be >= 0 (or -1: the sand's own)")},
      Setting<S>{"fill_rolling_friction", &S::fill_rolling_friction, rule::in_code("must be >= 0 (or -1: the sand's own)")},
      Setting<S>{"max_time", &S::max_time, rule::above(0.0, "must be > 0 (s)")},
      Setting<S>{"lift_time", &S::lift_time, rule::in_code("must be below the time cap max_time (simulated, s; < 0: by lift_energy_ratio)")},
  };
};


/// The measured heap.
struct ReposeResult {
  double angle_deg = 0.0;           ///< angle of repose from the stated surface fit (repose.cpp)
  double fit_r2 = 0.0;              ///< quality of that fit
  double fit_intercept_m = 0.0;     ///< the fitted line z = intercept − tan(angle) r
  double fit_r_min_m = 0.0;         ///< the flank range the line was fitted over
  double fit_r_max_m = 0.0;
  std::size_t fit_points = 0;       ///< surface cells in that range
  double fill_height_m = 0.0;       ///< settled fill: mean surface height inside the cylinder before the lift
  double lift_start_s = 0.0;        ///< simulated time at which the lift started
  double lift_energy_ratio = 0.0;   ///< kinetic energy per sphere / (m̄ g R̄) then (< the settings' ratio unless lift_time set the start)
  double time_step_s = 0.0;
  double heap_height_m = 0.0;       ///< highest surface point above the floor
  double heap_radius_m = 0.0;       ///< radius of the heap's foot
  std::size_t particles = 0;        ///< spheres inserted (the seed's N = π r² h ρ_bulk / m, or the settled count)
  double first_fill_height_m = 0.0;  ///< with fill_from_settled: h₁ of the first fill of N spheres
  double simulated_time_s = 0.0;
  double wall_seconds = 0.0;
  std::uint64_t steps = 0;
  /// The seed's measure (§3.3.1 steps 3–4: a side picture of the heap, the angle read off it):
  /// silhouette_angle below, over 4 views (8 flanks): the mean and the sd over the flanks.
  double silhouette_angle_deg = 0.0;
  double silhouette_angle_sd_deg = 0.0;
  /// The free-surface profile used by the fit: (r, z) pairs, m (for the side-view plot).
  std::vector<double> surface_r;
  std::vector<double> surface_z;
  /// The azimuthal mean of the free surface in rings one diameter wide (empty cells count 0):
  /// ring centres and mean heights, m — what the foot is found on, for other readings of the angle.
  std::vector<double> profile_r_m;
  std::vector<double> profile_z_m;
  /// Final particle positions (x, y, z interleaved) and radii (for the PNG side view and VTK).
  std::vector<double> positions;
  std::vector<double> radii;
};

/// The angle of a heap's side silhouette, as a picture from the side gives it: for each of `views`
/// horizontal view directions ψ_k = k π / views, every sphere (centres x, y, z interleaved, the
/// heap's axis at x = y = 0) is projected onto the plane across the view, s = x cos ψ + y sin ψ;
/// the silhouette over bins of width d (one grain diameter) is the highest point of the projected
/// discs at the bin's centre; on each side of the highest bin the foot is the first bin below
/// max(d, the largest sphere's diameter) (a grain lying on the floor is not heap);
/// z = a − b |s| is fitted over |s| in [fit_inner, fit_outer] × that side's foot, angle atan b.
/// Returns the mean and the sample sd over the 2 × views flanks (flanks of fewer than 3 bins are
/// left out; none: 0, 0).
struct SilhouetteAngle {
  double mean_deg = 0.0;
  double sd_deg = 0.0;
  int flanks = 0;
};
auto silhouette_angle(const std::vector<double>& positions, const std::vector<double>& radii, double d, double fit_inner,
                      double fit_outer, int views = 4) -> SilhouetteAngle;

/// The seed's particle count N = π r² h ρ_bulk / m = π r² h φ / V̄, V̄ the mean sphere volume
/// (4/3) π R³ (1 + s²) for radii uniform in R (1 ± s). Throws like run_repose for bad settings.
auto repose_particle_count(const ReposeSettings& settings) -> std::size_t;

/// Step 1 of a run with `count` spheres: the height of the insertion column (repose.cpp), and the
/// spheres placed in it (fill_cylinder seeded with `seed`; the cylinder's axis at x = y = 0).
auto repose_fill_column(const ReposeSettings& settings, std::size_t count) -> double;
auto repose_fill(const ReposeSettings& settings, std::uint64_t seed, std::size_t count) -> std::vector<FillSphere>;
/// The sand–floor pair a run uses (restitution, static, rolling friction), by floor_contact.
constexpr auto repose_floor_pair(const ReposeSettings& s) -> PairProperties {
  if (s.floor_contact == ReposeSettings::Floor::sand) return {s.restitution, s.static_friction, s.rolling_friction};
  return {s.wall_restitution, s.floor_static_friction, s.floor_rolling_friction};
}
/// "steel" or "sand".
constexpr auto floor_name(ReposeSettings::Floor f) -> std::string_view { return f == ReposeSettings::Floor::sand ? "sand" : "steel"; }

/// Check every field of the settings; throws terra::error(bad_input) naming the first bad one.
void validate(const ReposeSettings& settings);

/// Progress of one run: a stage name ("fill", "settle", "lift", "rest") and the simulated time.
using ReposeProgress = std::function<void(std::string_view stage, double time_s)>;

/// One repose run. Throws terra::error(bad_input) naming the field for settings outside their
/// domain, and terra::error(no_convergence) when the heap has not come to rest by max_time.
/// With a monitor path, the loads on the floor and the cylinder are written there as CSV
/// (monitor.hpp; walls "floor" and "cylinder") every monitor_interval_s of simulated time.
auto run_repose(const ReposeSettings& settings, std::uint64_t seed, const ReposeProgress& progress = {},
                const std::string& monitor_csv = {}, double monitor_interval_s = 0.01) -> ReposeResult;

/// Repose runs of the seeds first_seed .. first_seed + seeds − 1 and their statistics.
struct ReposeSeries {
  std::vector<ReposeResult> runs;   ///< in seed order
  double angle_mean_deg = 0.0;      ///< the fitted angles' mean
  double angle_sd_deg = 0.0;        ///< their sample sd (NaN for one run)
  double silhouette_mean_deg = 0.0;  ///< the side silhouettes' mean
  double silhouette_sd_deg = 0.0;    ///< their sample sd (NaN for one run)
};

/// progress(seed, stage, simulated time, runs finished, runs): from the workers, often.
using ReposeSeriesProgress =
    std::function<void(std::uint64_t seed, std::string_view stage, double time_s, std::size_t done, std::size_t total)>;

/// The runs of `seeds` seeds on the job pool (`threads` in all: seeds in parallel, the threads
/// left over inside each run; the angles depend on neither). With a monitor prefix P, each run's
/// loads go to P.seed<S>.csv. Throws as run_repose (the first failure, after every run ended).
auto run_repose_seeds(const ReposeSettings& settings, std::uint64_t first_seed, std::size_t seeds, std::size_t threads,
                      const ReposeSeriesProgress& progress = {}, const std::string& monitor_prefix = {}) -> ReposeSeries;

}  // namespace terra::dem
