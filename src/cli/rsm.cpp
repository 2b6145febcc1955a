// terra rsm: response-surface calibration. `rsm design` writes a run sheet (Box–Behnken, central
// composite, full factorial, path of steepest ascent); `rsm fit` fits the quadratic surface to the
// runs, prints the ANOVA as Design-Expert does (or one JSON object) and, with --target, optimises
// the desirability of a target response within the design box.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <memory>
#include <string_view>

#include "commands.hpp"
#include "common/json.hpp"
#include "common.hpp"
#include "terra/calibrate/design.hpp"
#include "terra/calibrate/optimize.hpp"
#include "terra/calibrate/report.hpp"
#include "terra/calibrate/runs.hpp"
#include "terra/calibrate/surface.hpp"
#include "terra/core/error.hpp"

namespace terra::cli {
namespace {

using namespace terra::calibrate;

auto number(std::string_view s, double& v) -> bool {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

// NAME=LOW:HIGH
auto parse_factor(const std::string& spec) -> Factor {
  const auto eq = spec.find('=');
  const auto colon = spec.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    raise_field("--factor", spec, "must be NAME=LOW:HIGH");
  Factor f;
  f.name = spec.substr(0, eq);
  const std::string lo = spec.substr(eq + 1, colon - eq - 1);
  const std::string hi = spec.substr(colon + 1);
  if (!number(lo, f.low)) raise_field("--factor " + f.name, lo, "LOW must be a finite number (NAME=LOW:HIGH)");
  if (!number(hi, f.high)) raise_field("--factor " + f.name, hi, "HIGH must be a finite number (NAME=LOW:HIGH)");
  if (!(f.low < f.high)) raise_field("--factor " + f.name, lo + ":" + hi, "must satisfy LOW < HIGH");
  return f;
}

auto parse_factors(const std::vector<std::string>& specs) -> std::vector<Factor> {
  std::vector<Factor> f;
  for (const auto& s : specs) f.push_back(parse_factor(s));
  check_factors(f);
  return f;
}


// ---------------------------------------------------------------------------------------------------
struct FitCli {
  std::string data;
  std::vector<std::string> factors;
  std::string response;
  bool json = false;
  std::optional<double> target;
  std::string limits;
  double tolerance = 0.0;
  std::size_t starts = 2000;
  std::size_t spread = 10;
  std::uint64_t seed = 1;
};

void run_fit(const FitCli& o) {
  if (o.factors.empty()) raise_field("--factor", "(none)", "name at least one factor: --factor NAME=LOW:HIGH");
  const std::vector<Factor> factors = parse_factors(o.factors);
  std::vector<std::string> names;
  for (const Factor& f : factors) names.push_back(f.name);
  const Runs runs = read_runs(o.data, names, o.response);
  const Surface s = fit_surface(factors, runs.x, runs.y, {}, o.data);

  std::optional<Optimum> opt;
  OptimizeOptions oo;
  if (o.target) {
    oo.target = *o.target;
    oo.lower = s.y.minCoeff();
    oo.upper = s.y.maxCoeff();
    if (!o.limits.empty()) {
      const auto c = o.limits.find(':');
      if (c == std::string::npos || !number(std::string_view(o.limits).substr(0, c), oo.lower) ||
          !number(std::string_view(o.limits).substr(c + 1), oo.upper) || !(oo.lower < oo.upper))
        raise_field("--limits", o.limits, "must be LOWER:UPPER with LOWER < UPPER");
    }
    if (o.tolerance < 0.0) raise_field("--tolerance", fmt::format("{}", o.tolerance), "must be >= 0");
    oo.tolerance = o.tolerance;
    oo.starts = o.starts;
    oo.spread = o.spread;
    oo.seed = o.seed;
    opt = optimize_target(s, oo);
  }

  if (o.json) {
    fmt::print("{}\n", surface_json(s, o.data, o.response, opt, oo));
    return;
  }
  fmt::print("{}", surface_text(s, o.data, o.response, opt, oo));
}

// ---------------------------------------------------------------------------------------------------
struct DesignCli {
  std::vector<std::string> factors;
  std::string type = "box-behnken";
  int centre_points = -1;
  std::uint64_t seed = 1;
  int levels = 0;
  std::string alpha = "rotatable";
  std::string gradient;
  double step = 1.0;
  std::string out;
};

void run_design(const DesignCli& o) {
  if (o.factors.empty()) raise_field("--factor", "(none)", "name at least one factor: --factor NAME=LOW:HIGH");
  const std::vector<Factor> factors = parse_factors(o.factors);
  const std::size_t k = factors.size();
  if (o.centre_points < -1 || o.centre_points > 1000)
    raise_field("--center-points", std::to_string(o.centre_points), "must be 0 to 1000");
  if (o.levels < 0) raise_field("--levels", std::to_string(o.levels), "must be >= 2");
  auto cp = [&](int def) { return static_cast<std::size_t>(o.centre_points < 0 ? def : o.centre_points); };
  Eigen::MatrixXd coded;
  bool randomise = true;
  if (o.type == "box-behnken") {
    coded = box_behnken(k, cp(5));
  } else if (o.type == "ccd") {
    double alpha = 0.0;
    if (o.alpha == "rotatable") alpha = rotatable_alpha(k);
    else if (o.alpha == "face-centred" || o.alpha == "face-centered" || o.alpha == "face") alpha = 1.0;
    else if (!number(o.alpha, alpha) || !(alpha > 0.0))
      raise_field("--alpha", o.alpha, "must be rotatable, face-centred or a number > 0");
    coded = central_composite(k, alpha, cp(6));
  } else if (o.type == "factorial") {
    coded = full_factorial(k, static_cast<std::size_t>(o.levels == 0 ? 2 : o.levels), cp(0));
  } else if (o.type == "steepest-ascent") {
    randomise = false;  // a path is run in order
    const auto levels = static_cast<std::size_t>(o.levels == 0 ? 6 : o.levels);
    if (levels < 2) raise_field("--levels", std::to_string(levels), "a path needs at least 2 levels");
    Eigen::MatrixXd actual;
    if (o.gradient.empty()) {
      actual = steepest_ascent_path(factors, levels);
    } else {
      const std::vector<double> g = parse_list(o.gradient, "--gradient");
      if (g.size() != k)
        raise_field("--gradient", o.gradient, fmt::format("needs one coefficient per factor ({})", k));
      actual = steepest_ascent_gradient(factors, Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(k)),
                                        o.step, levels);
    }
    coded = to_coded(factors, actual);
  } else {
    raise_field("--type", o.type, "must be box-behnken, ccd, factorial or steepest-ascent");
  }
  const Eigen::MatrixXd actual = to_actual(factors, coded);
  const auto n = static_cast<std::size_t>(coded.rows());
  std::vector<std::size_t> run(n);
  if (randomise) run = random_run_order(n, o.seed);
  else
    for (std::size_t i = 0; i < n; ++i) run[i] = i + 1;
  const std::string csv = run_sheet_csv(factors, coded, actual, run, o.type, randomise, o.seed);
  if (o.out.empty()) {
    fmt::print("{}", csv);
  } else {
    runtime::write_durably(o.out, csv);
    fmt::print("wrote {} runs ({}, {} factors) to {}\n", n, o.type, k, o.out);
  }
}

}  // namespace

void setup_rsm(CLI::App& app) {
  CLI::App* rsm = app.add_subcommand("rsm", "Response-surface calibration: designs, quadratic fit, ANOVA, target optimisation");
  rsm->require_subcommand(1);

  auto f = std::make_shared<FitCli>();
  CLI::App* fit = rsm->add_subcommand("fit", "Fit the quadratic response surface to runs; ANOVA as Design-Expert prints it");
  fit->add_option("--data", f->data, "Runs CSV: one column per factor (actual units) and the response; '#' comments")
      ->required();
  fit->add_option("--factor", f->factors, "Factor NAME=LOW:HIGH (a CSV column; LOW ↦ -1, HIGH ↦ +1), in order")
      ->required();
  fit->add_option("--response", f->response, "The response column")->required();
  fit->add_flag("--json", f->json, "Print one JSON object");
  fit->add_option("--target", f->target, "Optimise the desirability of this response value (target is best)");
  fit->add_option("--limits", f->limits, "Desirability limits LOWER:UPPER (default: the observed response range)");
  fit->add_option("--tolerance", f->tolerance, "|predicted - target| that meets the target (default 1e-6 of the limits' range)");
  fit->add_option("--starts", f->starts, "Random starts of the local searches")->capture_default_str();
  fit->add_option("--spread", f->spread, "Solutions to report besides the nearest")->capture_default_str();
  fit->add_option("--seed", f->seed, "Seed of the random starts")->capture_default_str();
  fit->callback([f] { run_fit(*f); });

  auto d = std::make_shared<DesignCli>();
  CLI::App* des = rsm->add_subcommand("design", "Write a run sheet: std order, run order, coded and actual levels");
  des->add_option("--factor", d->factors, "Factor NAME=LOW:HIGH, in order")->required();
  des->add_option("--type", d->type, "box-behnken (3-7 factors), ccd, factorial or steepest-ascent")->capture_default_str();
  des->add_option("--center-points", d->centre_points, "Centre runs (default: box-behnken 5, ccd 6, factorial 0)");
  des->add_option("--seed", d->seed, "Seed of the randomised run order")->capture_default_str();
  des->add_option("--levels", d->levels, "factorial: levels of each factor (2); steepest-ascent: points on the path (6)");
  des->add_option("--alpha", d->alpha, "ccd: rotatable, face-centred or a number")->capture_default_str();
  des->add_option("--gradient", d->gradient, "steepest-ascent: first-order coefficients b1,b2,... (coded) to follow from the centre");
  des->add_option("--step", d->step, "steepest-ascent with --gradient: coded step of the largest-|b| factor")->capture_default_str();
  des->add_option("--out", d->out, "Write the run sheet here (default: standard output)");
  des->callback([d] { run_design(*d); });
}

}  // namespace terra::cli
