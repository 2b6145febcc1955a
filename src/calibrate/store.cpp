// The run store: JSON lines in a runtime::ResultStore (the header written atomically, records appended
// by one write + fsync).
#include "terra/calibrate/store.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "common/json.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/store.hpp"

namespace terra::calibrate {
namespace {


// A minimal JSON reader for the store's own lines: objects, arrays, strings, numbers (kept as their
// text, so integers and doubles are converted exactly by the caller), true/false/null.
struct Json {
  struct Member;  // (key, value); a struct of its own, so that Json is complete where it is used (clang)
  enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
  std::string text;  // number text or string value
  std::vector<Json> items;
  std::vector<Member> members;

  [[nodiscard]] auto get(const std::string& key) const -> const Json*;
};
struct Json::Member {
  std::string first;
  Json second;
};
auto Json::get(const std::string& key) const -> const Json* {
  for (const auto& m : members)
    if (m.first == key) return &m.second;
  return nullptr;
}

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}
  auto parse(Json& out) -> bool {
    if (!value(out)) return false;
    ws();
    return p_ == s_.size();
  }

 private:
  static constexpr int max_depth = 32;  // a store nests two levels; a deeper text is not one (and no stack overflow)
  const std::string& s_;
  std::size_t p_ = 0;
  int depth_ = 0;

  void ws() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t' || s_[p_] == '\r')) ++p_;
  }
  auto lit(const char* w) -> bool {
    const std::size_t n = std::strlen(w);
    if (s_.compare(p_, n, w) != 0) return false;
    p_ += n;
    return true;
  }
  auto string(std::string& out) -> bool {
    if (p_ >= s_.size() || s_[p_] != '"') return false;
    ++p_;
    while (p_ < s_.size() && s_[p_] != '"') {
      char c = s_[p_++];
      if (c == '\\') {
        if (p_ >= s_.size()) return false;
        const char e = s_[p_++];
        if (e == 'u') {  // only the \u00XX control characters the writer emits
          if (p_ + 4 > s_.size()) return false;
          unsigned v = 0;
          const auto r = std::from_chars(s_.data() + p_, s_.data() + p_ + 4, v, 16);
          if (r.ptr != s_.data() + p_ + 4 || v > 0x7f) return false;
          p_ += 4;
          c = static_cast<char>(v);
        } else if (e == 'n') {
          c = '\n';
        } else if (e == 't') {
          c = '\t';
        } else {
          c = e;
        }
      }
      out += c;
    }
    if (p_ >= s_.size()) return false;
    ++p_;
    return true;
  }
  auto value(Json& v) -> bool {
    if (depth_ >= max_depth) return false;
    ++depth_;
    const bool ok = scalar_or_container(v);
    --depth_;
    return ok;
  }
  auto scalar_or_container(Json& v) -> bool {
    ws();
    if (p_ >= s_.size()) return false;
    const char c = s_[p_];
    if (c == '{') {
      v.kind = Json::Kind::object;
      ++p_;
      ws();
      if (p_ < s_.size() && s_[p_] == '}') return ++p_, true;
      for (;;) {
        ws();
        std::string key;
        if (!string(key)) return false;
        ws();
        if (p_ >= s_.size() || s_[p_] != ':') return false;
        ++p_;
        Json m;
        if (!value(m)) return false;
        v.members.push_back({std::move(key), std::move(m)});
        ws();
        if (p_ < s_.size() && s_[p_] == ',') { ++p_; continue; }
        if (p_ < s_.size() && s_[p_] == '}') return ++p_, true;
        return false;
      }
    }
    if (c == '[') {
      v.kind = Json::Kind::array;
      ++p_;
      ws();
      if (p_ < s_.size() && s_[p_] == ']') return ++p_, true;
      for (;;) {
        Json m;
        if (!value(m)) return false;
        v.items.push_back(std::move(m));
        ws();
        if (p_ < s_.size() && s_[p_] == ',') { ++p_; continue; }
        if (p_ < s_.size() && s_[p_] == ']') return ++p_, true;
        return false;
      }
    }
    if (c == '"') {
      v.kind = Json::Kind::string;
      return string(v.text);
    }
    if (lit("true")) { v.kind = Json::Kind::boolean; v.text = "true"; return true; }
    if (lit("false")) { v.kind = Json::Kind::boolean; v.text = "false"; return true; }
    if (lit("null")) { v.kind = Json::Kind::null; return true; }
    const std::size_t b = p_;
    while (p_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[p_])) || s_[p_] == '-' || s_[p_] == '+' ||
                              s_[p_] == '.' || s_[p_] == 'e' || s_[p_] == 'E'))
      ++p_;
    if (p_ == b) return false;
    v.kind = Json::Kind::number;
    v.text = s_.substr(b, p_ - b);
    return true;
  }
};

auto to_double(const Json* j, double& v) -> bool {
  if (j == nullptr || j->kind != Json::Kind::number) return false;
  const auto r = std::from_chars(j->text.data(), j->text.data() + j->text.size(), v);
  return r.ec == std::errc() && r.ptr == j->text.data() + j->text.size() && std::isfinite(v);
}
template <class U>
auto to_unsigned(const Json* j, U& v) -> bool {
  if (j == nullptr || j->kind != Json::Kind::number) return false;
  const auto r = std::from_chars(j->text.data(), j->text.data() + j->text.size(), v);
  return r.ec == std::errc() && r.ptr == j->text.data() + j->text.size();
}

auto parse_record(const std::string& line, RunRecord& r) -> bool {
  Json j;
  if (!Parser(line).parse(j) || j.kind != Json::Kind::object) return false;
  const Json* phase = j.get("phase");
  const Json* factors = j.get("factors");
  if (phase == nullptr || phase->kind != Json::Kind::string || factors == nullptr ||
      factors->kind != Json::Kind::array)
    return false;
  r.key.phase = phase->text;
  if (!to_unsigned(j.get("index"), r.key.index) || !to_unsigned(j.get("replicate"), r.key.replicate) ||
      !to_unsigned(j.get("seed"), r.key.seed) || !to_double(j.get("value"), r.value))
    return false;
  r.key.factors.clear();
  for (const Json& f : factors->items) {
    double v = 0.0;
    if (!to_double(&f, v)) return false;
    r.key.factors.push_back(v);
  }
  if (!to_double(j.get("wall_s"), r.wall_seconds)) r.wall_seconds = 0.0;
  return true;
}

auto parse_header(const std::string& line, StoreSettings& settings) -> bool {
  Json j;
  if (!Parser(line).parse(j) || j.kind != Json::Kind::object) return false;
  const Json* version = j.get("terra_calibrate_store");
  const Json* s = j.get("settings");
  if (version == nullptr || version->text != "1" || s == nullptr || s->kind != Json::Kind::object) return false;
  for (const auto& m : s->members) {
    if (m.second.kind != Json::Kind::string) return false;
    settings.emplace_back(m.first, m.second.text);
  }
  return true;
}

auto describe(const StoreSettings& s, const std::string& key) -> std::string {
  for (const auto& kv : s)
    if (kv.first == key) return kv.second;
  return "(absent)";
}

// The first line of a store: its header, with the settings the caller expects (any when null).
void check_header(const std::string& line, const std::string& path, const StoreSettings* expected,
                  StoreSettings& found) {
  if (!parse_header(line, found))
    raise_field("--work", path,
                "is not a terra calibration run store (first line is not its header); use --restart to "
                "start it afresh or choose another --work directory");
  if (expected == nullptr || found == *expected) return;
  const StoreSettings& settings = *expected;
  std::string key;
  for (const auto& kv : settings)
    if (describe(found, kv.first) != kv.second) { key = kv.first; break; }
  if (key.empty())
    for (const auto& kv : found)
      if (describe(settings, kv.first) != kv.second) { key = kv.first; break; }
  if (key.empty())  // the same values, but in another order or with a key repeated
    raise_field("--work", path,
                "holds runs of another calibration (the same settings in another order, or a setting repeated); "
                "rerun with the same settings to resume, or --restart to discard those runs");
  raise_field("--work", path,
              fmt::format("holds runs of another calibration (setting '{}' is {} there, {} now); "
                          "rerun with the same settings to resume, or --restart to discard those runs",
                          key, describe(found, key), describe(settings, key)));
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
    raise_field("--work", path().empty() ? "(memory)" : path(),
                fmt::format("has run {} #{} (replicate {}) at other factor values or another seed than this "
                            "calibration needs: it belongs to another calibration; use --restart",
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
