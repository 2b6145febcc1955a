// The DEM sweep's points and their CSV (`terra dem sweep`'s sweep.csv, written by the DEM
// sweep and read by `terra compare`, `terra diagnose` and Python's Model.compare): a header row
// naming at least the columns slip, drawbar_pull_N, torque_Nm, sinkage_m and their *_sd, then one
// point per row, every cell a finite number; empty lines are skipped, a UTF-8 BOM and CRLF line
// ends are taken. Target terra::io.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace terra::io {

/// A point of a DEM sweep: one slip, means over the seeds' runs (sd over seeds; one seed: the
/// steady samples' sd).
struct SweepPoint {
  double slip = 0.0;
  int seeds = 0;  ///< runs found for this slip
  double drawbar_pull_N = 0.0, drawbar_pull_sd_N = 0.0;
  double vertical_force_N = 0.0, vertical_force_sd_N = 0.0;
  double torque_Nm = 0.0, torque_sd_Nm = 0.0;
  double sinkage_m = 0.0, sinkage_sd_m = 0.0;
  double sinkage_touch_m = 0.0, sinkage_touch_sd_m = 0.0;  ///< its sd: the sinkage's samples spread for one seed
  bool steady = true;                                      ///< every seed's run steady

  /// The channels compared with the model: 0 drawbar pull (N), 1 torque (N m), 2 sinkage (m).
  [[nodiscard]] auto channel(int q) const -> double { return q == 0 ? drawbar_pull_N : q == 1 ? torque_Nm : sinkage_m; }
  [[nodiscard]] auto channel_sd(int q) const -> double {
    return q == 0 ? drawbar_pull_sd_N : q == 1 ? torque_sd_Nm : sinkage_sd_m;
  }
};

/// sweep.csv's text: every column of SweepPoint.
auto sweep_csv_text(const std::vector<SweepPoint>& points) -> std::string;

/// Read a sweep CSV's text. Throws terra::error(bad_input) naming `path` (and the line, the cell
/// or the missing column) when the text is not such a file or holds no point. The columns seeds,
/// vertical_force_N, sinkage_touch_m (and their sd) and steady are read where present.
auto parse_sweep_csv(std::string_view text, const std::string& path) -> std::vector<SweepPoint>;

/// Read the file at `path`: terra::error(io) when it cannot be opened, else parse_sweep_csv.
auto read_sweep_csv(const std::string& path) -> std::vector<SweepPoint>;

}  // namespace terra::io
