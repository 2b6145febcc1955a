// terra calibrate repose: the seed's calibration of the sand–sand contact parameters to a measured
// angle of repose as one closed loop (§3.3) — the path of steepest ascent with the DEM repose test,
// a Box–Behnken design centred on the best level, the quadratic surface, the optimum for the target,
// its verification by repeated runs — every run stored in --work as it finishes (an interrupted
// calibration resumes), the runs spread over --jobs threads, and a calibrated material file written.
#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string_view>
#include <thread>

#include "commands.hpp"
#include "common/json.hpp"
#include "common.hpp"
#include "terra/calibrate/loop.hpp"
#include "terra/calibrate/store.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/paper_materials.hpp"
#ifdef TERRA_HAVE_REPOSE
#include "terra/calibrate/repose.hpp"
#endif

namespace terra::cli {
namespace {

using namespace terra::calibrate;
namespace fs = std::filesystem;

// The sand the calibrated contact parameters belong to (seed Table 5), for the material file.
struct Sand {
  double radius = dem::paper::sand_radius;
  double density = dem::paper::sand_density;
  double youngs_modulus = dem::paper::sand_youngs_modulus;
  double poisson = dem::paper::sand_poisson;
  double restitution = dem::paper::sand_restitution;
  double static_friction = dem::paper::sand_static_friction;
  double rolling_friction = dem::paper::sand_rolling_friction;
};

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
};

auto number(std::string_view s, double& v) -> bool {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

auto toml_float(double v) -> std::string {  // a TOML float, never an integer
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// --factor NAME=LOW:HIGH for one of the three contact parameters, within its physical domain.
auto parse_factor(const std::string& spec) -> Factor {
  const auto eq = spec.find('=');
  const auto colon = spec.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    raise_field("--factor", spec, "must be NAME=LOW:HIGH (NAME restitution, static_friction or rolling_friction)");
  Factor f;
  f.name = spec.substr(0, eq);
  const std::string lo = spec.substr(eq + 1, colon - eq - 1);
  const std::string hi = spec.substr(colon + 1);
  if (f.name != "restitution" && f.name != "static_friction" && f.name != "rolling_friction")
    raise_field("--factor", spec, "NAME must be restitution, static_friction or rolling_friction");
  if (!number(lo, f.low)) raise_field("--factor " + f.name, lo, "LOW must be a finite number (NAME=LOW:HIGH)");
  if (!number(hi, f.high)) raise_field("--factor " + f.name, hi, "HIGH must be a finite number (NAME=LOW:HIGH)");
  if (!(f.low < f.high)) raise_field("--factor " + f.name, lo + ":" + hi, "must satisfy LOW < HIGH");
  if (f.name == "restitution" && !(f.low > 0.0 && f.high <= 1.0))
    raise_field("--factor restitution", lo + ":" + hi, "must satisfy 0 < LOW < HIGH <= 1 (a restitution coefficient)");
  if (f.name != "restitution" && !(f.low >= 0.0))
    raise_field("--factor " + f.name, lo + ":" + hi, "must satisfy 0 <= LOW < HIGH (a friction coefficient)");
  return f;
}

auto duration(double s) -> std::string {
  if (!std::isfinite(s) || s < 0.0) return "-";
  const auto t = static_cast<long long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{}:{:02}", t / 60, t % 60);
}

// The loop's progress line (cli::Progress: rewritten in place on a terminal, one line per run otherwise).
auto progress_text(const LoopProgress& p) -> std::string {
  return fmt::format("calibrate repose: {} {}/{} | runs {}/{}{} | last {} | elapsed {} | ETA {}", p.phase, p.phase_done,
                     p.phase_total, p.done, p.total, p.resumed ? fmt::format(" ({} resumed)", p.resumed) : "",
                     p.last ? fmt::format("{:.2f} deg", *p.last) : "-", duration(p.elapsed_s), p.eta_s ? duration(*p.eta_s) : "-");
}

// The answer as one JSON object: deterministic (no times, no paths), so a resumed calibration
// prints exactly what an uninterrupted one prints.
auto result_json(const LoopResult& r, const std::string& response_desc, const Sand& sand)
    -> std::string {
  const std::vector<Factor>& f = r.factors;
  auto point = [&](const std::vector<double>& x) {
    json::Value p = json::Value::object();
    for (std::size_t j = 0; j < f.size(); ++j) p[f[j].name] = x[j];
    return p;
  };
  json::Value j;
  j["command"] = "calibrate repose";
  j["response"] = response_desc;
  j["target_deg"] = r.options.target;
  json::Value factors = json::Value::array();
  for (const Factor& x : f) {
    json::Value fj;
    fj["name"] = x.name;
    fj["low"] = x.low;
    fj["high"] = x.high;
    factors.push_back(std::move(fj));
  }
  j["factors"] = std::move(factors);
  j["levels"] = r.options.levels;
  j["center_points"] = r.options.centre_points;
  j["verify"] = r.options.verify;
  j["seeds_per_run"] = r.options.seeds_per_run;
  j["seed"] = r.options.seed;
  j["tolerance_deg"] = r.options.tolerance;
  j["refine"] = r.options.refine;
  json::Value path = json::Value::array();
  for (std::size_t l = 0; l < r.path.size(); ++l) {
    const PathLevel& p = r.path[l];
    json::Value pj;
    pj["level"] = l + 1;
    pj["factors"] = point(p.factors);
    pj["values_deg"] = p.values;
    pj["mean_deg"] = p.mean;
    pj["relative_error_percent"] = p.relative_error_percent;
    path.push_back(std::move(pj));
  }
  j["path"] = std::move(path);
  json::Value choice;
  choice["level"] = r.path_choice + 1;
  choice["low_level"] = r.box_low + 1;
  choice["high_level"] = r.box_high + 1;
  j["path_choice"] = std::move(choice);
  json::Value stages = json::Value::array();
  for (const Stage& st : r.stages) {
    json::Value sj;
    sj["phase"] = st.phase;
    sj["design"] = st.design;
    json::Value box = json::Value::object();
    for (const Factor& x : st.box) box[x.name] = {x.low, x.high};
    sj["box"] = std::move(box);
    json::Value runs = json::Value::array();
    for (Eigen::Index i = 0; i < st.coded.rows(); ++i) {
      std::vector<double> coded, actual;
      for (Eigen::Index c = 0; c < st.coded.cols(); ++c) {
        coded.push_back(st.coded(i, c));
        actual.push_back(st.actual(i, c));
      }
      json::Value run;
      run["std_order"] = i + 1;
      run["coded"] = coded;
      run["factors"] = point(actual);
      run["values_deg"] = st.values[static_cast<std::size_t>(i)];
      run["mean_deg"] = st.y(i);
      runs.push_back(std::move(run));
    }
    sj["runs"] = std::move(runs);
    const Surface& sf = st.surface;
    const AnovaRow* lof = sf.row("lack_of_fit");
    const AnovaRow* model = sf.row("model");
    sj["r2"] = sf.r2;
    sj["r2_adj"] = sf.r2_adj;
    sj["r2_pred"] = json::optional(sf.r2_pred);
    sj["model_p"] = json::optional(model ? model->p : std::nullopt);
    sj["lack_of_fit_p"] = json::optional(lof ? lof->p : std::nullopt);
    sj["std_dev"] = sf.std_dev;
    json::Value coefs = json::Value::object();
    for (std::size_t t = 0; t < sf.terms.size(); ++t) coefs[sf.terms[t].name] = sf.coef_coded(static_cast<Eigen::Index>(t));
    sj["coefficients_coded"] = std::move(coefs);
    const Solution& b = st.optimum.best;
    sj["optimum"] = point(st.verification.factors);
    sj["optimum_coded"] = std::vector<double>(b.coded.data(), b.coded.data() + b.coded.size());
    sj["optimum_predicted_deg"] = b.predicted;
    sj["target_met"] = st.optimum.target_met;
    const Verification& v = st.verification;
    json::Value vj;
    vj["seeds"] = v.seeds;
    vj["values_deg"] = v.values;
    vj["mean_deg"] = v.mean;
    vj["sd_deg"] = v.sd;
    vj["se_deg"] = v.se;
    vj["error_deg"] = v.error;
    vj["tolerance_deg"] = v.tolerance;
    vj["converged"] = v.converged;
    sj["verification"] = std::move(vj);
    stages.push_back(std::move(sj));
  }
  j["stages"] = std::move(stages);
  const Verification& v = r.final_stage().verification;
  j["converged"] = r.converged;
  j["runs"] = r.runs;
  j["calibrated"] = point(v.factors);
  j["verification_mean_deg"] = v.mean;
  j["verification_sd_deg"] = v.sd;
  j["error_deg"] = v.error;
  j["tolerance_deg_final"] = v.tolerance;
  json::Value sj;
  sj["radius_m"] = sand.radius;
  sj["density_kg_m3"] = sand.density;
  sj["youngs_modulus_Pa"] = sand.youngs_modulus;
  sj["poisson"] = sand.poisson;
  sj["restitution"] = factor_value(f, v.factors, "restitution", sand.restitution);
  sj["static_friction"] = factor_value(f, v.factors, "static_friction", sand.static_friction);
  sj["rolling_friction"] = factor_value(f, v.factors, "rolling_friction", sand.rolling_friction);
  j["sand"] = std::move(sj);
  return json::dump(j, json::Digits::shortest, json::Separators::compact);
}

// The tables a reader of the seed's §3.3 expects: Table 2, Table 3 and the fit, the optimum, the check.
auto result_table(const LoopResult& r, const std::string& response_desc) -> std::string {
  const std::vector<Factor>& f = r.factors;
  std::string t = fmt::format("terra calibrate repose: target {:g} deg, response {}, {} factors\n\n", r.options.target,
                              response_desc, f.size());
  t += fmt::format("Path of steepest ascent (seed Table 2): {} levels, equal steps from LOW to HIGH\n", r.path.size());
  t += fmt::format("{:>5}", "level");
  for (const Factor& x : f) t += fmt::format(" {:>16}", x.name);
  t += fmt::format(" {:>12} {:>14}\n", "angle [deg]", "rel. error [%]");
  for (std::size_t l = 0; l < r.path.size(); ++l) {
    t += fmt::format("{:>5}", l + 1);
    for (double x : r.path[l].factors) t += fmt::format(" {:>16.5g}", x);
    t += fmt::format(" {:>12.3f} {:>14.2f}{}\n", r.path[l].mean, r.path[l].relative_error_percent,
                     l == r.path_choice ? "  <- nearest the target" : "");
  }
  t += fmt::format("  design levels {} (low) .. {} (high){}\n", r.box_low + 1, r.box_high + 1,
                   r.path_choice == 0 || r.path_choice + 1 == r.path.size()
                       ? " (the chosen level is at an end of the path: the window moved inward)"
                       : "");
  for (const Stage& st : r.stages) {
    t += fmt::format("\n{} ({}{}): {} runs, box", st.phase == "bbd" ? "Design" : "Refinement: second design",
                     st.design, st.phase == "bbd" ? ", seed Table 3" : ", centred on the optimum, halved ranges",
                     st.coded.rows());
    for (const Factor& x : st.box) t += fmt::format(" {} {:.5g}..{:.5g}", x.name, x.low, x.high);
    t += "\n";
    t += fmt::format("{:>4}", "std");
    for (std::size_t j = 0; j < f.size(); ++j) t += fmt::format(" {:>3}", factor_letter(j));
    for (const Factor& x : f) t += fmt::format(" {:>16}", x.name);
    t += fmt::format(" {:>12}\n", "angle [deg]");
    for (Eigen::Index i = 0; i < st.coded.rows(); ++i) {
      t += fmt::format("{:>4}", i + 1);
      for (Eigen::Index c = 0; c < st.coded.cols(); ++c) t += fmt::format(" {:>3g}", st.coded(i, c));
      for (Eigen::Index c = 0; c < st.actual.cols(); ++c) t += fmt::format(" {:>16.5g}", st.actual(i, c));
      t += fmt::format(" {:>12.3f}\n", st.y(i));
    }
    const Surface& s = st.surface;
    const AnovaRow* lof = s.row("lack_of_fit");
    const AnovaRow* model = s.row("model");
    auto p = [](const std::optional<double>& v) {
      return v ? (*v < 1e-4 ? std::string("< 0.0001") : fmt::format("{:.4f}", *v)) : std::string("n/a");
    };
    t += fmt::format("  quadratic fit: R² {:.4f}, adjusted R² {:.4f}, predicted R² {}, std. dev. {:.3g} deg\n", s.r2,
                     s.r2_adj, s.r2_pred ? fmt::format("{:.4f}", *s.r2_pred) : "n/a", s.std_dev);
    t += fmt::format("  model p {}, lack of fit p {}{}\n", p(model ? model->p : std::nullopt),
                     p(lof ? lof->p : std::nullopt),
                     lof && lof->p ? (*lof->p < 0.05 ? " (significant)" : " (not significant)") : "");
    t += "  coded coefficients:";
    for (std::size_t k = 0; k < s.terms.size(); ++k)
      t += fmt::format(" {} {:.4g}", s.terms[k].name, s.coef_coded(static_cast<Eigen::Index>(k)));
    t += "\n";
    t += fmt::format("  optimum ({}):", st.optimum.target_met ? "meets the target, nearest the design centre"
                                                              : "target not reached in the box: the most desirable point");
    for (std::size_t j = 0; j < f.size(); ++j) t += fmt::format(" {} {:.5g}", f[j].name, st.verification.factors[j]);
    t += fmt::format(", predicted {:.3f} deg\n", st.optimum.best.predicted);
    const Verification& v = st.verification;
    t += fmt::format("  verification ({} runs):", v.values.size());
    for (double x : v.values) t += fmt::format(" {:.3f}", x);
    t += fmt::format(" -> {:.3f} ± {:.3f} deg (mean ± sd); error {:+.3f} deg, tolerance {:.3g} deg: {}\n", v.mean, v.sd,
                     v.error, v.tolerance, v.converged ? "converged" : "NOT converged");
  }
  const Verification& v = r.final_stage().verification;
  t += fmt::format("\nResult: {}", r.converged ? "converged;" : "did not converge;");
  for (std::size_t j = 0; j < f.size(); ++j) t += fmt::format(" {} {:.5g}", f[j].name, v.factors[j]);
  t += fmt::format("; angle {:.3f} ± {:.3f} deg against the target {:g} deg ({} runs)\n", v.mean, v.sd, r.options.target,
                   r.runs);
  return t;
}

auto material_toml(const LoopResult& r, const std::string& response_desc, const Sand& sand,
                   const std::vector<std::string>& command) -> std::string {
  const std::vector<Factor>& f = r.factors;
  const Verification& v = r.final_stage().verification;
  std::string t;
  t += "# terra calibrate repose: sand-sand contact parameters calibrated to the angle of repose (seed paper\n";
  t += "# WEVJ 2025, 16, 569, §3.3: path of steepest ascent, Box-Behnken design, quadratic surface, optimum).\n";
  t += fmt::format("# target {} deg; verification {:.3f} +- {:.3f} deg (mean +- sd of {} runs), error {:+.3f} deg,\n",
                   r.options.target, v.mean, v.sd, v.values.size(), v.error);
  t += fmt::format("# tolerance {:.3g} deg = max({}, 2 SE); {} runs in all{}.\n", v.tolerance, r.options.tolerance, r.runs,
                   r.stages.size() > 1 ? ", after one refinement" : "");
  t += fmt::format("# response: {}; seed {}; path levels {}, centre points {}, seeds per run {}.\n", response_desc,
                   r.options.seed, r.options.levels, r.options.centre_points, r.options.seeds_per_run);
  t += "# path bounds:";
  for (const Factor& x : f) t += fmt::format(" {} {}:{}", x.name, x.low, x.high);
  t += "\n# final design box:";
  for (const Factor& x : r.final_stage().box) t += fmt::format(" {} {:.6g}:{:.6g}", x.name, x.low, x.high);
  t += fmt::format("\n# [sand] R, rho, E, nu: the sand of the repose test that was calibrated ({}).", response_desc);
  t += fmt::format("\n# produced by terra {}:", TERRA_VERSION);
  for (const std::string& a : command) t += " " + a;
  t += "\n\n[sand]\n";
  t += fmt::format("radius = {}            # m\n", toml_float(sand.radius));
  t += fmt::format("density = {}          # kg/m^3\n", toml_float(sand.density));
  t += fmt::format("youngs_modulus = {}     # Pa\n", toml_float(sand.youngs_modulus));
  t += fmt::format("poisson = {}\n", toml_float(sand.poisson));
  for (const auto& [name, fixed] : {std::pair<std::string, double>{"restitution", sand.restitution},
                                    {"static_friction", sand.static_friction},
                                    {"rolling_friction", sand.rolling_friction}}) {
    bool calibrated = false;
    for (const Factor& x : f) calibrated = calibrated || x.name == name;
    t += fmt::format("{} = {}   # {}\n", name, toml_float(factor_value(f, v.factors, name, fixed)),
                     calibrated ? "calibrated" : "fixed (not a factor)");
  }
  t += "\n[calibration]\n";
  t += fmt::format("target_deg = {}\n", toml_float(r.options.target));
  t += fmt::format("verification_mean_deg = {}\n", toml_float(v.mean));
  t += fmt::format("verification_sd_deg = {}\n", toml_float(v.sd));
  t += fmt::format("verification_runs = {}\n", v.values.size());
  t += fmt::format("tolerance_deg = {}\n", toml_float(v.tolerance));
  t += fmt::format("converged = {}\n", r.converged ? "true" : "false");
  return t;
}

// The options the answer depends on, as a command line (for the material file's provenance; --work,
// --out, --jobs and --progress left out: they do not change the answer).
auto provenance(const CalibrateCli& o, const std::vector<Factor>& factors) -> std::vector<std::string> {
  std::vector<std::string> c{"terra", "calibrate", "repose", "--target", num(o.target)};
  for (const Factor& f : factors) c.push_back(fmt::format("--factor {}={}:{}", f.name, f.low, f.high));
  c.push_back(fmt::format("--levels {} --center-points {} --verify {} --seeds-per-run {} --seed {} --tolerance {}",
                          o.levels, o.centre_points, o.verify, o.seeds_per_run, o.seed, num(o.tolerance)));
  if (o.no_refine) c.emplace_back("--no-refine");
  if (o.coarse) c.emplace_back("--coarse");
  if (o.response != "dem") c.push_back(fmt::format("--response {} --noise {}", o.response, num(o.noise)));
  return c;
}

void run_calibrate_repose(const CalibrateCli& o) {
  std::vector<Factor> factors;
  if (o.factors.empty()) {  // the seed's GEMM ranges (§3.3.2)
    factors = {{"restitution", 0.15, 0.75}, {"static_friction", 0.44, 2.5}, {"rolling_friction", 0.05, 0.3}};
  } else {
    for (const std::string& s : o.factors) factors.push_back(parse_factor(s));
  }
  for (std::size_t i = 0; i < factors.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (factors[i].name == factors[j].name) raise_field("--factor", factors[i].name, "is named twice");
  if (factors.size() < 2) raise_field("--factor", o.factors.front(), "name at least two of the three contact parameters");
  if (!std::isfinite(o.target) || !(o.target > 0.0 && o.target < 90.0))
    raise_field("--target", num(o.target), "must satisfy 0 < target < 90 (an angle of repose, degrees)");
  if (o.levels < 3 || o.levels > 50) raise_field("--levels", std::to_string(o.levels), "must be 3 to 50");
  if (o.centre_points < 1 || o.centre_points > 100)
    raise_field("--center-points", std::to_string(o.centre_points), "must be 1 to 100");
  if (o.verify < 2 || o.verify > 1000) raise_field("--verify", std::to_string(o.verify), "must be 2 to 1000");
  if (o.seeds_per_run < 1 || o.seeds_per_run > 100)
    raise_field("--seeds-per-run", std::to_string(o.seeds_per_run), "must be 1 to 100");
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
    raise_field("--tolerance", num(o.tolerance), "must be a finite number > 0 (degrees)");
  if (o.jobs < 0 || o.jobs > 1024) raise_field("--jobs", std::to_string(o.jobs), "must be 1 to 1024 (0: the number of cores)");
  if (o.work.empty()) raise_field("--work", "(empty)", "must name a directory");
  if (!o.floor.empty() && o.floor != "steel" && o.floor != "sand") raise_field("--floor", o.floor, "must be steel or sand");
  if (!(o.noise >= 0.0) || !std::isfinite(o.noise)) raise_field("--noise", num(o.noise), "must be >= 0 (degrees)");
  if (!(o.delay >= 0.0 && o.delay <= 60.0)) raise_field("--delay", num(o.delay), "must satisfy 0 <= delay <= 60 (s)");

  LoopOptions lo;
  lo.target = o.target;
  lo.levels = static_cast<std::size_t>(o.levels);
  lo.centre_points = static_cast<std::size_t>(o.centre_points);
  lo.verify = static_cast<std::size_t>(o.verify);
  lo.seeds_per_run = static_cast<std::size_t>(o.seeds_per_run);
  lo.seed = o.seed;
  lo.tolerance = o.tolerance;
  lo.refine = !o.no_refine;
  lo.jobs = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : std::max(1U, std::thread::hardware_concurrency());

  Sand sand;
  StoreSettings extra;
  Response response;
  std::string desc;
  if (o.response == "dem") {
#ifdef TERRA_HAVE_REPOSE
    dem::ReposeSettings base = o.coarse ? dem::ReposeSettings::coarse() : dem::ReposeSettings{};
    base.threads = 1;  // one run per job; a one-thread run is bit-for-bit repeatable
    if (!o.floor.empty()) base.floor_contact = o.floor == "sand" ? dem::ReposeSettings::Floor::sand : dem::ReposeSettings::Floor::steel;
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
    desc = fmt::format("seed Table 3 quadratic + noise sd {:g} deg (test stand-in for DEM)", o.noise);
    const double noise = o.noise;
    const auto delay = std::chrono::duration<double>(o.delay);
    const Sand fixed = sand;
    response = [factors, noise, delay, fixed](const std::vector<double>& x, std::uint64_t seed) {
      if (delay.count() > 0.0) std::this_thread::sleep_for(delay);
      return seed_table3_noisy(factor_value(factors, x, "restitution", fixed.restitution),
                               factor_value(factors, x, "static_friction", fixed.static_friction),
                               factor_value(factors, x, "rolling_friction", fixed.rolling_friction), seed, noise);
    };
  } else {
    raise_field("--response", o.response, "must be dem or quadratic (a test and demo stand-in)");
  }

  // The work directory: the run store, the answer, the report, the material file.
  const fs::path work(o.work);
  std::error_code ec;
  fs::create_directories(work, ec);
  if (ec) raise(errc::io, fmt::format("--work {}: cannot create the directory: {}", o.work, ec.message()));
  runtime::remove_stale_temporaries(work.string());  // of a process killed while writing
  RunStore store((work / "runs.jsonl").string(), loop_settings(factors, lo, extra), o.restart);
  if (store.resumed() > 0)
    fmt::print(stderr, "calibrate repose: resuming: {} finished runs read back from {}\n", store.resumed(),
               store.path());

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
  runtime::write_durably((work / "result.json").string(), json + "\n");
  runtime::write_durably((work / "report.txt").string(), table);
  if (o.json) fmt::print("{}\n", json);
  else fmt::print("{}", table);
  if (!r.converged) {
    const Verification& v = r.final_stage().verification;
    raise(errc::no_convergence,
          fmt::format("calibrate repose: not converged{}: the verification mean {:.3f} deg misses the target {:g} deg "
                      "by {:+.3f} deg (tolerance {:.3g} deg); path angles {:.2f} to {:.2f} deg — widen the factor "
                      "ranges if the target lies outside them, or add --verify / --seeds-per-run runs; no material "
                      "file written",
                      lo.refine ? " after one refinement" : "", v.mean, lo.target, v.error, v.tolerance,
                      std::min_element(r.path.begin(), r.path.end(),
                                       [](const PathLevel& a, const PathLevel& b) { return a.mean < b.mean; })->mean,
                      std::max_element(r.path.begin(), r.path.end(),
                                       [](const PathLevel& a, const PathLevel& b) { return a.mean < b.mean; })->mean));
  }
  const std::string out = o.out.empty() ? (work / "calibrated_sand.toml").string() : o.out;
  runtime::write_durably(out, material_toml(r, desc, sand, provenance(o, factors)));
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
  rep->add_option("--levels", o->levels, "Levels on the path of steepest ascent (seed Table 2: 6)")->capture_default_str();
  rep->add_option("--center-points", o->centre_points, "Centre runs of the Box-Behnken design (seed Table 3: 5)")
      ->capture_default_str();
  rep->add_option("--verify", o->verify, "Repeated runs at the optimum (seed §3.3.4: 4)")->capture_default_str();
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
  rep->callback([o] { run_calibrate_repose(*o); });
}

}  // namespace terra::cli
