// terra rsm: response-surface calibration. `rsm design` writes a run sheet (Box–Behnken, central
// composite, full factorial, path of steepest ascent); `rsm fit` fits the quadratic surface to the
// runs, prints the ANOVA as Design-Expert does (or one JSON object) and, with --target, optimises
// the desirability of a target response within the design box.
#include <fmt/format.h>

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
#include "terra/core/number.hpp"

namespace terra::cli {
namespace {

using namespace terra::calibrate;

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
      const auto lo = parse_number(std::string_view(o.limits).substr(0, c));
      std::optional<double> hi;
      if (c != std::string::npos) hi = parse_number(std::string_view(o.limits).substr(c + 1));
      if (!lo || !hi || !(*lo < *hi)) raise_field("--limits", o.limits, "must be LOWER:UPPER with LOWER < UPPER");
      oo.lower = *lo;
      oo.upper = *hi;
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
  DesignRequest request;
  std::string alpha = "rotatable";
  std::string gradient;
  std::string out;
};

void run_design(DesignCli& o) {
  if (o.factors.empty()) raise_field("--factor", "(none)", "name at least one factor: --factor NAME=LOW:HIGH");
  const std::vector<Factor> factors = parse_factors(o.factors);
  DesignRequest& r = o.request;
  if (o.alpha == "rotatable") r.alpha = 0.0;
  else if (o.alpha == "face-centred" || o.alpha == "face-centered" || o.alpha == "face") r.alpha = 1.0;
  else if (const auto a = parse_number(o.alpha); a && *a > 0.0) r.alpha = *a;
  else raise_field("--alpha", o.alpha, "must be rotatable, face-centred or a number > 0");
  r.gradient = o.gradient.empty() ? std::vector<double>{} : parse_list(o.gradient, "--gradient");
  const RunSheet sheet = design_runs(factors, r);
  if (o.out.empty()) {
    fmt::print("{}", sheet.csv);
  } else {
    runtime::write_durably(o.out, sheet.csv);
    fmt::print("wrote {} runs ({}, {} factors) to {}\n", sheet.runs, r.type, factors.size(), o.out);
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
  fit->callback(naming_flags({{"factor", "--factor"}}, [f] { run_fit(*f); }));

  auto d = std::make_shared<DesignCli>();
  CLI::App* des = rsm->add_subcommand("design", "Write a run sheet: std order, run order, coded and actual levels");
  des->add_option("--factor", d->factors, "Factor NAME=LOW:HIGH, in order")->required();
  des->add_option("--type", d->request.type, "box-behnken (3-7 factors), ccd, factorial or steepest-ascent")->capture_default_str();
  des->add_option("--center-points", d->request.centre_points, "Centre runs (default: box-behnken 5, ccd 6, factorial 0)");
  des->add_option("--seed", d->request.seed, "Seed of the randomised run order")->capture_default_str();
  des->add_option("--levels", d->request.levels, "factorial: levels of each factor (2); steepest-ascent: points on the path (6)");
  des->add_option("--alpha", d->alpha, "ccd: rotatable, face-centred or a number")->capture_default_str();
  des->add_option("--gradient", d->gradient, "steepest-ascent: first-order coefficients b1,b2,... (coded) to follow from the centre");
  des->add_option("--step", d->request.step, "steepest-ascent with --gradient: coded step of the largest-|b| factor")->capture_default_str();
  des->add_option("--out", d->out, "Write the run sheet here (default: standard output)");
  des->callback(naming_flags({{"factor", "--factor"}, {"type", "--type"}, {"centre_points", "--center-points"}, {"levels", "--levels"}, {"gradient", "--gradient"}}, [d] { run_design(*d); }));
}

}  // namespace terra::cli
