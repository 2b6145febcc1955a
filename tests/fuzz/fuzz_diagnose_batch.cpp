// Fuzz target: the settings header of `terra diagnose --batch DIR` (DIR/batch.json, read back on
// every later run, parsed as JSON) through terra::batch::difference, with settings like the CLI's (a model
// description, a hash, a fit list, alpha, folds; values with quotes, backslashes and control
// characters). It never throws; it is empty when the text is the header of the settings and only
// when it holds the header's JSON object, and otherwise names a setting that is absent or differs, or says the text is not a header.
// The same text as the batch's result store DIR/rows.jsonl (runtime::parse_store_text with
// batch::rows_format of those settings): an accepted store's rows, written again by
// batch::rows_record, read back to the same name and row.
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
  fz::contract("rows.jsonl", [&] {
    const terra::runtime::StoreFormat f = terra::batch::rows_format(settings);
    const terra::runtime::StoreText t = terra::runtime::parse_store_text(there, "rows.jsonl", f);
    fz::must_succeed("the rows written again read back", [&] {
      for (std::size_t k = 0; k < t.lines.size(); ++k) {
        const std::string row = terra::batch::row_of(t.lines[k]);
        const terra::runtime::StoreText one =
            terra::runtime::parse_store_text(f.header + terra::batch::rows_record(t.keys[k], row) + "\n", "one.jsonl", f);
        fz::require(one.lines.size() == 1 && one.keys[0] == t.keys[k] && terra::batch::row_of(one.lines[0]) == row,
                    "a row written again reads back differently");
      }
      const terra::runtime::StoreText again = terra::runtime::parse_store_text(t.kept(), "kept.jsonl", f);
      fz::require(again.lines == t.lines && !again.rewrite, "the rewritten store reads back differently");
    });
  });
  return 0;
}
