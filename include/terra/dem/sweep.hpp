// terra::dem the soil-bin sweep: bin runs over slips × bed seeds, resumable through a point store
// (point_store.hpp), the beds settled once per seed and cached, the runs on one deterministic job
// pool (terra/runtime/jobs.hpp), and the points aggregated per slip over the seeds. What
// `terra dem sweep` and `terra dem bin` run, and `terra dem import` aggregates with (README
// "DEM soil bin").
//
// Files under `out`: points.csv (the store: one row per finished run, point_columns), and per run
// series_slip<I>_seed<S>.csv (its monitor samples, complete only once the run is). The beds:
// `work`/bed_<scale>_seed<S>.ckpt.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/bin.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/io/sweep_csv.hpp"

namespace terra::dem {

/// One run of a sweep: a slip on the bed of one seed.
struct SweepJob {
  double slip = 0.0;
  std::uint64_t seed = 1;
};

struct SweepSpec {
  BinSettings base;          ///< every setting but the slip (validated by run_sweep)
  TriangleMesh tire;         ///< axle along y through the origin
  std::string tire_name;     ///< as the user named it (slick, treaded, FILE.stl): part of the store's key
  std::string scale = "default";  ///< names the bed files
  std::vector<double> slips;      ///< each 0 <= i < 1
  int seeds = 1;                  ///< beds first_seed, first_seed + 1, ...
  std::uint64_t first_seed = 1;
  std::size_t threads = 1;        ///< runs (and beds) in parallel, the rest inside each run
  std::string out;                ///< the directory of the store and the series
  std::string work;               ///< the directory of the settled beds
  bool resume = true;             ///< a point store in out/points.csv; false: every run afresh, no store
};

/// One finished run (of this call; the resumed ones are rows of the store).
struct SweepRun {
  SweepJob job;
  BinSettings settings;  ///< base with the job's slip
  BinResult result;
};

/// A point of the sweep (terra/io/sweep_csv.hpp: the one type sweep.csv is written from and read into).
using SweepPoint = io::SweepPoint;

struct SweepResult {
  std::vector<SweepRun> runs;               ///< the runs done by this call, in job order
  std::vector<std::vector<double>> rows;    ///< every run's row (point_columns): stored and new
  std::vector<SweepPoint> points;           ///< per slip of the spec, over its seeds
  std::size_t resumed = 0;                  ///< rows read back from the store
  std::size_t particles = 0;                ///< of the first bed settled (0: no bed needed)
  std::string store;                        ///< the store's path ("" without resume)
};

struct SweepHooks {
  /// A progress line (`what`) with the runs finished and to do; called from the workers, often.
  std::function<void(std::string_view what, std::size_t finished, std::size_t total)> progress;
  /// A run has finished, before it is stored (its figures, say): called one run at a time.
  std::function<void(const SweepRun&)> finished;
};

/// The store's columns: slip, seed, the BinResult's figures, steady, and the wall time last (the
/// only column a rerun changes).
auto point_columns() -> const std::vector<std::string>&;
/// The store row of one run.
auto point_row(double slip, std::uint64_t seed, const BinResult& r) -> std::vector<double>;
/// What identifies a sweep's runs: the bed's key, the sand–rubber contact, the tire (its name,
/// triangles, radius, volume), the drive and the monitor. v2: a store of v1 is refused.
auto sweep_key(const BinSettings& s, const TriangleMesh& tire, const std::string& tire_name) -> std::string;
/// A slip as the file names write it (3 decimals).
auto slip_tag(double slip) -> std::string;
/// A stored slip is the asked one within 1e-9 (a store of 3 × 0.1 serves a sweep asking 0.3).
auto same_slip(double stored, double asked) -> bool;
/// The points of `rows` (point_columns) per slip over the seeds first_seed .. first_seed + seeds − 1.
auto aggregate_points(const std::vector<std::vector<double>>& rows, const std::vector<double>& slips,
                      std::uint64_t first_seed, int seeds) -> std::vector<SweepPoint>;
/// sweep.csv's text (terra/io/sweep_csv.hpp: what terra compare and terra diagnose read).
using io::sweep_csv_text;

/// Run the sweep: the runs the store lacks (every run without resume), each bed settled or read
/// from `work`, each run's series committed and its row appended before it counts as done; then
/// sweep.csv written (with resume). Throws terra::error(bad_input) naming the field on invalid
/// settings or a store of other settings, io when a directory cannot be made.
auto run_sweep(const SweepSpec& spec, const SweepHooks& hooks = {}) -> SweepResult;

}  // namespace terra::dem
