// The one TOML number format of terra's writers (model files, calibrated materials, the Python
// module's to_toml): the shortest text that reads back to the same double, with ".0" where it
// would read as an integer. Header-only, internal (fmt).
#pragma once

#include <fmt/format.h>

#include <string>

namespace terra::toml_text {

inline auto toml_float(double v) -> std::string {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEin") == std::string::npos) s += ".0";
  return s;
}

}  // namespace terra::toml_text
