// The sweep CSV of `terra dem sweep` (its sweep.csv), as `terra compare` reads it: a header row
// naming at least the columns slip, drawbar_pull_N, torque_Nm, sinkage_m and their *_sd, then one
// point per row, every cell a finite number; empty lines are skipped. Target terra::io.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace terra::io {

/// One point of a DEM sweep: the slip, the means and their standard deviations over the seeds of
/// drawbar pull (N), torque (N m) and sinkage (m), in that order.
struct SweepPoint {
  double slip = 0.0;
  std::array<double, 3> v{};
  std::array<double, 3> sd{};
};

/// Read a sweep CSV's text. Throws terra::error(bad_input) naming `path` (and the line, the cell
/// or the missing column) when the text is not such a file or holds no point.
auto parse_sweep_csv(std::string_view text, const std::string& path) -> std::vector<SweepPoint>;

/// Read the file at `path`: terra::error(io) when it cannot be opened, else parse_sweep_csv.
auto read_sweep_csv(const std::string& path) -> std::vector<SweepPoint>;

}  // namespace terra::io
