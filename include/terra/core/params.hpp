// The model's inputs as small aggregates in SI units (MODEL.md §1–7). Templated on the scalar so
// that any field can carry a derivative; fields that are never differentiated stay double.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "terra/core/scalar.hpp"

namespace terra {

/// Pressure–sinkage law of a soil (MODEL.md §2).
enum class PressureLaw {
  bekker,  ///< p = (k_c / b + k_phi) z^n
  reece,   ///< p = (c k'_c + gamma b k'_phi) (z / b)^n
};

/// Soil parameters. Angles in radians, stresses in Pa, lengths in m.
template <class T = double>
struct Soil {
  PressureLaw pressure_law = PressureLaw::bekker;
  T n = T(1.0);               ///< sinkage exponent (–)
  T k_c = T(0.0);             ///< Bekker cohesive modulus, N/m^(n+1)
  T k_phi = T(0.0);           ///< Bekker frictional modulus, N/m^(n+2)
  T k_c_prime = T(0.0);       ///< Reece cohesive modulus (–)
  T k_phi_prime = T(0.0);     ///< Reece frictional modulus (–)
  T cohesion = T(0.0);        ///< c, Pa
  T friction_angle = T(0.0);  ///< φ, rad
  T shear_modulus = T(0.0);   ///< Janosi K, m
  T density = T(0.0);         ///< ρ, kg/m³ (Reece's unit weight γ = ρ g)
};

/// A rigid wheel; a treaded one is a slick of equivalent radius r0 + k b_L (MODEL.md §5).
template <class T = double>
struct Wheel {
  T radius = T(0.0);                   ///< r0, m (to the base of any lugs)
  T width = T(0.0);                    ///< b, m
  T lug_height = T(0.0);               ///< b_L, m (0: slick)
  T equivalence_coefficient = T(0.0);  ///< k in [0, 1]

  /// r = r0 + k b_L.
  [[nodiscard]] constexpr auto equivalent_radius() const -> T { return radius + equivalence_coefficient * lug_height; }
};

/// The contact rule: theta_m = (a + b i) theta1, theta2 = −c theta1 (MODEL.md §1).
template <class T = double>
struct Contact {
  T a = T(0.5);
  T b = T(0.0);
  T c = T(0.0);
};

/// The diagnose candidates of MODEL.md §7, each one parameter, zero meaning off.
template <class T = double>
struct Effects {
  T slip_sinkage = T(0.0);       ///< n1: n(i) = n + n1 i
  T stress_peak_shift = T(0.0);  ///< Δb: theta_m = (a + (b + Δb) i) theta1
  T exit_rebound = T(0.0);       ///< Δc: theta2 = −(c + Δc) theta1
  T bulldozing = T(0.0);         ///< k_b, N/m³: R_b = k_b b z0², subtracted from DP
  T tread_radius = T(0.0);       ///< Δr, m: stresses act at r + Δr
  T slip_shear_modulus = T(0.0); ///< k_K: Janosi's K(i) = K (1 + k_K i)
  T rate = T(0.0);               ///< k_v: k_p(v) = k_p (1 + k_v v / v_ref), c and tan φ likewise (v_ref = 1 m/s)
  T lug_thrust = T(0.0);         ///< k_g: the lugs' passive thrust H_g = k_g b L σ_g m(j_e), T_g = r H_g (MODEL.md §7)
};

/// The rate effect's reference speed v_ref (m/s): k_v is the relative rise of the moduli per v_ref.
inline constexpr double rate_reference_speed = 1.0;

/// The effects' one table: their names, in the order of MODEL.md §7 (what diagnose prints and the
/// model file's [effects] holds), and effect_fields() below, the fields in the same order. The model
/// file's reader and writer, cast_model, the diagnose parameters and the C API are made from these:
/// adding an effect is a field of Effects, its entry in both lists, its rule (terra/validate.hpp),
/// its row in src/diagnose/parameters.hpp and its physics.
inline constexpr const char* effect_names[] = {"slip_sinkage", "stress_peak_shift", "exit_rebound", "bulldozing",
                                               "tread_radius", "slip_shear_modulus", "rate",
                                               "lug_thrust"};
inline constexpr std::size_t effect_count = sizeof effect_names / sizeof effect_names[0];

/// The fields of `e`, in the order of effect_names.
template <class E>
constexpr auto effect_fields(E& e) {
  using F = std::remove_reference_t<decltype((e.slip_sinkage))>;  // const for a const e
  return std::array<F*, effect_count>{&e.slip_sinkage, &e.stress_peak_shift, &e.exit_rebound, &e.bulldozing,
                                      &e.tread_radius, &e.slip_shear_modulus, &e.rate,         &e.lug_thrust};
}

/// Soil, wheel, contact rule and effects: everything but the operating point.
template <class T = double>
struct Model {
  Soil<T> soil{};
  Wheel<T> wheel{};
  Contact<T> contact{};
  Effects<T> effects{};
  double speed = 0.0;  ///< v, m/s: the forward speed the rate effect reads (0: quasi-static; never fitted)
};

/// The state of a wheel at an operating point (MODEL.md §6): every output of a solve.
template <class T = double>
struct WheelState {
  T slip = T(0.0);           ///< i (–)
  T load = T(0.0);           ///< W asked for, N
  T theta1 = T(0.0);         ///< entry angle, rad
  T theta_m = T(0.0);        ///< angle of maximum normal stress, rad
  T theta2 = T(0.0);         ///< exit angle, rad
  T sinkage = T(0.0);        ///< z0 = r (1 − cos theta1), m
  T drawbar_pull = T(0.0);   ///< DP = H − R, N
  T torque = T(0.0);         ///< T, N m
  T thrust = T(0.0);         ///< H, N
  T resistance = T(0.0);     ///< R (compaction, plus bulldozing when that effect is on), N
  T load_check = T(0.0);     ///< W(theta1) from the integral, N
  T dp_over_w = T(0.0);      ///< DP / W
  T efficiency = T(0.0);     ///< η = DP (1 − i) r / T; meaningful only when has_efficiency
  bool has_efficiency = false;  ///< driving (0 <= i < 1) with T > 0
  int iterations = 0;        ///< solver iterations (W evaluations)
};

template <class T, class U>
constexpr auto cast_model(const Model<U>& m) -> Model<T> {
  Model<T> r;
  r.soil.pressure_law = m.soil.pressure_law;
  r.soil.n = T(value_of(m.soil.n));
  r.soil.k_c = T(value_of(m.soil.k_c));
  r.soil.k_phi = T(value_of(m.soil.k_phi));
  r.soil.k_c_prime = T(value_of(m.soil.k_c_prime));
  r.soil.k_phi_prime = T(value_of(m.soil.k_phi_prime));
  r.soil.cohesion = T(value_of(m.soil.cohesion));
  r.soil.friction_angle = T(value_of(m.soil.friction_angle));
  r.soil.shear_modulus = T(value_of(m.soil.shear_modulus));
  r.soil.density = T(value_of(m.soil.density));
  r.wheel.radius = T(value_of(m.wheel.radius));
  r.wheel.width = T(value_of(m.wheel.width));
  r.wheel.lug_height = T(value_of(m.wheel.lug_height));
  r.wheel.equivalence_coefficient = T(value_of(m.wheel.equivalence_coefficient));
  r.contact.a = T(value_of(m.contact.a));
  r.contact.b = T(value_of(m.contact.b));
  r.contact.c = T(value_of(m.contact.c));
  {
    const auto src = effect_fields(m.effects);
    const auto dst = effect_fields(r.effects);
    for (std::size_t k = 0; k < effect_count; ++k) *dst[k] = T(value_of(*src[k]));
  }
  r.speed = m.speed;
  return r;
}

}  // namespace terra
