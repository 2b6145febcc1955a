// The parameters a fit may move: the base model's (named with --fit) and the effect candidates of
// MODEL.md §7 (one parameter each). Their names, units, scales and bounds are their rows in the
// model's field tables (terra/core/params.hpp): a base parameter is its Param and its key in
// `base_keys` below; an effect is its row in the effects' table (a Param name only where code needs
// one), plus its physics.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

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
  two_sided_sinkage,
  skid_sinkage,
  skid_bulldozing,
  rim_friction,
  slip_excavation,
  lug_inertia,
};

/// Where a parameter's field lives: its struct and its row there.
enum class Part : unsigned char { soil, wheel, contact, effects };

/// What a fit needs to know about a parameter. Values are in the user's unit (the model file's):
/// the model field is value * to_model.
struct ParamInfo {
  Param id;
  const char* name;      ///< as --fit and the report spell it (effects: the MODEL.md §7 name)
  const char* key;       ///< the model-file key, "soil.k_phi"
  const char* unit;
  double to_model;       ///< model field = value * to_model
  double lo, hi;         ///< static bounds (the model's validator guards the rest)
  double physical_lo, physical_hi;  ///< the physically plausible range (the row's `physical`)
  bool effect;           ///< a MODEL.md §7 candidate
  Part part;             ///< the field: row `row` of this part's table
  std::size_t row;
};

inline constexpr double inf = std::numeric_limits<double>::infinity();

/// The base parameters --fit may name, in the order of Param, by model-file key.
inline constexpr std::array<const char*, static_cast<std::size_t>(Param::slip_sinkage)> base_keys{
    "soil.n",         "soil.k_c",      "soil.k_phi",    "soil.k_c_prime", "soil.k_phi_prime",
    "soil.cohesion",  "soil.friction_angle_deg",         "soil.shear_modulus",
    "contact.a",      "contact.b",     "contact.c",     "wheel.tread.equivalence_coefficient"};

namespace detail {
template <class S>
constexpr auto info_of(Param id, Part part, std::size_t row, bool effect) -> ParamInfo {
  const auto& f = field_rows<S>[row];
  return ParamInfo{id, f.name(), f.key, f.unit, f.to_model(), f.fit.lo, f.fit.hi, f.physical.lo, f.physical.hi,
                   effect, part, row};
}
template <class S>
constexpr auto find_row(const char* key) -> std::size_t {
  for (std::size_t k = 0; k < field_rows<S>.size(); ++k)
    if (terra::detail::same(field_rows<S>[k].key, key)) return k;
  return field_rows<S>.size();
}
// The row of a base parameter's key (a key in no table does not compile).
constexpr auto base_info(Param id, const char* key) -> ParamInfo {
  if (const auto k = find_row<Soil<double>>(key); k < field_rows<Soil<double>>.size())
    return info_of<Soil<double>>(id, Part::soil, k, false);
  if (const auto k = find_row<Wheel<double>>(key); k < field_rows<Wheel<double>>.size())
    return info_of<Wheel<double>>(id, Part::wheel, k, false);
  if (const auto k = find_row<Contact<double>>(key); k < field_rows<Contact<double>>.size())
    return info_of<Contact<double>>(id, Part::contact, k, false);
  throw "base_keys: a key that is in no field table";
}
}  // namespace detail

/// Every parameter, indexed by Param: the base ones, then the effects in their table's order.
inline constexpr auto parameters = [] {
  std::array<ParamInfo, base_keys.size() + effect_count> p{};
  for (std::size_t k = 0; k < base_keys.size(); ++k) p[k] = detail::base_info(static_cast<Param>(k), base_keys[k]);
  for (std::size_t k = 0; k < effect_count; ++k)
    p[base_keys.size() + k] =
        detail::info_of<Effects<double>>(static_cast<Param>(base_keys.size() + k), Part::effects, k, true);
  return p;
}();

inline constexpr auto info(Param p) -> const ParamInfo& {
  // every Param names an entry; the guard only tells GCC so (a false -Warray-bounds under ASan)
  const auto k = static_cast<std::size_t>(p);
  return parameters[k < parameters.size() ? k : 0];
}

/// The effect candidates, in the order of MODEL.md §7: the Params from slip_sinkage on, one per
/// row of the effects' table and in its order.
inline constexpr Param first_effect = Param::slip_sinkage;
inline constexpr auto candidates = [] {
  std::array<Param, effect_count> c{};
  for (std::size_t k = 0; k < effect_count; ++k) c[k] = static_cast<Param>(static_cast<int>(first_effect) + static_cast<int>(k));
  return c;
}();

namespace detail {
// Each Param enumerator is its row (by name), and the rows are indexed by Param.
constexpr auto names_match_the_table() -> bool {
  constexpr std::pair<Param, const char*> named[] = {
      {Param::n, "n"}, {Param::k_c, "k_c"}, {Param::k_phi, "k_phi"}, {Param::k_c_prime, "k_c_prime"},
      {Param::k_phi_prime, "k_phi_prime"}, {Param::cohesion, "cohesion"}, {Param::friction_angle, "friction_angle_deg"},
      {Param::shear_modulus, "shear_modulus"}, {Param::contact_a, "a"}, {Param::contact_b, "b"}, {Param::contact_c, "c"},
      {Param::equivalence_coefficient, "equivalence_coefficient"}, {Param::slip_sinkage, "slip_sinkage"},
      {Param::stress_peak_shift, "stress_peak_shift"}, {Param::exit_rebound, "exit_rebound"},
      {Param::bulldozing, "bulldozing"}, {Param::tread_radius, "tread_radius"},
      {Param::slip_shear_modulus, "slip_shear_modulus"}, {Param::rate, "rate"}, {Param::lug_thrust, "lug_thrust"},
      {Param::two_sided_sinkage, "two_sided_sinkage"}, {Param::skid_sinkage, "skid_sinkage"},
      {Param::skid_bulldozing, "skid_bulldozing"}, {Param::rim_friction, "rim_friction"},
      {Param::slip_excavation, "slip_excavation"}, {Param::lug_inertia, "lug_inertia"}};
  for (const auto& [p, name] : named)
    if (!terra::detail::same(info(p).name, name) || info(p).id != p) return false;
  return static_cast<std::size_t>(Param::lug_inertia) + 1 == parameters.size();
}
static_assert(names_match_the_table(), "Param: an enumerator that is not its row of the field tables");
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
  const ParamInfo& i = info(p);
  switch (i.part) {
    case Part::soil: return m.soil.*(field_rows<Soil<T>>[i.row].member);
    case Part::wheel: return m.wheel.*(field_rows<Wheel<T>>[i.row].member);
    case Part::contact: return m.contact.*(field_rows<Contact<T>>[i.row].member);
    case Part::effects: break;
  }
  return m.effects.*(field_rows<Effects<T>>[i.row].member);
}

/// A parameter's value in the user's unit.
inline auto get(Model<double> m, Param p) -> double { return field(m, p) / info(p).to_model; }
inline void set(Model<double>& m, Param p, double value) { field(m, p) = value * info(p).to_model; }

}  // namespace terra::diagnose
