// The closed loop's reports and its work directory (terra/calibrate/loop_report.hpp).
#include "terra/calibrate/loop_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#include "common/json.hpp"
#include "common/toml.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::calibrate {
namespace {

auto num(double v) -> std::string { return fmt::format("{}", v); }

auto duration(double s) -> std::string {
  if (!std::isfinite(s) || s < 0.0) return "-";
  const auto t = static_cast<long long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{}:{:02}", t / 60, t % 60);
}

}  // namespace

// --factor NAME=LOW:HIGH for one of the three contact parameters, within its physical domain.
auto contact_factor(const std::string& spec) -> Factor {
  const std::string names = "NAME restitution, static_friction or rolling_friction";
  Factor f = parse_factor(spec, names);
  if (f.name != "restitution" && f.name != "static_friction" && f.name != "rolling_friction")
    raise_field("factor", spec, names.substr(0, 4) + " must be" + names.substr(4));
  const std::string range = spec.substr(spec.find('=') + 1);
  if (f.name == "restitution" && !(f.low > 0.0 && f.high <= 1.0))
    raise_field("factor restitution", range, "must satisfy 0 < LOW < HIGH <= 1 (a restitution coefficient)");
  if (f.name != "restitution" && !(f.low >= 0.0))
    raise_field("factor " + f.name, range, "must satisfy 0 <= LOW < HIGH (a friction coefficient)");
  return f;
}

auto loop_factors(const std::vector<std::string>& specs) -> std::vector<Factor> {
  std::vector<Factor> factors;
  if (specs.empty()) {  // the paper's GEMM ranges (§3.3.2)
    factors = {{"restitution", 0.15, 0.75}, {"static_friction", 0.44, 2.5}, {"rolling_friction", 0.05, 0.3}};
  } else {
    for (const std::string& s : specs) factors.push_back(contact_factor(s));
  }
  for (std::size_t i = 0; i < factors.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (factors[i].name == factors[j].name) raise_field("factor", factors[i].name, "is named twice");
  if (factors.size() < 2) raise_field("factor", specs.front(), "name at least two of the three contact parameters");
  return factors;
}

void validate(const LoopOptions& o) {
  if (!std::isfinite(o.target) || !(o.target > 0.0 && o.target < 90.0))
    raise_field("target", num(o.target), "must satisfy 0 < target < 90 (an angle of repose, degrees)");
  if (o.levels < 3 || o.levels > 50) raise_field("levels", std::to_string(o.levels), "must be 3 to 50");
  if (o.centre_points < 1 || o.centre_points > 100) raise_field("centre_points", std::to_string(o.centre_points), "must be 1 to 100");
  if (o.verify < 2 || o.verify > 1000) raise_field("verify", std::to_string(o.verify), "must be 2 to 1000");
  if (o.seeds_per_run < 1 || o.seeds_per_run > 100) raise_field("seeds_per_run", std::to_string(o.seeds_per_run), "must be 1 to 100");
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
    raise_field("tolerance", num(o.tolerance), "must be a finite number > 0 (degrees)");
  if (o.jobs < 1 || o.jobs > 1024) raise_field("jobs", std::to_string(o.jobs), "must be 1 to 1024 (0: the number of cores)");
}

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
                   const std::vector<std::string>& command, const std::string& producer) -> std::string {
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
  t += fmt::format("\n# produced by {}:", producer);
  for (const std::string& a : command) t += " " + a;
  t += "\n\n[sand]\n";
  t += fmt::format("radius = {}            # m\n", toml_text::toml_float(sand.radius));
  t += fmt::format("density = {}          # kg/m^3\n", toml_text::toml_float(sand.density));
  t += fmt::format("youngs_modulus = {}     # Pa\n", toml_text::toml_float(sand.youngs_modulus));
  t += fmt::format("poisson = {}\n", toml_text::toml_float(sand.poisson));
  for (const auto& [name, fixed] : {std::pair<std::string, double>{"restitution", sand.restitution},
                                    {"static_friction", sand.static_friction},
                                    {"rolling_friction", sand.rolling_friction}}) {
    bool calibrated = false;
    for (const Factor& x : f) calibrated = calibrated || x.name == name;
    t += fmt::format("{} = {}   # {}\n", name, toml_text::toml_float(factor_value(f, v.factors, name, fixed)),
                     calibrated ? "calibrated" : "fixed (not a factor)");
  }
  t += "\n[calibration]\n";
  t += fmt::format("target_deg = {}\n", toml_text::toml_float(r.options.target));
  t += fmt::format("verification_mean_deg = {}\n", toml_text::toml_float(v.mean));
  t += fmt::format("verification_sd_deg = {}\n", toml_text::toml_float(v.sd));
  t += fmt::format("verification_runs = {}\n", v.values.size());
  t += fmt::format("tolerance_deg = {}\n", toml_text::toml_float(v.tolerance));
  t += fmt::format("converged = {}\n", r.converged ? "true" : "false");
  return t;
}

auto not_converged_message(const LoopResult& r) -> std::string {
  const Verification& v = r.final_stage().verification;
  const auto by_mean = [](const PathLevel& a, const PathLevel& b) { return a.mean < b.mean; };
  return fmt::format("calibrate repose: not converged{}: the verification mean {:.3f} deg misses the target {:g} deg "
                     "by {:+.3f} deg (tolerance {:.3g} deg); path angles {:.2f} to {:.2f} deg — widen the factor "
                     "ranges if the target lies outside them, or add --verify / --seeds-per-run runs; no material "
                     "file written",
                     r.options.refine ? " after one refinement" : "", v.mean, r.options.target, v.error, v.tolerance,
                     std::min_element(r.path.begin(), r.path.end(), by_mean)->mean,
                     std::max_element(r.path.begin(), r.path.end(), by_mean)->mean);
}

auto quadratic_response(const std::vector<Factor>& factors, double noise, double delay_s, const Sand& fixed) -> Response {
  const auto delay = std::chrono::duration<double>(delay_s);
  return [factors, noise, delay, fixed](const std::vector<double>& x, std::uint64_t seed) {
    if (delay.count() > 0.0) std::this_thread::sleep_for(delay);
    return seed_table3_noisy(factor_value(factors, x, "restitution", fixed.restitution),
                             factor_value(factors, x, "static_friction", fixed.static_friction),
                             factor_value(factors, x, "rolling_friction", fixed.rolling_friction), seed, noise);
  };
}

void WorkDirectory::prepare() const {
  if (dir.empty()) raise_field("work", "(empty)", "must name a directory");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) raise(errc::io, fmt::format("{}: cannot create the work directory: {}", dir.string(), ec.message()));
  runtime::remove_stale_temporaries(dir.string());  // of a process killed while writing
}

void WorkDirectory::write_results(const std::string& json, const std::string& table) const {
  runtime::write_durably(result(), json + "\n");
  runtime::write_durably(report(), table);
}

}  // namespace terra::calibrate
