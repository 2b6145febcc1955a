// The soil bin's sand bed (sand_bed.hpp).
#include "terra/dem/sand_bed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "terra/dem/fill.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/core/scalar.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

constexpr double gravity = standard_gravity;  // terra/core/scalar.hpp

auto num(double v) -> std::string { return fmt::format("{}", v); }

auto mean_volume(const SandBedSettings& s) -> double {
  return 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius * (1.0 + s.radius_spread * s.radius_spread);
}


}  // namespace

auto SandBedSettings::smoke() -> SandBedSettings {
  SandBedSettings s;
  s.radius = 0.010;
  s.youngs_modulus = 2e7;
  s.length = 0.8;
  s.width = 0.3;
  s.depth = 0.08;
  return s;
}

auto SandBedSettings::default_scale() -> SandBedSettings { return {}; }

auto SandBedSettings::paper_scale() -> SandBedSettings {
  SandBedSettings s;
  s.radius = 0.002;
  s.radius_spread = 0.0;
  s.length = 5.0;
  return s;
}

void validate(const SandBedSettings& s) {
  check_rows(s);
  const double d = 2.0 * s.radius * (1.0 + s.radius_spread);
  if (!(s.length >= 10.0 * d)) raise_field("length", num(s.length), fmt::format("must be >= 10 grain diameters ({} m)", 10.0 * d));
  if (!(s.width >= 5.0 * d)) raise_field("width", num(s.width), fmt::format("must be >= 5 grain diameters ({} m)", 5.0 * d));
  if (!(s.depth >= 2.0 * d)) raise_field("depth", num(s.depth), fmt::format("must be >= 2 grain diameters ({} m)", 2.0 * d));
  if (!(s.threads >= 1 && s.threads <= 1024)) raise_field("threads", num(s.threads), "must satisfy 1 <= threads <= 1024");
  check_contact(s.contact);
  const double n = s.length * s.width * s.depth * s.bulk_fraction / mean_volume(s);
  if (!(n < 2e7)) raise_field("particles", num(n), "must be < 2e7 (from the bin and the grain size)");
}

auto sand_bed_count(const SandBedSettings& s) -> std::size_t {
  validate(s);
  return static_cast<std::size_t>(std::llround(s.length * s.width * s.depth * s.bulk_fraction / mean_volume(s)));
}

auto sand_fill_column(const SandBedSettings& s) -> double {
  // settle_bed's fill_column (below), its height
  return static_cast<double>(sand_bed_count(s)) * mean_volume(s) / (sand_fill_fraction * s.length * s.width);
}

auto sand_materials(const SandBedSettings& s) -> MaterialTable {
  MaterialTable mt;
  mt.add({s.youngs_modulus, s.poisson, s.density});
  mt.add({s.wall_youngs_modulus, s.wall_poisson, s.wall_density});
  mt.add({s.rubber_youngs_modulus, s.rubber_poisson, s.rubber_density});
  mt.set_pair(sand_material, sand_material, {s.restitution, s.static_friction, s.rolling_friction});
  mt.set_pair(sand_material, steel_material, {s.wall_restitution, s.wall_static_friction, s.wall_rolling_friction});
  mt.set_pair(sand_material, rubber_material, {s.rubber_restitution, s.rubber_static_friction, s.rubber_rolling_friction});
  return mt;
}

auto make_bin_engine(const SandBedSettings& s) -> Engine {
  validate(s);
  EngineSettings es;
  es.gravity = {0.0, 0.0, -gravity};
  es.skin = 0.2 * s.radius;
  es.threads = s.threads;
  Engine e(sand_materials(s), es, chosen_contact(s.contact));
  e.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, steel_material);
  e.add_plane({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, steel_material);
  e.add_plane({s.length, 0.0, 0.0}, {-1.0, 0.0, 0.0}, steel_material);
  e.add_plane({0.0, -0.5 * s.width, 0.0}, {0.0, 1.0, 0.0}, steel_material);
  e.add_plane({0.0, 0.5 * s.width, 0.0}, {0.0, -1.0, 0.0}, steel_material);
  return e;
}

auto sand_surface_height(const ParticleStore& p, const SandBedSettings& s) -> double {
  const double cell = 2.0 * s.radius;
  const double x0 = 0.1 * s.length;
  const double x1 = 0.9 * s.length;
  const double y0 = -0.5 * s.width + 4.0 * s.radius;
  const double y1 = 0.5 * s.width - 4.0 * s.radius;
  const auto nx = std::max<std::size_t>(1, static_cast<std::size_t>((x1 - x0) / cell));
  const auto ny = std::max<std::size_t>(1, static_cast<std::size_t>((y1 - y0) / cell));
  std::vector<double> top(nx * ny, -1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (x.x < x0 || x.x >= x1 || x.y < y0 || x.y >= y1) continue;
    const auto cx = std::min(nx - 1, static_cast<std::size_t>((x.x - x0) / cell));
    const auto cy = std::min(ny - 1, static_cast<std::size_t>((x.y - y0) / cell));
    double& t = top[cy * nx + cx];
    t = std::max(t, x.z + p.radius[i]);
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (double t : top)
    if (t >= 0.0) {
      sum += t;
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

auto bed_key(const SandBedSettings& s, std::uint64_t seed) -> std::string {
  // every field that changes the bed (threads do not: the engine's forces are the same for any)
  return fmt::format(
      "terra sand bed v2; seed {}; R {} spread {} rho {} E {} nu {} e {} mus {} mur {}; wall E {} nu {} rho {} e {} mus {} "
      "mur {}; bin {} x {} x {} phi {}; rayleigh {} energy {}",
      seed, s.radius, s.radius_spread, s.density, s.youngs_modulus, s.poisson, s.restitution, s.static_friction,
      s.rolling_friction, s.wall_youngs_modulus, s.wall_poisson, s.wall_density, s.wall_restitution,
      s.wall_static_friction, s.wall_rolling_friction, s.length, s.width, s.depth, s.bulk_fraction, s.rayleigh_fraction,
      s.settle_energy_ratio) + contact_key(s.contact);
}

namespace {
// The column the bed is filled into: solid fraction sand_fill_fraction over the whole bin.
auto fill_column(const SandBedSettings& s, std::size_t count) -> BoxRegion {
  const double column = static_cast<double>(count) * mean_volume(s) / (sand_fill_fraction * s.length * s.width);
  return BoxRegion{{0.0, -0.5 * s.width, 0.0}, {s.length, 0.5 * s.width, column}};
}

void write_key(const std::string& path, const std::string& key) { runtime::write_durably(path, key + '\n'); }
}  // namespace

auto settle_bed(const SandBedSettings& s, std::uint64_t seed, const std::string& checkpoint_path,
                const BedProgress& progress) -> SettledBed {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const std::size_t count = sand_bed_count(s);
  const std::string key = bed_key(s, seed);
  const std::string key_path = checkpoint_path + ".key";
  SettledBed out;
  out.checkpoint = checkpoint_path;
  out.particles = count;
  Engine e = make_bin_engine(s);
  {
    std::ifstream k(key_path);
    std::string line;
    if (k && std::getline(k, line) && line == key && std::filesystem::exists(checkpoint_path)) {
      e.load_checkpoint(checkpoint_path);
      out.from_cache = true;
      out.surface_z_m = sand_surface_height(e.particles(), s);
      out.time_step_s = rayleigh_step(e.particles(), e.materials(), s.rayleigh_fraction);
      out.settle_time_s = e.time();
      return out;
    }
  }
  // An interrupted settling resumes from its last partial checkpoint (same key). The partial
  // checkpoints are taken at fixed simulated times, so a resumed bed equals an uninterrupted one
  // bit for bit (a checkpoint re-neighbours the engine; the loaded one continues alike).
  const std::string partial = checkpoint_path + ".partial";
  const std::string partial_key = partial + ".key";
  bool resumed = false;
  {
    std::ifstream k(partial_key);
    std::string line;
    if (k && std::getline(k, line) && line == key && std::filesystem::exists(partial)) {
      e.load_checkpoint(partial);
      resumed = true;
      out.resumed_at_s = e.time();
    }
  }
  const BoxRegion box = fill_column(s, count);
  if (!resumed) {
    // Fill: random sequential addition at solid fraction 0.3 in a column over the whole bin.
    const std::vector<FillSphere> fill = fill_box(box, count, s.radius, s.radius_spread, seed);
    for (std::size_t k = 0; k < fill.size(); ++k)
      e.add_sphere(static_cast<std::uint32_t>(k), fill[k].x, fill[k].radius, sand_material);
    if (progress) progress("fill", 0.0);
  }
  const double dt = rayleigh_step(e.particles(), e.materials(), s.rayleigh_fraction);
  const double m_mean = s.density * mean_volume(s);
  const double ke_limit = s.settle_energy_ratio * m_mean * gravity * s.radius * static_cast<double>(count);
  const double t_fall = std::sqrt(2.0 * box.hi.z / gravity);
  const auto check_every = static_cast<std::uint64_t>(std::max(1.0, std::round(2e-3 / dt)));
  const auto checks_per_partial = static_cast<std::uint64_t>(std::llround(partial_checkpoint_interval_s / 2e-3));
  if (!resumed) {  // a stale partial (other settings) goes before its key is replaced
    std::filesystem::remove(partial);
    write_key(partial_key, key);
  }
  e.prepare();
  for (std::uint64_t round = resumed ? std::llround(e.time() / (static_cast<double>(check_every) * dt)) : 0;;) {
    for (std::uint64_t k = 0; k < check_every; ++k) e.step(dt);
    ++round;
    if (progress) progress("settle", e.time());
    if (e.time() >= t_fall && e.kinetic_energy() < ke_limit) break;
    if (e.time() > s.max_settle_time)
      raise(errc::no_convergence,
            fmt::format("sand bed: not at rest by max settle time = {} s (kinetic energy {:.3g} J, criterion {:.3g} J)",
                        s.max_settle_time, e.kinetic_energy(), ke_limit));
    if (round % checks_per_partial == 0) e.save_checkpoint(partial);
  }
  e.save_checkpoint(checkpoint_path);
  write_key(key_path, key);
  std::filesystem::remove(partial);
  std::filesystem::remove(partial_key);
  out.surface_z_m = sand_surface_height(e.particles(), s);
  out.time_step_s = dt;
  out.settle_time_s = e.time();
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return out;
}

}  // namespace terra::dem
