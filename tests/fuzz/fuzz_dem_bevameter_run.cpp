// Fuzz target: a stored run of the virtual bevameter (`terra dem bevameter --work DIR`, read back
// on resume) through terra::dem::parse_plate_run and parse_shear_run with the key "fuzz" and two
// curves. An accepted run holds two curves whose numbers are finite (the shear curves' two
// fractions may be NaN, as the run writes them when the tray's body carried no load); written
// again by format_run it reads back to the same text. The same text as a run store (the runs as
// lines, dem::parse_run_store with the test key "fuzz"): every run's curves read back, and the
// text it would be rewritten to reads back to the same runs.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "terra/dem/bevameter.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;
namespace dem = terra::dem;

void finite(const std::vector<double>& v, const char* what) {
  for (double x : v) fz::require_finite(x, what);
}

void check(const dem::SinkageCurve& c) {
  for (double x : {c.width_m, c.length_m, c.speed_m_s, c.x_m, c.max_inertial_number, c.simulated_s, c.wall_seconds})
    fz::require_finite(x, "plate curve number");
  finite(c.sinkage_m, "sinkage_m");
  finite(c.pressure_Pa, "pressure_Pa");
}

void check(const dem::ShearCurve& c) {
  for (double x : {c.target_normal_stress_Pa, c.x_m, c.normal_stress_Pa, c.peak_shear_stress_Pa, c.peak_se_Pa,
                   c.peak_displacement_m, c.embedment_m, c.inertial_number, c.simulated_s, c.wall_seconds})
    fz::require_finite(x, "shear curve number");
  fz::require(std::isfinite(c.bulldozing_fraction) || std::isnan(c.bulldozing_fraction), "bulldozing_fraction not inf");
  fz::require(std::isfinite(c.side_fraction) || std::isnan(c.side_fraction), "side_fraction not inf");
  finite(c.displacement_m, "displacement_m");
  finite(c.shear_stress_Pa, "shear_stress_Pa");
  finite(c.normal_stress_series_Pa, "normal_stress_series_Pa");
  finite(c.rise_m, "rise_m");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fz::contract("bevameter_fuzz.run", [&] {
    const std::vector<dem::SinkageCurve> plates = dem::parse_plate_run(text, "bevameter_fuzz.run", "fuzz", 2);
    fz::require(plates.size() == 2, "two curves");
    for (const dem::SinkageCurve& c : plates) check(c);
    fz::must_succeed("round trip of an accepted plate run", [&] {
      const std::string again = dem::format_run("fuzz", {}, plates);
      if (dem::format_run("fuzz", {}, dem::parse_plate_run(again, "again.run", "fuzz", 2)) != again)
        fz::finding("plate run written back reads differently");
    });
  });
  fz::contract("bevameter_fuzz.run", [&] {
    const std::vector<dem::ShearCurve> shears = dem::parse_shear_run(text, "bevameter_fuzz.run", "fuzz", 2);
    fz::require(shears.size() == 2, "two curves");
    for (const dem::ShearCurve& c : shears) check(c);
    fz::must_succeed("round trip of an accepted shear run", [&] {
      const std::string again = dem::format_run("fuzz", shears, {});
      if (dem::format_run("fuzz", dem::parse_shear_run(again, "again.run", "fuzz", 2), {}) != again)
        fz::finding("shear run written back reads differently");
    });
  });
  fz::contract("bevameter_fuzz.runs", [&] {
    const terra::runtime::StoreText t = dem::parse_run_store(text, "bevameter_fuzz.runs", "fuzz");
    fz::require(t.lines.size() == t.keys.size(), "a key per run");
    for (std::size_t k = 0; k < t.lines.size(); ++k)
      fz::require(t.lines[k].rfind(t.keys[k], 0) == 0 && t.lines[k].find('\n') == std::string::npos, "a run is one line, its items first");
    fz::must_succeed("the rewritten run store reads back", [&] {
      const terra::runtime::StoreText again = dem::parse_run_store(t.kept(), "kept.runs", "fuzz");
      if (again.lines != t.lines || again.keys != t.keys || again.rewrite) fz::finding("the rewritten run store reads back differently");
    });
  });
  return 0;
}
