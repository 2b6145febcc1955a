// Fuzz target: the result store's reader (terra::runtime::parse_store_text, what ResultStore's
// constructor runs on the file's text; include/terra/runtime/store.hpp) with a format of its own:
// the header "# key: fuzz" and "name,value", records NAME,VALUE keyed by NAME, VALUE a finite
// number; once as it is, once skipping empty lines. An accepted store holds records of one line,
// each a key and a finite value, ending within the text at `complete`; the text it would be
// rewritten to (kept()) reads back to the same records without a rewrite, and every record
// appended to the header alone reads back as that one record.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_common.hpp"
#include "terra/runtime/store.hpp"

namespace {

namespace fz = terra::fuzz;
namespace rt = terra::runtime;

auto format(bool skip) -> rt::StoreFormat {
  rt::StoreFormat f;
  f.header = "# key: fuzz\nname,value\n";
  f.skip_empty_lines = skip;
  f.read = [](const std::string& line, const rt::StoreLine&, std::string& key) -> std::string {
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos || comma == 0) return "not NAME,VALUE";
    const char* v = line.c_str() + comma + 1;
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || end != line.c_str() + line.size()) return "VALUE is not a number";
    if (!std::isfinite(x)) return "VALUE must be a finite number";
    key = line.substr(0, comma);
    return {};
  };
  return f;
}

void check(const std::string& text, const rt::StoreFormat& f) {
  const rt::StoreText t = rt::parse_store_text(text, "fuzz.store", f);
  fz::require(t.complete <= text.size(), "the complete prefix lies within the text");
  fz::require(t.lines.size() == t.keys.size(), "a key per record");
  if (text.empty()) {
    fz::require(t.lines.empty() && t.header.empty(), "an empty text is an empty store");
    return;
  }
  fz::require(t.header == f.header, "the header accepted is the format's");
  for (std::size_t k = 0; k < t.lines.size(); ++k) {
    fz::require(t.lines[k].find('\n') == std::string::npos, "a record is one line");
    fz::require(!t.keys[k].empty() && t.lines[k].rfind(t.keys[k] + ",", 0) == 0, "the key begins the record");
    fz::require_finite(std::strtod(t.lines[k].c_str() + t.keys[k].size() + 1, nullptr), "record value");
  }
  fz::must_succeed("the rewritten store reads back", [&] {
    const rt::StoreText again = rt::parse_store_text(t.kept(), "kept.store", f);
    fz::require(again.lines == t.lines && again.keys == t.keys && !again.rewrite && again.complete == t.kept().size(),
                "the rewritten store reads back differently");
    for (const std::string& line : t.lines) {
      const rt::StoreText one = rt::parse_store_text(f.header + line + "\n", "one.store", f);
      fz::require(one.lines.size() == 1 && one.lines[0] == line, "a record alone reads back differently");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  for (const bool skip : {false, true}) fz::contract("fuzz.store", [&] { check(text, format(skip)); });
  return 0;
}
