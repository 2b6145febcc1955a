// Fuzz target: model files (TOML: [soil], [wheel] + [wheel.tread], [contact], [effects]) through
// terra::io::parse_model, the reader behind load_model. An accepted model must be finite and valid,
// and the file to_toml writes for it (diagnose --out-model) must read back to the same model.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "terra/io/model_file.hpp"
#include "terra/validate.hpp"

namespace {

namespace fz = terra::fuzz;
using terra::io::ModelSpec;

void check_finite(const ModelSpec& spec) {
  const terra::Model<double>& m = spec.model;
  for (const double v : {m.soil.n, m.soil.k_c, m.soil.k_phi, m.soil.k_c_prime, m.soil.k_phi_prime, m.soil.cohesion,
                         m.soil.friction_angle, m.soil.shear_modulus, m.soil.density, m.wheel.radius, m.wheel.width,
                         m.wheel.lug_height, m.wheel.equivalence_coefficient, m.contact.a, m.contact.b, m.contact.c})
    fz::require_finite(v, "model field");
  for (const double* v : terra::effect_fields(m.effects)) fz::require_finite(*v, "effect");
  for (const auto& [k, se] : spec.info.standard_error) fz::require_finite(se, k);
  fz::require(!terra::check_model(m).has_value(), "the model breaks a rule of terra/validate.hpp");
}

// Equal to a few ulps: the friction angle goes through degrees and back.
auto close(double a, double b) -> bool { return a == b || std::fabs(a - b) <= 1e-12 * std::fmax(std::fabs(a), std::fabs(b)); }

auto same_effects(const terra::Effects<double>& a, const terra::Effects<double>& b) -> bool {
  const auto x = terra::effect_fields(a);
  const auto y = terra::effect_fields(b);
  for (std::size_t k = 0; k < terra::effect_count; ++k)
    if (!close(*x[k], *y[k])) return false;
  return true;
}

void check_round_trip(const ModelSpec& spec) {
  ModelSpec back;
  fz::must_succeed("to_toml wrote a file parse_model refuses", [&] { back = terra::io::parse_model(terra::io::to_toml(spec), "again.toml"); });
  const terra::Model<double>& a = spec.model;
  const terra::Model<double>& b = back.model;
  const bool treaded = a.wheel.lug_height > 0.0;  // a zero lug height writes no [wheel.tread]
  const bool same =
      a.soil.pressure_law == b.soil.pressure_law && close(a.soil.n, b.soil.n) && close(a.soil.k_c, b.soil.k_c) &&
      close(a.soil.k_phi, b.soil.k_phi) && close(a.soil.k_c_prime, b.soil.k_c_prime) &&
      close(a.soil.k_phi_prime, b.soil.k_phi_prime) && close(a.soil.cohesion, b.soil.cohesion) &&
      close(a.soil.friction_angle, b.soil.friction_angle) && close(a.soil.shear_modulus, b.soil.shear_modulus) &&
      close(a.soil.density, b.soil.density) && close(a.wheel.radius, b.wheel.radius) &&
      close(a.wheel.width, b.wheel.width) && close(a.wheel.lug_height, b.wheel.lug_height) &&
      (!treaded || std::fabs(a.wheel.equivalence_coefficient - b.wheel.equivalence_coefficient) <= 1e-9) &&
      close(a.contact.a, b.contact.a) && close(a.contact.b, b.contact.b) && close(a.contact.c, b.contact.c) &&
      same_effects(a.effects, b.effects) && spec.info.standard_error == back.info.standard_error &&
      spec.info.soil_name == back.info.soil_name && spec.info.wheel_name == back.info.wheel_name &&
      spec.info.contact_name == back.info.contact_name && spec.info.soil_source == back.info.soil_source &&
      spec.info.wheel_source == back.info.wheel_source;
  fz::require(same, "to_toml does not read back to the same model");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("fuzz.toml", [&] {
    const ModelSpec spec = terra::io::parse_model(text, "fuzz.toml");
    check_finite(spec);
    check_round_trip(spec);
  });
  return 0;
}
