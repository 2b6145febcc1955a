// Reading model files with toml++ (MODEL.md §9).
#include "terra/io/model_file.hpp"

#include "common/toml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <variant>

#include "tomlpp.hpp"  // toml++, with its undefined behaviour on some non-ASCII text fixed

#include "terra/bekker/tread.hpp"
#include "terra/core/error.hpp"
#include "terra/validate.hpp"

namespace terra::io {
namespace {

enum class Kind { number, integer, string };

struct KeySpec {
  const char* key;
  Kind kind;
};

// Every key a model file may hold, by table: the names and provenance (strings), the soil's
// pressure law and the tread's lug count, then the fields of terra's tables (core/params.hpp) in
// their order. The order is that of to_toml() and of the "known keys" of a message.
struct Keys {
  std::array<KeySpec, 24> key{};
  std::size_t size = 0;
  constexpr void add(KeySpec k) { key.at(size++) = k; }
  [[nodiscard]] constexpr auto begin() const { return key.begin(); }
  [[nodiscard]] constexpr auto end() const { return key.begin() + static_cast<std::ptrdiff_t>(size); }
};

// The rows of S's table in the TOML table `table`; after the row named `after` (if any), `extra`.
template <class S>
constexpr void add_fields(Keys& k, std::string_view table, std::string_view after = {}, KeySpec extra = {}) {
  for (const auto& f : field_rows<S>) {
    if (f.table() != table) continue;
    k.add(KeySpec{f.name(), Kind::number});
    if (f.name() == after) k.add(extra);
  }
}

constexpr Keys soil_keys = [] {
  Keys k;
  for (const char* s : {"name", "source", "pressure_law"}) k.add(KeySpec{s, Kind::string});
  add_fields<Soil<double>>(k, "soil");
  return k;
}();
constexpr Keys wheel_keys = [] {
  Keys k;
  for (const char* s : {"name", "source"}) k.add(KeySpec{s, Kind::string});
  add_fields<Wheel<double>>(k, "wheel");
  return k;
}();
// lug_count: k derived from the tread (MODEL.md §5), instead of equivalence_coefficient
constexpr Keys tread_keys = [] {
  Keys k;
  add_fields<Wheel<double>>(k, "wheel.tread", "lug_height", KeySpec{"lug_count", Kind::integer});
  return k;
}();
constexpr Keys contact_keys = [] {
  Keys k;
  for (const char* s : {"name", "source", "braked_shear"}) k.add(KeySpec{s, Kind::string});
  add_fields<Contact<double>>(k, "contact");
  return k;
}();
constexpr Keys effect_keys = [] {
  Keys k;
  add_fields<Effects<double>>(k, "effects");
  return k;
}();

struct Value {
  std::variant<double, long long, std::string> v;
  std::string origin;  // "FILE:LINE" or "--set ..."
};

using Flat = std::map<std::string, Value>;

auto find_key(const Keys& keys, std::string_view k) -> const KeySpec* {
  for (const KeySpec& s : keys) {
    if (k == s.key) return &s;
  }
  return nullptr;
}

// The spec of "table.key" (or "effects.<name>_sd": a fitted parameter's standard error, kept for
// the reader of the file and ignored by the model).
auto spec_of(std::string_view full) -> const KeySpec* {
  static constexpr KeySpec sd{"", Kind::number};
  const auto dot = full.rfind('.');
  if (dot == std::string_view::npos) return nullptr;
  const std::string_view table = full.substr(0, dot);
  const std::string_view key = full.substr(dot + 1);
  if (table == "soil") return find_key(soil_keys, key);
  if (table == "wheel") return find_key(wheel_keys, key);
  if (table == "wheel.tread") return find_key(tread_keys, key);
  if (table == "contact") return find_key(contact_keys, key);
  if (table == "effects") {
    if (const KeySpec* s = find_key(effect_keys, key)) return s;
    if (key.size() > 3 && key.substr(key.size() - 3) == "_sd" && find_key(effect_keys, key.substr(0, key.size() - 3)))
      return &sd;
  }
  return nullptr;
}

auto key_list(const Keys& keys) -> std::string {
  std::string s;
  for (const KeySpec& k : keys) {
    if (!s.empty()) s += ", ";
    s += k.key;
  }
  return s;
}

auto known_keys_of(std::string_view table) -> std::string {
  if (table == "soil") return key_list(soil_keys);
  if (table == "wheel") return key_list(wheel_keys) + ", [wheel.tread]";
  if (table == "wheel.tread") return key_list(tread_keys);
  if (table == "contact") return key_list(contact_keys);
  if (table == "effects") return key_list(effect_keys);
  return "[soil], [wheel], [contact], [effects]";
}

auto where(std::string_view file, const toml::source_region& s) -> std::string {
  return fmt::format("{}:{}", file, s.begin.line);
}

void put(Flat& flat, const std::string& full, const toml::node& node, const std::string& origin) {
  const KeySpec* spec = spec_of(full);
  if (spec == nullptr) {
    const auto dot = full.rfind('.');
    raise(errc::bad_input, fmt::format("{}: unknown key '{}' (known keys in [{}]: {})", origin, full,
                                       full.substr(0, dot), known_keys_of(full.substr(0, dot))));
  }
  Value val;
  val.origin = origin;
  switch (spec->kind) {
    case Kind::number:
      if (const auto d = node.value_exact<double>()) {
        val.v = *d;
      } else if (const auto i = node.value_exact<int64_t>()) {
        val.v = static_cast<double>(*i);
      } else {
        raise(errc::bad_input, fmt::format("{}: field '{}' must be a number", origin, full));
      }
      break;
    case Kind::integer:
      if (const auto i = node.value_exact<int64_t>()) {
        val.v = static_cast<long long>(*i);
      } else {
        raise(errc::bad_input, fmt::format("{}: field '{}' must be an integer", origin, full));
      }
      break;
    case Kind::string:
      if (const auto s = node.value_exact<std::string>()) {
        val.v = *s;
      } else {
        raise(errc::bad_input, fmt::format("{}: field '{}' must be a string", origin, full));
      }
      break;
  }
  flat[full] = std::move(val);
}

void flatten(Flat& flat, const toml::table& root, std::string_view file) {
  for (auto&& [k, node] : root) {
    const std::string top(k.str());
    const std::string at = where(file, node.source());
    if (top != "soil" && top != "wheel" && top != "contact" && top != "effects") {
      raise(errc::bad_input, fmt::format("{}: unknown key '{}' (a model file holds the tables [soil], [wheel], "
                                         "[contact] and [effects])",
                                         at, top));
    }
    const toml::table* t = node.as_table();
    if (t == nullptr) raise(errc::bad_input, fmt::format("{}: '{}' must be a table", at, top));
    for (auto&& [k2, n2] : *t) {
      const std::string key = top + "." + std::string(k2.str());
      if (key == "wheel.tread") {
        const toml::table* tt = n2.as_table();
        if (tt == nullptr) raise(errc::bad_input, fmt::format("{}: 'wheel.tread' must be a table", where(file, n2.source())));
        for (auto&& [k3, n3] : *tt) {
          put(flat, key + "." + std::string(k3.str()), n3, where(file, n3.source()));
        }
        continue;
      }
      put(flat, key, n2, where(file, n2.source()));
    }
  }
}

void parse_into(Flat& flat, std::string_view text, std::string_view name) {
  try {
    const toml::table root = toml::parse(text, name);
    flatten(flat, root, name);
  } catch (const toml::parse_error& e) {
    raise(errc::bad_input, fmt::format("{}:{}:{}: TOML syntax error: {}", name, e.source().begin.line,
                                       e.source().begin.column, e.description()));
  }
}

void apply_override(Flat& flat, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string origin = "--set " + assignment;
  if (eq == std::string::npos || eq == 0) {
    raise(errc::bad_input, fmt::format("{}: expected TABLE.KEY=VALUE, for example --set soil.n=0.8", origin));
  }
  std::string key = assignment.substr(0, eq);
  key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
  const std::string rhs = assignment.substr(eq + 1);
  toml::table t;
  try {
    t = toml::parse("v = " + rhs);
  } catch (const toml::parse_error&) {
    t = toml::table{{"v", rhs}};  // a bare word: take it as a string
  }
  put(flat, key, *t.get("v"), origin);
}

auto number(const Flat& f, const std::string& key, double fallback) -> double {
  const auto it = f.find(key);
  return it == f.end() ? fallback : std::get<double>(it->second.v);
}
auto text(const Flat& f, const std::string& key, const std::string& fallback = {}) -> std::string {
  const auto it = f.find(key);
  return it == f.end() ? fallback : std::get<std::string>(it->second.v);
}

// require(key, why) for each row of S's table that `need` makes required, in the table's order.
template <class S, class Require>
void require_fields(Require& require, Need need, const char* why) {
  for (const auto& fld : field_rows<S>)
    if (fld.need == need) require(fld.key, why);
}

// Each field of S's table that the file gives; the others keep the struct's defaults.
template <class S>
void read_fields(const Flat& f, S& s) {
  for (const auto& fld : field_rows<S>) {
    if (const auto it = f.find(fld.key); it != f.end()) s.*fld.member = fld.from_file(std::get<double>(it->second.v));
  }
}

// "name = value" for each row of S's table in the TOML table `table` (and read by the soil's law).
template <class S>
void write_fields(std::string& out, const S& s, std::string_view table, Law law = Law::any,
                  const std::map<std::string, std::string>* comments = nullptr, bool toml_floats = false) {
  for (const auto& fld : field_rows<S>) {
    if (fld.table() != table || (fld.law != Law::any && fld.law != law)) continue;
    // a TOML float: "0.0", not the integer "0" (the shortest text that reads back exactly otherwise)
    const double x = fld.to_file(s.*fld.member);
    const std::string value = toml_floats ? toml_text::toml_float(x) : fmt::format("{}", x);
    const std::string kv = fmt::format("{} = {}", fld.name(), value);
    const auto c = comments != nullptr ? comments->find(fld.key) : std::map<std::string, std::string>::const_iterator{};
    if (comments != nullptr && c != comments->end()) {
      out += fmt::format("{:<30} # {}\n", kv, c->second);  // the layout of models/soils/*.toml
    } else {
      out += kv + "\n";
    }
  }
}

auto build(const Flat& f, const std::vector<std::string>& files) -> ModelSpec {
  ModelSpec spec;
  for (const auto& [k, v] : f) spec.info.origin[k] = v.origin;
  spec.info.files = files;
  std::string file_list;
  for (const auto& s : files) file_list += (file_list.empty() ? "" : ", ") + s;
  if (file_list.empty()) file_list = "<none>";
  auto require = [&](const std::string& key, const char* why = "") {
    if (f.find(key) == f.end()) {
      raise(errc::bad_input,
            fmt::format("missing required key '{}'{} (model files: {})", key, why, file_list));
    }
  };
  Model<double>& m = spec.model;
  const std::string law = text(f, "soil.pressure_law", "bekker");
  if (law != "bekker" && law != "reece") {
    raise(errc::bad_input, fmt::format("{}: field 'soil.pressure_law' = \"{}\": must be \"bekker\" or \"reece\"",
                                       spec.origin_of("soil.pressure_law"), law));
  }
  m.soil.pressure_law = law == "reece" ? PressureLaw::reece : PressureLaw::bekker;
  const bool bekker = m.soil.pressure_law == PressureLaw::bekker;
  require_fields<Soil<double>>(require, Need::always, "");
  require_fields<Soil<double>>(require, bekker ? Need::bekker : Need::reece,
                               bekker ? " for pressure_law = \"bekker\"" : " for pressure_law = \"reece\"");
  for (const auto& fld : field_rows<Soil<double>>) {  // the other law's moduli
    if (fld.law == (bekker ? Law::reece : Law::bekker) && f.count(fld.key) != 0) {
      raise(errc::bad_input, fmt::format("{}: field '{}' is a {} parameter but soil.pressure_law = \"{}\"",
                                         spec.origin_of(fld.key), fld.key, bekker ? "Reece" : "Bekker", law));
    }
  }
  require_fields<Wheel<double>>(require, Need::always, "");
  require_fields<Contact<double>>(require, Need::always, "");
  require_fields<Effects<double>>(require, Need::always, "");
  read_fields(f, m.soil);
  read_fields(f, m.wheel);  // the tread's lug_height and k too; checked below
  read_fields(f, m.contact);
  const std::string braked = text(f, "contact.braked_shear", "janosi");
  if (braked != "janosi" && braked != "wong") {
    raise(errc::bad_input, fmt::format("{}: field 'contact.braked_shear' = \"{}\": must be \"janosi\" (the shear timed by "
                                       "the rim's turn) or \"wong\" (Wong's braked wheel, timed by the travel)",
                                       spec.origin_of("contact.braked_shear"), braked));
  }
  m.contact.braked_shear = braked == "wong" ? BrakedShear::wong : BrakedShear::janosi;
  read_fields(f, m.effects);
  for (const auto& fld : field_rows<Effects<double>>) {
    const std::string sd = fmt::format("{}_sd", fld.key);
    if (f.count(sd) == 0) continue;
    const double v = number(f, sd, 0.0);
    if (!(std::isfinite(v) && v >= 0.0))
      raise_field(sd, fmt::format("{}", v), "must be a finite number >= 0 (a standard error)", spec.origin_of(sd));
    spec.info.standard_error[fld.key] = v;
  }
  spec.info.soil_name = text(f, "soil.name");
  spec.info.soil_source = text(f, "soil.source");
  spec.info.wheel_name = text(f, "wheel.name");
  spec.info.wheel_source = text(f, "wheel.source");
  spec.info.contact_name = text(f, "contact.name");
  spec.info.contact_source = text(f, "contact.source");

  // Tread: k given, or derived from the lug count (MODEL.md §5).
  const bool has_tread = f.count("wheel.tread.lug_height") + f.count("wheel.tread.lug_count") +
                             f.count("wheel.tread.equivalence_coefficient") != 0;
  if (has_tread) {
    require("wheel.tread.lug_height", " in [wheel.tread]");
    const bool has_k = f.count("wheel.tread.equivalence_coefficient") != 0;
    const bool has_count = f.count("wheel.tread.lug_count") != 0;
    if (has_k == has_count) {
      raise(errc::bad_input,
            fmt::format("{}: [wheel.tread] needs exactly one of 'equivalence_coefficient' (k) and 'lug_count' "
                        "(k derived from the tread geometry) (model files: {})",
                        spec.origin_of("wheel.tread.lug_height"), file_list));
    }
    if (!has_k) {
      const long long count = std::get<long long>(f.at("wheel.tread.lug_count").v);
      if (count < 2 || count > 10000) {
        raise(errc::bad_input, fmt::format("{}: field 'wheel.tread.lug_count' = {}: must satisfy 2 <= lug_count <= 10000",
                                           spec.origin_of("wheel.tread.lug_count"), count));
      }
      spec.info.lug_count = static_cast<int>(count);
      spec.info.equivalence_derived = true;
      if (m.wheel.lug_height > 0.0 && m.wheel.radius > 0.0) {
        m.wheel.equivalence_coefficient = bekker::equivalence_coefficient(
            m.wheel.radius, m.wheel.lug_height, spec.info.lug_count, m.soil.friction_angle);
      }
    }
  }
  if (const auto v = check_model(m)) {
    raise(errc::bad_input, describe(*v, spec.origin_of(v->field)));
  }
  return spec;
}

}  // namespace

auto ModelSpec::origin_of(std::string_view field) const -> std::string {
  if (const auto it = info.origin.find(std::string(field)); it != info.origin.end()) return it->second;
  // A compound field ("contact.a + (contact.b + ...) * slip"): the first key named in it that was set.
  std::string best;
  std::size_t best_pos = std::string_view::npos;
  for (const auto& [k, o] : info.origin) {
    const auto pos = field.find(k);
    if (pos != std::string_view::npos && pos < best_pos) {
      best_pos = pos;
      best = o;
    }
  }
  if (!best.empty()) return best;
  std::string all;
  for (const auto& s : info.files) all += (all.empty() ? "" : ", ") + s;
  return all;
}

void ModelSpec::check_operating_point(double load, double slip) const {
  check_operating_point(load, Slip::from_terra(slip));
}

void ModelSpec::check_operating_point(double load, const Slip& slip) const {
  if (const auto v = terra::check_operating_point(model, load, slip)) {
    const std::string_view f = v->field;
    const bool from_model = f.find('.') != std::string_view::npos;
    raise(errc::bad_input, describe(*v, from_model ? origin_of(f) : std::string_view{}));
  }
}

auto load_model(const std::vector<std::string>& files, const std::vector<std::string>& overrides) -> ModelSpec {
  Flat flat;
  for (const std::string& path : files) {
    // Read the file here (so an unreadable file is an io error with the system's reason), then
    // parse it like any other text.
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (in) text << in.rdbuf();
    if (!in) raise(errc::io, fmt::format("{}: cannot read model file: {}", path, std::strerror(errno)));
    parse_into(flat, text.str(), path);
  }
  for (const std::string& o : overrides) apply_override(flat, o);
  return build(flat, files);
}

auto parse_model(std::string_view toml_text, std::string_view source_name) -> ModelSpec {
  Flat flat;
  parse_into(flat, toml_text, source_name);
  return build(flat, {std::string(source_name)});
}

namespace {

// A TOML basic string: control characters escaped, not lost.
auto toml_string(const std::string& v) -> std::string {
  std::string q = "\"";
  for (const char ch : v) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      q += '\\';
      q += ch;
    } else if (u < 0x20 || u == 0x7f) {
      q += fmt::format("\\u{:04X}", u);
    } else {
      q += ch;
    }
  }
  return q + "\"";
}

// The [soil] table; comments and TOML floats for soil files (soil_toml), neither in to_toml.
auto soil_table(const Soil<double>& soil, const ModelInfo& i, const std::map<std::string, std::string>* comments,
                bool toml_floats) -> std::string {
  auto str = toml_string;
  std::string s = "[soil]\n";
  if (!i.soil_name.empty()) s += fmt::format("name = {}\n", (str(i.soil_name)));
  if (!i.soil_source.empty()) s += fmt::format("source = {}\n", (str(i.soil_source)));
  const bool reece = soil.pressure_law == PressureLaw::reece;
  s += fmt::format("pressure_law = \"{}\"\n", reece ? "reece" : "bekker");
  write_fields(s, soil, "soil", reece ? Law::reece : Law::bekker, comments, toml_floats);
  return s;
}

}  // namespace

auto soil_toml(const Soil<double>& soil, const ModelInfo& info, const std::map<std::string, std::string>& comments)
    -> std::string {
  return soil_table(soil, info, &comments, true);
}

auto to_toml(const ModelSpec& spec) -> std::string {
  const Model<double>& m = spec.model;
  const ModelInfo& i = spec.info;
  auto str = toml_string;
  std::string s = soil_table(m.soil, i, nullptr, false);
  s += "\n[wheel]\n";
  if (!i.wheel_name.empty()) s += fmt::format("name = {}\n", (str(i.wheel_name)));
  if (!i.wheel_source.empty()) s += fmt::format("source = {}\n", (str(i.wheel_source)));
  write_fields(s, m.wheel, "wheel");
  if (m.wheel.lug_height > 0.0) {
    s += fmt::format("\n[wheel.tread]\nlug_height = {}\n", m.wheel.lug_height);
    if (i.equivalence_derived) {
      s += fmt::format("lug_count = {}   # k = {} derived\n", i.lug_count, m.wheel.equivalence_coefficient);
    } else {
      s += fmt::format("equivalence_coefficient = {}\n", m.wheel.equivalence_coefficient);
    }
  }
  s += "\n[contact]\n";
  if (!i.contact_name.empty()) s += fmt::format("name = {}\n", (str(i.contact_name)));
  write_fields(s, m.contact, "contact");
  s += fmt::format("braked_shear = \"{}\"\n", to_string(m.contact.braked_shear));
  s += "\n[effects]\n";
  write_fields(s, m.effects, "effects");
  for (const auto& fld : field_rows<Effects<double>>) {
    const auto it = i.standard_error.find(fld.key);
    if (it != i.standard_error.end()) s += fmt::format("{}_sd = {}\n", fld.name(), it->second);
  }
  return s;
}

}  // namespace terra::io
