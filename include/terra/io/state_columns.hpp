// A wheel state as terra writes it (MODEL.md §10): the columns of the sweep's CSV, which are also
// the JSON keys of `terra solve --json` and of Python's state dicts, in order, and their values.
// Target terra::io.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"

namespace terra::io {

inline constexpr std::array<const char*, 12> state_columns{
    "slip",      "load_N",         "theta1_rad", "theta_m_rad", "theta2_rad",   "sinkage_m",
    "drawbar_pull_N", "torque_Nm", "thrust_N",   "resistance_N", "dp_over_w",   "efficiency"};

/// The values of state_columns for s, its slip in convention c; efficiency NaN where undefined.
auto state_values(const WheelState<double>& s, SlipConvention c = SlipConvention::terra) -> std::array<double, 12>;
/// The CSV header (state_columns joined by commas), and one row: 12 significant digits, an
/// undefined efficiency empty.
auto state_csv_header() -> std::string;
auto state_csv_row(const WheelState<double>& s, SlipConvention c = SlipConvention::terra) -> std::string;
/// One JSON object: state_columns (efficiency null where undefined), load_check_N and the
/// slip convention's name; 12 significant digits, or with `exact` the shortest text of each double
/// that reads back to it.
auto state_json(const WheelState<double>& s, SlipConvention c = SlipConvention::terra, bool exact = false) -> std::string;

}  // namespace terra::io
