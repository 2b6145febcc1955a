// terra::dem the virtual bevameter: the two field tests that give a terramechanics soil its
// Bekker–Wong–Janosi parameters (MODEL.md §2–3), run on the soil bin's settled sand bed
// (sand_bed.hpp: the same settings and seed as the tire runs), so that the analytic model can be
// given the DEM sand's own n, k_c, k_φ, c, φ and K.
//
// Plate sinkage (Bekker 1969; Wong, Theory of Ground Vehicles §2.2). A rigid rectangular steel
// plate of width b (along x, the short side) and length l = aspect · b (across, along y) — a
// closed one-sided block, tall enough that its top stays above the sand — is pushed down at a
// constant speed v from 1 R above the sand surface to max_sinkage. The sinkage is
// z = surface − (plate bottom), the surface being sand_surface_height() of the restored bed (the
// mean of the highest grain tops: the plate meets the first grains about R before z = 0), and
// the pressure p = F_z / (b l), F_z the sand's vertical force on the plate (its side faces
// included). Every step's (z, p) goes into bins R/4 wide; a bin's pressure is the mean of its
// samples. p = k z^n is fitted per plate and p = (k_c / b + k_φ) z^n jointly (fit_bekker: one n,
// one intercept per plate in log–log, then k_c, k_φ from the intercepts against 1/b) over
// fit_min_sinkage <= z <= max_sinkage.
//
// Quasi-static rule: the inertial number I = γ̇ d √(ρ_s / p), with γ̇ = v / b and d = 2R, stays
// below 1e-2 over the fitted bins (reported: max_inertial_number), and the pressure of the
// narrowest plate at v / 2, on the same spot of the same bed, is compared (speed_check). At
// 0.05 m/s the grains' inertial stress ρ_s v² is 7 Pa against kPa of pressure.
//
// Direct shear: a grouser shear plate under a constant normal load (a shear tray). A rigid tray
// of shear_length (x) × shear_width (y) — a lid block, walls round it and transverse grousers
// every grouser_spacing reaching grouser_height below the lid, the lid, the walls' inner skins
// and the grousers sand-coated (the sand–sand contact parameters: the trapped sand moves with the
// tray) — is lowered (press_speed to the first touch, then load_speed) until the sand carries σ · A, and
// no further: the sand is not loaded past the test's stress, and the grousers go in as far as
// that load takes them. A PI servo on the tray's vertical velocity then holds the load (the
// force-controlled axis the engine's prescribed-motion meshes do not have: every servo_interval
// v_z = −g (e + ∫e dt / 4τ), e = F_target − F̄_z, F̄_z filtered over 2 ms, g = 1 / (k τ_servo),
// k the sand's stiffness measured while pressing), for hold_time, and while the tray is dragged
// along +x at shear_speed for shear_travel (the tray rises when the sand dilates). The walls'
// outer skins are separate steel meshes: the front skin's load is the passive push of the sand
// ahead (bulldozing_fraction) and the side and rear skins' the friction of the sand beside
// (side_fraction); neither is the soil's shear strength, and neither is counted: τ = −F_x / A and
// σ = F_z / A of the body, A its footprint, binned in the shear displacement j (bins R/4 wide).
// The peak of each τ–j curve (its running mean over 1.25 R) gives Mohr–Coulomb
// τ_max = c + σ tan φ (fit_coulomb, terra/bevameter/fit.hpp; c >= 0: a negative intercept is refitted through the origin
// and reported so); K is fitted to all the curves with τ_max held at those peaks,
// τ = τ_max (1 − exp(−j / K)) (fit_janosi); the fit with one free τ_max per curve is the
// cross-check.
//
// Known biases at coarse scale (the default scale's grains are 12 mm: the plates are 4 and 8
// diameters wide, the tray 17 × 8, the grousers one diameter tall): the pressure is a sum over a
// few hundred grain contacts (noisy at small sinkage, whose first diameter is not fitted) and the
// sinkage's zero is uncertain to about R (the grain tops), which moves n; the floor is 1.5 b
// under the wide plate (stiffening: n and k_φ up); the grousers, one grain tall, are not fully
// in at the lowest stresses, so the tray shears the top grain layer; the shear band is several
// grain diameters thick, so K scales with the grain size (the coarse sand's K is larger than a
// finer sand's); and the tray forces the failure surface along its grousers (as any direct shear
// test does), which is known to give a φ a few degrees off triaxial tests.
//
// Runs. The plates share one run where their zones (5 b each) fit the bin's length, the trays
// another (2 L + travel each), each item at its zone's centre (several runs where they do not fit),
// the half-speed plate a run of its own at its twin's place. Each run is a pure function of
// (settings, seed), the runs go to a pool of workers (threads split between runs and inside them;
// the engine's gather scheme makes every run bit-identical for any thread count).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/mesh.hpp"
#include "terra/bevameter/fit.hpp"
#include "terra/dem/sand_bed.hpp"
#include "terra/dem/vec3.hpp"
#include "terra/runtime/store.hpp"

namespace terra::dem {

struct BevameterSettings {
  SandBedSettings bed;  ///< the bin's sand bed (same seed and scale as the tire runs)
  // Plate sinkage.
  std::vector<double> plate_widths{0.05, 0.10};  ///< b, m (at least two distinct widths)
  double plate_aspect = 2.0;        ///< l / b (>= 2)
  double sinkage_speed = 0.05;      ///< v, m/s
  double max_sinkage = 0.04;        ///< m
  double fit_min_sinkage = 0.006;   ///< m: below, the first grain contacts (not fitted)
  // Direct shear.
  std::vector<double> normal_stresses{5e3, 10e3, 20e3};  ///< σ, Pa (at least two)
  double shear_length = 0.20;       ///< the tray along the drag (x), outside, m
  double shear_width = 0.10;        ///< the tray across (y), outside, m
  double grouser_height = 0.012;    ///< walls and grousers below the lid, m
  double grouser_spacing = 0.05;    ///< between the grousers (and the end walls), m
  double wall_thickness = 0.0015;   ///< walls (an outer and an inner skin of half of it) and grousers, m
  double shear_speed = 0.05;        ///< m/s
  double shear_travel = 0.06;       ///< m
  double press_speed = 0.2;         ///< m/s: the tray's approach to the first touch (not measured)
  double load_speed = 0.1;          ///< m/s: from the first touch to the normal load (then the servo)
  double hold_time = 0.05;          ///< s under the servo before the drag
  double servo_time = 0.02;         ///< τ_servo, s
  double servo_interval = 5e-4;     ///< s between velocity updates (each costs one force pass)
  bool speed_check = false;         ///< rerun the narrowest plate at half the speed
  bool shear = true;                ///< run the direct shear (false: the plates alone, no c, φ, K)
  int threads = 1;                  ///< all runs together (split between and inside runs)

  static auto smoke() -> BevameterSettings;
  static auto default_scale() -> BevameterSettings;
  static auto paper_scale() -> BevameterSettings;
};

/// Check every field (and that the plates and the tray fit the bin); throws terra::error(bad_input)
/// naming the first bad one.
void validate(const BevameterSettings& s);

/// One plate's p–z curve.
struct SinkageCurve {
  double width_m = 0.0;       ///< b
  double length_m = 0.0;      ///< l
  double speed_m_s = 0.0;
  double x_m = 0.0;           ///< the plate's centre along the bin
  std::vector<double> sinkage_m;   ///< bin centres
  std::vector<double> pressure_Pa; ///< bin means
  // p = k z^n over the fitted range, this plate alone
  double n = 0.0, n_se = 0.0;
  double k = 0.0, k_se = 0.0;      ///< N/m^(n+2)
  std::size_t fit_points = 0;
  double max_inertial_number = 0.0;  ///< over the fitted bins
  std::size_t run_particles = 0;
  double simulated_s = 0.0;          ///< until this plate was through
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;         ///< of its whole run
};

/// One normal stress's τ–j curve.
struct ShearCurve {
  double target_normal_stress_Pa = 0.0;
  double x_m = 0.0;                    ///< the middle of the tray's travel along the bin
  double normal_stress_Pa = 0.0;       ///< mean measured σ during the drag
  std::vector<double> displacement_m;  ///< j, bin centres
  std::vector<double> shear_stress_Pa; ///< τ, bin means
  std::vector<double> normal_stress_series_Pa;  ///< σ per bin
  std::vector<double> rise_m;          ///< the tray's rise since the drag began, per bin (dilation > 0)
  double peak_shear_stress_Pa = 0.0;   ///< the peak of the curve's running mean over 5 bins (1.25 R)
  double peak_se_Pa = 0.0;             ///< its SE (the bins' scatter about the running mean)
  double peak_displacement_m = 0.0;    ///< where it is
  double tau_max_Pa = 0.0, tau_max_se_Pa = 0.0;  ///< Janosi asymptote of the free fit (a cross-check)
  double bulldozing_fraction = 0.0;    ///< front skin's horizontal force / the body's, over the drag (not counted)
  double side_fraction = 0.0;          ///< side and rear skins' horizontal force / the body's (not counted)
  double embedment_m = 0.0;            ///< the grouser tips below the surface when the drag began
  double inertial_number = 0.0;        ///< (v / 10 d) d √(ρ_s / σ): a shear band ~10 d thick
  std::size_t run_particles = 0;
  double simulated_s = 0.0;            ///< until this tray's drag ended
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;           ///< of its whole run
};

// The fits' results (terra::bevameter, the pure soil-identification component: no DEM).
using bevameter::BekkerFit;
using bevameter::CoulombFit;
using bevameter::JanosiFit;

struct BevameterResult {
  BevameterSettings settings;
  std::uint64_t seed = 0;
  SettledBed bed;
  double bulk_density_kg_m3 = 0.0;     ///< sand mass / (bin floor area × surface height)
  std::vector<SinkageCurve> plates;
  std::vector<ShearCurve> shears;
  bool speed_checked = false;
  SinkageCurve half_speed;             ///< the narrowest plate at v / 2 (speed_check)
  double speed_check_mean_change = 0.0;  ///< mean of p(v/2) / p(v) − 1 over the fitted bins
  double speed_check_rms_change = 0.0;
  BekkerFit bekker;
  JanosiFit janosi;                    ///< K with τ_max held at the peaks (the soil file's K)
  JanosiFit janosi_free;               ///< K and a τ_max per curve together (a cross-check)
  CoulombFit coulomb;                  ///< through the peak strengths (the soil file's c, φ)
  CoulombFit coulomb_asymptote;        ///< through janosi_free's τ_max (a cross-check)
  std::size_t runs = 0;                ///< engine runs (plates and trays share runs where they fit)
  std::size_t runs_from_store = 0;     ///< of them, read back from the run store (not rerun)
  double wall_seconds = 0.0;
};

/// Progress: the run ("plate 0.05 m", "shear 5000 Pa", "bed"), its stage and the fraction done.
/// Called from the worker threads: the callback must be thread-safe.
using BevameterProgress = std::function<void(std::string_view run, std::string_view stage, double fraction)>;

/// Settle (or reuse) the bed at checkpoint_path (settle_bed), run every test and fit.
/// run_store (a directory; empty: none) keeps each finished run's curves, as soon as the run ends,
/// in run_store/bevameter_<FNV-1a of the key>.runs: a runtime::ResultStore whose header is the key
/// (the settings but the threads, the bed's key) and whose records are the runs, one a line (the
/// run's items, then format_run's lines after its key line, each ending in "; " for a newline). A
/// rerun reads the stored runs back instead of running them again, so an interrupted test loses at
/// most the runs in progress, and the result equals an uninterrupted one's (the runs are
/// bit-identical). A run kept by an earlier version in a file of its own (bevameter_<FNV-1a of the
/// key and its items>.run, format_run's text) is read back and moved into the store.
/// Throws terra::error(bad_input) for bad settings or a store that is not this test's, or a damaged
/// run (naming the file and line), no_convergence when the bed does not settle or the tray cannot
/// reach its normal load.
auto run_bevameter(const BevameterSettings& s, std::uint64_t seed, const std::string& checkpoint_path,
                   const BevameterProgress& progress = {}, const std::string& run_store = {}) -> BevameterResult;

/// A plate of a run: its width b, its speed and the x of its centre (y = 0).
struct PlateSpec {
  double width = 0.0;
  double speed = 0.0;
  double x = 0.0;
};
/// A tray of a run: its normal stress and the x of the middle of its travel (y = 0).
struct ShearSpec {
  double normal_stress = 0.0;
  double x = 0.0;
};
/// One run on the settled bed with the plates pushed together (each stops at max_sinkage).
auto run_plates(const BevameterSettings& s, const SettledBed& bed, const std::vector<PlateSpec>& plates, int threads,
                const BevameterProgress& progress = {}) -> std::vector<SinkageCurve>;
/// One run on the settled bed with the trays pressed, held and dragged together (each on its own
/// servo; each stops at the end of its travel).
auto run_shears(const BevameterSettings& s, const SettledBed& bed, const std::vector<ShearSpec>& shears, int threads,
                const BevameterProgress& progress = {}) -> std::vector<ShearCurve>;

/// The text of one finished run (a line of run_bevameter's store, a newline for each "; ", after
/// the line `# key: SETTINGS; ITEMS`; an earlier version's file of one run): the line `# key: KEY`,
/// each curve as `curve shear|plate` and one line per field (its name, then its values), then
/// `end`. format_run writes it; parse_*_run read `count` curves of one kind back, and throw
/// terra::error(bad_input) naming `file` when the key differs or the text is not such a file (a
/// field missing or out of order, a value that is not a finite number, a count that is not one).
auto format_run(const std::string& key, const std::vector<ShearCurve>& shears, const std::vector<SinkageCurve>& plates)
    -> std::string;
auto parse_plate_run(const std::string& text, const std::string& file, const std::string& key, std::size_t count)
    -> std::vector<SinkageCurve>;
auto parse_shear_run(const std::string& text, const std::string& file, const std::string& key, std::size_t count)
    -> std::vector<ShearCurve>;
/// The text of a run store (run_bevameter's run_store/bevameter_<hash>.runs) of the test whose key
/// is `settings`, read as opening it does: every complete line a run whose curves read back as
/// parse_*_run reads them (the records and their items, the runs' keys). Throws
/// terra::error(bad_input) naming `file` (and the line) for another key or a damaged run.
auto parse_run_store(const std::string& text, const std::string& file, const std::string& settings) -> runtime::StoreText;

/// The fits of terra/bevameter/fit.hpp on the DEM curves' bins. fit_bekker also sets each curve's
/// own n and k; fit_janosi names a curve by its target normal stress. Throw
/// terra::error(no_convergence) when too few bins are in range.
auto fit_bekker(std::vector<SinkageCurve>& plates, double z_min, double z_max) -> BekkerFit;
auto fit_janosi(const std::vector<ShearCurve>& shears, const std::vector<double>* fixed_tau_max = nullptr) -> JanosiFit;
using bevameter::fit_coulomb;

/// An axis-aligned closed box (12 triangles, counter-clockwise seen from outside).
auto box_mesh(const Vec3& lo, const Vec3& hi) -> TriangleMesh;
/// Append b's vertices and triangles to a.
void append_mesh(TriangleMesh& a, const TriangleMesh& b);
/// The shear tray about the origin (the centre of the lid's bottom face, z up), each part a set of
/// closed boxes: the body (the lid block up to `top`, the walls' inner skins and the grousers
/// down to −grouser_height; the sand-coated material) and the walls' outer skins, full height
/// (steel; their loads are the sand outside the tray: not counted): the front (x = +L/2) and the
/// sides with the rear.
struct ShearTray {
  TriangleMesh body;
  TriangleMesh front;
  TriangleMesh sides;
};
auto make_shear_tray(const BevameterSettings& s, double top) -> ShearTray;


}  // namespace terra::dem
