// The settings header of `terra diagnose --batch DIR` (DIR/batch.json): written first, and read
// back on every later run of the same directory to refuse another batch's results, naming the
// setting that differs. Header-only; fuzzed by tests/fuzz/fuzz_diagnose_batch.cpp.
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/json.hpp"

namespace terra::batch {

using Settings = std::vector<std::pair<std::string, std::string>>;

/// The header's text: {"terra_diagnose_batch": 1, then one "key": "value" line per setting}.
inline auto header(const Settings& settings) -> std::string {
  std::string h = "{\"terra_diagnose_batch\": 1";
  for (const auto& [k, v] : settings) h += fmt::format(",\n {}: {}", json::quote(k), json::quote(v));
  return h + "}\n";
}

/// Why a stored header `there` is not the header of `settings`, in words ("setting 'alpha' is
/// "0.01" there, "0.05" now", or "the header is not a diagnose batch's"); empty when it is.
inline auto difference(std::string_view there, const Settings& settings) -> std::string {
  if (there == header(settings)) return {};
  std::string what = "the header is not a diagnose batch's";
  for (const auto& [k, v] : settings) {
    const std::string line = fmt::format("{}: {}", json::quote(k), json::quote(v));
    if (there.find(line) == std::string_view::npos) {
      const std::string key = json::quote(k) + ": ";
      const std::size_t at = there.find(key);
      const std::size_t end = at == std::string_view::npos ? at : there.find_first_of(",}\n", at + key.size());
      what = fmt::format("setting '{}' is {} there, {} now", k,
                         at == std::string_view::npos ? std::string("(absent)")
                                                      : std::string(there.substr(at + key.size(), end - at - key.size())),
                         json::quote(v));
      break;
    }
  }
  return what;
}

}  // namespace terra::batch
