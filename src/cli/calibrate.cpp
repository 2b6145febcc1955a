// terra calibrate repose: the paper's calibration of the sand–sand contact parameters to a measured
// angle of repose as one closed loop (§3.3) — the path of steepest ascent with the DEM repose test,
// a Box–Behnken design centred on the best level, the quadratic surface, the optimum for the target,
// its verification by repeated runs — every run stored in --work as it finishes (an interrupted
// calibration resumes), the runs spread over --jobs threads, and a calibrated material file written.
// The loop, its reports and its files are terra/calibrate's; this file parses, calls and prints.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "terra/calibrate/loop.hpp"
#include "terra/calibrate/loop_report.hpp"
#include "terra/calibrate/store.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/contact.hpp"
#ifdef TERRA_HAVE_REPOSE
#include "bin_options.hpp"
#include "terra/calibrate/repose.hpp"
#endif

namespace terra::cli {
namespace {

using namespace terra::calibrate;

struct CalibrateCli {
  double target = 31.579;
  std::vector<std::string> factors;
  int levels = 6;
  int centre_points = 5;
  int verify = 4;
  int seeds_per_run = 1;
  std::uint64_t seed = 1;
  double tolerance = 1.0;
  bool no_refine = false;
  bool coarse = false;
  std::string floor;  // empty: the scale's
  int jobs = 0;
  std::string work = "calibrate_repose";
  std::string out;
  bool json = false;
  bool restart = false;
  bool progress = false;
  std::string response = "dem";
  double noise = 0.544;
  double delay = 0.0;
  dem::ContactChoice contact;  // the DEM's contact law (terra/dem/contact.hpp)
};

// The options the answer depends on, as a command line (for the material file's provenance; --work,
// --out, --jobs and --progress left out: they do not change the answer).
auto provenance(const CalibrateCli& o, const std::vector<Factor>& factors) -> std::vector<std::string> {
  std::vector<std::string> c{"terra", "calibrate", "repose", "--target", num(o.target)};
  for (const Factor& f : factors) c.push_back(fmt::format("--factor {}={}:{}", f.name, f.low, f.high));
  c.push_back(fmt::format("--levels {} --center-points {} --verify {} --seeds-per-run {} --seed {} --tolerance {}",
                          o.levels, o.centre_points, o.verify, o.seeds_per_run, o.seed, num(o.tolerance)));
  if (o.no_refine) c.emplace_back("--no-refine");
  if (o.coarse) c.emplace_back("--coarse");
  if (o.contact.rolling != dem::RollingLaw::eq26) c.push_back(std::string("--rolling-law ") + dem::rolling_law_name(o.contact.rolling));
  if (o.contact.torsion) c.emplace_back("--rolling-torsion");
  if (o.contact.tangential != dem::TangentialCap::total)
    c.push_back(std::string("--tangential-cap ") + dem::tangential_cap_name(o.contact.tangential));
  if (o.response != "dem") c.push_back(fmt::format("--response {} --noise {}", o.response, num(o.noise)));
  return c;
}

void run_calibrate_repose(const CalibrateCli& o) {
  const std::vector<Factor> factors = loop_factors(o.factors);
  if (o.jobs < 0) raise_field("--jobs", std::to_string(o.jobs), "must be 1 to 1024 (0: the number of cores)");
  if (!o.floor.empty() && o.floor != "steel" && o.floor != "sand") raise_field("--floor", o.floor, "must be steel or sand");
  if (!(o.noise >= 0.0) || !std::isfinite(o.noise)) raise_field("--noise", num(o.noise), "must be >= 0 (degrees)");
  if (!(o.delay >= 0.0 && o.delay <= 60.0)) raise_field("--delay", num(o.delay), "must satisfy 0 <= delay <= 60 (s)");
  LoopOptions lo;
  lo.target = o.target;
  lo.levels = static_cast<std::size_t>(std::max(o.levels, 0));
  lo.centre_points = static_cast<std::size_t>(std::max(o.centre_points, 0));
  lo.verify = static_cast<std::size_t>(std::max(o.verify, 0));
  lo.seeds_per_run = static_cast<std::size_t>(std::max(o.seeds_per_run, 0));
  lo.seed = o.seed;
  lo.tolerance = o.tolerance;
  lo.refine = !o.no_refine;
  lo.jobs = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : std::max(1U, std::thread::hardware_concurrency());
  validate(lo);

  Sand sand;
  StoreSettings extra;
  Response response;
  std::string desc;
  if (o.response == "dem") {
#ifdef TERRA_HAVE_REPOSE
    dem::ReposeSettings base = o.coarse ? dem::ReposeSettings::coarse() : dem::ReposeSettings{};
    base.threads = 1;  // one run per job; a one-thread run is bit-for-bit repeatable
    if (!o.floor.empty()) base.floor_contact = o.floor == "sand" ? dem::ReposeSettings::Floor::sand : dem::ReposeSettings::Floor::steel;
    base.contact = o.contact;
    dem::validate(base);
    sand = {base.radius, base.density, base.youngs_modulus, base.poisson, base.restitution, base.static_friction,
            base.rolling_friction};
    extra.emplace_back("response", "dem");
    extra.emplace_back("coarse", o.coarse ? "true" : "false");
    for (const auto& kv : repose_store_settings(base)) extra.push_back(kv);
    desc = o.coarse ? "DEM repose test (coarse)" : "DEM repose test";
    response = repose_response(base, factors);
#else
    raise_field("--response", "dem", "this terra is built without the DEM repose test (TERRA_BUILD_DEM=OFF); "
                                     "--response quadratic is the analytic stand-in");
#endif
  } else if (o.response == "quadratic") {
    if (o.coarse) raise_field("--coarse", "true", "applies to --response dem only");
    extra.emplace_back("response", "quadratic");
    extra.emplace_back("noise", num(o.noise));
    desc = fmt::format("paper Table 3 quadratic + noise sd {:g} deg (test stand-in for DEM)", o.noise);
    response = quadratic_response(factors, o.noise, o.delay, sand);
  } else {
    raise_field("--response", o.response, "must be dem or quadratic (a test and demo stand-in)");
  }

  const WorkDirectory work{o.work};
  work.prepare();
  RunStore store(work.runs(), loop_settings(factors, lo, extra), o.restart);
  if (store.resumed() > 0)
    fmt::print(stderr, "calibrate repose: resuming: {} finished runs read back from {}\n", store.resumed(), store.path());
  Progress line(o.progress);
  LoopResult r;
  try {
    r = run_loop(factors, lo, response, store, [&line](const LoopProgress& p) { line.say(progress_text(p), true); });
  } catch (...) {
    line.finish();  // the error message on a line of its own
    throw;
  }
  line.finish();

  const std::string json = result_json(r, desc, sand);
  const std::string table = result_table(r, desc);
  work.write_results(json, table);
  if (o.json) fmt::print("{}\n", json);
  else fmt::print("{}", table);
  if (!r.converged) raise(errc::no_convergence, not_converged_message(r));
  const std::string out = o.out.empty() ? work.material() : o.out;
  runtime::write_durably(out, material_toml(r, desc, sand, provenance(o, factors), std::string("terra ") + TERRA_VERSION));
  fmt::print(stderr, "calibrate repose: converged in {} runs ({} resumed); wrote {}\n", r.runs, r.runs_resumed, out);
}

}  // namespace

void setup_calibrate(CLI::App& app) {
  CLI::App* cal = app.add_subcommand("calibrate", "Calibrate DEM contact parameters against a measurement (closed loop)");
  cal->require_subcommand(1);
  auto o = std::make_shared<CalibrateCli>();
  CLI::App* rep = cal->add_subcommand(
      "repose",
      "The seed's §3.3 calibration to an angle of repose: path of steepest ascent with the DEM repose test, "
      "Box-Behnken design on the best level, quadratic fit, optimum, verification; resumable, parallel");
  rep->add_option("--target", o->target, "Measured angle of repose, degrees")->capture_default_str();
  rep->add_option("--factor", o->factors,
                  "Factor NAME=LOW:HIGH, the path's bounds; NAME restitution, static_friction or rolling_friction, "
                  "at least two (default: the seed's GEMM ranges 0.15:0.75, 0.44:2.5, 0.05:0.3)");
  rep->add_option("--levels", o->levels, "Levels on the path of steepest ascent (paper Table 2: 6)")->capture_default_str();
  rep->add_option("--center-points", o->centre_points, "Centre runs of the Box-Behnken design (paper Table 3: 5)")
      ->capture_default_str();
  rep->add_option("--verify", o->verify, "Repeated runs at the optimum (paper §3.3.4: 4)")->capture_default_str();
  rep->add_option("--seeds-per-run", o->seeds_per_run, "Runs (seeds) averaged at each path level and design point")
      ->capture_default_str();
  rep->add_option("--seed", o->seed, "Base seed of the runs")->capture_default_str();
  rep->add_option("--tolerance", o->tolerance,
                  "Converged when |verification mean - target| <= max(TOLERANCE, 2 standard errors), degrees")
      ->capture_default_str();
  rep->add_flag("--no-refine", o->no_refine,
                "Give up at once when not converged (default: one refinement, a second design with halved ranges)");
  rep->add_flag("--coarse", o->coarse, "The CI-sized repose test (ReposeSettings::coarse())");
  rep->add_option("--floor", o->floor,
                  "What the heaps lie on: steel, or sand (the sand's own contact, moving with the factors; default: the "
                  "scale's, sand at full size, steel with --coarse)");
#ifdef TERRA_HAVE_REPOSE
  add_contact_options(*rep, o->contact);
#endif
  rep->add_option("--jobs", o->jobs, "DEM runs in parallel, one thread each (default: the number of cores)");
  rep->add_option("--work", o->work, "Directory of the run store (runs.jsonl), result.json, report.txt")
      ->capture_default_str();
  rep->add_option("--out", o->out, "Calibrated material file (TOML; default WORK/calibrated_sand.toml)");
  rep->add_flag("--json", o->json, "Print the answer as one JSON object");
  rep->add_flag("--restart", o->restart, "Discard the runs stored in --work (needed when the settings changed)");
  rep->add_flag("--progress", o->progress, "Show the progress line on stderr even when it is not a terminal");
  rep->add_option("--response", o->response,
                  "Test/demo option: dem (the DEM repose test) or quadratic (the seed's Table 3 surface plus "
                  "Gaussian noise, no DEM)")
      ->capture_default_str();
  rep->add_option("--noise", o->noise, "Test/demo option: noise sd of --response quadratic, degrees")
      ->capture_default_str();
  rep->add_option("--delay", o->delay, "Test/demo option: seconds each --response quadratic run sleeps")
      ->capture_default_str();
  FlagNames flags{{"target", "--target"},         {"factor", "--factor"},   {"levels", "--levels"},
                  {"centre_points", "--center-points"}, {"verify", "--verify"}, {"seeds_per_run", "--seeds-per-run"},
                  {"tolerance", "--tolerance"},   {"jobs", "--jobs"},       {"work", "--work"}};
#ifdef TERRA_HAVE_REPOSE
  for (const auto& f : contact_flags()) flags.push_back(f);
#endif
  rep->callback(naming_flags(flags, [o] { run_calibrate_repose(*o); }));
}

}  // namespace terra::cli
