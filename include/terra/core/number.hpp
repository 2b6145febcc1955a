// The one number parser of terra's readers and options: a whole string as a finite double.
// Header-only.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

namespace terra {

/// s as a finite double: an optional '+' or '-', then a decimal or scientific number
/// (std::from_chars' general format) that spans all of s; nullopt otherwise (empty, trailing
/// text, inf, nan, out of range). Spaces are the caller's to trim.
inline auto parse_number(std::string_view s) -> std::optional<double> {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '-' || s.front() == '+')) return std::nullopt;
  }
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace terra
