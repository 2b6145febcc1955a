// terra dem bin: the paper's soil-bin test at one slip (summary, CSV time series, PNGs, flow field).
// terra dem sweep: the same over slips, resumable (a point store: no finished point is lost).
// The settings, the figures and the reports are terra/dem/bin_report.hpp's; this file parses,
// calls and prints.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bin_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/bed_io.hpp"
#include "terra/dem/bin_report.hpp"
#include "terra/dem/sweep.hpp"

namespace terra::cli {
namespace {

namespace fs = std::filesystem;

void check(const BinOptions& o, const std::vector<double>& slips) {
  if (!(o.seeds >= 1 && o.seeds <= 100)) raise_field("--seeds", num(o.seeds), "must satisfy 1 <= seeds <= 100");
  if (!(o.first_seed >= 0 && o.first_seed <= 4000000000LL))
    raise_field("--first-seed", num(static_cast<double>(o.first_seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  if (slips.empty()) raise_field("--slips", o.slips, "must name at least one slip");
  for (double i : slips)
    if (!(i >= 0.0 && i < 1.0))
      raise_field(o.sweep ? "--slips" : "--slip", num(i),
                  o.convention == SlipConvention::skid
                      ? "must satisfy 0 <= slip < 1 (the soil bin drives the tire; a driven slip is the same in both "
                        "conventions)"
                      : "must satisfy 0 <= slip < 1");
  if (o.out.empty()) raise_field("--out", "''", "must name a directory");
}

void draw(const std::vector<dem::NamedFigure>& figures, const std::string& dir) {
  for (const dem::NamedFigure& f : figures) plot::write_png(f.figure, (fs::path(dir) / f.file).string());
}

auto make_directory(const std::string& dir, const char* flag) -> std::string {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) raise_field(flag, dir, "must be a directory that can be created");
  return dir;
}

void run_bin_cli(const BinOptions& o) {
  const std::vector<double> slips = o.sweep ? parse_range(o.slips, "--slips") : parse_list(o.slips, "--slip");
  check(o, slips);
  dem::SweepSpec spec;
  spec.base = dem::bin_settings(o.choice);
  dem::validate(spec.base);
  spec.tire = dem::tire_mesh(o.choice);
  spec.tire_name = o.choice.tire;
  spec.scale = dem::bed_label(o.choice);
  spec.slips = slips;
  spec.seeds = o.seeds;
  spec.first_seed = static_cast<std::uint64_t>(o.first_seed);
  spec.threads = static_cast<std::size_t>(o.threads);
  spec.out = make_directory(o.out, "--out");
  spec.resume = o.sweep;
  spec.work = make_directory(o.work.empty() ? (fs::path(o.out) / "beds").string() : o.work, "--work");
  const dem::BinSettings& base = spec.base;
  const std::string& tire = o.choice.tire;
  const std::string& scale = o.choice.scale;

  Progress line(o.progress);
  dem::SweepHooks hooks;
  hooks.progress = [&](std::string_view what, std::size_t done, std::size_t total) {
    line.say(fmt::format("{} ({} of {} points done, {:.0f} s)", what, done, total, line.seconds()));
  };
  if (o.sweep && !o.no_plot)
    hooks.finished = [&](const dem::SweepRun& r) {
      // Each point's figures and its flow VTK before the point counts as done (the library calls
      // this one run at a time: PLplot is one state).
      const std::string dir = (fs::path(o.out) / fmt::format("slip{}_seed{}", dem::slip_tag(r.job.slip), r.job.seed)).string();
      fs::create_directories(dir);
      draw(dem::run_figures(fmt::format("205/55 R16 {} ({} scale), slip {}, seed {}", tire, scale, r.job.slip, r.job.seed), r.result,
                            r.settings),
           dir);
      dem::write_flow_vtk((fs::path(dir) / "flow.vtk").string(), r.result.flow);
    };
  const dem::SweepResult res = dem::run_sweep(spec, hooks);
  line.clear();
  std::vector<dem::BinRunView> runs;
  for (const dem::SweepRun& r : res.runs) runs.push_back({r.job, &r.result});

  const std::string title = fmt::format("205/55 R16 {} on bin sand ({} scale), {} N, {} m/s", tire, scale, base.load, base.speed);
  if (!o.sweep && !runs.empty()) {
    const dem::BinResult& r = *runs[0].result;
    if (!o.no_plot) {
      draw(dem::run_figures(fmt::format("{}, slip {}", title, runs[0].job.slip), r, base), o.out);
      dem::write_flow_vtk((fs::path(o.out) / "flow.vtk").string(), r.flow);
    }
    dem::write_vtk((fs::path(o.out) / "final.vtk").string(), r.final_particles, r.final_ids, r.t_end_s);
    dem::write_stl((fs::path(o.out) / "tire_final.stl").string(), r.final_tire, "tire at the end of the run");
  }
  if (o.sweep && !o.no_plot) plot::write_png(dem::sweep_figure(res.points, title, o.seeds), (fs::path(o.out) / "sweep.png").string());

  const double seconds = line.seconds();
  if (o.json) {
    fmt::print("{}\n", dem::bin_json({tire, scale, base, res.particles, seconds}, runs, res.points, o.sweep, res.resumed));
    return;
  }
  fmt::print("# dem {} (paper 5.1): {}; {} spheres of R {} mm; {} seed{}; {:.0f} s\n", o.sweep ? "sweep" : "bin", title,
             res.particles, 1e3 * base.sand.radius, o.seeds, o.seeds > 1 ? "s" : "", seconds);
  fmt::print("# sand-rubber e {} mus {} mur {}; drive ramp {} s; sinkage from the mean surface + r and (touch) from the "
             "centre height of first contact\n",
             base.sand.rubber_restitution, base.sand.rubber_static_friction, base.sand.rubber_rolling_friction,
             base.drive_ramp_time);
  fmt::print("{}", dem::points_table(res.points));
  if (o.seeds == 1)
    for (const dem::BinRunView& run : runs) fmt::print("{}", dem::drift_line(run));
  if (res.resumed > 0) fmt::print("({} points from {})\n", res.resumed, res.store);
  fmt::print("wrote {}\n", o.out);
}

}  // namespace

void setup_dem_bin(CLI::App& dem) {
  setup_dem_tire(dem);

  auto b = std::make_shared<BinOptions>();
  CLI::App* bc = dem.add_subcommand("bin", "The seed's soil-bin test at one slip: drawbar pull, vertical force, torque, sinkage, sand flow");
  bc->add_option("--slip", b->slips, "Slip i = 1 - v / (omega r), 0 <= i < 1")->capture_default_str();
  add_bin_options(bc, b);
  bc->callback(naming_flags(bin_flags(false), [b] { run_bin_cli(*b); }));

  auto s = std::make_shared<BinOptions>();
  s->sweep = true;
  s->slips = "0:0.6:0.1";
  s->out = "sweep";
  CLI::App* sc = dem.add_subcommand("sweep", "The soil-bin test over slips; resumes where it stopped (OUT/points.csv)");
  sc->add_option("--slips", s->slips, "START:STOP:STEP or one slip")->capture_default_str();
  add_bin_options(sc, s);
  sc->callback(naming_flags(bin_flags(true), [s] { run_bin_cli(*s); }));

  setup_dem_exchange(dem);
}

}  // namespace terra::cli
