// The bench scenario (bench.hpp).
#include "terra/dem/bench.hpp"

#include "common/json.hpp"
#include "contact_batch.hpp"
#include "contact_json.hpp"

#include <fmt/format.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "terra/core/error.hpp"
#include "terra/dem/bed_io.hpp"
#include "terra/dem/engine.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/paper_materials.hpp"

namespace terra::dem {

namespace {

auto num(double v) -> std::string { return fmt::format("{}", v); }

}  // namespace

void validate(const BenchSettings& s) {
  if (s.data.empty()) raise_field("data", "(none)", "must name a LAMMPS data file (atom_style sphere)");
  if (!(s.steps >= 1 && s.steps <= 1000000000)) raise_field("steps", num(static_cast<double>(s.steps)), "must satisfy 1 <= steps <= 1e9");
  if (!(s.threads >= 1 && s.threads <= 1024)) raise_field("threads", num(s.threads), "must satisfy 1 <= threads <= 1024");
  if (!(s.replicate_x >= 1 && s.replicate_x <= 64)) raise_field("replicate_x", num(s.replicate_x), "must satisfy 1 <= NX <= 64");
  check_contact(s.contact);
  if (!(s.replicate_y >= 1 && s.replicate_y <= 64)) raise_field("replicate_y", num(s.replicate_y), "must satisfy 1 <= NY <= 64");
  check_rows(s);
  if (!s.vtk.empty()) {
    std::error_code ec;
    const auto dir = std::filesystem::path(s.vtk).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) raise_field("vtk", s.vtk, "must be a file in an existing directory");
  }
}

auto run_bench(const BenchSettings& s, const BenchProgress& progress) -> BenchResult {
  validate(s);
  const BedData bed = replicate(read_lammps_data(s.data), s.replicate_x, s.replicate_y);

  // One material per atom type, its density from the file (all atoms of a type must agree).
  MaterialTable mt;
  std::map<int, double> density;
  for (const BedAtom& a : bed.atoms) {
    const auto [it, fresh] = density.emplace(a.type, a.density);
    if (!fresh && it->second != a.density)
      raise_field("data", fmt::format("type {} density {} and {}", a.type, it->second, a.density),
                  "atoms of one type must share one density", s.data);
  }
  for (int t = 1; t <= bed.atom_types; ++t) {
    const auto it = density.find(t);
    mt.add({s.youngs_modulus, s.poisson, it == density.end() ? paper::sand_density : it->second});  // a type without atoms
  }
  const PairProperties pp{s.restitution, s.friction, s.rolling_friction};
  for (std::size_t a = 0; a < mt.size(); ++a)
    for (std::size_t b = 0; b < mt.size(); ++b) mt.set_pair(static_cast<MaterialId>(a), static_cast<MaterialId>(b), pp);

  EngineSettings es;
  es.box = {bed.lo, bed.hi, true, true};
  es.gravity = {0.0, 0.0, -s.gravity};
  es.skin = s.skin;
  es.threads = s.threads;
  es.scheme = s.buffers ? ForceScheme::buffers : ForceScheme::gather;
  es.batch = s.batch;
  Engine eng(mt, es, chosen_contact(s.contact));
  for (const BedAtom& a : bed.atoms) eng.add_sphere(a.id, a.x, 0.5 * a.diameter, static_cast<MaterialId>(a.type - 1), a.v, a.w);
  eng.add_plane({0.0, 0.0, bed.lo.z}, {0.0, 0.0, 1.0}, 0);  // the frictional floor, material of type 1

  BenchResult r;
  r.rayleigh_step_s = rayleigh_step(eng.particles(), mt, 1.0);
  using clock = std::chrono::steady_clock;
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const auto t_setup = clock::now();
  eng.prepare();
  const auto t0 = clock::now();
  const double cpu0 = cpu_now();
  for (long long k = 1; k <= s.steps; ++k) {
    eng.step(s.dt);
    if (progress && (k & 63) == 0) progress(k, std::chrono::duration<double>(clock::now() - t0).count(), eng.size());
  }
  const auto t1 = clock::now();
  r.cpu_seconds = cpu_now() - cpu0;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  r.setup_seconds = std::chrono::duration<double>(t0 - t_setup).count();
  r.particles = eng.size();
  const auto n = static_cast<double>(eng.size());
  r.particle_steps_per_second = n * static_cast<double>(s.steps) / r.seconds;
  const EngineStats& st = eng.stats();
  r.contacts_per_particle = 2.0 * static_cast<double>(st.sphere_contacts) / n;
  r.floor_contacts = st.plane_contacts;
  r.neighbor_entries_per_particle = static_cast<double>(st.list_entries) / n;
  r.neighbor_builds = st.rebuilds;
  r.kinetic_energy_J = eng.kinetic_energy();
  if (!s.vtk.empty()) write_vtk(s.vtk, eng.particles(), eng.ids(), eng.time());
  return r;
}

auto bench_json(const BenchSettings& s, const BenchResult& r) -> std::string {
  const double rate = r.particle_steps_per_second;
  const char* scheme = s.buffers ? "buffers" : "gather";
  json::Value j;
  j["particles"] = r.particles;
  j["steps"] = s.steps;
  j["threads"] = s.threads;
  j["scheme"] = scheme;
  j["batch"] = s.batch;
  j["lanes"] = s.batch ? detail::batch_lanes() : 1;  // contacts computed side by side
  add_contact_json(j, s.contact);
  j["replicate"] = {s.replicate_x, s.replicate_y};
  j["dt_s"] = s.dt;
  j["rayleigh_fraction"] = s.dt / r.rayleigh_step_s;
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
  return json::dump(j, json::Digits::g10);
}

auto bench_text(const BenchSettings& s, const BenchResult& r) -> std::string {
  const double rate = r.particle_steps_per_second;
  const char* scheme = s.buffers ? "buffers" : "gather";
  std::string out;
  out += fmt::format("# dem bench: {} spheres ({} x {} tiles of {}), {} steps of {} s ({:.3g} of the Rayleigh time), {} thread{}, {} scheme\n",
             r.particles, s.replicate_x, s.replicate_y, s.data, s.steps, s.dt, s.dt / r.rayleigh_step_s, s.threads,
             s.threads == 1 ? "" : "s", scheme);
  out += fmt::format("{:<28} {:>14}\n", "contacts",
                     s.batch ? fmt::format("in batches, {} lanes", detail::batch_lanes()) : "one by one");
  out += fmt::format("{:<28} {:>14.6g}\n", "particle-steps per second", rate);
  out += fmt::format("{:<28} {:>14.6g}\n", "ns per particle-step", 1e9 / rate);
  out += fmt::format("{:<28} {:>14.6g}\n", "seconds (steps only)", r.seconds);
  out += fmt::format("{:<28} {:>14.6g}\n", "setup seconds", r.setup_seconds);
  out += fmt::format("{:<28} {:>14.6g}\n", "contacts per particle", r.contacts_per_particle);
  out += fmt::format("{:<28} {:>14}\n", "floor contacts", r.floor_contacts);
  out += fmt::format("{:<28} {:>14}\n", "neighbour builds", r.neighbor_builds);
  out += fmt::format("{:<28} {:>14.6g}\n", "kinetic energy [J]", r.kinetic_energy_J);
  return out;
}

}  // namespace terra::dem
