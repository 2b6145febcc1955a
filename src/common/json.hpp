// JSON text for the CLI's and the libraries' reports. The values are built as
// nlohmann::ordered_json (the keys stay in the order they were set) and printed by dump() in the
// style of the outputs: one line, {"a": 1, "b": [1, 2]} (or {"a":1,"b":[1,2]}, as the writer
// says), doubles at the writer's stated precision and a non-finite one as null, integers whole,
// strings quoted by quote() (RFC 8259 §7: '"' and '\' escaped, control characters as \u00XX).
// Header-only, internal (fmt and nlohmann-json, Debian's nlohmann-json3-dev).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace terra::json {

using Value = nlohmann::ordered_json;

/// s as a JSON string literal, quotes included.
inline auto quote(std::string_view s) -> std::string {
  std::string o;
  o.reserve(s.size() + 2);
  o += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += buf;
    } else {
      o += c;
    }
  }
  o += '"';
  return o;
}

/// How dump() prints a double (an integer is always printed whole).
enum class Digits {
  shortest,  ///< the shortest text that reads back to the same double (fmt "{}")
  g8,        ///< 8 significant digits (fmt "{:.8g}")
  g10,       ///< 10 significant digits (fmt "{:.10g}")
  g12,       ///< 12 significant digits (fmt "{:.12g}")
  fixed3,    ///< 3 decimals (fmt "{:.3f}")
};

/// The separators between items and after keys.
enum class Separators {
  spaced,   ///< ", " and ": "
  compact,  ///< "," and ":"
  lines,    ///< ",\n " between an object's items (one a line after the first), ": " after keys
};

/// v as a JSON value, null where it is empty.
inline auto optional(const std::optional<double>& v) -> Value { return v ? Value(*v) : Value(nullptr); }

/// key: v added at the end of the object j (made one where it is null), also where j has key
/// already: a writer of the pairs it is given, a repeated key written again as it comes.
inline void append(Value& j, std::string key, Value v) {
  if (j.is_null()) j = Value::object();
  Value::object_t& m = j.get_ref<Value::object_t&>();
  m.Container::emplace_back(std::move(key), std::move(v));
}

namespace detail {

// A number printed ahead of dump() at its own precision: its text as a binary value of this
// subtype (JSON text has no binary values, so nothing else is one).
inline constexpr std::uint64_t number_text = 0x6e;

inline void number(std::string& o, double v, Digits d) {
  if (!std::isfinite(v)) {
    o += "null";
    return;
  }
  auto out = std::back_inserter(o);
  switch (d) {
    case Digits::shortest: fmt::format_to(out, "{}", v); return;
    case Digits::g8: fmt::format_to(out, "{:.8g}", v); return;
    case Digits::g10: fmt::format_to(out, "{:.10g}", v); return;
    case Digits::g12: fmt::format_to(out, "{:.12g}", v); return;
    case Digits::fixed3: fmt::format_to(out, "{:.3f}", v); return;
  }
}

}  // namespace detail

/// v printed as d says whatever the precision dump() is given: a number of an object whose other
/// numbers have another precision.
inline auto number(double v, Digits d) -> Value {
  std::string text;
  detail::number(text, v, d);
  return Value::binary(std::vector<std::uint8_t>(text.begin(), text.end()), detail::number_text);
}

namespace detail {

inline void dump(std::string& o, const Value& j, Digits d, Separators s) {
  const char* comma = s == Separators::compact ? "," : ", ";
  switch (j.type()) {
    case Value::value_t::object: {
      o += '{';
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) o += s == Separators::lines ? ",\n " : comma;
        first = false;
        o += quote(it.key());
        o += s == Separators::compact ? ":" : ": ";
        dump(o, it.value(), d, s);
      }
      o += '}';
      return;
    }
    case Value::value_t::array: {
      o += '[';
      bool first = true;
      for (const Value& v : j) {
        if (!first) o += comma;
        first = false;
        dump(o, v, d, s);
      }
      o += ']';
      return;
    }
    case Value::value_t::string: o += quote(j.get_ref<const std::string&>()); return;
    case Value::value_t::boolean: o += j.get<bool>() ? "true" : "false"; return;
    case Value::value_t::number_integer: fmt::format_to(std::back_inserter(o), "{}", j.get<std::int64_t>()); return;
    case Value::value_t::number_unsigned: fmt::format_to(std::back_inserter(o), "{}", j.get<std::uint64_t>()); return;
    case Value::value_t::number_float: number(o, j.get<double>(), d); return;
    case Value::value_t::null:
    case Value::value_t::discarded: o += "null"; return;
    case Value::value_t::binary: {
      const Value::binary_t& b = j.get_binary();
      if (!b.has_subtype() || b.subtype() != number_text) break;
      o.append(b.begin(), b.end());
      return;
    }
  }
  throw std::invalid_argument("terra::json::dump: a binary value has no JSON text");
}

}  // namespace detail

/// j as one line of JSON text (no newline), its doubles printed as d says.
inline auto dump(const Value& j, Digits d, Separators s = Separators::spaced) -> std::string {
  std::string o;
  detail::dump(o, j, d, s);
  return o;
}

}  // namespace terra::json
