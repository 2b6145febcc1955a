// The shape of the DEM settings' field tables, as terra/core/fields.hpp is the model's: a row per
// number a user may set, giving its name (the member's, as errors and the command line name it),
// the member and its own rule (terra::Rule: finite and within a range). The tables sit under their
// structs (sand_bed.hpp, bin.hpp, repose.hpp, collision.hpp); each validate() checks the rows, then
// the rules that read other fields, and the CLI registers its options from the rows.
#pragma once

#include <cstddef>
#include <string_view>

#include "terra/core/fields.hpp"

namespace terra::dem {

/// One row of a settings struct S's table: the number `member`.
template <class S>
struct Setting {
  const char* name;  ///< the member's name: "rubber_static_friction"
  double S::*member;
  Rule rule;
};

/// The table of a settings struct: specialised as `static constexpr std::array rows{...}`.
template <class S>
struct SettingTable;

/// The row named `name`, or nullptr.
template <class S>
constexpr auto setting_row(std::string_view name) -> const Setting<S>* {
  for (const auto& r : SettingTable<S>::rows)
    if (name == r.name) return &r;
  return nullptr;
}

/// Throw bad_input naming the first row whose value breaks its rule (src/dem/fields.cpp;
/// instantiated for the tabled structs).
template <class S>
void check_rows(const S& s);

}  // namespace terra::dem
