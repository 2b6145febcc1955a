// The repose test's reports (terra/dem/repose_report.hpp).
#include "terra/dem/repose_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/json.hpp"
#include "contact_json.hpp"
#include "terra/dem/bed_io.hpp"

namespace terra::dem {

// Side view: every sphere centre projected onto the x–z plane, and the fitted flank on both sides.
auto repose_figure(const ReposeResult& r, const ReposeSettings& o, double mean, double sd, std::size_t runs) -> plot::Figure {
  plot::Series spheres{"sphere centres (x-z projection)", {}, {}, true};
  spheres.marker_scale = 0.5;
  for (std::size_t i = 0; 3 * i + 2 < r.positions.size(); ++i) {
    spheres.x.push_back(1e3 * r.positions[3 * i]);
    spheres.y.push_back(1e3 * r.positions[3 * i + 2]);
  }
  const double b = std::tan(r.angle_deg * std::numbers::pi / 180.0);
  plot::Series line{fmt::format("fit {:.2f} deg", r.angle_deg), {}, {}};
  line.colour = 1;
  plot::Series line2{"", {}, {}};
  line2.colour = 1;
  for (double rr : {r.fit_r_min_m, r.fit_r_max_m}) {
    line.x.push_back(1e3 * rr);
    line.y.push_back(1e3 * (r.fit_intercept_m - b * rr));
    line2.x.push_back(-1e3 * rr);
    line2.y.push_back(1e3 * (r.fit_intercept_m - b * rr));
  }
  plot::Figure fig;
  fig.title = std::isfinite(sd) ? fmt::format("repose e {} mu_s {} mu_r {}: {:.2f} +- {:.2f} deg ({} runs)", o.restitution,
                                              o.static_friction, o.rolling_friction, mean, sd, runs)
                                : fmt::format("repose e {} mu_s {} mu_r {}: {:.2f} deg", o.restitution, o.static_friction,
                                              o.rolling_friction, mean);
  fig.xlabel = "x [mm]";
  fig.panels.push_back({"z [mm]", {spheres, line, line2}});
  fig.equal_aspect = true;
  fig.width_px = 1100;
  fig.height_px_per_panel = 500;
  fig.legend_width = 0.2;
  return fig;
}

void write_repose_vtk(const std::string& path, const ReposeResult& r, const ReposeSettings& s) {
  ParticleStore p;
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < r.radii.size(); ++i) {
    p.add({r.positions[3 * i], r.positions[3 * i + 1], r.positions[3 * i + 2]}, r.radii[i], s.density, 0);
    ids.push_back(static_cast<std::uint32_t>(i));
  }
  write_vtk(path, p, ids, r.simulated_time_s);
}

auto repose_json(const ReposeSeries& series, const ReposeSettings& st, const ReposeReportHead& h) -> std::string {
  const std::vector<ReposeResult>& results = series.runs;
  const std::size_t n = results.size();
    json::Value angles = json::Value::array();
  json::Value runs = json::Value::array();
  for (std::size_t k = 0; k < n; ++k) {
    const ReposeResult& r = results[k];
    angles.push_back(r.angle_deg);
    json::Value run;
    run["seed"] = h.first_seed + k;
    run["angle_deg"] = r.angle_deg;
    run["fit_r2"] = r.fit_r2;
    run["fit_points"] = r.fit_points;
    run["heap_height_m"] = r.heap_height_m;
    run["heap_radius_m"] = r.heap_radius_m;
    run["fill_height_m"] = r.fill_height_m;
    run["lift_start_s"] = r.lift_start_s;
    run["lift_energy_ratio"] = r.lift_energy_ratio;
    run["first_fill_height_m"] = r.first_fill_height_m;
    run["particles"] = r.particles;
    run["silhouette_angle_deg"] = r.silhouette_angle_deg;
    run["silhouette_angle_sd_deg"] = r.silhouette_angle_sd_deg;
    json::Value pr = json::Value::array(), pz = json::Value::array();
    for (std::size_t i = 0; i < r.profile_r_m.size(); ++i) {
      pr.push_back(r.profile_r_m[i]);
      pz.push_back(r.profile_z_m[i]);
    }
    run["profile_r_m"] = std::move(pr);
    run["profile_z_m"] = std::move(pz);
    run["simulated_time_s"] = r.simulated_time_s;
    run["steps"] = r.steps;
    run["wall_seconds"] = r.wall_seconds;
    runs.push_back(std::move(run));
  }
  json::Value settings;
  settings["coarse"] = h.coarse;
  settings["fill_from_settled"] = st.fill_from_settled;
  settings["restitution"] = st.restitution;
  settings["static_friction"] = st.static_friction;
  settings["rolling_friction"] = st.rolling_friction;
  settings["radius_m"] = st.radius;
  settings["radius_spread"] = st.radius_spread;
  settings["youngs_modulus_Pa"] = st.youngs_modulus;
  settings["poisson"] = st.poisson;
  settings["density_kg_m3"] = st.density;
  settings["cylinder_diameter_m"] = st.cylinder_diameter;
  settings["fill_height_m"] = st.fill_height;
  settings["lift_speed_m_s"] = st.lift_speed;
  settings["cylinder_static_friction"] = st.wall_static_friction;
  {
    const PairProperties fp = repose_floor_pair(st);  // the floor's contact as run
    settings["floor"] = std::string(floor_name(st.floor_contact));
    settings["floor_restitution"] = fp.restitution;
    settings["floor_static_friction"] = fp.friction;
    settings["floor_rolling_friction"] = fp.rolling_friction;
  }
  settings["bulk_fraction"] = st.bulk_fraction;
  settings["rayleigh_fraction"] = st.rayleigh_fraction;
  settings["settle_energy_ratio"] = st.settle_energy_ratio;
  settings["lift_energy_ratio"] = st.lift_energy_ratio;
  settings["lift_time_s"] = st.lift_time;
  settings["fill_static_friction"] = st.fill_static_friction;
  settings["fill_rolling_friction"] = st.fill_rolling_friction;
  settings["fit_inner"] = st.fit_inner;
  settings["fit_outer"] = st.fit_outer;
  add_contact_json(settings, st.contact);
  settings["time_step_s"] = results[0].time_step_s;
  json::Value j;
  j["angle_mean_deg"] = series.angle_mean_deg;
  j["angle_sd_deg"] = series.angle_sd_deg;
  j["angles_deg"] = std::move(angles);
  j["silhouette_angle_mean_deg"] = series.silhouette_mean_deg;
  j["silhouette_angle_sd_deg"] = series.silhouette_sd_deg;
  j["seeds"] = n;
  j["first_seed"] = h.first_seed;
  j["settings"] = std::move(settings);
  j["particles"] = results[0].particles;
  j["threads"] = h.threads;
  j["seconds"] = h.seconds;
  j["runs"] = std::move(runs);
  return json::dump(j, json::Digits::g10);
}

auto repose_text(const ReposeSeries& series, const ReposeSettings& st, const ReposeReportHead& h) -> std::string {
  const std::vector<ReposeResult>& results = series.runs;
  const std::size_t n = results.size();
  const double mean = series.angle_mean_deg, sd = series.angle_sd_deg;
  const double sil_mean = series.silhouette_mean_deg, sil_sd = series.silhouette_sd_deg;
  std::string out;
  out += fmt::format("# dem repose (cylinder method, paper 3.3.1){}: e {}, mu_s {}, mu_r {}; {} spheres of R {} mm, "
             "cylinder {} mm filled to {} mm, lifted at {:.3g} m/s; dt {:.3g} s\n",
             h.coarse ? ", coarse" : "", st.restitution, st.static_friction, st.rolling_friction, results[0].particles,
             1e3 * st.radius, 1e3 * st.cylinder_diameter, 1e3 * st.fill_height, st.lift_speed, results[0].time_step_s);
  out += fmt::format("{:>6} {:>10} {:>7} {:>11} {:>10} {:>10} {:>10} {:>8} {:>8}\n", "seed", "angle_deg", "fit_r2", "silhouette",
             "height_mm", "foot_mm", "fill_mm", "sim_s", "wall_s");
  for (std::size_t k = 0; k < n; ++k) {
    const ReposeResult& r = results[k];
    out += fmt::format("{:>6} {:>10.3f} {:>7.3f} {:>11.3f} {:>10.2f} {:>10.2f} {:>10.2f} {:>8.3f} {:>8.2f}\n",
               h.first_seed + k, r.angle_deg, r.fit_r2, r.silhouette_angle_deg, 1e3 * r.heap_height_m,
               1e3 * r.heap_radius_m, 1e3 * r.fill_height_m, r.simulated_time_s, r.wall_seconds);
  }
  if (std::isfinite(sd)) out += fmt::format("angle of repose: {:.3f} +- {:.3f} deg (mean +- sd of {} runs, {:.1f} s)\n", mean, sd, n, h.seconds);
  else out += fmt::format("angle of repose: {:.3f} deg (1 run, {:.1f} s)\n", mean, h.seconds);
  out += fmt::format("side silhouette (the seed's picture; 4 views, 8 flanks a run): {:.3f}{} deg\n", sil_mean,
             std::isfinite(sil_sd) ? fmt::format(" +- {:.3f}", sil_sd) : std::string{});
  return out;
}

}  // namespace terra::dem
