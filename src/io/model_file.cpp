// Reading model files with toml++ (MODEL.md §9).
#include "terra/io/model_file.hpp"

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

// Every key a model file may hold, by table. Order is the order of to_toml().
constexpr std::array soil_keys{KeySpec{"name", Kind::string},        KeySpec{"source", Kind::string},
                               KeySpec{"pressure_law", Kind::string}, KeySpec{"n", Kind::number},
                               KeySpec{"k_c", Kind::number},          KeySpec{"k_phi", Kind::number},
                               KeySpec{"k_c_prime", Kind::number},    KeySpec{"k_phi_prime", Kind::number},
                               KeySpec{"cohesion", Kind::number},     KeySpec{"friction_angle_deg", Kind::number},
                               KeySpec{"shear_modulus", Kind::number}, KeySpec{"density", Kind::number}};
constexpr std::array wheel_keys{KeySpec{"name", Kind::string}, KeySpec{"source", Kind::string},
                                KeySpec{"radius", Kind::number}, KeySpec{"width", Kind::number}};
constexpr std::array tread_keys{KeySpec{"lug_height", Kind::number}, KeySpec{"lug_count", Kind::integer},
                                KeySpec{"equivalence_coefficient", Kind::number}};
constexpr std::array contact_keys{KeySpec{"name", Kind::string}, KeySpec{"source", Kind::string},
                                  KeySpec{"a", Kind::number}, KeySpec{"b", Kind::number}, KeySpec{"c", Kind::number}};
// [effects]: one number per entry of terra::effect_names (params.hpp), in its order
constexpr auto effect_keys = [] {
  std::array<KeySpec, effect_count> k{};
  for (std::size_t i = 0; i < effect_count; ++i) k[i] = KeySpec{effect_names[i], Kind::number};
  return k;
}();

struct Value {
  std::variant<double, long long, std::string> v;
  std::string origin;  // "FILE:LINE" or "--set ..."
};

using Flat = std::map<std::string, Value>;

template <std::size_t N>
auto find_key(const std::array<KeySpec, N>& keys, std::string_view k) -> const KeySpec* {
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

template <std::size_t N>
auto key_list(const std::array<KeySpec, N>& keys) -> std::string {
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
  for (const char* k : {"soil.n", "soil.cohesion", "soil.friction_angle_deg", "soil.shear_modulus"}) require(k);
  if (m.soil.pressure_law == PressureLaw::bekker) {
    require("soil.k_c", " for pressure_law = \"bekker\"");
    require("soil.k_phi", " for pressure_law = \"bekker\"");
    for (const char* k : {"soil.k_c_prime", "soil.k_phi_prime"}) {
      if (f.count(k) != 0) {
        raise(errc::bad_input, fmt::format("{}: field '{}' is a Reece parameter but soil.pressure_law = \"bekker\"",
                                           spec.origin_of(k), k));
      }
    }
  } else {
    for (const char* k : {"soil.k_c_prime", "soil.k_phi_prime", "soil.density"}) require(k, " for pressure_law = \"reece\"");
    for (const char* k : {"soil.k_c", "soil.k_phi"}) {
      if (f.count(k) != 0) {
        raise(errc::bad_input, fmt::format("{}: field '{}' is a Bekker parameter but soil.pressure_law = \"reece\"",
                                           spec.origin_of(k), k));
      }
    }
  }
  require("wheel.radius");
  require("wheel.width");
  m.soil.n = number(f, "soil.n", 0.0);
  m.soil.k_c = number(f, "soil.k_c", 0.0);
  m.soil.k_phi = number(f, "soil.k_phi", 0.0);
  m.soil.k_c_prime = number(f, "soil.k_c_prime", 0.0);
  m.soil.k_phi_prime = number(f, "soil.k_phi_prime", 0.0);
  m.soil.cohesion = number(f, "soil.cohesion", 0.0);
  m.soil.friction_angle = number(f, "soil.friction_angle_deg", 0.0) * pi / 180.0;
  m.soil.shear_modulus = number(f, "soil.shear_modulus", 0.0);
  m.soil.density = number(f, "soil.density", 0.0);
  m.wheel.radius = number(f, "wheel.radius", 0.0);
  m.wheel.width = number(f, "wheel.width", 0.0);
  m.contact.a = number(f, "contact.a", 0.5);
  m.contact.b = number(f, "contact.b", 0.0);
  m.contact.c = number(f, "contact.c", 0.0);
  {
    const auto fields = effect_fields(m.effects);
    for (std::size_t k = 0; k < effect_count; ++k)
      *fields[k] = number(f, fmt::format("effects.{}", effect_names[k]), 0.0);
  }
  for (const KeySpec& k : effect_keys) {
    const std::string sd = fmt::format("effects.{}_sd", k.key);
    if (f.count(sd) == 0) continue;
    const double v = number(f, sd, 0.0);
    if (!(std::isfinite(v) && v >= 0.0))
      raise_field(sd, fmt::format("{}", v), "must be a finite number >= 0 (a standard error)", spec.origin_of(sd));
    spec.info.standard_error[fmt::format("effects.{}", k.key)] = v;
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
    m.wheel.lug_height = number(f, "wheel.tread.lug_height", 0.0);
    const bool has_k = f.count("wheel.tread.equivalence_coefficient") != 0;
    const bool has_count = f.count("wheel.tread.lug_count") != 0;
    if (has_k == has_count) {
      raise(errc::bad_input,
            fmt::format("{}: [wheel.tread] needs exactly one of 'equivalence_coefficient' (k) and 'lug_count' "
                        "(k derived from the tread geometry) (model files: {})",
                        spec.origin_of("wheel.tread.lug_height"), file_list));
    }
    if (has_k) {
      m.wheel.equivalence_coefficient = number(f, "wheel.tread.equivalence_coefficient", 0.0);
    } else {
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

auto to_toml(const ModelSpec& spec) -> std::string {
  const Model<double>& m = spec.model;
  const ModelInfo& i = spec.info;
  std::string s;
  auto str = [](const std::string& v) {  // a TOML basic string: control characters escaped, not lost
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
  };
  s += "[soil]\n";
  if (!i.soil_name.empty()) s += fmt::format("name = {}\n", (str(i.soil_name)));
  if (!i.soil_source.empty()) s += fmt::format("source = {}\n", (str(i.soil_source)));
  const bool reece = m.soil.pressure_law == PressureLaw::reece;
  s += fmt::format("pressure_law = \"{}\"\n", reece ? "reece" : "bekker");
  s += fmt::format("n = {}\n", m.soil.n);
  if (reece) {
    s += fmt::format("k_c_prime = {}\nk_phi_prime = {}\n", m.soil.k_c_prime, m.soil.k_phi_prime);
  } else {
    s += fmt::format("k_c = {}\nk_phi = {}\n", m.soil.k_c, m.soil.k_phi);
  }
  s += fmt::format("cohesion = {}\nfriction_angle_deg = {}\nshear_modulus = {}\ndensity = {}\n", m.soil.cohesion,
                   m.soil.friction_angle * 180.0 / pi, m.soil.shear_modulus, m.soil.density);
  s += "\n[wheel]\n";
  if (!i.wheel_name.empty()) s += fmt::format("name = {}\n", (str(i.wheel_name)));
  if (!i.wheel_source.empty()) s += fmt::format("source = {}\n", (str(i.wheel_source)));
  s += fmt::format("radius = {}\nwidth = {}\n", m.wheel.radius, m.wheel.width);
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
  s += fmt::format("a = {}\nb = {}\nc = {}\n", m.contact.a, m.contact.b, m.contact.c);
  s += "\n[effects]\n";
  {
    const auto fields = effect_fields(m.effects);
    for (std::size_t k = 0; k < effect_count; ++k) s += fmt::format("{} = {}\n", effect_names[k], *fields[k]);
  }
  for (const KeySpec& k : effect_keys) {
    const auto it = i.standard_error.find(fmt::format("effects.{}", k.key));
    if (it != i.standard_error.end()) s += fmt::format("{}_sd = {}\n", k.key, it->second);
  }
  return s;
}

}  // namespace terra::io
