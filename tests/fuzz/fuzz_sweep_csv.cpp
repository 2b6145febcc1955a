// Fuzz target: the DEM sweep CSV (terra dem sweep's sweep.csv) through terra::io::parse_sweep_csv,
// the reader behind `terra compare --dem NAME=FILE`. An accepted sweep has at least one point and
// every slip, mean and standard deviation finite; the same text read again gives the same points,
// and a sweep written back from them (%.17g) reads back bit for bit.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "terra/io/sweep_csv.hpp"

namespace {

namespace fz = terra::fuzz;
using terra::io::SweepPoint;

void check(const std::vector<SweepPoint>& pts) {
  fz::require(!pts.empty(), "at least one point");
  for (const SweepPoint& p : pts) {
    fz::require_finite(p.slip, "slip");
    for (int q = 0; q < 3; ++q) {
      fz::require_finite(p.channel(q), "mean");
      fz::require_finite(p.channel_sd(q), "standard deviation");
    }
  }
}

auto same(const std::vector<SweepPoint>& a, const std::vector<SweepPoint>& b) -> bool {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int q = 0; q < 3; ++q)
      if (a[k].slip != b[k].slip || a[k].channel(q) != b[k].channel(q) || a[k].channel_sd(q) != b[k].channel_sd(q)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("sweep.csv", [&] {
    const std::vector<SweepPoint> pts = terra::io::parse_sweep_csv(text, "sweep.csv");
    check(pts);
    fz::must_succeed("round trip of an accepted sweep", [&] {
      std::string out = "slip,drawbar_pull_N,drawbar_pull_N_sd,torque_Nm,torque_Nm_sd,sinkage_m,sinkage_m_sd\n";
      for (const SweepPoint& p : pts)
        out += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.slip, p.drawbar_pull_N, p.drawbar_pull_sd_N,
                           p.torque_Nm, p.torque_sd_Nm, p.sinkage_m, p.sinkage_sd_m);
      if (!same(terra::io::parse_sweep_csv(out, "again.csv"), pts)) fz::finding("sweep written back reads differently");
      if (!same(terra::io::parse_sweep_csv(text, "sweep.csv"), pts)) fz::finding("the same text reads differently");
    });
  });
  return 0;
}
