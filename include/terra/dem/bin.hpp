// terra::dem the soil-bin test of the seed (§5.1): a rigid tire driven through the settled sand
// bed at a set slip, with the drawbar pull, vertical force, torque and sinkage monitored.
//
// Stages of one run (bin.cpp):
//  1. The settled bed (sand_bed.hpp) is restored from its checkpoint.
//  2. The tire (a one-sided mesh, axle along y) is placed, centre at start_x, 2 mm above the
//     highest centre height at which it could touch a grain under it (a cylinder of its outer
//     radius over every sphere in its width), and lowered at lower_speed until the sand carries
//     the load; the centre height at the first step with a vertical force is the touch height
//     z_touch (the seed's sinkage reference, §5.3); then it is free in z under the load
//     (m z'' = F_z − W − c ż, c = m / lower_time_constant) for at least 0.05 s and until, over a
//     monitor interval, |F_z − W| < 5 % W and |ż| < rest_velocity (the sand creeps under the
//     tire: it never stops sinking altogether).
//  3. It is driven: translation `speed` along +x and spin ω = v / ((1 − i) r) about +y (slip
//     i = 1 − v/(ω r), r the tire's outer radius), both raised together from rest as
//     3 s² − 2 s³, s = t / drive_ramp_time (the slip is i throughout; 0: at once),
//     free in z (m z'' = F_z − W − c_d ż, c_d = m / drive_time_constant; 0: undamped as the
//     seed's free tire), until its centre reaches end_x. The damper stands in for the seed's
//     longer bin: the tire's bounce on the sand (~10–15 Hz) decays within our shorter drive
//     instead of biasing the steady means.
// Monitors every monitor_interval (the seed's 0.01 s): the sand's force on the tire (x: the
// drawbar pull, z: the vertical force), the torque the drive needs (−M_y of the sand on the tire
// about the axle), the sinkage z_ref − z, z_ref = surface + r the centre height at which the
// tire's lowest point lies on the mean surface, and beside it the seed's z_touch − z. The steady
// phase (the transition excluded) is stated: travelled distance from steady_from × the drive
// distance to the end; its means are time averages over every step in it, the sd that of the
// monitor samples in it. The steady-state test (drift_test): the slope of the pull and of the
// sinkage against the distance travelled, fitted to the means of each monitor interval of the
// steady phase; the point is steady when, for both, the drift over the window (slope × window)
// lies within its 95 % confidence half-width.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/mesh.hpp"
#include "terra/dem/sand_bed.hpp"

namespace terra::dem {

struct BinSettings {
  SandBedSettings sand;
  double load = 1000.0;         ///< W: the tire's vertical load on the sand (seed 1000 N), N
  double tire_mass = 20.0;      ///< kg (chosen: a 205/55 R16 tire on a steel rim); W − m g is applied
  double speed = 5.0;           ///< forward speed v, m/s (seed 5 m/s)
  double slip = 0.3;            ///< i, 0 <= i < 1
  double start_x = 0.25;        ///< the centre at the start of the drive, m
  double end_x = 1.2;           ///< the centre at the end of the drive, m
  double lower_speed = 0.2;     ///< m/s
  double lower_time_constant = 0.05;  ///< s (c = m / τ: 400 N s/m for 20 kg; the creeping sand reaches W within 1–2 %)
  double rest_velocity = 0.05;   ///< m/s (the sand creeps under the load)
  double drive_time_constant = 0.05;  ///< s; the vertical damper while driving (0: none)
  double drive_ramp_time = 0.1;  ///< s; v and ω rise together from rest over this time (0: at once)
  double max_lower_time = 1.5;  ///< s of lowering and rest before the run fails
  double monitor_interval = 0.01;  ///< s
  double steady_from = 0.4;     ///< fraction of the drive distance where the steady phase starts
  double flow_cell = 0.0;       ///< flow-field cell edge, m (0: one mean grain diameter)
  double flow_slab = 0.0;       ///< half-thickness of the mid-plane slab of the flow field, m (0: one diameter)

  /// The three scales of sand_bed.hpp with bins long enough for a steady phase.
  static auto smoke() -> BinSettings;
  static auto default_scale() -> BinSettings;
  static auto paper_scale() -> BinSettings;
};

/// The bin run's numbers and their own rules (fields.hpp); validate() adds the sand's, the tire's
/// weight against the load, the drive's span and the ramp against the steady phase.
template <>
struct SettingTable<BinSettings> {
  using S = BinSettings;
  static constexpr std::array rows{
      Setting<S>{"load", &S::load, rule::above(0.0, "must be > 0 (N)")},
      Setting<S>{"tire_mass", &S::tire_mass, rule::above(0.0, "must be > 0 (kg)")},
      Setting<S>{"speed", &S::speed, rule::above(0.0, "must be > 0 (m/s)")},
      Setting<S>{"slip", &S::slip, rule::range(0.0, false, 1.0, true, "must satisfy 0 <= slip < 1 (a driven tire)")},
      Setting<S>{"start_x", &S::start_x, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"end_x", &S::end_x, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"lower_speed", &S::lower_speed, rule::above(0.0, "must be > 0 (m/s)")},
      Setting<S>{"lower_time_constant", &S::lower_time_constant, rule::above(0.0, "must be > 0 (s)")},
      Setting<S>{"rest_velocity", &S::rest_velocity, rule::above(0.0, "must be > 0 (m/s)")},
      Setting<S>{"drive_time_constant", &S::drive_time_constant, rule::at_least(0.0, "must be >= 0 (s; 0: undamped)")},
      Setting<S>{"drive_ramp_time", &S::drive_ramp_time, rule::at_least(0.0, "must be >= 0 (s; 0: at once)")},
      Setting<S>{"max_lower_time", &S::max_lower_time, rule::above(0.0, "must be > 0 (s)")},
      Setting<S>{"monitor_interval", &S::monitor_interval, rule::above(0.0, "must be > 0 (s)")},
      Setting<S>{"steady_from", &S::steady_from, rule::range(0.0, false, 0.95, true, "must satisfy 0 <= fraction < 0.95")},
      Setting<S>{"flow_cell", &S::flow_cell, rule::at_least(0.0, "must be >= 0 (m; 0: a grain diameter)")},
      Setting<S>{"flow_slab", &S::flow_slab, rule::at_least(0.0, "must be >= 0 (m; 0: a grain diameter)")},
  };
};

void validate(const BinSettings& s);

struct BinSample {
  double t = 0.0;        ///< s since the start of the lowering
  double x = 0.0;        ///< tire centre, m
  double z = 0.0;        ///< m
  double force_x = 0.0;  ///< sand on the tire, N (driving: the drawbar pull)
  double force_z = 0.0;  ///< N
  double torque = 0.0;   ///< drive torque, N m
  double sinkage = 0.0;  ///< m
  int stage = 0;         ///< 2 lowering, 3 driving
};

/// The mid-plane velocity field under the tire (ground frame), averaged over the steady phase,
/// on a grid in (x − x_tire, z): cell (i, k) at x_rel = x0 + (i + ½) cell, z = (k + ½) cell.
struct FlowField {
  double x0 = 0.0;
  double cell = 0.0;
  int nx = 0;
  int nz = 0;
  std::vector<double> vx, vz;      ///< mean velocity per cell, m/s (0 where no sample)
  std::vector<std::uint32_t> hits;  ///< particle samples per cell
};

/// A particle of the final mid-plane slab for the side view: where it is and whether it lies
/// above (1), on (0) or below (−1) the original surface (its top above surface + R, its centre
/// within a grain diameter of the surface, below): the colours of the seed's Figs. 13 and 17.
struct SidePoint {
  double x = 0.0;
  double z = 0.0;
  int level = 0;
};

/// The path of a grain near the surface that the tire passes over in the steady phase (mid-plane
/// slab, ground frame, every 2 ms of the drive), with its final level as SidePoint::level: the
/// trajectory picture of the seed's Figs. 13 and 17.
struct Trajectory {
  std::vector<double> x, z;
  int level = 0;
};

/// The steady-state test of one quantity y sampled at travelled distances x (bin.hpp header): the
/// least-squares slope, the drift over the window (slope × (x_last − x_first)) and its 95 %
/// confidence half-width, t(0.975, n_eff − 2) × se(slope) × window, with the effective sample
/// size n_eff = n (1 − ρ₁) / (1 + ρ₁) for the residuals' lag-1 autocorrelation ρ₁ > 0 (Santer et
/// al. 2000, J. Geophys. Res. 105(D6)); steady when |drift| <= the half-width. Fewer than 3
/// samples: not steady.
struct DriftTest {
  double slope = 0.0;     ///< per metre travelled
  double drift = 0.0;     ///< over the window
  double drift_ci = 0.0;  ///< 95 % half-width of the drift
  double n_eff = 0.0;
  std::size_t samples = 0;
  bool steady = false;
};

auto drift_test(const std::vector<double>& x, const std::vector<double>& y) -> DriftTest;

/// Two-sided 95 % Student t quantile t(0.975, dof) for dof >= 1 (table to 30, then the
/// Cornish–Fisher series in 1/dof, within 1e-3).
auto t_quantile_975(double dof) -> double;

struct BinResult {
  double drawbar_pull_N = 0.0, drawbar_pull_sd_N = 0.0;
  double vertical_force_N = 0.0, vertical_force_sd_N = 0.0;
  double torque_Nm = 0.0, torque_sd_Nm = 0.0;
  double sinkage_m = 0.0, sinkage_sd_m = 0.0;
  double sinkage_touch_m = 0.0;  ///< z_touch − z, the seed's reference (its sd is sinkage_sd_m)
  std::size_t steady_samples = 0;
  DriftTest pull_drift, sinkage_drift;  ///< on the means of the monitor intervals of the steady phase
  bool steady = false;                  ///< both drifts within their noise
  double touch_z_m = 0.0;          ///< z_touch: the centre height at the first vertical force of the lowering
  double surface_z_m = 0.0;    ///< the settled bed's surface
  double reference_z_m = 0.0;  ///< z_ref = surface + r
  double omega_rad_s = 0.0;
  double time_step_s = 0.0;
  double lowered_sinkage_m = 0.0;  ///< static sinkage under W at the end of stage 2 (from z_ref)
  double lowered_sinkage_touch_m = 0.0;  ///< the same from z_touch
  double t_drive_s = 0.0;          ///< when the drive started
  double t_steady_s = 0.0;         ///< when the steady phase started
  double t_end_s = 0.0;
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
  std::vector<BinSample> series;
  FlowField flow;
  std::vector<SidePoint> side;
  std::vector<Trajectory> trajectories;  ///< up to 400, spread evenly over the chosen grains
  ParticleStore final_particles;  ///< for VTK
  std::vector<std::uint32_t> final_ids;
  TriangleMesh final_tire;         ///< the tire at its final pose, m
};

/// The tire's outer radius r (the largest distance of a vertex from the axle, y) and half width.
auto tire_outer_radius(const TriangleMesh& tire) -> double;
auto tire_half_width(const TriangleMesh& tire) -> double;
/// Stage 2's start: the centre height 2 mm above the highest one at which a cylinder of radius r
/// and half width hw, its axle at x, could touch a sphere of p (never below reference_z).
auto tire_start_height(const ParticleStore& p, double x, double r, double half_width, double reference_z) -> double;
/// Where the steady phase starts: x_drive + steady_from × (end_x − x_drive).
auto steady_start_x(const BinSettings& s, double x_drive) -> double;
/// The steady-state verdict of a run: both drifts within their noise.
auto steady_verdict(const DriftTest& pull, const DriftTest& sinkage) -> bool;

using BinProgress = std::function<void(std::string_view stage, double time_s, double x_m)>;

/// A running point's checkpoint: taken every bin_checkpoint_interval_s of simulated time as
/// PATH.run (run_bin's own state and the result so far) and PATH.<step>.engine (the engine's); a
/// run given the same path and key resumes from it, to the same bytes as an uninterrupted run. The
/// key names the run (its settings, tire, bed, slip and seed): a checkpoint of another key is
/// replaced. Empty path: none taken (the run is the same).
struct BinCheckpoint {
  std::string path;
  std::string key;
};
/// Every run re-neighbours its engine at these simulated times (the checkpoints' barrier), so that
/// a run's result does not depend on whether it was checkpointed or resumed.
inline constexpr double bin_checkpoint_interval_s = 0.05;

/// One run on the bed `bed` (settle_bed with the same sand settings). `tire` is the tire mesh
/// with its axle along y through the origin (make_tire or an STL). With monitor_csv, the samples
/// are also written there as they are taken (a resumed run writes the ones before first). Throws
/// terra::error(bad_input) naming the field, no_convergence when the tire does not come to rest
/// under the load by max_lower_time, io for a damaged checkpoint (naming it). A finished run
/// removes its checkpoint.
auto run_bin(const BinSettings& s, const TriangleMesh& tire, const SettledBed& bed, const BinProgress& progress = {},
             const std::string& monitor_csv = {}, const BinCheckpoint& checkpoint = {}) -> BinResult;
/// Remove a checkpoint's files (PATH.run and PATH.*.engine).
void remove_bin_checkpoint(const std::string& path);

/// Write the flow field as legacy VTK structured points (vectors "velocity", scalars "samples").
void write_flow_vtk(const std::string& path, const FlowField& f, double y_mid = 0.0);

}  // namespace terra::dem
