// The settings header of `terra diagnose --batch DIR` (DIR/batch.json): written first, and read
// back on every later run of the same directory (parsed as JSON) to refuse another batch's
// results, naming the setting that differs; and the format of the batch's result store
// DIR/rows.jsonl (a runtime::ResultStore). Header-only; fuzzed by tests/fuzz/fuzz_diagnose_batch.cpp.
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/hash.hpp"
#include "common/json.hpp"
#include "common/settings.hpp"
#include "terra/runtime/store.hpp"

namespace terra::batch {

using Settings = std::vector<std::pair<std::string, std::string>>;

/// The header's text: {"terra_diagnose_batch": 1, then one "key": "value" line per setting}.
inline auto header(const Settings& settings) -> std::string {
  json::Value j;
  j["terra_diagnose_batch"] = 1;
  for (const auto& [k, v] : settings) json::append(j, k, v);
  return json::dump(j, json::Digits::shortest, json::Separators::lines) + "\n";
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
  Settings found;
  for (const auto& [k, v] : j.items())
    if (k != "terra_diagnose_batch") found.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
  return settings::difference(found, settings, /*quote=*/true);
}

/// The rows of the files done: DIR/rows.jsonl, a runtime::ResultStore of {"name": NAME, "row": ROW}
/// lines (JSON, so that a row holding any byte of a file name stays one line), keyed by NAME. Its
/// header names the settings by the FNV-1a of batch.json's text (batch.json itself, checked
/// first, names the setting that differs).
inline auto rows_format(const Settings& settings) -> runtime::StoreFormat {
  runtime::StoreFormat f;
  f.header = fmt::format("# key: terra diagnose batch rows v1; batch.json fnv1a {:016x}\n", hash::fnv1a(header(settings)));
  f.read = [](const std::string& line, const runtime::StoreLine&, std::string& key) -> std::string {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    const auto name = j.is_object() ? j.find("name") : j.end();
    const auto row = j.is_object() ? j.find("row") : j.end();
    if (j.is_discarded() || !j.is_object() || j.size() != 2 || name == j.end() || !name->is_string() || row == j.end() ||
        !row->is_string() || name->get_ref<const std::string&>().empty())
      return "not a row of a diagnose batch ({\"name\": NAME, \"row\": ROW})";
    key = name->get<std::string>();
    return {};
  };
  return f;
}

/// A line of DIR/rows.jsonl.
inline auto rows_record(const std::string& name, const std::string& row) -> std::string {
  json::Value j;
  j["name"] = name;
  j["row"] = row;
  return json::dump(j, json::Digits::shortest);
}

/// The row of a line that rows_format's reader has accepted.
inline auto row_of(const std::string& record) -> std::string {
  return nlohmann::json::parse(record).at("row").get<std::string>();
}

}  // namespace terra::batch
