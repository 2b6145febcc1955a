// Fuzz target: the monitor files of an exported LIGGGHTS soil-bin run (`terra dem import
// --engine liggghts DIR`): the same text through terra::dem::read_liggghts_monitor (monitor.txt),
// read_liggghts_approach (approach.txt, load 1000 N) and read_key_values (stages.txt,
// terra.meta). An accepted monitor file has rows of finite numbers, stage 2 or 3 never going
// back, times strictly increasing; its rows written back (%.17g) read back bit for bit. An
// accepted approach file has a touch height that is finite.
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "terra/dem/liggghts.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;
namespace dem = terra::dem;

auto values(const dem::LiggghtsMonitorRow& r) -> std::vector<double> {
  return {r.t, r.x, r.z, r.force_x, r.force_z, r.torque, static_cast<double>(r.stage), r.mean_x, r.mean_z, r.mean_force_x,
          r.mean_force_z, r.mean_torque};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("monitor.txt", [&] {
    std::istringstream in(text);
    const std::vector<dem::LiggghtsMonitorRow> rows = dem::read_liggghts_monitor(in, "monitor.txt");
    fz::require(!rows.empty(), "at least one row");
    for (std::size_t k = 0; k < rows.size(); ++k) {
      for (double v : values(rows[k])) fz::require_finite(v, "row value");
      fz::require(rows[k].stage == 2 || rows[k].stage == 3, "stage 2 or 3");
      if (k > 0) fz::require(rows[k].t > rows[k - 1].t && rows[k].stage >= rows[k - 1].stage, "time increasing, stage not back");
    }
    fz::must_succeed("round trip of an accepted monitor file", [&] {
      std::string out = "# t_s x_m z_m ...\n";
      for (const auto& r : rows) {
        const std::vector<double> v = values(r);
        for (std::size_t c = 0; c < v.size(); ++c) out += fmt::format("{}{:.17g}", c ? " " : "", v[c]);
        out += "\n";
      }
      std::istringstream again(out);
      const std::vector<dem::LiggghtsMonitorRow> back = dem::read_liggghts_monitor(again, "again.txt");
      if (back.size() != rows.size()) fz::finding("the rows written back read to another count");
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (values(back[k]) != values(rows[k])) fz::finding("a row written back reads differently");
    });
  });
  fz::contract("approach.txt", [&] {
    std::istringstream in(text);
    const dem::LiggghtsApproach a = dem::read_liggghts_approach(in, "approach.txt", 1000.0);
    fz::require(a.touched && a.rows > 0, "a touch row");
    fz::require_finite(a.touch_z, "touch height");
    fz::require_finite(a.t_free, "release time");
  });
  fz::contract("stages.txt", [&] {
    std::istringstream in(text);
    const auto kv = dem::read_key_values(in, "stages.txt");
    for (const auto& [k, v] : kv) fz::require(!k.empty() && k.find(' ') == std::string::npos && k.find('#') != 0, "a key without blanks");
  });
  return 0;
}
