// The run store: JSON lines in a runtime::ResultStore (the header written atomically, records appended
// by one write + fsync).
#include "terra/calibrate/store.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "common/json.hpp"
#include "common/settings.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/store.hpp"

namespace terra::calibrate {
namespace {


// The store's lines are read by nlohmann-json (the writer's library): a line that is not JSON, or
// not the object a record or the header is, is not one of the store's.
auto parse_object(const std::string& line) -> json::Value {
  json::Value j = json::Value::parse(line, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : json::Value();
}

auto to_double(const json::Value& j, const char* key, double& v) -> bool {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return false;
  v = it->get<double>();
  return std::isfinite(v);
}
template <class U>
auto to_unsigned(const json::Value& j, const char* key, U& v) -> bool {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_unsigned()) return false;
  const auto u = it->get<std::uint64_t>();
  if (u > std::numeric_limits<U>::max()) return false;
  v = static_cast<U>(u);
  return true;
}

auto parse_record(const std::string& line, RunRecord& r) -> bool {
  const json::Value j = parse_object(line);
  if (!j.is_object()) return false;
  const auto phase = j.find("phase");
  const auto factors = j.find("factors");
  if (phase == j.end() || !phase->is_string() || factors == j.end() || !factors->is_array()) return false;
  r.key.phase = phase->get<std::string>();
  if (!to_unsigned(j, "index", r.key.index) || !to_unsigned(j, "replicate", r.key.replicate) ||
      !to_unsigned(j, "seed", r.key.seed) || !to_double(j, "value", r.value))
    return false;
  r.key.factors.clear();
  for (const json::Value& f : *factors) {
    if (!f.is_number() || !std::isfinite(f.get<double>())) return false;
    r.key.factors.push_back(f.get<double>());
  }
  if (!to_double(j, "wall_s", r.wall_seconds)) r.wall_seconds = 0.0;
  return true;
}

auto parse_header(const std::string& line, StoreSettings& settings) -> bool {
  const json::Value j = parse_object(line);
  if (!j.is_object()) return false;
  const auto version = j.find("terra_calibrate_store");
  const auto s = j.find("settings");
  if (version == j.end() || !version->is_number_unsigned() || version->get<std::uint64_t>() != 1 || s == j.end() ||
      !s->is_object())
    return false;
  for (const auto& [key, value] : s->items()) {
    if (!value.is_string()) return false;
    settings.emplace_back(key, value.get<std::string>());
  }
  return true;
}

// The first line of a store: its header, with the settings the caller expects (any when null).
void check_header(const std::string& line, const std::string& path, const StoreSettings* expected,
                  StoreSettings& found) {
  if (!parse_header(line, found))
    raise_field("work", path,
                "is not a terra calibration run store (first line is not its header); restart the store to "
                "start it afresh, or choose another work directory");
  if (expected == nullptr || found == *expected) return;
  const std::string what = settings::difference(found, *expected, /*quote=*/false);
  if (what.empty())  // the same values, but in another order or with a key repeated
    raise_field("work", path,
                "holds runs of another calibration (the same settings in another order, or a setting repeated); "
                "rerun with the same settings to resume, or restart the store to discard those runs");
  raise_field("work", path,
              fmt::format("holds runs of another calibration ({}); rerun with the same settings to resume, or restart the "
                          "store to discard those runs",
                          what));
}

}  // namespace

auto store_header_line(const StoreSettings& settings) -> std::string {
  json::Value values = json::Value::object();
  for (const auto& [key, value] : settings) json::append(values, key, value);  // a repeated key kept
  json::Value j;
  j["terra_calibrate_store"] = 1;
  j["settings"] = std::move(values);
  return json::dump(j, json::Digits::shortest, json::Separators::compact);
}

auto store_record_line(const RunRecord& r) -> std::string {
  json::Value j;
  j["phase"] = r.key.phase;
  j["index"] = r.key.index;
  j["replicate"] = r.key.replicate;
  j["seed"] = r.key.seed;
  j["factors"] = r.key.factors;
  j["value"] = r.value;
  j["wall_s"] = json::number(r.wall_seconds, json::Digits::fixed3);
  return json::dump(j, json::Digits::shortest, json::Separators::compact);
}

namespace {

// The store's lines as a runtime::ResultStore reads them: the header (any settings when `expected`
// is empty), records keyed by (phase, index, replicate), empty lines skipped.
auto run_format(std::optional<StoreSettings> expected) -> runtime::StoreFormat {
  runtime::StoreFormat f;
  f.header = expected ? store_header_line(*expected) + "\n" : std::string("\n");  // one line
  f.check_header = [expected = std::move(expected)](const std::string& found, const std::string& path) {
    StoreSettings settings;
    check_header(found.substr(0, found.find('\n')), path, expected ? &*expected : nullptr, settings);
  };
  f.read = [](const std::string& line, const runtime::StoreLine&, std::string& key) -> std::string {
    RunRecord r;
    if (!parse_record(line, r)) return "not a run record of a terra calibration store: " + line.substr(0, 120);
    key = fmt::format("{} {} {}", r.key.phase, r.key.index, r.key.replicate);
    return {};
  };
  f.skip_empty_lines = true;
  return f;
}

auto record_of(const std::string& line) -> RunRecord {
  RunRecord r;
  parse_record(line, r);  // read by the store already
  return r;
}

}  // namespace

auto parse_store(const std::string& text, const std::string& path, const StoreSettings* expected) -> StoreContents {
  const runtime::StoreFormat f = run_format(expected ? std::optional<StoreSettings>(*expected) : std::nullopt);
  const runtime::StoreText t = runtime::parse_store_text(text, path, f);
  StoreContents c;
  if (text.empty()) return c;
  parse_header(t.header.substr(0, t.header.size() - 1), c.settings);
  for (const std::string& l : t.lines) c.records.push_back(record_of(l));
  c.kept = t.kept();
  c.dropped_tail = t.rewrite;
  return c;
}

RunStore::RunStore(std::string path, StoreSettings settings, bool restart)
    : store_(std::make_unique<runtime::ResultStore>(std::move(path), run_format(std::move(settings)), restart)) {
  for (const std::string& l : store_->lines()) {
    RunRecord r = record_of(l);
    const Id id{r.key.phase, r.key.index, r.key.replicate};
    if (index_.count(id) == 0) {
      index_[id] = records_.size();
      records_.push_back(std::move(r));
    }
  }
  resumed_ = records_.size();
}

RunStore::RunStore() = default;
RunStore::~RunStore() = default;

auto RunStore::path() const -> const std::string& {
  static const std::string none;
  return store_ ? store_->path() : none;
}

auto RunStore::find(const RunKey& key) const -> std::optional<double> {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(Id{key.phase, key.index, key.replicate});
  if (it == index_.end()) return std::nullopt;
  const RunRecord& r = records_[it->second];
  if (r.key.factors != key.factors || r.key.seed != key.seed)
    raise_field("work", path().empty() ? "(memory)" : path(),
                fmt::format("has run {} #{} (replicate {}) at other factor values or another seed than this "
                            "calibration needs: it belongs to another calibration; restart the store",
                            key.phase, key.index + 1, key.replicate));
  return r.value;
}

void RunStore::append(const RunRecord& record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (store_) store_->append(store_record_line(record));
  const Id id{record.key.phase, record.key.index, record.key.replicate};
  if (index_.count(id) == 0) {
    index_[id] = records_.size();
    records_.push_back(record);
  }
}

auto RunStore::size() const -> std::size_t {
  const std::lock_guard<std::mutex> lock(mutex_);
  return records_.size();
}

auto RunStore::records() const -> std::vector<RunRecord> {
  const std::lock_guard<std::mutex> lock(mutex_);
  return records_;
}

}  // namespace terra::calibrate
