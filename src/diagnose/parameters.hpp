// The parameters a fit may move: the base model's (named with --fit) and the effect candidates of
// MODEL.md §7 (one parameter each). A candidate is one row of `parameters` below (its bounds), its
// Param, and its entry in terra::effect_names / effect_fields (params.hpp), plus its physics.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "terra/core/params.hpp"

namespace terra::diagnose {

enum class Param : int {
  n,
  k_c,
  k_phi,
  k_c_prime,
  k_phi_prime,
  cohesion,
  friction_angle,
  shear_modulus,
  contact_a,
  contact_b,
  contact_c,
  equivalence_coefficient,
  slip_sinkage,
  stress_peak_shift,
  exit_rebound,
  bulldozing,
  tread_radius,
  slip_shear_modulus,
  rate,
  lug_thrust,
};

/// What a fit needs to know about a parameter. Values are in the user's unit (the model file's):
/// the model field is value * to_model.
struct ParamInfo {
  Param id;
  const char* name;      ///< as --fit and the report spell it (effects: the MODEL.md §7 name)
  const char* key;       ///< the model-file key, "soil.k_phi"
  const char* unit;
  double to_model;       ///< model field = value * to_model
  double lo, hi;         ///< static bounds (the model's validator guards the rest)
  bool effect;           ///< a MODEL.md §7 candidate
};

inline constexpr double inf = std::numeric_limits<double>::infinity();

inline constexpr std::array parameters{
    ParamInfo{Param::n, "n", "soil.n", "-", 1.0, 0.05, 3.0, false},
    ParamInfo{Param::k_c, "k_c", "soil.k_c", "N/m^(n+1)", 1.0, -inf, inf, false},
    ParamInfo{Param::k_phi, "k_phi", "soil.k_phi", "N/m^(n+2)", 1.0, 0.0, inf, false},
    ParamInfo{Param::k_c_prime, "k_c_prime", "soil.k_c_prime", "-", 1.0, 0.0, inf, false},
    ParamInfo{Param::k_phi_prime, "k_phi_prime", "soil.k_phi_prime", "-", 1.0, 0.0, inf, false},
    ParamInfo{Param::cohesion, "cohesion", "soil.cohesion", "Pa", 1.0, 0.0, inf, false},
    ParamInfo{Param::friction_angle, "friction_angle_deg", "soil.friction_angle_deg", "deg", pi / 180.0, 0.0, 59.9,
              false},
    ParamInfo{Param::shear_modulus, "shear_modulus", "soil.shear_modulus", "m", 1.0, 1e-6, inf, false},
    ParamInfo{Param::contact_a, "a", "contact.a", "-", 1.0, 0.0, 1.0, false},
    ParamInfo{Param::contact_b, "b", "contact.b", "-", 1.0, -inf, inf, false},
    ParamInfo{Param::contact_c, "c", "contact.c", "-", 1.0, 0.0, 1.0, false},
    ParamInfo{Param::equivalence_coefficient, "equivalence_coefficient", "wheel.tread.equivalence_coefficient", "-",
              1.0, 0.0, 1.0, false},
    ParamInfo{Param::slip_sinkage, "slip_sinkage", "effects.slip_sinkage", "-", 1.0, -inf, inf, true},
    ParamInfo{Param::stress_peak_shift, "stress_peak_shift", "effects.stress_peak_shift", "-", 1.0, -inf, inf, true},
    ParamInfo{Param::exit_rebound, "exit_rebound", "effects.exit_rebound", "-", 1.0, -1.0, 1.0, true},
    ParamInfo{Param::bulldozing, "bulldozing", "effects.bulldozing", "N/m^3", 1.0, 0.0, inf, true},
    ParamInfo{Param::tread_radius, "tread_radius", "effects.tread_radius", "m", 1.0, -inf, inf, true},
    ParamInfo{Param::slip_shear_modulus, "slip_shear_modulus", "effects.slip_shear_modulus", "-", 1.0, -1.0, 20.0,
              true},
    ParamInfo{Param::rate, "rate", "effects.rate", "-", 1.0, -0.9, 50.0, true},
    ParamInfo{Param::lug_thrust, "lug_thrust", "effects.lug_thrust", "-", 1.0, 0.0, 5.0, true},
};

inline constexpr auto info(Param p) -> const ParamInfo& {
  // every Param names an entry; the guard only tells GCC so (a false -Warray-bounds under ASan)
  const auto k = static_cast<std::size_t>(p);
  return parameters[k < parameters.size() ? k : 0];
}

/// The effect candidates, in the order of MODEL.md §7: the Params from slip_sinkage on, one per
/// entry of terra::effect_names and in its order (checked below).
inline constexpr Param first_effect = Param::slip_sinkage;
inline constexpr auto candidates = [] {
  std::array<Param, effect_count> c{};
  for (std::size_t k = 0; k < effect_count; ++k) c[k] = static_cast<Param>(static_cast<int>(first_effect) + static_cast<int>(k));
  return c;
}();

namespace detail {
constexpr auto same(const char* a, const char* b) -> bool {
  for (; *a != '\0' && *a == *b; ++a, ++b) {
  }
  return *a == *b;
}
constexpr auto effects_match_the_table() -> bool {
  if (static_cast<std::size_t>(first_effect) + effect_count != parameters.size()) return false;
  for (std::size_t k = 0; k < effect_count; ++k) {
    const ParamInfo& i = parameters[static_cast<std::size_t>(first_effect) + k];
    if (!i.effect || static_cast<std::size_t>(i.id) != static_cast<std::size_t>(first_effect) + k ||
        !same(i.name, effect_names[k]))
      return false;
  }
  for (std::size_t k = 0; k < static_cast<std::size_t>(first_effect); ++k)
    if (parameters[k].effect || static_cast<std::size_t>(parameters[k].id) != k) return false;
  return true;
}
static_assert(effects_match_the_table(), "parameters: one row per Param in order, the effects as terra::effect_names");
}  // namespace detail

/// Look a parameter up by its name ("k_phi") or model-file key ("soil.k_phi").
inline auto find_parameter(std::string_view name) -> std::optional<Param> {
  for (const ParamInfo& p : parameters)
    if (name == p.name || name == p.key) return p.id;
  return std::nullopt;
}

/// The model field a parameter sets.
template <class T>
constexpr auto field(Model<T>& m, Param p) -> T& {
  switch (p) {
    case Param::n: return m.soil.n;
    case Param::k_c: return m.soil.k_c;
    case Param::k_phi: return m.soil.k_phi;
    case Param::k_c_prime: return m.soil.k_c_prime;
    case Param::k_phi_prime: return m.soil.k_phi_prime;
    case Param::cohesion: return m.soil.cohesion;
    case Param::friction_angle: return m.soil.friction_angle;
    case Param::shear_modulus: return m.soil.shear_modulus;
    case Param::contact_a: return m.contact.a;
    case Param::contact_b: return m.contact.b;
    case Param::contact_c: return m.contact.c;
    case Param::equivalence_coefficient: return m.wheel.equivalence_coefficient;
    default:  // an effect: its field in the table's order
      return *effect_fields(m.effects)[static_cast<std::size_t>(static_cast<int>(p) - static_cast<int>(first_effect))];
  }
  return m.soil.n;  // unreachable
}

/// A parameter's value in the user's unit.
inline auto get(Model<double> m, Param p) -> double { return field(m, p) / info(p).to_model; }
inline void set(Model<double>& m, Param p, double value) { field(m, p) = value * info(p).to_model; }

}  // namespace terra::diagnose
