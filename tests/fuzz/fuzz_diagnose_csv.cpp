// Fuzz target: measured single-wheel data (MODEL.md §8 CSV) through terra::diagnose::parse_dataset,
// the reader behind `terra diagnose --data`. An accepted dataset holds finite numbers within the
// rules the reader states (the slip in its convention's domain, load > 0, sinkage >= 0, sigma > 0, speed >= 0), at least one
// measured cell per row.
#include <cstddef>
#include <cstdint>
#include <string>

#include "terra/diagnose/data.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;
namespace dg = terra::diagnose;

void check(const dg::Dataset& d) {
  fz::require(!d.rows.empty(), "a dataset without rows");
  for (const dg::Row& r : d.rows) {
    fz::require(r.slip.s == r.slip.s, "slip");
    fz::require_finite(r.load, "load_N");
    fz::require(r.slip.s >= -1.0 && r.slip.s <= 1.0 && r.slip.i <= 1.0, "slip in its convention's domain");
    fz::require(r.load > 0.0, "load_N > 0");
    bool any = false;
    for (std::size_t c = 0; c < dg::channel_count; ++c) {
      if (!r.has[c]) continue;
      any = true;
      fz::require_finite(r.value[c], dg::channel_columns[c]);
      fz::require_finite(r.sigma[c], dg::sigma_columns[c]);
      fz::require(r.sigma[c] >= 0.0, "sigma >= 0");
    }
    fz::require(any, "a row that measures nothing");
    fz::require(!r.has[2] || r.value[2] >= 0.0, "sinkage_m >= 0");
    fz::require_finite(r.speed, "speed_m_s");
    fz::require(r.speed >= 0.0, "speed_m_s >= 0");
  }
  fz::require(d.cells() > 0 && !d.loads().empty(), "cells and loads of a non-empty dataset");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("fuzz.csv", [&] { check(dg::parse_dataset(text, "fuzz.csv")); });
  return 0;
}
