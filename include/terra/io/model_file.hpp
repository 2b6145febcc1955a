// Model files (MODEL.md §9): TOML tables [soil], [wheel] (+ [wheel.tread]), [contact], [effects],
// merged key by key in the order given, then --set overrides; every key is checked (unknown,
// missing, wrong type) and every rule (terra/validate.hpp), and errors name the file and line.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"

namespace terra::io {

/// Names and provenance that travel with a model (not used by the physics).
struct ModelInfo {
  std::string soil_name, soil_source, wheel_name, wheel_source, contact_name, contact_source;
  int lug_count = 0;                       ///< 0 when k was given or the wheel is slick
  bool equivalence_derived = false;        ///< k computed from lug_count (models/README.md)
  std::vector<std::string> files;          ///< the model files, in merge order
  std::map<std::string, std::string> origin;  ///< key ("soil.n") -> "FILE:LINE" or "--set"
  std::map<std::string, double> standard_error;  ///< "effects.<name>" -> 1 sigma of a fit ([effects] <name>_sd)
};

/// A model as read from files: the parameters, validated, and where each came from.
struct ModelSpec {
  Model<double> model{};
  ModelInfo info{};

  /// "FILE:LINE" where a field (or the first key named in a compound field) was set, or "".
  [[nodiscard]] auto origin_of(std::string_view field) const -> std::string;
  /// Throw terra::error(bad_input) naming field, value, rule and file when (load, slip) is invalid.
  void check_operating_point(double load, double slip) const;
  /// The same at a slip in either convention (terra/core/slip.hpp).
  void check_operating_point(double load, const Slip& slip) const;
  /// For headers: "205/55 R16 slick on Dry sand (LLL)" ("wheel" / "soil" when unnamed).
  [[nodiscard]] auto description() const -> std::string {
    return (info.wheel_name.empty() ? std::string("wheel") : info.wheel_name) + " on " +
           (info.soil_name.empty() ? std::string("soil") : info.soil_name);
  }
};

/// Read and merge model files, then apply "table.key=value" overrides. Throws terra::error.
auto load_model(const std::vector<std::string>& files, const std::vector<std::string>& overrides = {}) -> ModelSpec;

/// The same from TOML text held in memory (`source_name` names it in messages).
auto parse_model(std::string_view toml_text, std::string_view source_name = "<text>") -> ModelSpec;

/// A model file with every field of the model (and names), readable by load_model.
auto to_toml(const ModelSpec& spec) -> std::string;

/// Its [soil] table alone (a soil file, as models/soils/*.toml), the soil's name and source from
/// `info`, every number a TOML float; `comments` ("soil.n" -> "+- 0.01") go after their keys'
/// values, from column 32.
auto soil_toml(const Soil<double>& soil, const ModelInfo& info, const std::map<std::string, std::string>& comments = {})
    -> std::string;

}  // namespace terra::io
