// The one "which setting differs" check of terra's resumable stores (the calibration's run store,
// the diagnose batch's header): a store's settings against the settings of this run, in words.
// Header-only, internal (fmt).
#pragma once

#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "common/json.hpp"

namespace terra::settings {

using Settings = std::vector<std::pair<std::string, std::string>>;

/// The value of key in s (its first), or nullptr.
inline auto value_of(const Settings& s, const std::string& key) -> const std::string* {
  for (const auto& [k, v] : s)
    if (k == key) return &v;
  return nullptr;
}

/// The first setting of `expected` whose value differs in `found` (a store's), then the first of
/// `found` that `expected` lacks, in words: "setting 'alpha' is 0.01 there, 0.05 now" ("(absent)"
/// for a missing one; `quote`: the values as JSON strings). Empty when they hold the same values
/// (an order or a repetition of their own is the caller's to judge).
inline auto difference(const Settings& found, const Settings& expected, bool quote) -> std::string {
  const auto show = [quote](const std::string* v) { return v == nullptr ? std::string("(absent)") : quote ? json::quote(*v) : *v; };
  for (const auto& [k, v] : expected)
    if (const std::string* f = value_of(found, k); f == nullptr || *f != v)
      return fmt::format("setting '{}' is {} there, {} now", k, show(f), show(&v));
  for (const auto& [k, v] : found)
    if (value_of(expected, k) == nullptr) return fmt::format("setting '{}' is {} there, {} now", k, show(&v), show(nullptr));
  return {};
}

}  // namespace terra::settings
