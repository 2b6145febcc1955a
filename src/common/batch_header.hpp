// The settings header of `terra diagnose --batch DIR` (DIR/batch.json): written first, and read
// back on every later run of the same directory (parsed as JSON) to refuse another batch's
// results, naming the setting that differs. Header-only; fuzzed by tests/fuzz/fuzz_diagnose_batch.cpp.
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>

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
/// "0.01" there, "0.05" now", or "the header is not a diagnose batch's"); empty when it holds the
/// same settings (read as JSON: the layout of the text does not matter).
inline auto difference(std::string_view there, const Settings& settings) -> std::string {
  const nlohmann::json j = nlohmann::json::parse(there.begin(), there.end(), nullptr, /*allow_exceptions=*/false);
  const std::string not_header = "the header is not a diagnose batch's";
  if (j.is_discarded() || !j.is_object()) return not_header;
  const auto tag = j.find("terra_diagnose_batch");
  if (tag == j.end() || !tag->is_number_integer() || tag->get<long long>() != 1) return not_header;
  for (const auto& [k, v] : settings) {
    const auto at = j.find(k);
    if (at == j.end()) return fmt::format("setting '{}' is (absent) there, {} now", k, json::quote(v));
    if (!at->is_string() || at->get_ref<const std::string&>() != v)
      return fmt::format("setting '{}' is {} there, {} now", k,
                         at->is_string() ? json::quote(at->get_ref<const std::string&>()) : at->dump(), json::quote(v));
  }
  if (j.size() != settings.size() + 1) return not_header;  // a setting this version does not know
  return {};
}

}  // namespace terra::batch
