// Writes the seeds no file of the repository provides, as the writers make them: calibration run
// stores written through RunStore, and (built with TERRA_FUZZ_DEM, as terra_fuzz_seeds_dem, so
// that the other targets need no DEM build) DEM checkpoints of the engines of fuzz_dem_setup.hpp,
// a few spheres after some steps, so that contact histories are in the file, and stored runs of
// the virtual bevameter (dem::format_run, the key "fuzz" of fuzz_dem_bevameter_run.cpp).
//   terra_fuzz_seeds OUTDIR        -> OUTDIR/calibrate_store/*.jsonl
//   terra_fuzz_seeds_dem OUTDIR    -> OUTDIR/dem_checkpoint/*.bin, OUTDIR/dem_bevameter_run/*.run, store.runs
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#ifdef TERRA_FUZZ_DEM
#include "terra/dem/bevameter.hpp"
#include "fuzz_dem_setup.hpp"
#else
#include "terra/calibrate/store.hpp"
#endif

namespace {

namespace fs = std::filesystem;

#ifdef TERRA_FUZZ_DEM
// A small pile falling onto the floor (inside the tube in config 1), saved after `steps` steps.
void checkpoint(const fs::path& file, int config, int spheres, int steps) {
  terra::dem::Engine e = terra::fuzz::make_dem_engine(config);
  const double r = 2e-3;
  for (int k = 0; k < spheres; ++k) {
    const double x = 0.019 + 0.0045 * (k % 3);
    const double y = 0.019 + 0.0045 * ((k / 3) % 3);
    const double z = r + 0.0042 * (k / 9) + 1e-4 * k;
    e.add_sphere(static_cast<std::uint32_t>(k + 1), {x, y, z}, r, 0, {0.01 * (k % 2), 0.0, -0.05});
  }
  for (int k = 0; k < steps; ++k) e.step(2e-5);  // a fifth of the Rayleigh step of the sand
  e.save_checkpoint(file.string());
}

// Two plate curves and two shear curves as a finished run stores them (one fraction NaN, as
// run_shears writes it when the tray's body carried no load).
void bevameter_runs(const fs::path& dir) {
  std::vector<terra::dem::SinkageCurve> plates(2);
  std::vector<terra::dem::ShearCurve> shears(2);
  for (std::size_t i = 0; i < 2; ++i) {
    terra::dem::SinkageCurve& p = plates[i];
    p.width_m = 0.05 * static_cast<double>(i + 1);
    p.length_m = 4.0 * p.width_m;
    p.speed_m_s = 0.05;
    p.x_m = 0.3 + 0.4 * static_cast<double>(i);
    for (int k = 0; k < 6; ++k) {
      p.sinkage_m.push_back(0.0025 + 0.005 * k);
      p.pressure_Pa.push_back(1.0e4 * (1.0 + k) / (1.0 + static_cast<double>(i)));
    }
    p.max_inertial_number = 1.0 / 3.0;
    p.run_particles = 12345;
    p.simulated_s = 0.8;
    p.steps = 160000;
    p.wall_seconds = 12.5;
    terra::dem::ShearCurve& s = shears[i];
    s.target_normal_stress_Pa = 5e3 * static_cast<double>(i + 1);
    s.x_m = 0.4;
    s.normal_stress_Pa = 0.98 * s.target_normal_stress_Pa;
    for (int k = 0; k < 5; ++k) {
      s.displacement_m.push_back(0.001 * (k + 0.5));
      s.shear_stress_Pa.push_back(s.normal_stress_Pa * 0.7 * (1.0 - 1.0 / (1.0 + k)));
      s.normal_stress_series_Pa.push_back(s.normal_stress_Pa * (1.0 + 0.01 * k));
      s.rise_m.push_back(-1e-5 * k);
    }
    s.peak_shear_stress_Pa = s.shear_stress_Pa.back();
    s.peak_se_Pa = 12.0;
    s.peak_displacement_m = s.displacement_m.back();
    s.bulldozing_fraction = i == 0 ? 0.125 : std::nan("");
    s.side_fraction = i == 0 ? 0.0625 : std::nan("");
    s.embedment_m = 0.004;
    s.inertial_number = 1e-3;
    s.run_particles = 23456;
    s.simulated_s = 1.5;
    s.steps = 300000;
    s.wall_seconds = 30.25;
  }
  std::ofstream(dir / "plates.run", std::ios::binary) << terra::dem::format_run("fuzz", {}, plates);
  std::ofstream(dir / "shears.run", std::ios::binary) << terra::dem::format_run("fuzz", shears, {});
  // The same runs as lines of a run store (dem::parse_run_store, the test key "fuzz"): the items,
  // then the run's lines after its key line, each ending in "; " for a newline.
  auto record = [](std::string items, const std::string& text) {
    for (std::size_t at = text.find('\n') + 1; at < text.size();) {
      const std::size_t next = text.find('\n', at);
      items += "; " + text.substr(at, next - at);
      at = next + 1;
    }
    return items;
  };
  std::ofstream(dir / "store.runs", std::ios::binary)
      << "# key: fuzz\n"
      << record("run of plates: b 0.05 v 0.05 at 0.3 b 0.1 v 0.05 at 0.7", terra::dem::format_run("fuzz", {}, plates)) << "\n"
      << record("run of trays: sigma 5000 at 0.4 sigma 10000 at 0.4", terra::dem::format_run("fuzz", shears, {})) << "\n";
}

#else
namespace cal = terra::calibrate;

void store(const fs::path& file, int records, bool torn) {
  const cal::StoreSettings settings{{"target", "31.579"}, {"factor.restitution", "0.15:0.75"},
                                    {"levels", "6"}, {"note", "quote \" backslash \\ tab \t"}};
  fs::remove(file);
  {
    cal::RunStore s(file.string(), settings, false);
    for (int k = 0; k < records; ++k)
      s.append({{k < 3 ? "path" : "bbd", static_cast<std::size_t>(k), static_cast<std::size_t>(k % 2),
                 {0.15 + 0.1 * k, 1.0 / 3.0, -1e-300}, 9007199254740991ULL - static_cast<std::uint64_t>(k)},
                26.123456789012345 + k,
                0.25 * k});
  }
  if (torn) std::ofstream(file, std::ios::app) << R"({"phase":"bbd","index":4,"repl)";
}
#endif

}  // namespace

auto main(int argc, char** argv) -> int {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  try {
    const fs::path out(argv[1]);
#ifdef TERRA_FUZZ_DEM
    fs::create_directories(out / "dem_checkpoint");
    checkpoint(out / "dem_checkpoint" / "open_box.bin", 0, 12, 200);
    checkpoint(out / "dem_checkpoint" / "tube.bin", 1, 12, 200);
    checkpoint(out / "dem_checkpoint" / "empty.bin", 0, 0, 0);
    fs::create_directories(out / "dem_bevameter_run");
    bevameter_runs(out / "dem_bevameter_run");
#else
    fs::create_directories(out / "calibrate_store");
    store(out / "calibrate_store" / "header_only.jsonl", 0, false);
    store(out / "calibrate_store" / "runs.jsonl", 6, false);
    store(out / "calibrate_store" / "torn.jsonl", 2, true);
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
