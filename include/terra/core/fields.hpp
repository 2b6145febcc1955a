// The shape of the model's one field table (the tables themselves sit under their structs in
// terra/core/params.hpp): a row per input field, giving the model file's key, the member, the unit
// and scale of the file's value, the field's own rule, the bounds a fit keeps it in and the range
// in which a fitted value is physically plausible. The model
// file's reader and writer, cast_model, validation, the C API, the Python module and the diagnose
// parameters all loop over the rows. Everything here is constexpr; nothing runs in a solve.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string_view>
#include <type_traits>

#include "terra/core/scalar.hpp"

namespace terra {

namespace detail {
constexpr auto finite(double x) noexcept -> bool { return x == x && x - x == 0.0; }
inline constexpr double unbounded = std::numeric_limits<double>::infinity();
}  // namespace detail

/// How a model file's value becomes the model's: as it is, or degrees to radians.
enum class Scale : unsigned char { one, degrees };

/// The pressure law that reads a soil field (MODEL.md §2); every other field: any.
enum class Law : unsigned char { any, bekker, reece };

/// When a model file must give a field: never (the struct's default stands), always, or under one
/// pressure law.
enum class Need : unsigned char { optional, always, bekker, reece };

/// A field's rule when it is a range of its own value, in model units: finite and lo <(=) v <(=) hi.
/// A rule that reads other fields is `in_code`: terra/validate.hpp checks it at the row's place and
/// reports `text`.
struct Rule {
  double lo = -detail::unbounded;
  double hi = detail::unbounded;
  bool lo_open = false;
  bool hi_open = false;
  const char* text = "must be finite";
  bool in_code = false;

  [[nodiscard]] constexpr auto holds(double v) const noexcept -> bool {
    return detail::finite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

namespace rule {
constexpr auto finite(const char* text = "must be finite") -> Rule { return Rule{.text = text}; }
constexpr auto above(double lo, const char* text) -> Rule { return Rule{.lo = lo, .lo_open = true, .text = text}; }
constexpr auto at_least(double lo, const char* text) -> Rule { return Rule{.lo = lo, .text = text}; }
/// lo <(=) v <(=) hi.
constexpr auto range(double lo, bool lo_open, double hi, bool hi_open, const char* text) -> Rule {
  return Rule{.lo = lo, .hi = hi, .lo_open = lo_open, .hi_open = hi_open, .text = text};
}
/// Checked by terra/validate.hpp (it reads other fields).
constexpr auto in_code(const char* text) -> Rule { return Rule{.text = text, .in_code = true}; }
}  // namespace rule

/// The bounds a fit keeps a field's value within, in the file's unit (diagnose).
struct Bounds {
  double lo = -detail::unbounded;
  double hi = detail::unbounded;
};

/// One row of a struct S's table: the field `member` of type T.
template <class S, class T>
struct Field {
  const char* key;         ///< the model file's key: "[table]" then "name", e.g. "soil.k_phi"
  T S::*member;
  const char* unit;        ///< of the file's value ("-": none)
  Scale scale = Scale::one;
  Rule rule{};
  Bounds fit{};
  Law law = Law::any;
  Need need = Need::optional;
  /// The range a fitted value is physically plausible in, in the file's unit (diagnose reports a
  /// fit outside it as implausible and does not take it); unbounded where any value can be real.
  Bounds physical{};

  /// The key's last part: "k_phi" (the name in its TOML table, the Python dict, diagnose's --fit).
  [[nodiscard]] constexpr auto name() const -> const char* {
    const std::string_view k = key;
    return key + (k.rfind('.') + 1);
  }
  /// The TOML table: "soil", "wheel.tread".
  [[nodiscard]] constexpr auto table() const -> std::string_view {
    const std::string_view k = key;
    return k.substr(0, k.rfind('.'));
  }
  /// model value = file value * to_model (the unit a derivative is taken per).
  [[nodiscard]] constexpr auto to_model() const -> double { return scale == Scale::degrees ? pi / 180.0 : 1.0; }
  /// The model's value of a file's value, and back: x pi / 180 and v 180 / pi for degrees.
  [[nodiscard]] constexpr auto from_file(double x) const -> double { return scale == Scale::degrees ? x * pi / 180.0 : x; }
  [[nodiscard]] constexpr auto to_file(double v) const -> double { return scale == Scale::degrees ? v * 180.0 / pi : v; }
};

/// The table of a struct: specialised in params.hpp as `static constexpr auto rows = std::array{...}`.
template <class S>
struct FieldTable;

/// The rows of S's table (const S or S).
template <class S>
inline constexpr const auto& field_rows = FieldTable<std::remove_cv_t<S>>::rows;

/// The fields of `s`, as pointers in the order of its table (const for a const s).
template <class S>
constexpr auto fields(S& s) {
  constexpr const auto& rows = field_rows<S>;
  using F = std::remove_reference_t<decltype(s.*(rows[0].member))>;
  std::array<F*, rows.size()> p{};
  for (std::size_t k = 0; k < rows.size(); ++k) p[k] = &(s.*(rows[k].member));
  return p;
}

namespace detail {
// The number of members of an aggregate: the most initialisers a brace list takes (members of
// scalar or enum type only, as the model's structs hold).
struct any_value {
  template <class U>
  constexpr operator U() const noexcept;  // never defined: only asked whether S{...} is well-formed
};
template <class S, class... A>
constexpr auto member_count() -> std::size_t {
  if constexpr (requires { S{A{}..., any_value{}}; })
    return member_count<S, A..., any_value>();
  else
    return sizeof...(A);
}

constexpr auto same(const char* a, const char* b) -> bool { return std::string_view(a) == std::string_view(b); }

/// Every row names its own member and key, and its bounds are ordered.
template <class Rows>
constexpr auto rows_are_distinct(const Rows& rows) -> bool {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!(rows[i].rule.lo <= rows[i].rule.hi) || !(rows[i].fit.lo <= rows[i].fit.hi) ||
        !(rows[i].physical.lo <= rows[i].physical.hi))
      return false;
    for (std::size_t j = 0; j < i; ++j)
      if (rows[i].member == rows[j].member || same(rows[i].key, rows[j].key)) return false;
  }
  return true;
}
}  // namespace detail

/// S has one row per member, less `untabled` members kept out of the table (the pressure law):
/// with distinct members this says every member has its row.
template <class S>
constexpr auto table_covers(std::size_t untabled = 0) -> bool {
  return detail::member_count<S>() == field_rows<S>.size() + untabled && detail::rows_are_distinct(field_rows<S>);
}

}  // namespace terra
