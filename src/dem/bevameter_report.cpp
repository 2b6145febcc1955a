// The virtual bevameter's reports (terra/dem/bevameter_report.hpp).
#include "terra/dem/bevameter_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "common/json.hpp"
#include "terra/bevameter/fit.hpp"
#include "terra/core/error.hpp"

namespace terra::dem {
namespace {

auto max_inertial_number(const BevameterResult& r) -> double {
  double imax = 0.0;
  for (const SinkageCurve& p : r.plates) imax = std::max(imax, p.max_inertial_number);
  return imax;
}

auto plate_json(const SinkageCurve& c) -> json::Value {
  json::Value j;
  j["width_m"] = c.width_m;
  j["length_m"] = c.length_m;
  j["speed_m_s"] = c.speed_m_s;
  j["x_m"] = c.x_m;
  j["run_particles"] = c.run_particles;
  j["n"] = c.n;
  j["n_se"] = c.n_se;
  j["k"] = c.k;
  j["k_se"] = c.k_se;
  j["fit_points"] = c.fit_points;
  j["max_inertial_number"] = c.max_inertial_number;
  j["simulated_s"] = c.simulated_s;
  j["steps"] = c.steps;
  j["wall_seconds"] = c.wall_seconds;
  j["sinkage_m"] = c.sinkage_m;
  j["pressure_Pa"] = c.pressure_Pa;
  return j;
}

auto plates_json(const std::vector<SinkageCurve>& plates) -> json::Value {
  json::Value list = json::Value::array();
  for (const SinkageCurve& c : plates) list.push_back(plate_json(c));
  return list;
}

// n, k_c, k_phi and their standard errors: the first keys of both JSON objects.
auto bekker_keys(const BekkerFit& b) -> json::Value {
  json::Value j;
  j["n"] = b.n;
  j["n_se"] = b.n_se;
  j["k_c"] = b.k_c;
  j["k_c_se"] = b.k_c_se;
  j["k_phi"] = b.k_phi;
  j["k_phi_se"] = b.k_phi_se;
  return j;
}

// The joint Bekker fit's lines beside n, k_c and k_phi.
auto bekker_json(const BekkerFit& b) -> json::Value {
  json::Value j;
  j["points"] = b.points;
  j["rms_log_residual"] = b.rms_log_residual;
  j["r2_log"] = b.r2_log;
  j["k"] = b.k;
  j["k_se"] = b.k_se;
  return j;
}

// The text table of the plates, and the lines of the joint Bekker fit (both outputs).
auto plate_table(const BevameterResult& r) -> std::string {
  std::string out;
  out += fmt::format("{:>10} {:>10} {:>16} {:>22} {:>8}\n", "plate b", "l [m]", "n (alone)", "k [N/m^(n+2)]", "max I");
  for (const SinkageCurve& p : r.plates)
    out += fmt::format("{:>10} {:>10} {:>7.3f} +- {:<5.3f} {:>11.4g} +- {:<8.2g} {:>8.2g}\n", p.width_m, p.length_m, p.n, p.n_se, p.k,
               p.k_se, p.max_inertial_number);
  return out;
}
auto bekker_lines(const BekkerFit& b) -> std::string {
  std::string out;
  out += fmt::format("n     = {:.4f} +- {:.4f}\n", b.n, b.n_se);
  out += fmt::format("k_c   = {:.5g} +- {:.3g} N/m^(n+1)\n", b.k_c, b.k_c_se);
  out += fmt::format("k_phi = {:.5g} +- {:.3g} N/m^(n+2)   (RMS ln residual {:.3f})\n", b.k_phi, b.k_phi_se, b.rms_log_residual);
  return out;
}

}  // namespace

auto bevameter_settings(const std::string& scale) -> BevameterSettings {
  if (scale == "smoke") return BevameterSettings::smoke();
  if (scale == "default") return BevameterSettings::default_scale();
  if (scale == "paper" || scale == "seed") return BevameterSettings::paper_scale();
  raise_field("scale", scale, "must be smoke, default or paper");
}

auto soil_toml(const BevameterResult& r, const BevameterReportHead& o) -> std::string {
  const BevameterSettings& s = r.settings;
  const BekkerFit& b = r.bekker;
  const CoulombFit& c = r.coulomb;
  std::string widths;
  for (std::size_t i = 0; i < r.plates.size(); ++i) {
    const SinkageCurve& p = r.plates[i];
    widths += fmt::format("{}b = {} m: n = {:.3f} +- {:.3f}, k = {:.4g} +- {:.2g} N/m^(n+2)", i ? "; " : "", p.width_m, p.n,
                          p.n_se, p.k, p.k_se);
  }
  std::string stresses;
  for (std::size_t i = 0; i < r.shears.size(); ++i) {
    const ShearCurve& h = r.shears[i];
    stresses += fmt::format("{}sigma = {:.4g} Pa: peak tau = {:.4g} +- {:.2g} Pa at j = {:.3g} m", i ? "; " : "",
                            h.normal_stress_Pa, h.peak_shear_stress_Pa, h.peak_se_Pa, h.peak_displacement_m);
  }
  bevameter::SoilFile f;
  f.name = fmt::format("DEM bin sand (virtual bevameter, {} scale, seed {})", o.scale, o.seed);
  f.source = fmt::format("terra dem bevameter --scale {} --seed {}", o.scale, o.seed);
  f.density_kg_m3 = r.bulk_density_kg_m3;
  f.density_note = "(the settled bed's bulk density)";
  f.header = {
      "DEM virtual bevameter on the soil bin's sand, Bekker form. SI units.",
      fmt::format("terra dem bevameter --scale {} --seed {} (include/terra/dem/bevameter.hpp); {:.0f} s on {} thread{}.", o.scale, o.seed,
                  r.wall_seconds, o.threads, o.threads == 1 ? "" : "s"),
      fmt::format("Bed: {} spheres of R {} mm (+-{:.0f} %), E {:.3g} Pa, mu_s {}, mu_r {}, e {}; bin {} x {} m, surface {:.4f} m.",
                  r.bed.particles, 1e3 * s.bed.radius, 100.0 * s.bed.radius_spread, s.bed.youngs_modulus, s.bed.static_friction,
                  s.bed.rolling_friction, s.bed.restitution, s.bed.length, s.bed.width, r.bed.surface_z_m),
      fmt::format("Plate sinkage at {} m/s, l = {} b, fitted over {} <= z <= {} m: {}.", s.sinkage_speed, s.plate_aspect,
                  s.fit_min_sinkage, s.max_sinkage, widths),
      fmt::format("Joint fit p = (k_c/b + k_phi) z^n: {} bins, RMS of ln residuals {:.3f}, R^2(log) {:.4f}.", b.points,
                  b.rms_log_residual, b.r2_log),
      fmt::format("Direct shear (grouser tray {} x {} m, grousers {} m, at {} m/s over {} m): {}.", s.shear_length, s.shear_width,
                  s.grouser_height, s.shear_speed, s.shear_travel, stresses),
      fmt::format("Mohr-Coulomb through the peaks: RMS {:.3g} Pa{}; through the Janosi asymptotes: c {:.4g} Pa, phi {:.2f} deg.",
                  c.rms_residual_Pa,
                  c.c_on_bound ? fmt::format(" (free intercept {:.4g} Pa < 0: held at 0)", c.c_free) : std::string{},
                  r.coulomb_asymptote.c, r.coulomb_asymptote.phi_deg),
      fmt::format("Janosi K with tau_max at the peaks: {} bins, RMS residual {:.3g} Pa{}; with free tau_max: K {:.4g} m.",
                  r.janosi.points, r.janosi.rms_residual_Pa, r.janosi.on_bound ? " (K ON ITS SEARCH BOUND)" : "", r.janosi_free.K),
      "Coarse-scale bias (include/terra/dem/bevameter.hpp, validation/dem/compare_smoke): few grains across the plates and the tray,",
      "the floor under the wide plate, a shear band ~10 grain diameters thick (K scales with the grain size).",
  };
  return bevameter::soil_toml(b, c, r.janosi, f);
}

auto bevameter_figures(const BevameterResult& r, const BevameterReportHead& o, const std::string& path) -> std::vector<plot::NamedFigure> {
  // p–z and τ–j (both against mm), stacked.
  plot::Panel pz{"pressure p [kPa]", {}};
  for (std::size_t i = 0; i < r.plates.size(); ++i) {
    const SinkageCurve& c = r.plates[i];
    const bevameter::LawCurve law = bevameter::bekker_curve(r.bekker, c.width_m, r.settings.fit_min_sinkage, r.settings.max_sinkage);
    plot::add_measured_and_fit(pz, static_cast<int>(i), fmt::format("b {} m", c.width_m), c.sinkage_m, c.pressure_Pa,
                               "Bekker fit", law.x, law.y, 1e3, 1e-3);
  }
  plot::Panel tj{"shear stress tau [kPa]", {}};
  for (std::size_t i = 0; i < r.shears.size(); ++i) {
    const ShearCurve& c = r.shears[i];
    const bevameter::LawCurve law = bevameter::janosi_curve(c.peak_shear_stress_Pa, r.janosi.K, r.settings.shear_travel);
    plot::add_measured_and_fit(tj, static_cast<int>(i) + 2, fmt::format("{:.1f} kPa", 1e-3 * c.normal_stress_Pa),
                               c.displacement_m, c.shear_stress_Pa, "Janosi fit", law.x, law.y, 1e3, 1e-3);
  }
  if (!r.settings.shear) {
    plot::Figure fig;
    fig.title = fmt::format("{}, seed {}, plates at {} m/s (max inertial number {:.2g}): n {:.3f}, k_c {:.3g}, k_phi {:.3g}",
                            o.scale, o.seed, r.settings.sinkage_speed, max_inertial_number(r), r.bekker.n, r.bekker.k_c, r.bekker.k_phi);
    fig.xlabel = "sinkage z [mm]";
    fig.panels = {std::move(pz)};
    fig.width_px = 1200;
    fig.height_px_per_panel = 560;
    fig.legend_width = 0.22;
    return {{path, std::move(fig)}};
  }
  std::vector<plot::NamedFigure> out;
  out.push_back({path, plot::bevameter_figure(fmt::format("{}, seed {}: n {:.3f}, k_c {:.3g}, k_phi {:.3g}; c {:.3g} Pa, phi {:.1f} deg, K {:.1f} mm",
                                                          o.scale, o.seed, r.bekker.n, r.bekker.k_c, r.bekker.k_phi, r.coulomb.c,
                                                          r.coulomb.phi_deg, 1e3 * r.janosi.K),
                                              std::move(pz), std::move(tj))});

  // Mohr–Coulomb: τ_max (and the peaks) against σ with the fitted line.
  plot::Series peaks{"peak (fitted)", {}, {}, true};
  plot::Series pts{"free asymptote", {}, {}, true};
  pts.colour = 3;
  double smax = 0.0;
  for (const ShearCurve& c : r.shears) {
    pts.x.push_back(1e-3 * c.normal_stress_Pa);
    pts.y.push_back(1e-3 * c.tau_max_Pa);
    peaks.x.push_back(1e-3 * c.normal_stress_Pa);
    peaks.y.push_back(1e-3 * c.peak_shear_stress_Pa);
    smax = std::max(smax, c.normal_stress_Pa);
  }
  plot::Series line{fmt::format("phi {:.1f} deg", r.coulomb.phi_deg), {0.0, 1.1e-3 * smax},
                    {1e-3 * bevameter::coulomb_strength(r.coulomb, 0.0), 1e-3 * bevameter::coulomb_strength(r.coulomb, 1.1 * smax)}};
  line.colour = 1;
  plot::Figure mc;
  mc.title = fmt::format("Mohr-Coulomb ({}, seed {}): c {}, phi {:.2f} +- {:.2f} deg", o.scale, o.seed,
                         std::isfinite(r.coulomb.c_se) ? fmt::format("{:.3g} +- {:.2g} Pa", r.coulomb.c, r.coulomb.c_se)
                                                       : std::string("0 (held)"),
                         r.coulomb.phi_deg, r.coulomb.phi_se_deg);
  mc.xlabel = "normal stress sigma [kPa]";
  mc.panels.push_back({"shear strength [kPa]", {peaks, pts, line}});
  mc.width_px = 900;
  mc.legend_width = 0.26;
  mc.height_px_per_panel = 600;
  const std::filesystem::path p(path);
  out.push_back({(p.parent_path() / (p.stem().string() + "-coulomb" + p.extension().string())).string(), std::move(mc)});
  return out;
}

auto bevameter_json(const BevameterResult& r, const BevameterReportHead& o) -> std::string {
  const BekkerFit& b = r.bekker;
  const CoulombFit& c = r.coulomb;
  auto coulomb_json = [](const CoulombFit& f) {
    json::Value j;
    j["c"] = f.c;
    j["c_se"] = f.c_se;
    j["phi_deg"] = f.phi_deg;
    j["phi_se_deg"] = f.phi_se_deg;
    j["c_on_bound"] = f.c_on_bound;
    j["c_free"] = f.c_free;
    j["c_free_se"] = f.c_free_se;
    j["phi_free_deg"] = f.phi_free_deg;
    j["phi_free_se_deg"] = f.phi_free_se_deg;
    j["rms_residual_Pa"] = f.rms_residual_Pa;
    return j;
  };
  auto janosi_json = [](const JanosiFit& f) {
    json::Value j;
    j["K"] = f.K;
    j["K_se"] = f.K_se;
    j["fixed_tau_max"] = f.fixed_tau_max;
    j["tau_max_Pa"] = f.tau_max;
    j["tau_max_se_Pa"] = f.tau_max_se;
    j["points"] = f.points;
    j["rms_residual_Pa"] = f.rms_residual_Pa;
    j["on_bound"] = f.on_bound;
    return j;
  };
  json::Value shears = json::Value::array();
  for (const ShearCurve& h : r.shears) {
    json::Value sj;
    sj["target_normal_stress_Pa"] = h.target_normal_stress_Pa;
    sj["x_m"] = h.x_m;
    sj["normal_stress_Pa"] = h.normal_stress_Pa;
    sj["peak_shear_stress_Pa"] = h.peak_shear_stress_Pa;
    sj["peak_se_Pa"] = h.peak_se_Pa;
    sj["peak_displacement_m"] = h.peak_displacement_m;
    sj["tau_max_Pa"] = h.tau_max_Pa;
    sj["tau_max_se_Pa"] = h.tau_max_se_Pa;
    sj["bulldozing_fraction"] = h.bulldozing_fraction;
    sj["side_fraction"] = h.side_fraction;
    sj["embedment_m"] = h.embedment_m;
    sj["inertial_number"] = h.inertial_number;
    sj["simulated_s"] = h.simulated_s;
    sj["steps"] = h.steps;
    sj["wall_seconds"] = h.wall_seconds;
    sj["displacement_m"] = h.displacement_m;
    sj["shear_stress_Pa"] = h.shear_stress_Pa;
    sj["normal_stress_series_Pa"] = h.normal_stress_series_Pa;
    sj["rise_m"] = h.rise_m;
    shears.push_back(std::move(sj));
  }
  json::Value speed(nullptr);
  if (r.speed_checked) {
    speed["plate"] = plate_json(r.half_speed);
    speed["mean_change"] = r.speed_check_mean_change;
    speed["rms_change"] = r.speed_check_rms_change;
  }
  json::Value j = bekker_keys(b);
  j["c"] = c.c;
  j["c_se"] = c.c_se;
  j["phi_deg"] = c.phi_deg;
  j["phi_se_deg"] = c.phi_se_deg;
  j["K"] = r.janosi.K;
  j["K_se"] = r.janosi.K_se;
  j["density_kg_m3"] = r.bulk_density_kg_m3;
  j["bekker"] = bekker_json(b);
  j["janosi"] = janosi_json(r.janosi);
  j["janosi_free"] = janosi_json(r.janosi_free);
  j["coulomb"] = coulomb_json(c);
  j["coulomb_asymptote"] = coulomb_json(r.coulomb_asymptote);
  j["plates"] = plates_json(r.plates);
  j["shears"] = std::move(shears);
  j["speed_check"] = std::move(speed);
  json::Value bj;
  bj["particles"] = r.bed.particles;
  bj["surface_z_m"] = r.bed.surface_z_m;
  bj["time_step_s"] = r.bed.time_step_s;
  bj["settle_time_s"] = r.bed.settle_time_s;
  bj["from_cache"] = r.bed.from_cache;
  bj["checkpoint"] = o.bed;
  j["bed"] = std::move(bj);
  j["scale"] = o.scale;
  j["seed"] = o.seed;
  j["threads"] = o.threads;
  j["runs"] = r.runs;
  j["runs_from_store"] = r.runs_from_store;
  j["seconds"] = r.wall_seconds;
  j["soil_file"] = o.soil_file;
  j["soil_file_valid"] = o.soil_file_error.empty();
  j["soil_file_error"] = o.soil_file_error.empty() ? json::Value(nullptr) : json::Value(o.soil_file_error);
  j["plot"] = o.plot.empty() ? json::Value(nullptr) : json::Value(o.plot);
  return json::dump(j, json::Digits::g10);
}

auto bevameter_text(const BevameterResult& r, const BevameterReportHead& o) -> std::string {
  const BekkerFit& b = r.bekker;
  const CoulombFit& c = r.coulomb;
  std::string out;
    out += fmt::format("# dem bevameter, {} scale, seed {}: {} spheres of R {} mm, surface {:.4f} m; {:.0f} s\n", o.scale, o.seed,
             r.bed.particles, 1e3 * r.settings.bed.radius, r.bed.surface_z_m, r.wall_seconds);
  out += plate_table(r);
  out += fmt::format("{:>12} {:>12} {:>20} {:>10} {:>12} {:>10} {:>10}\n", "sigma [Pa]", "measured", "peak tau [Pa]", "at j [mm]",
             "asymptote", "front", "sides");
  for (const ShearCurve& h : r.shears)
    out += fmt::format("{:>12.4g} {:>12.4g} {:>10.4g} +- {:<6.2g} {:>10.1f} {:>12.4g} {:>10.3f} {:>10.3f}\n", h.target_normal_stress_Pa,
               h.normal_stress_Pa, h.peak_shear_stress_Pa, h.peak_se_Pa, 1e3 * h.peak_displacement_m, h.tau_max_Pa,
               h.bulldozing_fraction, h.side_fraction);
  out += bekker_lines(b);
  if (c.c_on_bound) out += fmt::format("c     = 0 (held: the free intercept is {:.4g} Pa)\n", c.c_free);
  else out += fmt::format("c     = {:.4g} +- {:.3g} Pa\n", c.c, c.c_se);
  out += fmt::format("phi   = {:.2f} +- {:.2f} deg   (through the Janosi asymptotes: c {:.4g} Pa, phi {:.2f} deg)\n", c.phi_deg,
             c.phi_se_deg, r.coulomb_asymptote.c, r.coulomb_asymptote.phi_deg);
  out += fmt::format("K     = {:.4g} +- {:.3g} m{}   (with free asymptotes: {:.4g} m)\n", r.janosi.K, r.janosi.K_se,
             r.janosi.on_bound ? " (on its search bound)" : "", r.janosi_free.K);
  if (r.speed_checked)
    out += fmt::format("half speed: pressure changes by {:+.1f} % on average (RMS {:.1f} %)\n", 100.0 * r.speed_check_mean_change,
               100.0 * r.speed_check_rms_change);
  return out;
}

auto plates_only_json(const BevameterResult& r, const BevameterReportHead& o) -> std::string {
  const BekkerFit& b = r.bekker;
  const double imax = max_inertial_number(r);
  json::Value j = bekker_keys(b);
  j["sinkage_speed_m_s"] = r.settings.sinkage_speed;
  j["max_inertial_number"] = imax;
  j["bekker"] = bekker_json(b);
  j["plates"] = plates_json(r.plates);
  json::Value bj;
  bj["particles"] = r.bed.particles;
  bj["surface_z_m"] = r.bed.surface_z_m;
  bj["checkpoint"] = o.bed;
  j["bed"] = std::move(bj);
  j["scale"] = o.scale;
  j["seed"] = o.seed;
  j["runs"] = r.runs;
  j["runs_from_store"] = r.runs_from_store;
  j["seconds"] = r.wall_seconds;
  j["plot"] = o.plot.empty() ? json::Value(nullptr) : json::Value(o.plot);
  return json::dump(j, json::Digits::g10);
}

auto plates_only_text(const BevameterResult& r, const BevameterReportHead& o) -> std::string {
  const double imax = max_inertial_number(r);
  std::string out;
  out += fmt::format("# dem bevameter --plates-only, {} scale, seed {}: plates at {} m/s (max inertial number {:.2g}); {:.0f} s\n",
             o.scale, o.seed, r.settings.sinkage_speed, imax, r.wall_seconds);
  out += plate_table(r);
  out += bekker_lines(r.bekker);
  out += fmt::format("(no soil file: --plates-only runs no direct shear)\n");
  return out;
}

}  // namespace terra::dem
