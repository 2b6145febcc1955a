// terra bevameter fit: a real bevameter's plate sinkage and shear-box CSV files fitted to Bekker,
// Janosi and Mohr–Coulomb (terra/bevameter/data.hpp), printed, written as a soil file and plotted.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plot.hpp"
#include "terra/bevameter/data.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::cli {
namespace {

namespace fs = std::filesystem;

struct FitOptions {
  std::string plates, shear, out, plot, name;
  bool json = false;
  double min_sinkage = 0.0;
  double max_sinkage = std::numeric_limits<double>::infinity();
  double density = 0.0;
};

void check_output_file(const std::string& option, const std::string& path) {
  std::error_code ec;
  const auto dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) raise_field(option, path, "must be a file in an existing directory");
}

void run_fit(const FitOptions& o) {
  if (!o.out.empty()) check_output_file("--out", o.out);
  if (!o.plot.empty()) check_output_file("--plot", o.plot);
  if (!(o.density >= 0.0 && std::isfinite(o.density)))
    raise_field("--density", fmt::format("{}", o.density), "must be a finite number >= 0 (kg/m^3; 0: not measured)");
  bevameter::FitOptions fo;
  fo.min_sinkage_m = o.min_sinkage;
  fo.max_sinkage_m = o.max_sinkage;
  bevameter::validate(fo);
  const bevameter::SoilFit f = bevameter::fit_soil(bevameter::read_plate_csv(o.plates), bevameter::read_shear_csv(o.shear), fo);
  if (!o.out.empty()) {
    const std::string name = o.name.empty() ? fs::path(o.out).stem().string() : o.name;
    runtime::write_durably(o.out, bevameter::soil_toml(f, name, fmt::format("terra bevameter fit --plates {} --shear {}", o.plates, o.shear),
                                                       o.density));
  }
  if (!o.plot.empty()) plot::write_png(bevameter::fit_figure(f), o.plot);
  if (o.json) fmt::print("{}\n", bevameter::to_json(f, {o.plates, o.shear, o.out, o.plot}));
  else fmt::print("{}", bevameter::to_text(f, {o.plates, o.shear, o.out, o.plot}));
}

}  // namespace

void setup_bevameter(CLI::App& app) {
  CLI::App* bev = app.add_subcommand("bevameter", "Soil identification from bevameter tests (plate sinkage, shear box)");
  bev->require_subcommand(1);
  auto o = std::make_shared<FitOptions>();
  CLI::App* c = bev->add_subcommand(
      "fit", "Fit Bekker n, k_c, k_phi, Janosi K and Mohr-Coulomb c, phi to a bevameter's CSV files -> a terra soil file");
  c->add_option("--plates", o->plates, "Plate sinkage CSV: plate_width_m,sinkage_m,pressure_Pa (>= 2 widths)")->required();
  c->add_option("--shear", o->shear, "Shear-box CSV: normal_stress_Pa,shear_displacement_m,shear_stress_Pa (>= 2 stresses)")
      ->required();
  c->add_option("--out", o->out, "Write the soil file (TOML, readable by terra solve --model)");
  c->add_option("--name", o->name, "The soil's name in the file (default: the --out file's stem)");
  c->add_option("--plot", o->plot, "PNG of the p-z and tau-j samples with the fitted laws");
  c->add_option("--min-sinkage", o->min_sinkage, "Fit the plates over z >= this, m (default 0: every z > 0)");
  c->add_option("--max-sinkage", o->max_sinkage, "... and z <= this, m (default: no limit)");
  c->add_option("--density", o->density, "The soil's density for the file, kg/m^3 (default 0: not measured)");
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { run_fit(*o); });
}

}  // namespace terra::cli
