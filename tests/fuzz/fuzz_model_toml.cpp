// Fuzz target: model files (TOML: [soil], [wheel] + [wheel.tread], [contact], [effects]) through
// terra::io::parse_model, the reader behind load_model. An accepted model must be finite and valid,
// and the file to_toml writes for it (diagnose --out-model) must read back to the same model.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "fuzz_common.hpp"
#include "terra/io/model_file.hpp"
#include "terra/validate.hpp"

namespace {

namespace fz = terra::fuzz;
using terra::io::ModelSpec;

void check_finite(const ModelSpec& spec) {
  const terra::Model<double>& m = spec.model;
  auto finite = [](const auto& s) {
    for (const auto& f : terra::field_rows<std::remove_cvref_t<decltype(s)>>) fz::require_finite(s.*f.member, f.key);
  };
  finite(m.soil);
  finite(m.wheel);
  finite(m.contact);
  finite(m.effects);
  for (const auto& [k, se] : spec.info.standard_error) fz::require_finite(se, k);
  fz::require(!terra::check_model(m).has_value(), "the model breaks a rule of terra/validate.hpp");
}

// Equal to a few ulps: the friction angle goes through degrees and back.
auto close(double a, double b) -> bool { return a == b || std::fabs(a - b) <= 1e-12 * std::fmax(std::fabs(a), std::fabs(b)); }

// Every field of a table alike; a derived k (written to 1e-9) only when the wheel has lugs (a zero
// lug height writes no [wheel.tread]).
template <class S>
auto same_fields(const S& a, const S& b, bool treaded = false) -> bool {
  for (const auto& f : terra::field_rows<S>) {
    const double x = a.*f.member;
    const double y = b.*f.member;
    if (std::string_view(f.key) == "wheel.tread.equivalence_coefficient") {
      if (treaded && std::fabs(x - y) > 1e-9) return false;
    } else if (!close(x, y)) {
      return false;
    }
  }
  return true;
}

void check_round_trip(const ModelSpec& spec) {
  ModelSpec back;
  fz::must_succeed("to_toml wrote a file parse_model refuses", [&] { back = terra::io::parse_model(terra::io::to_toml(spec), "again.toml"); });
  const terra::Model<double>& a = spec.model;
  const terra::Model<double>& b = back.model;
  const bool same =
      a.soil.pressure_law == b.soil.pressure_law && same_fields(a.soil, b.soil) &&
      same_fields(a.wheel, b.wheel, a.wheel.lug_height > 0.0) &&
      same_fields(a.contact, b.contact) && same_fields(a.effects, b.effects) &&
      spec.info.standard_error == back.info.standard_error &&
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
