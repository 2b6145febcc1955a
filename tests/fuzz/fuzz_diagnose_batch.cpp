// Fuzz target: the settings header of `terra diagnose --batch DIR` (DIR/batch.json, read back on
// every later run, parsed as JSON) through terra::batch::difference, with settings like the CLI's (a model
// description, a hash, a fit list, alpha, folds; values with quotes, backslashes and control
// characters). It never throws; it is empty when the text is the header of the settings and only
// when it holds the header's JSON object, and otherwise names a setting that is absent or differs, or says the text is not a header.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "common/batch_header.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;

const terra::batch::Settings settings{
    {"model", "Dry sand (LLL) \"quoted\" \\ slash\ttab; 205/55 R16 slick; a 0.5, b 0, c 0"},
    {"model_fnv1a", "0123456789abcdef"},
    {"fit", "k_phi,n"},
    {"alpha", "0.01"},
    {"folds", "5"},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string there = fz::as_text(data, size);
  fz::must_succeed("difference of a batch header", [&] {
    const std::string what = terra::batch::difference(there, settings);
    if (there == terra::batch::header(settings)) fz::require(what.empty(), "empty when the text is the header");
    if (what.empty()) {
      // the same settings as JSON: the same object as the header's, whatever the layout
      const auto a = nlohmann::json::parse(there, nullptr, false);
      const auto b = nlohmann::json::parse(terra::batch::header(settings), nullptr, false);
      fz::require(!a.is_discarded() && a == b, "empty only when the text holds the header's object");
    } else {
      fz::require(what == "the header is not a diagnose batch's" || what.rfind("setting '", 0) == 0,
                  "names a setting, or says the text is not a header");
    }
  });
  return 0;
}
