// Fuzz target: the settings header of `terra diagnose --batch DIR` (DIR/batch.json, read back on
// every later run) through terra::batch::difference, with settings like the CLI's (a model
// description, a hash, a fit list, alpha, folds; values with quotes, backslashes and control
// characters). It never throws; it is empty exactly when the text is the header of the settings,
// and otherwise names a setting that is absent or differs, or says the text is not a header.
#include <cstddef>
#include <cstdint>
#include <string>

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
    const bool same = there == terra::batch::header(settings);
    fz::require(what.empty() == same, "empty exactly when the text is the header");
    if (!same)
      fz::require(what == "the header is not a diagnose batch's" || what.rfind("setting '", 0) == 0,
                  "names a setting, or says the text is not a header");
  });
  return 0;
}
