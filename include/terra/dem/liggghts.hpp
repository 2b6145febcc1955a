// terra::dem LIGGGHTS decks: the soil bin (bin.hpp) and the angle-of-repose test (repose.hpp)
// written as complete LIGGGHTS 3.8 input decks for a cluster, and the bin's monitor files read
// back into the point terra's own run reports (BinResult: same window rule, same sinkage
// reference, same steady test).
//
// What the bin deck does (in.bin, commented in the file itself):
//  - the sand, steel and rubber of SandBedSettings as atom types 1, 2, 3 (Hertz–Mindlin,
//    `pair gran model hertz tangential history`), with the rolling friction of Eq. 26 stood in by
//    LIGGGHTS' constant directional torque model `rolling_friction cdt` (README "LIGGGHTS");
//  - the five steel planes of make_bin_engine as `fix wall/gran ... primitive`;
//  - terra's settled bed (settle_bed) as bed.data, or at the seed scale the bed placed and
//    settled by LIGGGHTS itself (a jittered lattice at terra's fill fraction, the same kinetic-energy
//    criterion; written to settled.data);
//  - the tire as tire.stl (ASCII: LIGGGHTS reads no binary STL), a `mesh/surface/stress` wall;
//  - stage 2 and 3 of run_bin: lowered at lower_speed until the sand carries W, then free in z
//    under m z'' = F_z − W − c ż; driven at v and ω = v / ((1 − i) r), ramped as 3 s² − 2 s³ over
//    drive_ramp_time. LIGGGHTS' mesh servo cannot be combined with fix move/mesh (its manual),
//    so the free vertical motion is integrated by a ghost sphere of the tire's mass (type 4, no
//    contacts, fix addforce F_z − W − c ż) whose vertical speed drives the mesh
//    (fix move/mesh linear/variable), with the spin superposed (rotate/variable);
//  - monitors every monitor_interval: monitor.txt (instantaneous values and the interval means
//    of every step, fix ave/time), stage times in stages.txt.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "terra/dem/bin.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/repose.hpp"
#include "terra/dem/sweep.hpp"

namespace terra::dem {

/// What export_liggghts_bin needs besides the settings: the tire and where the bed comes from.
struct LiggghtsBinSource {
  const TriangleMesh* tire = nullptr;  ///< axle along y through the origin
  /// terra's settled bed (settle_bed with the same sand settings); null: LIGGGHTS places and
  /// settles the bed itself (the seed scale, out of reach of terra on a small machine).
  const SettledBed* bed = nullptr;
  /// Written to terra.meta for `terra dem import` (the CLI's names: tire, scale, overrides).
  std::map<std::string, std::string> meta;
};

/// What an export wrote.
struct LiggghtsExport {
  std::vector<std::string> files;  ///< relative to the directory
  std::size_t particles = 0;
  double time_step_s = 0.0;
  std::uint64_t drive_steps = 0;   ///< steps of stage 3
  double tire_start_z_m = 0.0;     ///< 0 when LIGGGHTS settles the bed (computed in the deck)
};

/// A deck runs LIGGGHTS' own law: cdt (with the run's torsion flag) and its tangential cap. Throws
/// terra::error(bad_input) naming rolling_law (Eq. 26 has no LIGGGHTS counterpart) or tangential_cap
/// for a run of other choices, pointing to the ones to run: never a deck of other physics in silence.
void check_liggghts_law(const ContactChoice& c);

/// Write DIR/in.bin, DIR/tire.stl, DIR/bed.data (with a terra bed), DIR/terra.meta, DIR/run.sh and
/// DIR/job.slurm. Throws terra::error(bad_input) naming the field for bad settings, io when a
/// file cannot be written.
auto export_liggghts_bin(const BinSettings& s, const LiggghtsBinSource& src, const std::string& dir) -> LiggghtsExport;

/// Write DIR/in.repose (terra's fill of run_repose with `seed` as fill.data, settled, lifted and
/// rested by the same criteria, the heap written to heap.dump), DIR/cylinder.stl, DIR/terra.meta,
/// DIR/run.sh and DIR/job.slurm. fill_from_settled is refused (bad_input).
auto export_liggghts_repose(const ReposeSettings& s, std::uint64_t seed, const std::string& dir,
                            std::map<std::string, std::string> meta = {}) -> LiggghtsExport;

/// An ASCII STL (LIGGGHTS reads no binary STL), atomically. Throws terra::error(io).
void write_ascii_stl(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name);

/// One row of the bin deck's monitor.txt: the instantaneous values at the row's step and the
/// means over every step of the interval that ends there.
struct LiggghtsMonitorRow {
  double t = 0.0, x = 0.0, z = 0.0, force_x = 0.0, force_z = 0.0, torque = 0.0;
  int stage = 0;  ///< 2 lowering, 3 driving (BinSample::stage)
  double mean_x = 0.0, mean_z = 0.0, mean_force_x = 0.0, mean_force_z = 0.0, mean_torque = 0.0;
};

/// Read monitor.txt: `#` comment lines, then rows of 12 numbers (t x z fx fz torque stage and the
/// five means). Throws terra::error(bad_input) naming name:line, the rule and the text for a bad
/// row (not 12 finite numbers, stage not 2 or 3, time not increasing), and for no rows at all.
auto read_liggghts_monitor(std::istream& in, const std::string& name) -> std::vector<LiggghtsMonitorRow>;
auto read_liggghts_monitor(const std::string& path) -> std::vector<LiggghtsMonitorRow>;

/// approach.txt of the bin deck (rows `t z F_z`, every step of stage 2): the touch height (z of
/// the first row with F_z > 0) and the release (t of the first with F_z >= load). Throws
/// bad_input naming name:line for a bad row (not 3 finite numbers, time not increasing) and when
/// no row has F_z > 0.
struct LiggghtsApproach {
  double touch_z = 0.0;
  double t_free = 0.0;
  bool touched = false;
  bool released = false;
  std::size_t rows = 0;
};
auto read_liggghts_approach(std::istream& in, const std::string& name, double load) -> LiggghtsApproach;
auto read_liggghts_approach(const std::string& path, double load) -> LiggghtsApproach;

/// `key value` lines (terra.meta, stages.txt; `#` comments). Throws bad_input naming name:line.
auto read_key_values(std::istream& in, const std::string& name) -> std::map<std::string, std::string>;
auto read_key_values(const std::string& path) -> std::map<std::string, std::string>;

/// The stage times a finished bin run wrote to stages.txt.
struct LiggghtsStages {
  double touch_z = 0.0;   ///< z_touch (from approach.txt)
  double t_drive = 0.0;   ///< the drive's start
  double z_lowered = 0.0; ///< the centre at the end of stage 2
  double wall_seconds = 0.0;
  int ranks = 0;
};

/// The point of a LIGGGHTS run, as run_bin reports it: steady phase from steady_start_x of the
/// drive's start, its means the means of the monitor intervals in it (every step, as run_bin's),
/// the sds of the instantaneous samples in it, sinkage z_ref − z with z_ref = surface + r, the
/// touch sinkage from z_touch, the drift tests on the interval means (drift_test, steady_verdict).
/// `name` names the monitor file in messages. Throws bad_input when no interval lies in the steady
/// phase or the drive never started.
auto summarize_liggghts_bin(const BinSettings& s, const std::vector<LiggghtsMonitorRow>& rows, const LiggghtsStages& st,
                            double surface_z, double outer_radius, const std::string& name) -> BinResult;

/// Read a bin run's directory: terra.meta, stages.txt, monitor.txt and the bed (bed.data or
/// settled.data, for the surface: sand_surface_height). The settings come from `settings`.
struct LiggghtsBinImport {
  std::map<std::string, std::string> meta;
  BinResult result;
};
auto import_liggghts_bin(const BinSettings& s, const std::string& dir, const std::map<std::string, std::string>& meta)
    -> LiggghtsBinImport;

/// One exported run's settings, tire and scale, read from its terra.meta (bin_run_meta of
/// terra/dem/bin_report.hpp: the choice `terra dem export` wrote there).
struct LiggghtsRunMeta {
  BinSettings settings;  ///< without the slip: import_liggghts_sweep reads it
  std::string tire;
  std::string scale;
};

/// What import_liggghts_sweep gathers: every run (in the order of the directories) and the points
/// per slip over the seeds, as `terra dem sweep` makes them.
struct LiggghtsSweepImport {
  std::string tire;
  std::string scale;
  BinSettings base;  ///< the first run's settings
  std::size_t particles = 0;
  std::vector<SweepJob> jobs;
  std::vector<BinResult> results;
  std::vector<std::vector<double>> rows;  ///< point_row of each run
  std::vector<SweepPoint> points;         ///< ascending slip
};

/// A number of terra.meta: `none` is NaN; throws bad_input naming `key` and `file` when it is
/// missing or not a finite number.
auto meta_number(const std::map<std::string, std::string>& meta, const std::string& key, const std::string& file) -> double;
/// A text of terra.meta; throws bad_input naming `key` and `file` when it is missing.
auto meta_text(const std::map<std::string, std::string>& meta, const std::string& key, const std::string& file) -> std::string;

/// Import exported and run bin decks (one directory per slip and seed; each its own run of
/// LIGGGHTS): each run's result (import_liggghts_bin) and the points per slip over the seeds.
/// Writes csv_path (sweep_csv_text) and, beside it, points.csv: the runs' rows under the header of
/// point_columns, as `terra dem sweep` stores them. Throws bad_input naming the file when a run is
/// not a bin run, its tire or scale differ from the first run's, or its seed is not an integer.
auto import_liggghts_sweep(const std::vector<std::string>& dirs, const std::string& csv_path) -> LiggghtsSweepImport;

/// The repose heap of heap.dump (a LIGGGHTS `dump custom` of id x y z radius): the silhouette
/// angle (silhouette_angle with the settings' grain diameter and fit range). Throws bad_input.
auto import_liggghts_repose(const ReposeSettings& s, const std::string& dir) -> ReposeResult;

/// The report of `terra dem export`: one JSON object (json) or a line naming the deck and how to
/// run it. experiment: "bin" (tire, scale, slip, bed_by_terra: terra settled the bed) or "repose".
auto export_report(const LiggghtsExport& x, const std::string& experiment, const std::string& dir, const std::string& tire,
                   const std::string& scale, double slip, bool bed_by_terra, bool json) -> std::string;
/// The report of a repose import: the heap's silhouette angle (JSON or a line).
auto repose_import_report(const ReposeResult& r, const std::string& scale, bool json) -> std::string;

}  // namespace terra::dem
