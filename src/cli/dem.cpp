// terra dem collide: one binary collision with the seed's DEM contact law (Chung & Ooi 2011).
// terra dem bench: the many-sphere engine on a settled bed (a LAMMPS data file), timed.
// terra dem repose: the angle of repose by the cylinder method (seed §3.3.1), over seeds.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "common/json.hpp"
#include "terra/dem/bed_io.hpp"
#include "terra/dem/bench.hpp"
#include "terra/dem/collision.hpp"
#include "terra/dem/repose.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::cli {
namespace {

struct CollideOptions {
  dem::CollisionSetup s;
  bool json = false;
};

void check(const CollideOptions& o) {
  const dem::CollisionSetup& s = o.s;
  if (!(s.radius > 0.0 && std::isfinite(s.radius))) raise_field("--radius", num(s.radius), "must be > 0 (m)");
  if (!(s.youngs_modulus > 0.0 && std::isfinite(s.youngs_modulus)))
    raise_field("--youngs-modulus", num(s.youngs_modulus), "must be > 0 (Pa)");
  if (!(s.poisson > -1.0 && s.poisson < 0.5)) raise_field("--poisson", num(s.poisson), "must satisfy -1 < nu < 0.5");
  if (!(s.density > 0.0 && std::isfinite(s.density))) raise_field("--density", num(s.density), "must be > 0 (kg/m^3)");
  if (!(s.speed > 0.0 && std::isfinite(s.speed))) raise_field("--speed", num(s.speed), "must be > 0 (m/s)");
  if (!(s.angle_deg >= 0.0 && s.angle_deg < 90.0))
    raise_field("--angle", num(s.angle_deg), "must satisfy 0 <= angle < 90 (degrees from the normal)");
  if (!(s.restitution > 0.0 && s.restitution <= 1.0))
    raise_field("--restitution", num(s.restitution), "must satisfy 0 < e <= 1");
  if (!(s.friction >= 0.0 && std::isfinite(s.friction))) raise_field("--friction", num(s.friction), "must be >= 0");
  if (!(s.rolling_friction >= 0.0 && std::isfinite(s.rolling_friction)))
    raise_field("--rolling-friction", num(s.rolling_friction), "must be >= 0");
  if (!std::isfinite(s.spin)) raise_field("--spin", num(s.spin), "must be finite (rad/s)");
  if (!(s.steps_per_contact >= 10 && s.steps_per_contact <= 100000))
    raise_field("--steps", num(s.steps_per_contact), "must satisfy 10 <= steps <= 100000");
}

void run_collide(const CollideOptions& o) {
  check(o);
  const dem::CollisionResult r = dem::collide(o.s);
  const dem::CollisionSetup& s = o.s;
  if (o.json) {
    json::Value j;
    j["geometry"] = s.plane ? "sphere-plane" : "sphere-sphere";
    j["radius_m"] = s.radius;
    j["youngs_modulus_Pa"] = s.youngs_modulus;
    j["poisson"] = s.poisson;
    j["density_kg_m3"] = s.density;
    j["speed_m_s"] = s.speed;
    j["angle_deg"] = s.angle_deg;
    j["restitution_in"] = s.restitution;
    j["friction"] = s.friction;
    j["rolling_friction"] = s.rolling_friction;
    j["spin_in_rad_s"] = s.spin;
    j["max_overlap_m"] = r.max_overlap;
    j["max_force_N"] = r.max_force;
    j["contact_time_s"] = r.contact_time;
    j["restitution_out"] = r.restitution;
    j["tangential_restitution"] = r.tangential_restitution;
    j["spin_out_rad_s"] = r.spin_out;
    j["tangential_velocity_out_m_s"] = r.tangential_velocity_out;
    j["time_step_s"] = r.time_step;
    j["steps"] = r.steps;
    j["hertz_max_overlap_m"] = r.hertz_max_overlap;
    j["hertz_max_force_N"] = r.hertz_max_force;
    j["hertz_contact_time_s"] = r.hertz_contact_time;
    fmt::print("{}\n", dump(j));
    return;
  }
  fmt::print("# dem collide: {}, R {} m, E {} Pa, nu {}, rho {} kg/m^3, V {} m/s at {} deg; e {}, mu {}, mu_r {}\n",
             s.plane ? "sphere on rigid plane" : "two spheres", s.radius, s.youngs_modulus, s.poisson, s.density,
             s.speed, s.angle_deg, s.restitution, s.friction, s.rolling_friction);
  fmt::print("{:<24} {:>14} {:>14}\n", "", "DEM", "Hertz (elastic)");
  fmt::print("{:<24} {:>14.6g} {:>14.6g}\n", "max overlap [um]", r.max_overlap * 1e6, r.hertz_max_overlap * 1e6);
  fmt::print("{:<24} {:>14.6g} {:>14.6g}\n", "max normal force [N]", r.max_force, r.hertz_max_force);
  fmt::print("{:<24} {:>14.6g} {:>14.6g}\n", "contact time [us]", r.contact_time * 1e6, r.hertz_contact_time * 1e6);
  fmt::print("{:<24} {:>14.6g}\n", "restitution out", r.restitution);
  if (std::isfinite(r.tangential_restitution))
    fmt::print("{:<24} {:>14.6g}\n", "tangential restitution", r.tangential_restitution);
  fmt::print("{:<24} {:>14.6g}\n", "spin out [rad/s]", r.spin_out);
  fmt::print("{:<24} {:>14.6g}\n", "tangential v out [m/s]", r.tangential_velocity_out);
  fmt::print("{:<24} {:>14.6g}  ({} steps, dt = t_c/{})\n", "time step [s]", r.time_step, r.steps,
             s.steps_per_contact);
}

// --- bench ---------------------------------------------------------------------------------------

struct BenchOptions {
  std::string data;
  long long steps = 2000;
  int threads = 1;
  double dt = 5e-6;
  double skin = 4e-4;
  std::string replicate = "1,1";
  std::string scheme = "gather";
  std::string vtk;
  bool json = false;
  bool progress = false;
  double youngs_modulus = 2e8;
  double poisson = 0.3;
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0.1;
  double gravity = 9.81;
};

auto parse_replicate(const std::string& v) -> std::pair<int, int> {
  const auto c = v.find(',');
  auto count = [&](const std::string& t) -> int {
    std::size_t used = 0;
    int k = 0;
    try {
      k = std::stoi(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || t.empty() || k < 1 || k > 64)
      raise_field("--replicate", v, "must be NX,NY with integers 1 <= NX, NY <= 64");
    return k;
  };
  if (c == std::string::npos) raise_field("--replicate", v, "must be NX,NY with integers 1 <= NX, NY <= 64");
  return {count(v.substr(0, c)), count(v.substr(c + 1))};
}

void check(const BenchOptions& o) {
  std::error_code ec;
  if (o.data.empty() || !std::filesystem::is_regular_file(o.data, ec))
    raise_field("--data", o.data, "must be a readable LAMMPS data file (atom_style sphere)", o.data);
  if (o.scheme != "gather" && o.scheme != "buffers") raise_field("--scheme", o.scheme, "must be gather or buffers");
}

// The library's field names as this command's options ("youngs modulus": --youngs-modulus).
auto bench_option(std::string_view field) -> std::string {
  std::string o = "--";
  for (const char c : field) o += c == ' ' ? '-' : c;
  return o;
}

void run_bench(const BenchOptions& o) {
  check(o);
  dem::BenchSettings s;
  s.data = o.data;
  s.steps = o.steps;
  s.threads = o.threads;
  s.dt = o.dt;
  s.skin = o.skin;
  std::tie(s.replicate_x, s.replicate_y) = parse_replicate(o.replicate);
  s.buffers = o.scheme == "buffers";
  s.vtk = o.vtk;
  s.youngs_modulus = o.youngs_modulus;
  s.poisson = o.poisson;
  s.restitution = o.restitution;
  s.friction = o.friction;
  s.rolling_friction = o.rolling_friction;
  s.gravity = o.gravity;
  dem::validate(s, bench_option);  // the ranges, named by the options

  const bool show = o.progress || isatty(fileno(stderr)) != 0;
  const bool tty = isatty(fileno(stderr)) != 0;
  double last = 0.0;
  const dem::BenchResult r = dem::run_bench(s, [&](long long k, double el, std::size_t n) {
    if (!show || el - last < 1.0) return;
    last = el;
    const double rate = static_cast<double>(k) * static_cast<double>(n) / el;
    fmt::print(stderr, "{}dem bench: step {}/{} ({:.0f} %), {:.3g} particle-steps/s, {:.0f} s left{}", tty ? "\r" : "", k,
               o.steps, 100.0 * static_cast<double>(k) / static_cast<double>(o.steps), rate,
               el * static_cast<double>(o.steps - k) / static_cast<double>(k), tty ? "" : "\n");
    std::fflush(stderr);
  });
  if (show && tty) fmt::print(stderr, "\r{:80}\r", "");
  const double rate = r.particle_steps_per_second;
  if (o.json) {
    json::Value j;
    j["particles"] = r.particles;
    j["steps"] = o.steps;
    j["threads"] = o.threads;
    j["scheme"] = o.scheme;
    j["replicate"] = {s.replicate_x, s.replicate_y};
    j["dt_s"] = o.dt;
    j["rayleigh_fraction"] = o.dt / r.rayleigh_step_s;
    j["seconds"] = r.seconds;
    j["cpu_seconds"] = r.cpu_seconds;
    j["setup_seconds"] = r.setup_seconds;
    j["particle_steps_per_second"] = rate;
    j["ns_per_particle_step"] = 1e9 / rate;
    j["contacts_per_particle"] = r.contacts_per_particle;
    j["floor_contacts"] = r.floor_contacts;
    j["neighbor_entries_per_particle"] = r.neighbor_entries_per_particle;
    j["neighbor_builds"] = r.neighbor_builds;
    j["kinetic_energy_J"] = r.kinetic_energy_J;
    fmt::print("{}\n", dump(j));
    return;
  }
  fmt::print("# dem bench: {} spheres ({} x {} tiles of {}), {} steps of {} s ({:.3g} of the Rayleigh time), {} thread{}, {} scheme\n",
             r.particles, s.replicate_x, s.replicate_y, o.data, o.steps, o.dt, o.dt / r.rayleigh_step_s, o.threads,
             o.threads == 1 ? "" : "s", o.scheme);
  fmt::print("{:<28} {:>14.6g}\n", "particle-steps per second", rate);
  fmt::print("{:<28} {:>14.6g}\n", "ns per particle-step", 1e9 / rate);
  fmt::print("{:<28} {:>14.6g}\n", "seconds (steps only)", r.seconds);
  fmt::print("{:<28} {:>14.6g}\n", "setup seconds", r.setup_seconds);
  fmt::print("{:<28} {:>14.6g}\n", "contacts per particle", r.contacts_per_particle);
  fmt::print("{:<28} {:>14}\n", "floor contacts", r.floor_contacts);
  fmt::print("{:<28} {:>14}\n", "neighbour builds", r.neighbor_builds);
  fmt::print("{:<28} {:>14.6g}\n", "kinetic energy [J]", r.kinetic_energy_J);
  if (!o.vtk.empty()) fmt::print("wrote {}\n", o.vtk);
}


// --- repose --------------------------------------------------------------------------------------

struct ReposeOptions {
  double restitution = dem::paper::sand_restitution;
  double static_friction = dem::paper::sand_static_friction;
  double rolling_friction = dem::paper::sand_rolling_friction;
  int seeds = 4;
  long long first_seed = 1;
  bool coarse = false;
  bool fill_settled = false;
  int threads = 1;
  bool json = false;
  std::string plot = "repose.png";
  bool no_plot = false;
  std::string vtk;
  std::string monitor;  // prefix: PREFIX.seed<k>.csv
  double max_time = 0.0;  // 0: the settings' cap
  double youngs_modulus = std::numeric_limits<double>::quiet_NaN();  // NaN: the scale's
  double radius = std::numeric_limits<double>::quiet_NaN();          // NaN: the scale's
  double fill_height = std::numeric_limits<double>::quiet_NaN();     // NaN: the scale's
  double lift_speed = dem::ReposeSettings{}.lift_speed;
  double cylinder_friction = dem::ReposeSettings{}.wall_static_friction;
  double floor_friction = dem::ReposeSettings{}.floor_static_friction;
  double floor_rolling_friction = dem::ReposeSettings{}.floor_rolling_friction;
  std::string floor;  // empty: the scale's (sand at full size, steel with --coarse)
  bool floor_friction_given = false;  // --floor-friction on the command line
  bool floor_rolling_given = false;   // --floor-rolling-friction on the command line
  double radius_spread = dem::ReposeSettings{}.radius_spread;
  double time_step_fraction = dem::ReposeSettings{}.rayleigh_fraction;
  double lift_energy_ratio = dem::ReposeSettings{}.lift_energy_ratio;
  double lift_time = dem::ReposeSettings{}.lift_time;
  double fill_friction = dem::ReposeSettings{}.fill_static_friction;
  double fill_rolling_friction = dem::ReposeSettings{}.fill_rolling_friction;
  bool progress = false;
};

void check_output_file(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (path.empty()) raise_field(option, "''", "must name a file");
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) raise_field(option, path, "must be a file in an existing directory");
}

void check(const ReposeOptions& o) {
  if (!(o.restitution > 0.0 && o.restitution <= 1.0)) raise_field("--restitution", num(o.restitution), "must satisfy 0 < e <= 1");
  auto nonnegative = [](const char* option, double v) {
    if (!(v >= 0.0 && std::isfinite(v))) raise_field(option, num(v), "must be >= 0");
  };
  nonnegative("--static-friction", o.static_friction);
  nonnegative("--rolling-friction", o.rolling_friction);
  if (!(o.seeds >= 1 && o.seeds <= 1000)) raise_field("--seeds", num(o.seeds), "must satisfy 1 <= seeds <= 1000");
  if (!(o.first_seed >= 0 && o.first_seed <= 4000000000LL))
    raise_field("--first-seed", num(static_cast<double>(o.first_seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  if (!o.no_plot) check_output_file("--plot", o.plot);
  if (!o.vtk.empty()) check_output_file("--vtk", o.vtk);
  if (!o.monitor.empty()) check_output_file("--monitor", o.monitor);
  if (!(o.max_time >= 0.0 && std::isfinite(o.max_time))) raise_field("--max-time", num(o.max_time), "must be > 0 (s; 0: the default cap)");
  if (!std::isnan(o.youngs_modulus) && !(o.youngs_modulus >= 1e5 && o.youngs_modulus <= 1e12))
    raise_field("--youngs-modulus", num(o.youngs_modulus), "must satisfy 1e5 <= E <= 1e12 (Pa)");
  if (!std::isnan(o.radius) && !(o.radius > 0.0 && o.radius <= 0.01)) raise_field("--radius", num(o.radius), "must satisfy 0 < R <= 0.01 (m)");
  if (!std::isnan(o.fill_height) && !(o.fill_height > 0.0 && o.fill_height < 0.25))
    raise_field("--fill-height", num(o.fill_height), "must satisfy 0 < h < 0.25 (m, below the cylinder's top)");
  if (!(o.lift_speed >= 0.01 && o.lift_speed <= 10.0)) raise_field("--lift-speed", num(o.lift_speed), "must satisfy 0.01 <= v <= 10 (m/s)");
  nonnegative("--cylinder-friction", o.cylinder_friction);
  nonnegative("--floor-friction", o.floor_friction);
  nonnegative("--floor-rolling-friction", o.floor_rolling_friction);
  if (!o.floor.empty() && o.floor != "steel" && o.floor != "sand") raise_field("--floor", o.floor, "must be steel or sand");
  if (o.floor == "sand" && (o.floor_friction_given || o.floor_rolling_given))
    raise_field("--floor", o.floor,
                "must not be given with --floor-friction or --floor-rolling-friction (a sand floor has the sand's own contact)");
  if (o.floor.empty() && (o.floor_friction_given || o.floor_rolling_given) && !o.coarse)
    raise_field(o.floor_friction_given ? "--floor-friction" : "--floor-rolling-friction",
                num(o.floor_friction_given ? o.floor_friction : o.floor_rolling_friction),
                "must come with --floor steel (at full size the default floor is of the same sand, whose contact is the sand's own)");
  if (!(o.radius_spread >= 0.0 && o.radius_spread < 0.5))
    raise_field("--radius-spread", num(o.radius_spread), "must satisfy 0 <= s < 0.5 (radii uniform in R (1 +- s))");
  if (!(o.time_step_fraction > 0.0 && o.time_step_fraction <= 0.5))
    raise_field("--time-step-fraction", num(o.time_step_fraction), "must satisfy 0 < f <= 0.5 (of the Rayleigh time)");
  if (!(o.lift_energy_ratio > 0.0 && o.lift_energy_ratio <= 1e3))
    raise_field("--lift-energy-ratio", num(o.lift_energy_ratio), "must satisfy 0 < r <= 1000 (kinetic energy per sphere / (m g R))");
  const double cap = o.max_time > 0.0 ? o.max_time : (o.coarse ? dem::ReposeSettings::coarse() : dem::ReposeSettings{}).max_time;
  if (!(std::isfinite(o.lift_time) && o.lift_time < cap))
    raise_field("--lift-time", num(o.lift_time),
                fmt::format("must be below the time cap {} s (simulated; < 0: by --lift-energy-ratio)", num(cap)));
  auto fill = [](const char* option, double v) {
    if (!(std::isfinite(v) && (v >= 0.0 || v == -1.0)))
      raise_field(option, num(v), "must be >= 0 (or -1: the sand's own)");
  };
  fill("--fill-friction", o.fill_friction);
  fill("--fill-rolling-friction", o.fill_rolling_friction);
}

// Side view: every sphere centre projected onto the x–z plane, and the fitted flank on both sides.
void write_side_view(const std::string& path, const dem::ReposeResult& r, const ReposeOptions& o, double mean, double sd,
                     std::size_t runs) {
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
  plot::write_png(fig, path);
}

void run_repose_cli(const ReposeOptions& o) {
  check(o);
  dem::ReposeSettings st = o.coarse ? dem::ReposeSettings::coarse() : dem::ReposeSettings{};
  st.restitution = o.restitution;
  st.static_friction = o.static_friction;
  st.rolling_friction = o.rolling_friction;
  st.fill_from_settled = o.fill_settled;
  if (o.max_time > 0.0) st.max_time = o.max_time;
  if (!std::isnan(o.youngs_modulus)) st.youngs_modulus = o.youngs_modulus;
  if (!std::isnan(o.radius)) st.radius = o.radius;
  if (!std::isnan(o.fill_height)) st.fill_height = o.fill_height;
  st.lift_speed = o.lift_speed;
  st.wall_static_friction = o.cylinder_friction;
  st.floor_static_friction = o.floor_friction;
  st.floor_rolling_friction = o.floor_rolling_friction;
  if (!o.floor.empty()) st.floor_contact = o.floor == "sand" ? dem::ReposeSettings::Floor::sand : dem::ReposeSettings::Floor::steel;
  st.radius_spread = o.radius_spread;
  st.rayleigh_fraction = o.time_step_fraction;
  st.lift_energy_ratio = o.lift_energy_ratio;
  st.lift_time = o.lift_time;
  st.fill_static_friction = o.fill_friction;
  st.fill_rolling_friction = o.fill_rolling_friction;
  const std::size_t n = static_cast<std::size_t>(o.seeds);
  Progress line(o.progress);
  dem::ReposeSeries series;
  std::exception_ptr failure;
  try {
    // seeds in parallel, one run per worker; threads left over go inside the runs
    series = dem::run_repose_seeds(st, static_cast<std::uint64_t>(o.first_seed), n, static_cast<std::size_t>(o.threads),
                                   [&](std::uint64_t seed, std::string_view stage, double t, std::size_t done, std::size_t total) {
                                     line.say(fmt::format("dem repose: seed {} {} t = {:.3f} s ({} of {} runs done, {:.0f} s)", seed,
                                                          stage, t, done, total, line.seconds()));
                                   },
                                   o.monitor);
  } catch (...) {
    failure = std::current_exception();
  }
  line.clear();
  if (failure) std::rethrow_exception(failure);
  const std::vector<dem::ReposeResult>& results = series.runs;
  const double mean = series.angle_mean_deg, sd = series.angle_sd_deg;
  const double sil_mean = series.silhouette_mean_deg, sil_sd = series.silhouette_sd_deg;
  const double seconds = line.seconds();
  if (!o.no_plot) write_side_view(o.plot, results[0], o, mean, sd, n);
  if (!o.vtk.empty()) {
    dem::ParticleStore p;
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < results[0].radii.size(); ++i) {
      p.add({results[0].positions[3 * i], results[0].positions[3 * i + 1], results[0].positions[3 * i + 2]},
            results[0].radii[i], st.density, 0);
      ids.push_back(static_cast<std::uint32_t>(i));
    }
    dem::write_vtk(o.vtk, p, ids, results[0].simulated_time_s);
  }

  if (o.json) {
    json::Value angles = json::Value::array();
    json::Value runs = json::Value::array();
    for (std::size_t k = 0; k < n; ++k) {
      const dem::ReposeResult& r = results[k];
      angles.push_back(r.angle_deg);
      json::Value run;
      run["seed"] = static_cast<std::uint64_t>(o.first_seed) + k;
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
    settings["coarse"] = o.coarse;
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
      const dem::PairProperties fp = dem::repose_floor_pair(st);  // the floor's contact as run
      settings["floor"] = std::string(dem::floor_name(st.floor_contact));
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
    settings["time_step_s"] = results[0].time_step_s;
    json::Value j;
    j["angle_mean_deg"] = mean;
    j["angle_sd_deg"] = sd;
    j["angles_deg"] = std::move(angles);
    j["silhouette_angle_mean_deg"] = sil_mean;
    j["silhouette_angle_sd_deg"] = sil_sd;
    j["seeds"] = n;
    j["first_seed"] = o.first_seed;
    j["settings"] = std::move(settings);
    j["particles"] = results[0].particles;
    j["threads"] = o.threads;
    j["seconds"] = seconds;
    j["runs"] = std::move(runs);
    fmt::print("{}\n", dump(j));
    return;
  }
  fmt::print("# dem repose (cylinder method, seed 3.3.1){}: e {}, mu_s {}, mu_r {}; {} spheres of R {} mm, "
             "cylinder {} mm filled to {} mm, lifted at {:.3g} m/s; dt {:.3g} s\n",
             o.coarse ? ", coarse" : "", st.restitution, st.static_friction, st.rolling_friction, results[0].particles,
             1e3 * st.radius, 1e3 * st.cylinder_diameter, 1e3 * st.fill_height, st.lift_speed, results[0].time_step_s);
  fmt::print("{:>6} {:>10} {:>7} {:>11} {:>10} {:>10} {:>10} {:>8} {:>8}\n", "seed", "angle_deg", "fit_r2", "silhouette",
             "height_mm", "foot_mm", "fill_mm", "sim_s", "wall_s");
  for (std::size_t k = 0; k < n; ++k) {
    const dem::ReposeResult& r = results[k];
    fmt::print("{:>6} {:>10.3f} {:>7.3f} {:>11.3f} {:>10.2f} {:>10.2f} {:>10.2f} {:>8.3f} {:>8.2f}\n",
               static_cast<std::uint64_t>(o.first_seed) + k, r.angle_deg, r.fit_r2, r.silhouette_angle_deg, 1e3 * r.heap_height_m,
               1e3 * r.heap_radius_m, 1e3 * r.fill_height_m, r.simulated_time_s, r.wall_seconds);
  }
  if (std::isfinite(sd)) fmt::print("angle of repose: {:.3f} +- {:.3f} deg (mean +- sd of {} runs, {:.1f} s)\n", mean, sd, n, seconds);
  else fmt::print("angle of repose: {:.3f} deg (1 run, {:.1f} s)\n", mean, seconds);
  fmt::print("side silhouette (the seed's picture; 4 views, 8 flanks a run): {:.3f}{} deg\n", sil_mean,
             std::isfinite(sil_sd) ? fmt::format(" +- {:.3f}", sil_sd) : std::string{});
  if (!o.no_plot) fmt::print("wrote {}\n", o.plot);
  if (!o.vtk.empty()) fmt::print("wrote {}\n", o.vtk);
}

}  // namespace

void setup_dem(CLI::App& app) {
  CLI::App* dem = app.add_subcommand("dem", "Discrete element method: the seed's contact law (Hertz–Mindlin, EDEM)");
  dem->require_subcommand(1);
  setup_dem_bin(*dem);
  setup_dem_bevameter(*dem);
  auto o = std::make_shared<CollideOptions>();
  CLI::App* c = dem->add_subcommand(
      "collide", "Two identical spheres at relative speed V, or one sphere onto a rigid plane (--plane)");
  c->add_option("--radius", o->s.radius, "Sphere radius R, m")->required();
  c->add_option("--youngs-modulus", o->s.youngs_modulus, "Young's modulus E, Pa")->required();
  c->add_option("--poisson", o->s.poisson, "Poisson's ratio nu")->required();
  c->add_option("--density", o->s.density, "Density rho, kg/m^3")->required();
  c->add_option("--speed", o->s.speed, "Relative impact speed V, m/s (two spheres: +-V/2 each)")->required();
  c->add_flag("--plane", o->s.plane, "One sphere onto a rigid plane");
  c->add_option("--angle", o->s.angle_deg, "Incidence angle from the normal, degrees")->capture_default_str();
  c->add_option("--restitution", o->s.restitution, "Coefficient of restitution e (1: elastic)")->capture_default_str();
  c->add_option("--friction", o->s.friction, "Static friction coefficient mu_s")->capture_default_str();
  c->add_option("--rolling-friction", o->s.rolling_friction, "Rolling friction coefficient mu_r")
      ->capture_default_str();
  c->add_option("--spin", o->s.spin,
                "Initial angular velocity about the axis normal to the plane of incidence, rad/s "
                "(two spheres: both spin alike, the contact slips at 2 R W)")
      ->capture_default_str();
  c->add_option("--steps", o->s.steps_per_contact, "Time steps per Hertz contact time (dt = t_c / steps)")
      ->capture_default_str();
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { run_collide(*o); });

  auto b = std::make_shared<BenchOptions>();
  CLI::App* bc = dem->add_subcommand(
      "bench", "Run the many-sphere engine on a settled bed (LAMMPS data file) and print particle-steps per second");
  bc->add_option("--data", b->data, "LAMMPS data file, atom_style sphere (validation/dem/bench/settled.data)")->required();
  bc->add_option("--steps", b->steps, "Time steps")->capture_default_str();
  bc->add_option("--threads", b->threads, "OpenMP threads")->capture_default_str();
  bc->add_option("--dt", b->dt, "Time step, s")->capture_default_str();
  bc->add_option("--skin", b->skin, "Neighbour skin, m (LAMMPS 'neighbor 0.0004 bin')")->capture_default_str();
  bc->add_option("--replicate", b->replicate, "Tile the periodic bed NX,NY times in x and y")->capture_default_str();
  bc->add_option("--scheme", b->scheme, "Force pass: gather (deterministic) or buffers (per-thread arrays)")
      ->capture_default_str();
  bc->add_option("--vtk", b->vtk, "Write the final state as legacy VTK PolyData (ParaView)");
  bc->add_option("--youngs-modulus", b->youngs_modulus, "Young's modulus E, Pa")->capture_default_str();
  bc->add_option("--poisson", b->poisson, "Poisson's ratio nu")->capture_default_str();
  bc->add_option("--restitution", b->restitution, "Coefficient of restitution e")->capture_default_str();
  bc->add_option("--friction", b->friction, "Static friction mu_s (spheres and floor)")->capture_default_str();
  bc->add_option("--rolling-friction", b->rolling_friction, "Rolling friction mu_r (constant torque)")
      ->capture_default_str();
  bc->add_option("--gravity", b->gravity, "Gravity along -z, m/s^2")->capture_default_str();
  bc->add_flag("--json", b->json, "Print one JSON object");
  bc->add_flag("--progress", b->progress, "Progress lines on stderr even when it is not a terminal");
  bc->callback([b] { run_bench(*b); });

  auto r = std::make_shared<ReposeOptions>();
  CLI::App* rc = dem->add_subcommand(
      "repose", "Angle of repose by the cylinder method (seed 3.3.1): fill, settle, lift, measure; over seeds");
  rc->add_option("--restitution", r->restitution, "Sand-sand coefficient of restitution e (seed factor A)")->capture_default_str();
  rc->add_option("--static-friction", r->static_friction, "Sand-sand static friction mu_s (factor B)")->capture_default_str();
  rc->add_option("--rolling-friction", r->rolling_friction, "Sand-sand rolling friction mu_r (factor C)")->capture_default_str();
  rc->add_option("--seeds", r->seeds, "Runs, seeds first-seed, first-seed + 1, ...")->capture_default_str();
  rc->add_option("--first-seed", r->first_seed, "Seed of the first run")->capture_default_str();
  rc->add_flag("--coarse", r->coarse, "The CI-sized test (larger spheres, smaller cylinder, softer E; README)");
  rc->add_flag("--fill-settled", r->fill_settled,
               "Count the spheres from the settled height (a first fill measures it; the seed's 150 mm of settled sand)");
  rc->add_option("--threads", r->threads, "Threads: seeds run in parallel, the rest inside each run")->capture_default_str();
  rc->add_flag("--json", r->json, "Print one JSON object");
  rc->add_option("--plot", r->plot, "PNG side view of the first seed's heap with the fitted flank")->capture_default_str();
  rc->add_flag("--no-plot", r->no_plot, "Do not write the PNG");
  rc->add_option("--vtk", r->vtk, "Write the first seed's final state as legacy VTK PolyData");
  rc->add_option("--monitor", r->monitor,
                 "CSV time series of the floor and cylinder loads every 0.01 s: PREFIX.seed<k>.csv per run");
  rc->add_option("--max-time", r->max_time,
                 "Simulated-time cap per run, s (past it the run fails: no_convergence, exit 1; default 5)");
  rc->add_option("--youngs-modulus", r->youngs_modulus,
                 "Sand Young's modulus E, Pa (default: the scale's, 2e8 as the seed's Table 5, 5e6 with --coarse)");
  rc->add_option("--radius", r->radius, "Sphere radius R, m (default: the scale's, 0.002 as the seed's, 0.0025 with --coarse)");
  rc->add_option("--fill-height", r->fill_height,
                 "Fill height, m (default: the scale's, 0.150 as the seed's, 0.050 with --coarse; with --fill-settled the settled height)");
  rc->add_option("--lift-speed", r->lift_speed, "Speed the cylinder is lifted at, m/s (the seed's simulation: 0.5)")
      ->capture_default_str();
  rc->add_option("--cylinder-friction", r->cylinder_friction, "Sand-cylinder static friction mu_s (steel, the seed's sand-steel)")
      ->capture_default_str();
  rc->add_option("--floor", r->floor,
                 "What the heap lies on: steel (the floor frictions below, steel's restitution) or sand (a base covered "
                 "with the same sand: the sand's own e, mu_s, mu_r); the seed names none (default: the scale's, sand at "
                 "full size, steel with --coarse: the nearer the seed's Table 2 at each)");
  auto* ff = rc->add_option("--floor-friction", r->floor_friction, "Sand-floor static friction mu_s of the steel floor")
                 ->capture_default_str();
  auto* fr = rc->add_option("--floor-rolling-friction", r->floor_rolling_friction, "Sand-floor rolling friction mu_r of the steel floor")
                 ->capture_default_str();
  rc->add_option("--radius-spread", r->radius_spread,
                 "Radii uniform in R (1 +- s); the count fills the same volume (0: one size, as the seed's)")
      ->capture_default_str();
  rc->add_option("--time-step-fraction", r->time_step_fraction, "Time step as a fraction of the smallest sphere's Rayleigh time")
      ->capture_default_str();
  rc->add_option("--lift-energy-ratio", r->lift_energy_ratio,
                 "Lift once the kinetic energy per sphere < ratio x m g R (above the rest criterion 1e-4: before the "
                 "column has come to rest)")
      ->capture_default_str();
  rc->add_option("--lift-time", r->lift_time,
                 "Lift at this simulated time whatever the column's state (0: at once, still falling; < 0: by "
                 "--lift-energy-ratio)")
      ->capture_default_str();
  rc->add_option("--fill-friction", r->fill_friction,
                 "Sand-sand static friction while the column fills and settles, the sand's own from the lift on (a "
                 "denser column; -1: the sand's own)")
      ->capture_default_str();
  rc->add_option("--fill-rolling-friction", r->fill_rolling_friction,
                 "Sand-sand rolling friction while the column fills and settles (-1: the sand's own)")
      ->capture_default_str();
  rc->add_flag("--progress", r->progress, "Progress lines on stderr even when it is not a terminal");
  rc->callback([r, ff, fr] {
    r->floor_friction_given = ff->count() > 0;
    r->floor_rolling_given = fr->count() > 0;
    run_repose_cli(*r);
  });
}

}  // namespace terra::cli
