// Input rules of MODEL.md, checked without allocation: a check returns the first violation (field,
// value, rule) or nothing; validate() turns it into terra::error. The file readers add the file a
// field came from. Each field's own rule is its row's (terra/core/params.hpp); the rules across
// fields are written here.
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"
#include "terra/core/slip.hpp"

namespace terra {

/// A broken rule: static strings and a value, so a check never allocates.
struct Violation {
  const char* field = "";  ///< e.g. "soil.n", "slip", "contact.a + contact.b * slip"
  double value = 0.0;      ///< the offending value
  const char* rule = "";   ///< e.g. "must satisfy 0 < n <= 3"
};

namespace detail {
/// The first row of `s`'s table read under `law` whose rule `s` breaks, in the table's order; a rule
/// in code goes to `in_code(row, value)`.
template <class S, class InCode>
constexpr auto check_fields(const S& s, Law law, InCode&& in_code) noexcept -> std::optional<Violation> {
  for (const auto& f : field_rows<S>) {
    if (f.law != law) continue;
    const double v = s.*f.member;
    if (f.rule.in_code) {
      if (const auto x = in_code(f, v)) return x;
    } else if (!f.rule.holds(v)) {
      return Violation{f.key, f.to_file(v), f.rule.text};
    }
  }
  return std::nullopt;
}
/// A row's rule in code: `holds`, or the row's violation.
template <class F>
constexpr auto unless(bool holds, const F& f, double v) noexcept -> std::optional<Violation> {
  if (holds) return std::nullopt;
  return Violation{f.key, f.to_file(v), f.rule.text};
}
/// A table whose rules are all ranges; a rule in code this check does not know makes every model
/// invalid, so that a test names it.
inline constexpr auto no_rule_in_code = [](const auto& f, double v) noexcept -> std::optional<Violation> {
  return Violation{f.key, v, "has a rule in code that check_model does not know"};
};
}  // namespace detail

/// Check a model's fields (everything that does not depend on the operating point): each field's
/// rule from its table (terra/core/params.hpp), in the tables' order, and the rules across fields.
inline auto check_model(const Model<double>& m) noexcept -> std::optional<Violation> {
  using detail::check_fields;
  using detail::finite;
  using detail::unless;
  const Soil<double>& s = m.soil;
  const Wheel<double>& w = m.wheel;
  const Contact<double>& c = m.contact;
  const Effects<double>& e = m.effects;
  if (const auto v = check_fields(w, Law::any, [&](const auto& f, double x) noexcept -> std::optional<Violation> {
        if (f.member == &Wheel<double>::lug_height) return unless(finite(x) && x >= 0.0 && x < w.radius, f, x);
        return detail::no_rule_in_code(f, x);
      }))
    return v;
  if (const auto v = check_fields(s, Law::any, detail::no_rule_in_code)) return v;
  if (s.pressure_law == PressureLaw::bekker) {
    if (const auto v = check_fields(s, Law::bekker, detail::no_rule_in_code)) return v;
    if (!(s.k_c / w.width + s.k_phi > 0.0))
      return Violation{"soil.k_c", s.k_c, "must make k_c / wheel.width + k_phi > 0 (the soil must carry load)"};
  } else {
    if (const auto v = check_fields(s, Law::reece, detail::no_rule_in_code)) return v;
    if (!(s.density > 0.0)) return Violation{"soil.density", s.density, "must be > 0 for the Reece law (kg/m^3)"};
    if (!(s.cohesion * s.k_c_prime + s.density * standard_gravity * w.width * s.k_phi_prime > 0.0))
      return Violation{"soil.k_phi_prime", s.k_phi_prime,
                       "must make cohesion * k_c_prime + density * g * width * k_phi_prime > 0"};
  }
  if (const auto v = check_fields(c, Law::any, detail::no_rule_in_code)) return v;
  if (const auto v = check_fields(e, Law::any, [&](const auto& f, double x) noexcept -> std::optional<Violation> {
        if (f.member == &Effects<double>::exit_rebound) return unless(finite(x) && c.c + x >= 0.0 && c.c + x <= 1.0, f, x);
        if (f.member == &Effects<double>::tread_radius) return unless(finite(x) && w.equivalent_radius() + x > 0.0, f, x);
        return detail::no_rule_in_code(f, x);
      }))
    return v;
  if (e.lug_thrust > 0.0 && !(w.lug_height > 0.0))
    return Violation{"effects.lug_thrust", e.lug_thrust, "must be 0 on a wheel without lugs (wheel.tread.lug_height 0)"};
  if (e.lug_inertia > 0.0 && !(w.lug_height > 0.0))
    return Violation{"effects.lug_inertia", e.lug_inertia, "must be 0 on a wheel without lugs (wheel.tread.lug_height 0)"};
  if (!(finite(m.speed) && m.speed >= 0.0)) return Violation{"speed_m_s", m.speed, "must be >= 0 (m/s)"};
  if (!(1.0 + e.rate * m.speed / rate_reference_speed > 0.0))
    return Violation{"1 + effects.rate * speed_m_s", 1.0 + e.rate * m.speed / rate_reference_speed,
                     "must be > 0 (the rate factor keeps the moduli > 0)"};
  return std::nullopt;
}

/// Check an operating point against a (valid) model: the load, the slip's domain in the convention
/// it was given in (terra/core/slip.hpp) and the slip-dependent rules of MODEL.md §1 and §7. A rule
/// written in terra's i with a slip term (contact.b, the effects slip_sinkage, stress_peak_shift and
/// slip_shear_modulus) is not defined at the locked wheel, where i = −∞.
inline auto check_operating_point(const Model<double>& m, double load, const Slip& slip) noexcept
    -> std::optional<Violation> {
  using detail::finite;
  if (!(finite(load) && load > 0.0)) return Violation{"load_N", load, "must be > 0 (N)"};
  const SlipConvention given = slip.given_skid ? SlipConvention::skid : SlipConvention::terra;
  if (!slip_in_domain(given, slip.in(given)) || !(slip.s >= -1.0 && slip.s <= 1.0))
    return Violation{"slip", slip.in(given), slip_rule(given)};
  const Effects<double>& e = m.effects;
  if (slip.locked()) {
    constexpr const char* why = "must be 0 at a locked wheel (skid -1): the rule is written in terra's slip i "
                                "(MODEL.md §1), which is -inf there";
    if (m.contact.b + e.stress_peak_shift != 0.0)
      return Violation{"contact.b + effects.stress_peak_shift", m.contact.b + e.stress_peak_shift, why};
    if (e.slip_sinkage != 0.0) return Violation{"effects.slip_sinkage", e.slip_sinkage, why};
    if (e.slip_shear_modulus != 0.0) return Violation{"effects.slip_shear_modulus", e.slip_shear_modulus, why};
  }
  const double i = slip.i;
  const double peak = slip.locked() ? m.contact.a : m.contact.a + (m.contact.b + e.stress_peak_shift) * i;
  if (!(peak >= 0.0 && peak <= 1.0))
    return Violation{"contact.a + (contact.b + effects.stress_peak_shift) * slip", peak,
                     "must lie in [0, 1] (theta_m between 0 and theta1)"};
  double n = slip.locked() ? m.soil.n : m.soil.n + e.slip_sinkage * i;
  const bool skid_terms = e.two_sided_sinkage != 0.0 || e.skid_sinkage != 0.0;
  if (skid_terms) n += e.two_sided_sinkage * std::abs(slip.s) + e.skid_sinkage * slip.skid_magnitude();
  if (!(n > 0.0 && n <= 3.0))
    return Violation{skid_terms ? "soil.n + slip_sinkage i + two_sided_sinkage |s| + skid_sinkage i_s (effects)"
                                : "soil.n + effects.slip_sinkage * slip",
                     n, "must satisfy 0 < n(i) <= 3"};
  const double k = slip.locked() ? 1.0 : 1.0 + e.slip_shear_modulus * i;
  if (!(k > 0.0))
    return Violation{"1 + effects.slip_shear_modulus * slip", k, "must be > 0 (the shear modulus K(i) > 0)"};
  if (e.lug_inertia > 0.0 && m.speed > 0.0 && !(slip.s < 1.0))
    return Violation{"slip", slip.in(given),
                     "must be < 1 with effects.lug_inertia and a speed > 0 (a wheel spinning in place at a forward "
                     "speed turns infinitely fast: its slip speed v i / (1 - i) has no value)"};
  return std::nullopt;
}

/// The same at terra's slip i.
inline auto check_operating_point(const Model<double>& m, double load, double slip) noexcept
    -> std::optional<Violation> {
  return check_operating_point(m, load, Slip::from_terra(slip));
}

/// "field 'soil.n' = -1: must satisfy 0 < n <= 3", optionally prefixed by "FILE: ".
inline auto describe(const Violation& v, std::string_view file = {}) -> std::string {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v.value);
  std::string m;
  if (!file.empty()) m.append(file).append(": ");
  m.append("field '").append(v.field).append("' = ").append(buf).append(": ").append(v.rule);
  return m;
}

/// Throw terra::error(bad_input) on the first violation.
inline void validate(const Model<double>& m, std::string_view file = {}) {
  if (const auto v = check_model(m)) raise(errc::bad_input, describe(*v, file));
}
inline void validate(const Model<double>& m, double load, double slip) {
  if (const auto v = check_model(m)) raise(errc::bad_input, describe(*v));
  if (const auto v = check_operating_point(m, load, slip)) raise(errc::bad_input, describe(*v));
}
inline void validate(const Model<double>& m, double load, const Slip& slip) {
  if (const auto v = check_model(m)) raise(errc::bad_input, describe(*v));
  if (const auto v = check_operating_point(m, load, slip)) raise(errc::bad_input, describe(*v));
}

}  // namespace terra
