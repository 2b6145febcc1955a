// terra::dem the soil-bin test as a user asks for it and as it is reported: the choice of tire,
// scale and the settings changed from the scale's (BinChoice) made into BinSettings, the export's
// terra.meta keys written and read back, and the reports of runs and sweeps: the figures (as data,
// for terra/plot to draw), the JSON object and the text table that `terra dem bin`, `sweep` and
// `import` print. The CLI and the Python module only parse, call and print.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "terra/dem/bin.hpp"
#include "terra/dem/liggghts.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/sweep.hpp"
#include "terra/plot/figure.hpp"

namespace terra::dem {

/// What a soil-bin run is asked for: the tire, the scale, and the settings changed from the
/// scale's (NaN: the scale's own). Errors name the settings' rows ("rubber_static_friction",
/// "rolling_friction" for sand_rolling_friction) or these members.
struct BinChoice {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  std::string tire = "slick";      ///< slick, treaded or FILE.stl (axle along y through the origin)
  double stl_scale = 1.0;          ///< an STL's coordinates to metres
  std::string scale = "default";   ///< smoke, default or paper (the paper's 5 m bin of R 2 mm)
  double speed = unset;            ///< m/s
  double load = 1000.0;            ///< N on the sand
  double tire_mass = 20.0;         ///< kg
  double rubber_restitution = unset;
  double rubber_static_friction = unset;
  double rubber_rolling_friction = unset;
  double drive_ramp_time = unset;        ///< s
  double sand_rolling_friction = unset;  ///< another value settles another bed
  double bin_length = unset;             ///< m; the drive ends as far from the far wall as the scale's
  double grain_radius = unset;           ///< m; another value settles another bed
  ContactChoice contact;  ///< the contact law's choices (contact.hpp: --rolling-law, --rolling-torsion, --tangential-cap)
};

/// The scale's settings (smoke, default, paper; "seed" is read as paper) with the choice's
/// changes. Throws bad_input naming the BinChoice member.
auto bin_settings(const BinChoice& c) -> BinSettings;
/// The name of the bed files of a choice: the scale, and the grain radius where it is not the scale's.
auto bed_label(const BinChoice& c) -> std::string;
/// A settled bed's cache file in `work`: bed_<label>_seed<S>.ckpt.
auto bed_file(const std::string& work, const std::string& label, std::uint64_t seed) -> std::string;
/// The tire's mesh: make_tire of slick() or treaded(), or the STL scaled. Throws bad_input naming tire.
auto tire_mesh(const BinChoice& c) -> TriangleMesh;

/// The terra.meta keys of an exported bin deck: the choice as given ("none" for the scale's), the
/// slip and the seed. read_bin_choice reads them back; bin_run_meta is the reader of
/// import_liggghts_sweep.
auto bin_meta(const BinChoice& c, double slip, std::uint64_t seed) -> std::map<std::string, std::string>;
auto read_bin_choice(const std::map<std::string, std::string>& meta, const std::string& file) -> BinChoice;
auto bin_run_meta(const std::map<std::string, std::string>& meta, const std::string& file) -> LiggghtsRunMeta;

// --- reports --------------------------------------------------------------------------------------

/// A figure and the file name it is written to (in the run's directory).
using NamedFigure = plot::NamedFigure;

/// The figures of one run: force.png (pull, vertical force, torque over time), sinkage.png,
/// flow.png (the mid-plane flow field with the rim), side.png (the rut coloured by level, the
/// paper's Figs. 13 and 17) and, when the run traced grains, trajectories.png.
auto run_figures(const std::string& title, const BinResult& r, const BinSettings& s) -> std::vector<NamedFigure>;
/// The sweep's figure: pull, torque and sinkage against slip, ± sd, the points not steady marked.
auto sweep_figure(const std::vector<SweepPoint>& points, const std::string& title, int seeds) -> plot::Figure;

/// One run as the reports list it.
struct BinRunView {
  SweepJob job;
  const BinResult* result = nullptr;
};

/// What the reports say before the points: the tire and scale as named, the settings, the spheres
/// and the wall time.
struct BinReportHead {
  std::string tire, scale;
  BinSettings base;
  std::size_t particles = 0;
  double seconds = 0.0;
};

/// The JSON object of `terra dem bin --json` (as_sweep false: the one point's keys beside the
/// run's) and of `terra dem sweep` / `import` (as_sweep: the points listed with resumed_points).
auto bin_json(const BinReportHead& h, const std::vector<BinRunView>& runs, const std::vector<SweepPoint>& points, bool as_sweep,
              std::size_t resumed) -> std::string;
/// The table of points (terra dem sweep, bin and import), a header line and a line a point.
auto points_table(const std::vector<SweepPoint>& points) -> std::string;
/// The drift line of one run over its steady window.
auto drift_line(const BinRunView& run) -> std::string;

}  // namespace terra::dem
