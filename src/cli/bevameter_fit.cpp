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

void write_plot(const std::string& path, const bevameter::SoilFit& f) {
  plot::Panel pz{"pressure p [kPa]", {}};
  double z_hi = 0.0;
  for (const bevameter::PlateCurve& c : f.plates)
    for (double z : c.sinkage_m) z_hi = std::max(z_hi, z);
  const double lo = f.options.min_sinkage_m;
  const double hi = std::min(f.options.max_sinkage_m, z_hi);
  for (std::size_t i = 0; i < f.plates.size(); ++i) {
    const bevameter::PlateCurve& c = f.plates[i];
    const bevameter::LawCurve law = bevameter::bekker_curve(f.bekker, c.width_m, lo, hi);
    plot::add_measured_and_fit(pz, static_cast<int>(i), fmt::format("b {} m", c.width_m), c.sinkage_m, c.pressure_Pa,
                               "Bekker fit", law.x, law.y, 1e3, 1e-3);
  }
  plot::Panel tj{"shear stress tau [kPa]", {}};
  for (std::size_t i = 0; i < f.shears.size(); ++i) {
    const bevameter::ShearCurve& c = f.shears[i];
    double j_hi = 0.0;
    for (double j : c.displacement_m) j_hi = std::max(j_hi, j);
    const bevameter::LawCurve law = bevameter::janosi_curve(f.janosi.tau_max[i], f.janosi.K, j_hi);
    plot::add_measured_and_fit(tj, static_cast<int>(i) + 2, fmt::format("{:.4g} kPa", 1e-3 * c.normal_stress_Pa),
                               c.displacement_m, c.shear_stress_Pa, "Janosi fit", law.x, law.y, 1e3, 1e-3);
  }
  plot::write_png(plot::bevameter_figure(fmt::format("n {:.3f}, k_c {:.4g}, k_phi {:.4g}; c {:.4g} Pa, phi {:.2f} deg, K {:.3g} mm",
                                                     f.bekker.n, f.bekker.k_c, f.bekker.k_phi, f.coulomb.c, f.coulomb.phi_deg,
                                                     1e3 * f.janosi.K),
                                         std::move(pz), std::move(tj)),
                  path);
}

void print_text(const bevameter::SoilFit& f, const FitOptions& o) {
  const bevameter::BekkerFit& b = f.bekker;
  const bevameter::CoulombFit& c = f.coulomb;
  std::size_t samples = 0;
  for (const bevameter::PlateCurve& p : f.plates) samples += p.sinkage_m.size();
  std::size_t shear_samples = 0;
  for (const bevameter::ShearCurve& s : f.shears) shear_samples += s.displacement_m.size();
  fmt::print("# bevameter fit: {} ({} plates, {} samples), {} ({} normal stresses, {} samples)\n", o.plates, f.plates.size(),
             samples, o.shear, f.shears.size(), shear_samples);
  fmt::print("{:>12} {:>16} {:>22} {:>8}\n", "plate b [m]", "n (alone)", "k [N/m^(n+2)]", "fitted");
  for (const bevameter::PlateFit& p : b.plates)
    fmt::print("{:>12} {:>7.4f} +- {:<6.4f} {:>11.5g} +- {:<8.2g} {:>8}\n", p.width_m, p.n, p.n_se, p.k, p.k_se, p.fit_points);
  fmt::print("{:>16} {:>24}\n", "sigma [Pa]", "tau_max [Pa]");
  for (std::size_t i = 0; i < f.shears.size(); ++i)
    fmt::print("{:>16.6g} {:>12.6g} +- {:.3g}\n", f.shears[i].normal_stress_Pa, f.janosi.tau_max[i], f.janosi.tau_max_se[i]);
  fmt::print("n     = {:.5g} +- {:.3g}\n", b.n, b.n_se);
  fmt::print("k_c   = {:.6g} +- {:.3g} N/m^(n+1)\n", b.k_c, b.k_c_se);
  fmt::print("k_phi = {:.6g} +- {:.3g} N/m^(n+2)   (RMS ln residual {:.3g}, R^2(log) {:.5f})\n", b.k_phi, b.k_phi_se,
             b.rms_log_residual, b.r2_log);
  if (c.c_on_bound) fmt::print("c     = 0 (held: the free intercept is {:.4g} Pa)\n", c.c_free);
  else fmt::print("c     = {:.6g} +- {:.3g} Pa\n", c.c, c.c_se);
  fmt::print("phi   = {:.4f} +- {:.3g} deg\n", c.phi_deg, c.phi_se_deg);
  fmt::print("K     = {:.5g} +- {:.3g} m{}   (RMS residual {:.3g} Pa)\n", f.janosi.K, f.janosi.K_se,
             f.janosi.on_bound ? " (on its search bound)" : "", f.janosi.rms_residual_Pa);
  if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  if (!o.plot.empty()) fmt::print("wrote {}\n", o.plot);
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
  if (!o.plot.empty()) write_plot(o.plot, f);
  if (o.json) fmt::print("{}\n", bevameter::to_json(f, {o.plates, o.shear, o.out, o.plot}));
  else print_text(f, o);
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
