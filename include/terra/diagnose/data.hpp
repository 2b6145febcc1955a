// Measured single-wheel data (MODEL.md §8): one operating point per row, any subset of drawbar
// pull, torque and sinkage, optional 1-sigma errors, '#' comment lines for provenance.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include "terra/core/slip.hpp"

namespace terra::diagnose {

/// The measured channels, in the order of MODEL.md §8.
enum class Channel : std::size_t { drawbar_pull = 0, torque = 1, sinkage = 2 };
inline constexpr std::size_t channel_count = 3;

/// CSV column of each channel, of its sigma, a short name and a plot label with its unit.
inline constexpr std::array<const char*, channel_count> channel_columns{"drawbar_pull_N", "torque_Nm", "sinkage_m"};
inline constexpr std::array<const char*, channel_count> sigma_columns{"sigma_drawbar_pull_N", "sigma_torque_Nm",
                                                                      "sigma_sinkage_m"};
inline constexpr std::array<const char*, channel_count> channel_names{"drawbar pull", "torque", "sinkage"};

/// One operating point and what was measured there.
struct Row {
  Slip slip{};                                ///< the row's slip, both conventions (as read: exact in the file's)
  double load = 0.0;                          ///< N
  std::array<double, channel_count> value{};  ///< measured value (valid where has[c])
  std::array<double, channel_count> sigma{};  ///< 1-sigma error, 0 when not given
  std::array<bool, channel_count> has{};      ///< the cell was measured
  double speed = 0.0;                         ///< forward speed v, m/s (the `speed_m_s` column or --speed; 0: none)
  std::string source;                         ///< the row's `source` column, if any
  int line = 0;                               ///< line in the file (for messages)
};

/// A measured dataset.
struct Dataset {
  std::vector<Row> rows;
  SlipConvention convention = SlipConvention::terra;  ///< the file's (`# slip_convention: ...`) or the option's
  std::string file;                            ///< where it came from (messages)
  std::vector<std::string> comments;           ///< the '#' lines, without the '#'
  bool speed_column = false;                   ///< the file has a speed_m_s column

  /// Number of measured cells of a channel, and of all channels.
  [[nodiscard]] auto count(Channel c) const -> std::size_t;
  [[nodiscard]] auto cells() const -> std::size_t;
  /// Some row has a forward speed > 0 (the rate effect can be told from the moduli).
  [[nodiscard]] auto has_speed() const -> bool;
  /// Distinct loads, ascending.
  [[nodiscard]] auto loads() const -> std::vector<double>;
  /// Some row brakes (skid-convention slip < 0), some row is a locked wheel (-1).
  [[nodiscard]] auto has_braking() const -> bool;
  [[nodiscard]] auto has_locked() const -> bool;
  /// A row's slip as the file writes it.
  [[nodiscard]] auto slip_of(const Row& r) const -> double { return r.slip.in(convention); }
};

/// Rows grouped by what a rig holds fixed (the replicates of its operating points).
///  - Load levels: the distinct loads sorted and split where one is more than `load_gap` (15 %)
///    above the one before, so that loads measured per trial (a rig that does not hold the load)
///    stay one level while nominal loads (500 and 1000 N) are two; each level is its median load.
///  - Operating points: within a level, rows whose skid-convention slips lie within
///    `slip_tolerance` (0.02) of the point's first (a slip set point's trials).
struct Groups {
  std::vector<std::size_t> level_of;            ///< row -> load level
  std::vector<double> level_load;               ///< each level's median load, ascending
  std::vector<std::size_t> point_of;            ///< row -> operating point
  std::vector<std::vector<std::size_t>> points; ///< operating point -> rows, ordered by level then slip
  /// Operating points with more than one row (replicated).
  [[nodiscard]] auto replicated() const -> std::size_t;
};
inline constexpr double load_gap = 0.15;
inline constexpr double slip_tolerance = 0.02;
auto group_rows(const Dataset& d) -> Groups;

/// The model at a row's forward speed (Model::speed, read by the rate effect only).
template <class M>
auto at_speed(M m, const Row& r) -> M {
  m.speed = r.speed;
  return m;
}

/// Parse CSV text; `name` is the file named in messages. The slips are in the convention a comment
/// line `# slip_convention: terra|skid` states, else `convention` (default terra); a file's and a
/// given `convention` that differ are an error. Throws terra::error(bad_input) naming the file,
/// line, column, value and rule.
auto parse_dataset(std::string_view text, std::string_view name,
                   std::optional<SlipConvention> convention = std::nullopt) -> Dataset;

/// Every row at the forward speed v, m/s (--speed). Throws terra::error(bad_input) naming `option`
/// when v is not >= 0 or when the file has its own speed_m_s column.
auto with_speed(Dataset d, double v, const char* option) -> Dataset;

/// Read a CSV file (terra::error(io) when it cannot be read).
auto read_dataset(const std::string& path, std::optional<SlipConvention> convention = std::nullopt) -> Dataset;

/// The dataset as CSV (its slip convention's line, the comments; only the channels and sigmas that
/// hold a value).
auto to_csv(const Dataset& d) -> std::string;

}  // namespace terra::diagnose
