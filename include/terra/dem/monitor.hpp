// terra::dem CSV monitors: a time series of wall loads (force, moment, touching spheres), one row
// per record, each row flushed as it is written. A run restarted from a checkpoint reopens the file
// with the checkpoint's time: the rows up to that time are kept (a half-written last row, left by
// a killed run, is dropped) and the series continues, so no finished row is lost or doubled.
#pragma once

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "terra/dem/walls.hpp"

namespace terra::dem {

class MonitorCsv {
 public:
  /// Columns: t_s, then for each wall name W: W_fx_N, W_fy_N, W_fz_N, W_tx_Nm, W_ty_Nm, W_tz_Nm,
  /// W_contacts. resume_time < 0 starts a new file; >= 0 keeps an existing file's complete rows with
  /// t_s <= resume_time (a missing file or one with other columns starts anew). Throws
  /// terra::error(io) when the file cannot be written, bad_input for no wall names.
  MonitorCsv(std::string path, std::vector<std::string> walls, double resume_time = -1.0);
  MonitorCsv(const MonitorCsv&) = delete;
  auto operator=(const MonitorCsv&) -> MonitorCsv& = delete;
  MonitorCsv(MonitorCsv&& other) noexcept;
  auto operator=(MonitorCsv&& other) noexcept -> MonitorCsv&;
  ~MonitorCsv();

  /// One row: the time and one load per wall name, in the constructor's order. Throws
  /// terra::error(bad_input) for a wrong number of loads, io for a failed write.
  void record(double time_s, std::span<const WallLoad> loads);
  [[nodiscard]] auto rows() const noexcept -> std::size_t { return rows_; }
  [[nodiscard]] auto path() const noexcept -> const std::string& { return path_; }

 private:
  std::string path_;
  std::size_t walls_ = 0;
  std::size_t rows_ = 0;
  std::FILE* f_ = nullptr;
};

}  // namespace terra::dem
