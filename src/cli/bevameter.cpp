// terra dem bevameter: the virtual bevameter on the soil bin's sand (include/terra/dem/bevameter.hpp) —
// plate sinkage at two widths and direct shear at three normal stresses — fitted to Bekker,
// Janosi and Mohr–Coulomb and written as a terra soil file (MODEL.md §9). The test, its fits and
// its reports are the library's (terra/dem/bevameter_report.hpp); this file parses, calls and prints.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/bevameter.hpp"
#include "terra/dem/bevameter_report.hpp"
#include "terra/dem/bin_report.hpp"
#include "terra/io/model_file.hpp"

namespace terra::cli {
namespace {

namespace fs = std::filesystem;

struct BevameterOptions {
  std::string scale = "default";
  long long seed = 1;
  int threads = 1;
  std::string out = "bevameter.toml";
  bool json = false;
  std::string plot;
  std::string work;  // default: beds/ beside --out
  bool speed_check = false;
  bool progress = false;
  double sinkage_speed = 0.0;  // 0: the scale's
  bool plates_only = false;
};

void check_output_file(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (path.empty()) raise_field(option, "''", "must name a file");
  const auto dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) raise_field(option, path, "must be a file in an existing directory");
}

void check(const BevameterOptions& o) {
  if (!(o.seed >= 0 && o.seed <= 4000000000LL)) raise_field("--seed", num(static_cast<double>(o.seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  check_output_file("--out", o.out);
  if (!(o.sinkage_speed == 0.0 || (o.sinkage_speed > 0.0 && o.sinkage_speed <= 10.0)))
    raise_field("--sinkage-speed", num(o.sinkage_speed), "must satisfy 0 < v <= 10 (m/s)");
  if (!o.plot.empty()) check_output_file("--plot", o.plot);
}

// The fitted soil must read as a model (with the bundled slick tire and the paper's contact rule).
auto model_error(const std::string& soil) -> std::string {
  try {
    const std::string d = models_dir();
    (void)io::load_model({soil, d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"});
  } catch (const terra::error& e) {
    return e.what();
  }
  return {};
}

void run_bevameter_cli(const BevameterOptions& o) {
  dem::BevameterSettings s = dem::bevameter_settings(o.scale);
  check(o);
  s.threads = o.threads;
  s.speed_check = o.speed_check;
  if (o.sinkage_speed > 0.0) s.sinkage_speed = o.sinkage_speed;
  s.shear = !o.plates_only;
  dem::validate(s);
  std::error_code ec;
  const std::string work = o.work.empty() ? (fs::path(o.out).parent_path() / "beds").string() : o.work;
  fs::create_directories(work, ec);
  if (ec || !fs::is_directory(work)) raise_field("--work", work, "must be a directory that can be created");
  // The bed's file is the one `terra dem bin` uses, so that a shared --work directory holds one bed.
  const auto seed = static_cast<std::uint64_t>(o.seed);
  dem::BevameterReportHead head{o.scale, seed, o.threads, dem::bed_file(work, o.scale, seed), o.out, {}, o.plot};
  Progress line(o.progress);
  const dem::BevameterResult r = dem::run_bevameter(
      s, seed, head.bed,
      [&](std::string_view run, std::string_view stage, double f) {
        line.say(fmt::format("dem bevameter: {} {} {:.0f} % ({:.0f} s)", run, stage, 100.0 * f, line.seconds()), stage == "done");
      },
      (fs::path(work) / "bevameter_runs").string());
  line.clear();
  if (!o.plot.empty()) plot::write_pngs(dem::bevameter_figures(r, head, o.plot));
  if (o.plates_only) {
    if (o.json) fmt::print("{}\n", dem::plates_only_json(r, head));
    else fmt::print("{}{}", dem::plates_only_text(r, head), o.plot.empty() ? "" : fmt::format("wrote {}\n", o.plot));
    return;
  }
  runtime::write_durably(o.out, dem::soil_toml(r, head));
  head.soil_file_error = model_error(o.out);
  if (o.json) {
    fmt::print("{}\n", dem::bevameter_json(r, head));
  } else {
    fmt::print("{}wrote {}\n", dem::bevameter_text(r, head), o.out);
    if (!o.plot.empty()) fmt::print("wrote {}\n", o.plot);
  }
  if (!head.soil_file_error.empty())
    raise(errc::no_convergence, fmt::format("{}: the fitted soil is outside the model's domain: {}", o.out, head.soil_file_error));
}

}  // namespace

void setup_dem_bevameter(CLI::App& dem) {
  auto o = std::make_shared<BevameterOptions>();
  CLI::App* c = dem.add_subcommand(
      "bevameter", "Virtual bevameter on the bin's sand: plate sinkage and direct shear -> a terra soil file (Bekker, Janosi, Mohr-Coulomb)");
  c->add_option("--scale", o->scale, "smoke (CI), default or paper: the sand bed of terra dem bin ('seed' is read as paper)")
      ->capture_default_str()
      ->transform([](std::string s) { return s == "seed" ? std::string("paper") : s; });
  c->add_option("--seed", o->seed, "Seed of the bed")->capture_default_str();
  c->add_option("--threads", o->threads, "Threads: the runs in parallel, the rest inside each run")->capture_default_str();
  c->add_option("--out", o->out, "The soil file (TOML, MODEL.md section 9)")->capture_default_str();
  c->add_flag("--json", o->json, "Print one JSON object");
  c->add_option("--plot", o->plot, "PNG of the p-z and tau-j curves with their fits (and F-coulomb.png: the Mohr-Coulomb line)");
  c->add_option("--work", o->work, "Directory of the settled beds and of the finished runs (WORK/bevameter_runs; default: beds/ beside --out); both are reused, so an interrupted test resumes");
  c->add_flag("--speed-check", o->speed_check, "Also push the narrowest plate at half the speed (quasi-static check)");
  c->add_option("--sinkage-speed", o->sinkage_speed, "The plates' speed, m/s (default: the scale's, 0.05: quasi-static)");
  c->add_flag("--plates-only", o->plates_only,
              "Plate sinkage alone (n, k_c, k_phi; no direct shear, no soil file): e.g. at a tire's speed, against the quasi-static plates");
  c->add_flag("--progress", o->progress, "Progress lines on stderr even when it is not a terminal");
  c->callback(naming_flags({{"scale", "--scale"}, {"threads", "--threads"}}, [o] { run_bevameter_cli(*o); }));
}

}  // namespace terra::cli
