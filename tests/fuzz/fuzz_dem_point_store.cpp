// Fuzz target: the sweep point store (`terra dem sweep`'s WORK/points.csv, read on resume) through
// terra::dem::parse_point_store, what PointStore's constructor runs on the file's text, with the
// key "fuzz" and three columns. An accepted store has rows of exactly three finite numbers and a
// complete prefix that ends a line within the text; that prefix read again gives the same rows,
// and rows written back as PointStore::append writes them (%.17g) read back bit for bit.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "terra/dem/detail/point_store.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;
namespace dem = terra::dem;

const std::vector<std::string> columns{"slip", "drawbar_pull_N", "torque_Nm"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("points.csv", [&] {
    const dem::PointStoreText s = dem::parse_point_store(text, "points.csv", "fuzz", columns);
    fz::require(s.complete <= text.size() && s.complete > 0 && text[s.complete - 1] == '\n',
                "the complete prefix ends a line");
    for (const std::vector<double>& row : s.rows) {
      fz::require(row.size() == columns.size(), "three numbers a row");
      for (double v : row) fz::require_finite(v, "row value");
    }
    fz::must_succeed("round trip of an accepted store", [&] {
      if (dem::parse_point_store(text.substr(0, s.complete), "points.csv", "fuzz", columns).rows != s.rows)
        fz::finding("the complete prefix reads differently");
      std::string out = "# key: fuzz\nslip,drawbar_pull_N,torque_Nm\n";
      for (const std::vector<double>& row : s.rows) out += fmt::format("{:.17g},{:.17g},{:.17g}\n", row[0], row[1], row[2]);
      const dem::PointStoreText back = dem::parse_point_store(out, "again.csv", "fuzz", columns);
      if (back.rows != s.rows || back.complete != out.size()) fz::finding("rows written back read differently");
    });
  });
  return 0;
}
