// terra dem collide: one binary collision with the paper's DEM contact law (Chung & Ooi 2011).
// terra dem bench: the many-sphere engine on a settled bed (a LAMMPS data file), timed.
// terra dem repose: the angle of repose by the cylinder method (the paper's §3.3.1), over seeds.
// The settings' rules and the reports are the library's (terra/dem/collision.hpp, bench.hpp,
// repose_report.hpp); this file parses, calls and prints.
#include <fmt/format.h>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bin_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "repose_options.hpp"
#include "setting_options.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/bench.hpp"
#include "terra/dem/collision.hpp"
#include "terra/dem/repose.hpp"
#include "terra/dem/repose_report.hpp"

namespace terra::cli {
namespace {

// --- collide -------------------------------------------------------------------------------------

struct CollideOptions {
  std::shared_ptr<SettingOptions<dem::CollisionSetup>> set;
  dem::CollisionSetup s;
  bool json = false;
};

void run_collide(CollideOptions& o) {
  o.set->apply(o.s);
  const dem::CollisionResult r = dem::collide(o.s);
  if (o.json) fmt::print("{}\n", dem::collision_json(o.s, r));
  else fmt::print("{}", dem::collision_text(o.s, r));
}

// --- bench ---------------------------------------------------------------------------------------

struct BenchOptions {
  std::shared_ptr<SettingOptions<dem::BenchSettings>> set;
  dem::BenchSettings s;
  std::string replicate = "1,1";
  std::string scheme = "gather";
  bool json = false;
  bool progress = false;
};

auto parse_replicate(const std::string& v) -> std::pair<int, int> {
  const std::vector<double> n = parse_list(v, "--replicate");
  for (double k : n)
    if (n.size() != 2 || !(k >= 1 && k <= 64 && k == static_cast<int>(k)))
      raise_field("--replicate", v, "must be NX,NY with integers 1 <= NX, NY <= 64");
  if (n.size() != 2) raise_field("--replicate", v, "must be NX,NY with integers 1 <= NX, NY <= 64");
  return {static_cast<int>(n[0]), static_cast<int>(n[1])};
}

void run_bench(BenchOptions& o) {
  dem::BenchSettings& s = o.s;
  o.set->apply(s);
  std::error_code ec;
  if (s.data.empty() || !std::filesystem::is_regular_file(s.data, ec))
    raise_field("--data", s.data, "must be a readable LAMMPS data file (atom_style sphere)", s.data);
  if (o.scheme != "gather" && o.scheme != "buffers") raise_field("--scheme", o.scheme, "must be gather or buffers");
  std::tie(s.replicate_x, s.replicate_y) = parse_replicate(o.replicate);
  s.buffers = o.scheme == "buffers";
  dem::validate(s);
  Progress line(o.progress);
  const dem::BenchResult r = dem::run_bench(s, [&](long long k, double el, std::size_t n) {
    const double rate = static_cast<double>(k) * static_cast<double>(n) / el;
    line.say(fmt::format("dem bench: step {}/{} ({:.0f} %), {:.3g} particle-steps/s, {:.0f} s left", k, s.steps,
                         100.0 * static_cast<double>(k) / static_cast<double>(s.steps), rate,
                         el * static_cast<double>(s.steps - k) / static_cast<double>(k)));
  });
  line.clear();
  if (o.json) {
    fmt::print("{}\n", dem::bench_json(s, r));
    return;
  }
  fmt::print("{}", dem::bench_text(s, r));
  if (!s.vtk.empty()) fmt::print("wrote {}\n", s.vtk);
}

// --- repose --------------------------------------------------------------------------------------

struct ReposeOptions {
  std::shared_ptr<SettingOptions<dem::ReposeSettings>> set;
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
  std::string floor;    // empty: the scale's (sand at full size, steel with --coarse)
  bool progress = false;
  dem::ContactChoice contact;
};

void check_output_file(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (path.empty()) raise_field(option, "''", "must name a file");
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) raise_field(option, path, "must be a file in an existing directory");
}

// What the command line adds to the settings' own rules: the run's counts, the files, the floor.
void check(const ReposeOptions& o) {
  if (!(o.seeds >= 1 && o.seeds <= 1000)) raise_field("--seeds", num(o.seeds), "must satisfy 1 <= seeds <= 1000");
  if (!(o.first_seed >= 0 && o.first_seed <= 4000000000LL))
    raise_field("--first-seed", num(static_cast<double>(o.first_seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  if (!o.no_plot) check_output_file("--plot", o.plot);
  if (!o.vtk.empty()) check_output_file("--vtk", o.vtk);
  if (!o.monitor.empty()) check_output_file("--monitor", o.monitor);
}

void run_repose_cli(const ReposeOptions& o) {
  check(o);
  dem::ReposeSettings st = o.coarse ? dem::ReposeSettings::coarse() : dem::ReposeSettings{};
  o.set->apply(st);
  apply_repose_floor(*o.set, o.floor, o.coarse, st);
  st.fill_from_settled = o.fill_settled;
  st.contact = o.contact;
  dem::validate(st);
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
  const dem::ReposeReportHead head{o.coarse, static_cast<std::uint64_t>(o.first_seed), o.threads, line.seconds()};
  if (!o.no_plot) plot::write_png(dem::repose_figure(series.runs[0], st, series.angle_mean_deg, series.angle_sd_deg, n), o.plot);
  if (!o.vtk.empty()) dem::write_repose_vtk(o.vtk, series.runs[0], st);
  if (o.json) {
    fmt::print("{}\n", dem::repose_json(series, st, head));
    return;
  }
  fmt::print("{}", dem::repose_text(series, st, head));
  if (!o.no_plot) fmt::print("wrote {}\n", o.plot);
  if (!o.vtk.empty()) fmt::print("wrote {}\n", o.vtk);
}

}  // namespace

void setup_dem(CLI::App& app) {
  CLI::App* dem = app.add_subcommand("dem", "Discrete element method: the paper's contact law (Hertz–Mindlin, EDEM)");
  dem->require_subcommand(1);
  setup_dem_bin(*dem);
  setup_dem_bevameter(*dem);
  auto o = std::make_shared<CollideOptions>();
  CLI::App* c = dem->add_subcommand(
      "collide", "Two identical spheres at relative speed V, or one sphere onto a rigid plane (--plane)");
  o->set = std::make_shared<SettingOptions<dem::CollisionSetup>>(*c);
  auto& cs = *o->set;
  cs.add("radius", "Sphere radius R, m", {}, false)->required();
  cs.add("youngs_modulus", "Young's modulus E, Pa", {}, false)->required();
  cs.add("poisson", "Poisson's ratio nu", {}, false)->required();
  cs.add("density", "Density rho, kg/m^3", {}, false)->required();
  cs.add("speed", "Relative impact speed V, m/s (two spheres: +-V/2 each)", {}, false)->required();
  c->add_flag("--plane", o->s.plane, "One sphere onto a rigid plane");
  cs.add("angle_deg", "Incidence angle from the normal, degrees", "--angle");
  cs.add("restitution", "Coefficient of restitution e (1: elastic)");
  cs.add("friction", "Static friction coefficient mu_s");
  cs.add("rolling_friction", "Rolling friction coefficient mu_r");
  cs.add("spin",
         "Initial angular velocity about the axis normal to the plane of incidence, rad/s "
         "(two spheres: both spin alike, the contact slips at 2 R W)");
  c->add_option("--steps", o->s.steps_per_contact, "Time steps per Hertz contact time (dt = t_c / steps)")
      ->capture_default_str();
  add_contact_options(*c, o->s.contact);
  c->add_flag("--json", o->json, "Print one JSON object");
  FlagNames cf = cs.flags();
  for (const auto& f : contact_flags()) cf.push_back(f);
  cf.emplace_back("steps_per_contact", "--steps");
  c->callback(naming_flags(cf, [o] { run_collide(*o); }));

  auto b = std::make_shared<BenchOptions>();
  CLI::App* bc = dem->add_subcommand(
      "bench", "Run the many-sphere engine on a settled bed (LAMMPS data file) and print particle-steps per second");
  b->set = std::make_shared<SettingOptions<dem::BenchSettings>>(*bc);
  auto& bs = *b->set;
  bc->add_option("--data", b->s.data, "LAMMPS data file, atom_style sphere (validation/dem/bench/settled.data)")->required();
  bc->add_option("--steps", b->s.steps, "Time steps")->capture_default_str();
  bc->add_option("--threads", b->s.threads, "OpenMP threads")->capture_default_str();
  bs.add("dt", "Time step, s");
  bs.add("skin", "Neighbour skin, m (LAMMPS 'neighbor 0.0004 bin')");
  bc->add_option("--replicate", b->replicate, "Tile the periodic bed NX,NY times in x and y")->capture_default_str();
  bc->add_option("--scheme", b->scheme, "Force pass: gather (deterministic) or buffers (per-thread arrays)")
      ->capture_default_str();
  bc->add_flag("--one-by-one{false}", b->s.batch,
               "Contacts one pair after the other, not in batches of 8 or 4 lanes (the same results: the reference path's speed)");
  bc->add_option("--vtk", b->s.vtk, "Write the final state as legacy VTK PolyData (ParaView)");
  bs.add("youngs_modulus", "Young's modulus E, Pa");
  bs.add("poisson", "Poisson's ratio nu");
  bs.add("restitution", "Coefficient of restitution e");
  bs.add("friction", "Static friction mu_s (spheres and floor)");
  bs.add("rolling_friction", "Rolling friction mu_r (the torque's coefficient; the law: --rolling-law)");
  bs.add("gravity", "Gravity along -z, m/s^2");
  add_contact_options(*bc, b->s.contact);
  bc->add_flag("--json", b->json, "Print one JSON object");
  bc->add_flag("--progress", b->progress, "Progress lines on stderr even when it is not a terminal");
  FlagNames bf = bs.flags();
  for (const char* f : {"data", "steps", "threads", "vtk"}) bf.emplace_back(f, std::string("--") + f);
  for (const auto& f : contact_flags()) bf.push_back(f);
  bf.emplace_back("replicate_x", "--replicate");
  bf.emplace_back("replicate_y", "--replicate");
  bc->callback(naming_flags(bf, [b] { run_bench(*b); }));

  auto r = std::make_shared<ReposeOptions>();
  CLI::App* rc = dem->add_subcommand(
      "repose", "Angle of repose by the cylinder method (the paper's 3.3.1): fill, settle, lift, measure; over seeds");
  r->set = std::make_shared<SettingOptions<dem::ReposeSettings>>(*rc);
  auto& rs = *r->set;
  add_repose_sand_options(rs);
  rc->add_option("--seeds", r->seeds, "Runs, seeds first-seed, first-seed + 1, ...")->capture_default_str();
  rc->add_option("--first-seed", r->first_seed, "Seed of the first run")->capture_default_str();
  rc->add_flag("--coarse", r->coarse, "The CI-sized test (larger spheres, smaller cylinder, softer E; README)");
  rc->add_flag("--fill-settled", r->fill_settled,
               "Count the spheres from the settled height (a first fill measures it; the paper's 150 mm of settled sand)");
  rc->add_option("--threads", r->threads, "Threads: seeds run in parallel, the rest inside each run")->capture_default_str();
  rc->add_flag("--json", r->json, "Print one JSON object");
  rc->add_option("--plot", r->plot, "PNG side view of the first seed's heap with the fitted flank")->capture_default_str();
  rc->add_flag("--no-plot", r->no_plot, "Do not write the PNG");
  rc->add_option("--vtk", r->vtk, "Write the first seed's final state as legacy VTK PolyData");
  rc->add_option("--monitor", r->monitor,
                 "CSV time series of the floor and cylinder loads every 0.01 s: PREFIX.seed<k>.csv per run");
  rs.add("max_time", "Simulated-time cap per run, s (past it the run fails: no_convergence, exit 1; default 5)", {}, false);
  rs.add("youngs_modulus",
         "Sand Young's modulus E, Pa (default: the scale's, 2e8 as the paper's Table 5, 5e6 with --coarse)", {}, false);
  rs.add("radius", "Sphere radius R, m (default: the scale's, 0.002 as the paper's, 0.0025 with --coarse)", {}, false);
  rs.add("fill_height",
         "Fill height, m (default: the scale's, 0.150 as the paper's, 0.050 with --coarse; with --fill-settled the settled height)", {},
         false);
  rs.add("lift_speed", "Speed the cylinder is lifted at, m/s (the paper's simulation: 0.5)");
  add_repose_wall_options(*rc, rs, r->floor);
  rs.add("radius_spread",
         "Radii uniform in R (1 +- s); the count fills the same volume (0: one size, as the paper's)");
  rs.add("rayleigh_fraction", "Time step as a fraction of the smallest sphere's Rayleigh time", "--time-step-fraction");
  rs.add("lift_energy_ratio",
         "Lift once the kinetic energy per sphere < ratio x m g R (above the rest criterion 1e-4: before the "
                 "column has come to rest)");
  rs.add("lift_time",
         "Lift at this simulated time whatever the column's state (0: at once, still falling; < 0: by "
                 "--lift-energy-ratio)");
  rs.add("fill_static_friction",
         "Sand-sand static friction while the column fills and settles, the sand's own from the lift on (a "
         "denser column; -1: the sand's own)",
         "--fill-friction");
  rs.add("fill_rolling_friction",
         "Sand-sand rolling friction while the column fills and settles (-1: the sand's own)");
  add_contact_options(*rc, r->contact);
  rc->add_flag("--progress", r->progress, "Progress lines on stderr even when it is not a terminal");
  FlagNames rf = rs.flags();
  rf.emplace_back("threads", "--threads");
  for (const auto& f : contact_flags()) rf.push_back(f);
  rc->callback(naming_flags(rf, [r] { run_repose_cli(*r); }));
}

}  // namespace terra::cli

