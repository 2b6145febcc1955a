// Input rules of MODEL.md and the issue tracker, checked without allocation: a check returns the
// first violation (field, value, rule) or nothing; validate() turns it into terra::error. The file
// readers add the file a field came from.
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"

namespace terra {

/// A broken rule: static strings and a value, so a check never allocates.
struct Violation {
  const char* field = "";  ///< e.g. "soil.n", "slip", "contact.a + contact.b * slip"
  double value = 0.0;      ///< the offending value
  const char* rule = "";   ///< e.g. "must satisfy 0 < n <= 3"
};

namespace detail {
constexpr auto finite(double x) noexcept -> bool { return x == x && x - x == 0.0; }
}  // namespace detail

/// Check a model's fields (everything that does not depend on the operating point).
inline auto check_model(const Model<double>& m) noexcept -> std::optional<Violation> {
  using detail::finite;
  const Soil<double>& s = m.soil;
  const Wheel<double>& w = m.wheel;
  if (!(finite(w.radius) && w.radius > 0.0)) return Violation{"wheel.radius", w.radius, "must be > 0 (m)"};
  if (!(finite(w.width) && w.width > 0.0)) return Violation{"wheel.width", w.width, "must be > 0 (m)"};
  if (!(finite(w.lug_height) && w.lug_height >= 0.0 && w.lug_height < w.radius))
    return Violation{"wheel.tread.lug_height", w.lug_height, "must satisfy 0 <= lug_height < radius (m)"};
  if (!(finite(w.equivalence_coefficient) && w.equivalence_coefficient >= 0.0 && w.equivalence_coefficient <= 1.0))
    return Violation{"wheel.tread.equivalence_coefficient", w.equivalence_coefficient, "must satisfy 0 <= k <= 1"};
  if (!(finite(s.n) && s.n > 0.0 && s.n <= 3.0)) return Violation{"soil.n", s.n, "must satisfy 0 < n <= 3"};
  if (!(finite(s.cohesion) && s.cohesion >= 0.0)) return Violation{"soil.cohesion", s.cohesion, "must be >= 0 (Pa)"};
  const double phi_deg = s.friction_angle * 180.0 / pi;
  if (!(finite(s.friction_angle) && s.friction_angle >= 0.0 && s.friction_angle < pi / 3.0))
    return Violation{"soil.friction_angle_deg", phi_deg, "must satisfy 0 <= friction_angle_deg < 60"};
  if (!(finite(s.shear_modulus) && s.shear_modulus > 0.0))
    return Violation{"soil.shear_modulus", s.shear_modulus, "must be > 0 (K, m)"};
  if (!(finite(s.density) && s.density >= 0.0)) return Violation{"soil.density", s.density, "must be >= 0 (kg/m^3)"};
  if (s.pressure_law == PressureLaw::bekker) {
    if (!finite(s.k_c)) return Violation{"soil.k_c", s.k_c, "must be finite (N/m^(n+1))"};
    if (!(finite(s.k_phi) && s.k_phi >= 0.0)) return Violation{"soil.k_phi", s.k_phi, "must be >= 0 (N/m^(n+2))"};
    if (!(s.k_c / w.width + s.k_phi > 0.0))
      return Violation{"soil.k_c", s.k_c, "must make k_c / wheel.width + k_phi > 0 (the soil must carry load)"};
  } else {
    if (!(finite(s.k_c_prime) && s.k_c_prime >= 0.0)) return Violation{"soil.k_c_prime", s.k_c_prime, "must be >= 0"};
    if (!(finite(s.k_phi_prime) && s.k_phi_prime >= 0.0))
      return Violation{"soil.k_phi_prime", s.k_phi_prime, "must be >= 0"};
    if (!(s.density > 0.0)) return Violation{"soil.density", s.density, "must be > 0 for the Reece law (kg/m^3)"};
    if (!(s.cohesion * s.k_c_prime + s.density * standard_gravity * w.width * s.k_phi_prime > 0.0))
      return Violation{"soil.k_phi_prime", s.k_phi_prime,
                       "must make cohesion * k_c_prime + density * g * width * k_phi_prime > 0"};
  }
  const Contact<double>& c = m.contact;
  if (!finite(c.a)) return Violation{"contact.a", c.a, "must be finite"};
  if (!finite(c.b)) return Violation{"contact.b", c.b, "must be finite"};
  if (!(finite(c.c) && c.c >= 0.0 && c.c <= 1.0)) return Violation{"contact.c", c.c, "must satisfy 0 <= c <= 1"};
  const Effects<double>& e = m.effects;
  if (!finite(e.slip_sinkage)) return Violation{"effects.slip_sinkage", e.slip_sinkage, "must be finite"};
  if (!finite(e.stress_peak_shift))
    return Violation{"effects.stress_peak_shift", e.stress_peak_shift, "must be finite"};
  if (!(finite(e.exit_rebound) && c.c + e.exit_rebound >= 0.0 && c.c + e.exit_rebound <= 1.0))
    return Violation{"effects.exit_rebound", e.exit_rebound, "must satisfy 0 <= contact.c + exit_rebound <= 1"};
  if (!(finite(e.bulldozing) && e.bulldozing >= 0.0))
    return Violation{"effects.bulldozing", e.bulldozing, "must be >= 0 (N/m^3)"};
  if (!(finite(e.tread_radius) && w.equivalent_radius() + e.tread_radius > 0.0))
    return Violation{"effects.tread_radius", e.tread_radius, "must keep the radius r + tread_radius > 0 (m)"};
  if (!finite(e.slip_shear_modulus))
    return Violation{"effects.slip_shear_modulus", e.slip_shear_modulus, "must be finite"};
  if (!finite(e.rate)) return Violation{"effects.rate", e.rate, "must be finite"};
  if (!(finite(e.lug_thrust) && e.lug_thrust >= 0.0))
    return Violation{"effects.lug_thrust", e.lug_thrust, "must be >= 0 (the lug faces' share of the contact area)"};
  if (e.lug_thrust > 0.0 && !(w.lug_height > 0.0))
    return Violation{"effects.lug_thrust", e.lug_thrust, "must be 0 on a wheel without lugs (wheel.tread.lug_height 0)"};
  if (!(finite(m.speed) && m.speed >= 0.0)) return Violation{"speed_m_s", m.speed, "must be >= 0 (m/s)"};
  if (!(1.0 + e.rate * m.speed / rate_reference_speed > 0.0))
    return Violation{"1 + effects.rate * speed_m_s", 1.0 + e.rate * m.speed / rate_reference_speed,
                     "must be > 0 (the rate factor keeps the moduli > 0)"};
  return std::nullopt;
}

/// Check an operating point against a (valid) model.
inline auto check_operating_point(const Model<double>& m, double load, double slip) noexcept
    -> std::optional<Violation> {
  using detail::finite;
  if (!(finite(load) && load > 0.0)) return Violation{"load_N", load, "must be > 0 (N)"};
  if (!(finite(slip) && slip > -1.0 && slip < 1.0)) return Violation{"slip", slip, "must satisfy -1 < slip < 1"};
  const double peak = m.contact.a + (m.contact.b + m.effects.stress_peak_shift) * slip;
  if (!(peak >= 0.0 && peak <= 1.0))
    return Violation{"contact.a + (contact.b + effects.stress_peak_shift) * slip", peak,
                     "must lie in [0, 1] (theta_m between 0 and theta1)"};
  const double n = m.soil.n + m.effects.slip_sinkage * slip;
  if (!(n > 0.0 && n <= 3.0))
    return Violation{"soil.n + effects.slip_sinkage * slip", n, "must satisfy 0 < n(i) <= 3"};
  const double k = 1.0 + m.effects.slip_shear_modulus * slip;
  if (!(k > 0.0))
    return Violation{"1 + effects.slip_shear_modulus * slip", k, "must be > 0 (the shear modulus K(i) > 0)"};
  return std::nullopt;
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

}  // namespace terra
