// A wheel state's columns (terra/io/state_columns.hpp).
#include "terra/io/state_columns.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "common/json.hpp"

namespace terra::io {

auto state_values(const WheelState<double>& s, SlipConvention c) -> std::array<double, 12> {
  return {c == SlipConvention::skid ? s.skid : s.slip,
          s.load,
          s.theta1,
          s.theta_m,
          s.theta2,
          s.sinkage,
          s.drawbar_pull,
          s.torque,
          s.thrust,
          s.resistance,
          s.dp_over_w,
          s.has_efficiency ? s.efficiency : std::numeric_limits<double>::quiet_NaN()};
}

auto state_csv_header() -> std::string {
  std::string h;
  for (std::size_t k = 0; k < state_columns.size(); ++k) {
    if (k) h += ',';
    h += state_columns[k];
  }
  return h;
}

auto state_csv_row(const WheelState<double>& s, SlipConvention c) -> std::string {
  const auto v = state_values(s, c);
  std::string row;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) row += ',';
    if (!(k + 1 == v.size() && !s.has_efficiency)) row += fmt::format("{:.12g}", v[k]);
  }
  return row;
}

auto state_json(const WheelState<double>& s, SlipConvention c, bool exact) -> std::string {
  const auto v = state_values(s, c);
  json::Value j;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) j[state_columns[k]] = v[k];
  j["efficiency"] = s.has_efficiency ? json::Value(s.efficiency) : json::Value(nullptr);
  j["load_check_N"] = s.load_check;
  j["slip_convention"] = to_string(c);
  return json::dump(j, exact ? json::Digits::shortest : json::Digits::g12);
}

}  // namespace terra::io
