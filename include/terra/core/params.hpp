// The model's inputs as small aggregates in SI units (MODEL.md §1–7), each followed by its field
// table (terra/core/fields.hpp): a new field is a member and its row, and the static_asserts below
// fail the build when a struct and its table differ. Templated on the scalar so that any field can
// carry a derivative; fields that are never differentiated stay double.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "terra/core/fields.hpp"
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

/// Soil's table: the [soil] keys of a model file, in the order the writer gives them (the pressure
/// law, a string, is read and written apart). Rules in model units (radians), fit bounds in the file's.
template <class T>
struct FieldTable<Soil<T>> {
  using F = Field<Soil<T>, T>;
  static constexpr auto rows = std::array{
      F{"soil.n", &Soil<T>::n, "-", Scale::one, rule::range(0.0, true, 3.0, false, "must satisfy 0 < n <= 3"),
        {0.05, 3.0}, Law::any, Need::always, {0.2, 2.0}},
      F{"soil.k_c", &Soil<T>::k_c, "N/m^(n+1)", Scale::one, rule::finite("must be finite (N/m^(n+1))"), {},
        Law::bekker, Need::bekker},
      F{"soil.k_phi", &Soil<T>::k_phi, "N/m^(n+2)", Scale::one, rule::at_least(0.0, "must be >= 0 (N/m^(n+2))"),
        {0.0, detail::unbounded}, Law::bekker, Need::bekker},
      F{"soil.k_c_prime", &Soil<T>::k_c_prime, "-", Scale::one, rule::at_least(0.0, "must be >= 0"),
        {0.0, detail::unbounded}, Law::reece, Need::reece},
      F{"soil.k_phi_prime", &Soil<T>::k_phi_prime, "-", Scale::one, rule::at_least(0.0, "must be >= 0"),
        {0.0, detail::unbounded}, Law::reece, Need::reece},
      F{"soil.cohesion", &Soil<T>::cohesion, "Pa", Scale::one, rule::at_least(0.0, "must be >= 0 (Pa)"),
        {0.0, detail::unbounded}, Law::any, Need::always, {0.0, 20e3}},
      F{"soil.friction_angle_deg", &Soil<T>::friction_angle, "deg", Scale::degrees,
        rule::range(0.0, false, pi / 3.0, true, "must satisfy 0 <= friction_angle_deg < 60"), {0.0, 59.9}, Law::any,
        Need::always, {5.0, 45.0}},
      F{"soil.shear_modulus", &Soil<T>::shear_modulus, "m", Scale::one, rule::above(0.0, "must be > 0 (K, m)"),
        {1e-6, detail::unbounded}, Law::any, Need::always, {2e-4, 0.1}},
      // the Reece law's unit weight gamma = rho g: given, and > 0 (terra/validate.hpp), under that law
      F{"soil.density", &Soil<T>::density, "kg/m^3", Scale::one, rule::at_least(0.0, "must be >= 0 (kg/m^3)"), {},
        Law::any, Need::reece},
  };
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

/// Wheel's table: [wheel], then [wheel.tread] (whose lug_count, a file's alternative to k, is read
/// apart: src/io/model_file.cpp).
template <class T>
struct FieldTable<Wheel<T>> {
  using F = Field<Wheel<T>, T>;
  static constexpr auto rows = std::array{
      F{"wheel.radius", &Wheel<T>::radius, "m", Scale::one, rule::above(0.0, "must be > 0 (m)"), {}, Law::any,
        Need::always},
      F{"wheel.width", &Wheel<T>::width, "m", Scale::one, rule::above(0.0, "must be > 0 (m)"), {}, Law::any,
        Need::always},
      F{"wheel.tread.lug_height", &Wheel<T>::lug_height, "m", Scale::one,
        rule::in_code("must satisfy 0 <= lug_height < radius (m)")},
      F{"wheel.tread.equivalence_coefficient", &Wheel<T>::equivalence_coefficient, "-", Scale::one,
        rule::range(0.0, false, 1.0, false, "must satisfy 0 <= k <= 1"), {0.0, 1.0}},
  };
};

/// How the shear displacement of a braked wheel is timed (MODEL.md §3). Both are the same when
/// the wheel drives (ω r >= v).
enum class BrakedShear : unsigned char {
  janosi,  ///< by the rim's turn, as when driving (Janosi and Hanamoto): full mobilisation at the lock
  wong,    ///< by the travel (Wong's braked wheel): finite at the lock, j = −r (sin theta1 − sin theta)
};

constexpr auto to_string(BrakedShear b) noexcept -> const char* { return b == BrakedShear::wong ? "wong" : "janosi"; }

/// The contact rule: theta_m = (a + b i) theta1, theta2 = −c theta1 (MODEL.md §1), and the braked
/// wheel's shear timing (read and written apart: a string in the file).
template <class T = double>
struct Contact {
  T a = T(0.5);
  T b = T(0.0);
  T c = T(0.0);
  BrakedShear braked_shear = BrakedShear::janosi;
};

/// Contact's table: [contact].
template <class T>
struct FieldTable<Contact<T>> {
  using F = Field<Contact<T>, T>;
  static constexpr auto rows = std::array{
      F{"contact.a", &Contact<T>::a, "-", Scale::one, rule::finite(), {0.0, 1.0}, Law::any, Need::optional, {0.1, 0.9}},
      F{"contact.b", &Contact<T>::b, "-", Scale::one, rule::finite(), {}},
      F{"contact.c", &Contact<T>::c, "-", Scale::one, rule::range(0.0, false, 1.0, false, "must satisfy 0 <= c <= 1"),
        {0.0, 1.0}},
  };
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
  T two_sided_sinkage = T(0.0);  ///< n2: n(s) = n + n2 |s|, s the skid-convention slip (both ways from s = 0)
  T skid_sinkage = T(0.0);       ///< n_s: n + n_s i_s, i_s = 1 − ω r / v braking (0 driving, 1 locked)
  T skid_bulldozing = T(0.0);    ///< k_s, N/m³: the soil a braked wheel pushes ahead, R_s = k_s i_s b z0²
  T rim_friction = T(0.0);       ///< μ_r = tan δ: a rim–soil interface weaker than the soil (δ < φ) shears at δ
  T slip_excavation = T(0.0);    ///< k_x: the soil a slipping rim carries away lowers the wheel, z = z_c (1 + k_x |s|)
  T lug_inertia = T(0.0);        ///< k_a: the soil the lugs throw, H_a = k_a b L ρ v_s |v_s|, v_s = ω r − v (MODEL.md §7)
};

/// The rate effect's reference speed v_ref (m/s): k_v is the relative rise of the moduli per v_ref.
inline constexpr double rate_reference_speed = 1.0;

/// The effects' table, in the order of MODEL.md §7 (what diagnose prints and the model file's
/// [effects] holds). Adding an effect is a field of Effects, its row here (the fit bounds are the
/// diagnose candidate's) and its physics; the C API's terra_effects gets it with a new API version.
template <class T>
struct FieldTable<Effects<T>> {
  using F = Field<Effects<T>, T>;
  static constexpr auto rows = std::array{
      F{"effects.slip_sinkage", &Effects<T>::slip_sinkage, "-", Scale::one, rule::finite(), {}, Law::any, Need::optional,
        {-1.0, 2.5}},
      F{"effects.stress_peak_shift", &Effects<T>::stress_peak_shift, "-", Scale::one, rule::finite(), {}, Law::any,
        Need::optional, {-1.0, 1.0}},
      F{"effects.exit_rebound", &Effects<T>::exit_rebound, "-", Scale::one,
        rule::in_code("must satisfy 0 <= contact.c + exit_rebound <= 1"), {-1.0, 1.0}, Law::any, Need::optional,
        {-0.5, 0.5}},
      F{"effects.bulldozing", &Effects<T>::bulldozing, "N/m^3", Scale::one, rule::at_least(0.0, "must be >= 0 (N/m^3)"),
        {0.0, detail::unbounded}},
      F{"effects.tread_radius", &Effects<T>::tread_radius, "m", Scale::one,
        rule::in_code("must keep the radius r + tread_radius > 0 (m)"), {}},
      F{"effects.slip_shear_modulus", &Effects<T>::slip_shear_modulus, "-", Scale::one, rule::finite(), {-1.0, 20.0},
        Law::any, Need::optional, {-0.9, 3.0}},
      F{"effects.rate", &Effects<T>::rate, "-", Scale::one, rule::finite(), {-0.9, 50.0}, Law::any, Need::optional,
        {-0.5, 5.0}},
      // and 0 on a wheel without lugs (terra/validate.hpp)
      F{"effects.lug_thrust", &Effects<T>::lug_thrust, "-", Scale::one,
        rule::at_least(0.0, "must be >= 0 (the lug faces' share of the contact area)"), {0.0, 5.0}, Law::any,
        Need::optional, {0.0, 1.0}},
      F{"effects.two_sided_sinkage", &Effects<T>::two_sided_sinkage, "-", Scale::one, rule::finite(), {-2.0, 3.0},
        Law::any, Need::optional, {-1.0, 2.5}},
      F{"effects.skid_sinkage", &Effects<T>::skid_sinkage, "-", Scale::one, rule::finite(), {-2.0, 3.0}, Law::any,
        Need::optional, {-1.0, 2.5}},
      F{"effects.skid_bulldozing", &Effects<T>::skid_bulldozing, "N/m^3", Scale::one,
        rule::at_least(0.0, "must be >= 0 (N/m^3)"), {0.0, detail::unbounded}},
      F{"effects.rim_friction", &Effects<T>::rim_friction, "-", Scale::one,
        rule::at_least(0.0, "must be >= 0 (tan of the rim-soil friction angle; 0: off)"), {0.0, 2.0}, Law::any,
        Need::optional, {0.05, 1.0}},
      F{"effects.slip_excavation", &Effects<T>::slip_excavation, "-", Scale::one,
        rule::at_least(0.0, "must be >= 0 (the rut dug by slip, per unit of |slip| and of the contact's sinkage)"),
        {0.0, 10.0}, Law::any, Need::optional, {0.0, 4.0}},
      // and 0 on a wheel without lugs, and finite: not at slip 1 with a speed (terra/validate.hpp)
      F{"effects.lug_inertia", &Effects<T>::lug_inertia, "-", Scale::one,
        rule::at_least(0.0, "must be >= 0 (the lug faces' inertial share: N_a b_L / pitch)"), {0.0, 2.0}, Law::any,
        Need::optional, {0.0, 0.5}},
  };
};

inline constexpr std::size_t effect_count = field_rows<Effects<double>>.size();

/// The effects' names ("slip_sinkage", ...), in the table's order.
inline constexpr auto effect_names = [] {
  std::array<const char*, effect_count> n{};
  for (std::size_t k = 0; k < effect_count; ++k) n[k] = field_rows<Effects<double>>[k].name();
  return n;
}();

/// The fields of `e`, in the table's order.
template <class E>
constexpr auto effect_fields(E& e) {
  return fields(e);
}

// Each struct has its table, a row per member (the soil's pressure law apart).
static_assert(table_covers<Soil<double>>(1), "Soil: a field without its row in FieldTable<Soil> (or a row twice)");
static_assert(table_covers<Wheel<double>>(), "Wheel: a field without its row in FieldTable<Wheel> (or a row twice)");
static_assert(table_covers<Contact<double>>(1), "Contact: a field without its row in FieldTable<Contact>");
static_assert(table_covers<Effects<double>>(), "Effects: a field without its row in FieldTable<Effects>");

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
  T slip = T(0.0);           ///< terra's i (–); −∞ for a locked wheel
  double skid = 0.0;         ///< the same slip in the skid convention, (ω r − v) / max(v, ω r) (terra/core/slip.hpp)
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

namespace detail {
template <class T, class Dst, class Src>
constexpr void cast_fields(Dst& d, const Src& s) {
  const auto from = fields(s);
  const auto to = fields(d);
  for (std::size_t k = 0; k < from.size(); ++k) *to[k] = T(value_of(*from[k]));
}
}  // namespace detail

/// The model in another scalar: every field of every table, values only.
template <class T, class U>
constexpr auto cast_model(const Model<U>& m) -> Model<T> {
  Model<T> r;
  r.soil.pressure_law = m.soil.pressure_law;
  detail::cast_fields<T>(r.soil, m.soil);
  detail::cast_fields<T>(r.wheel, m.wheel);
  detail::cast_fields<T>(r.contact, m.contact);
  r.contact.braked_shear = m.contact.braked_shear;
  detail::cast_fields<T>(r.effects, m.effects);
  r.speed = m.speed;
  return r;
}

}  // namespace terra
