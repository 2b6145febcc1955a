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


// Design-Expert's habit: two decimals from 1 up, four significant digits below.
auto de(double v) -> std::string {
  if (!std::isfinite(v)) return "-";
  if (std::abs(v) >= 1.0 || v == 0.0) return fmt::format("{:.2f}", v);
  return fmt::format("{:.4g}", v);
}
auto de_p(double p) -> std::string { return p < 1e-4 ? "< 0.0001" : fmt::format("{:.4f}", p); }

// "A-restitution", "AB", "A²"
auto label(const Surface& s, const std::string& source) -> std::string {
  if (source == "model") return "Model";
  if (source == "residual") return "Residual";
  if (source == "lack_of_fit") return "Lack of Fit";
  if (source == "pure_error") return "Pure Error";
  if (source == "total") return "Cor Total";
  for (std::size_t i = 0; i < s.factors.size(); ++i)
    if (source == factor_letter(i)) return source + "-" + s.factors[i].name;
  if (source.size() >= 2 && source.back() == '2') return source.substr(0, source.size() - 1) + "²";
  return source;
}

auto display_width(const std::string& s) -> std::size_t {  // UTF-8 code points
  std::size_t n = 0;
  for (char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
}
auto pad(const std::string& s, std::size_t w) -> std::string {
  const std::size_t d = display_width(s);
  return d >= w ? s : s + std::string(w - d, ' ');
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

auto equation(const Surface& s, const Eigen::VectorXd& coef, bool actual) -> std::string {
  std::string out = "response =\n";
  for (std::size_t t = 0; t < s.terms.size(); ++t) {
    std::string name = s.terms[t].name;
    if (actual && t > 0) {
      name.clear();
      for (std::size_t j = 0; j < s.factors.size(); ++j)
        for (int p = 0; p < s.terms[t].powers[j]; ++p) name += (name.empty() ? "" : " * ") + s.factors[j].name;
    } else if (t > 0) {
      name = label(s, name);
      if (name.find('-') != std::string::npos) name = name.substr(0, name.find('-'));
      std::string spaced;  // "A * B"
      for (std::size_t c = 0; c < name.size(); ++c) {
        spaced += name[c];
        if (c + 1 < name.size() && std::isupper(static_cast<unsigned char>(name[c + 1]))) spaced += " * ";
      }
      name = spaced;
    }
    const double c = coef(static_cast<Eigen::Index>(t));
    const std::string num = actual ? fmt::format("{:.6g}", std::abs(c)) : fmt::format("{:.4g}", std::abs(c));
    if (t == 0) out += fmt::format("  {}{}\n", c < 0 ? "-" : "+", num);
    else out += fmt::format("  {}{} * {}\n", c < 0 ? "-" : "+", num, name);
  }
  return out;
}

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
  const auto k = factors.size();
  auto idx = [](std::size_t i) { return static_cast<Eigen::Index>(i); };

  if (o.json) {
    json::Value j;
    j["data"] = o.data;
    j["response"] = o.response;
    j["runs"] = s.y.size();
    j["model"] = "quadratic";
    json::Value fs = json::Value::array();
    for (std::size_t i = 0; i < k; ++i) {
      json::Value f;
      f["letter"] = factor_letter(i);
      f["name"] = factors[i].name;
      f["low"] = factors[i].low;
      f["high"] = factors[i].high;
      fs.push_back(std::move(f));
    }
    j["factors"] = std::move(fs);
    auto coefs = [&](const Eigen::VectorXd& c) {
      json::Value m = json::Value::object();
      for (std::size_t t = 0; t < s.terms.size(); ++t) m[s.terms[t].name] = c(idx(t));
      return m;
    };
    j["coefficients_coded"] = coefs(s.coef_coded);
    j["coefficients_actual"] = coefs(s.coef_actual);
    j["std_errors_coded"] = coefs(s.std_error);
    j["r2"] = s.r2;
    j["r2_adj"] = s.r2_adj;
    j["r2_pred"] = json::optional(s.r2_pred);
    j["press"] = json::optional(s.press);
    j["cv_percent"] = s.cv_percent;
    j["adeq_precision"] = s.adeq_precision;
    j["std_dev"] = s.std_dev;
    j["mean"] = s.mean;
    json::Value anova = json::Value::array();
    for (const AnovaRow& a : s.anova) {
      json::Value row;
      row["source"] = a.source;
      row["ss"] = a.ss;
      row["df"] = a.df;
      row["ms"] = a.ms;
      row["f"] = json::optional(a.f);
      row["p"] = json::optional(a.p);
      anova.push_back(std::move(row));
    }
    j["anova"] = std::move(anova);
    if (opt) {
      auto point = [&](const Eigen::VectorXd& v, bool coded) {
        json::Value p = json::Value::object();
        for (std::size_t i = 0; i < k; ++i) p[coded ? factor_letter(i) : factors[i].name] = v(idx(i));
        return p;
      };
      j["target"] = oo.target;
      j["desirability_limits"] = {oo.lower, oo.upper};
      j["tolerance"] = oo.tolerance > 0 ? oo.tolerance : 1e-6 * (oo.upper - oo.lower);
      j["target_met"] = opt->target_met;
      j["optimum"] = point(opt->best.actual, false);
      j["optimum_coded"] = point(opt->best.coded, true);
      j["optimum_predicted"] = opt->best.predicted;
      j["optimum_desirability"] = opt->best.desirability;
      j["optimum_distance_coded"] = opt->best.distance;
      j["solutions_found"] = opt->solutions_found;
      json::Value list = json::Value::array();
      for (const Solution& q : opt->solutions) {
        json::Value sol;
        sol["actual"] = point(q.actual, false);
        sol["coded"] = point(q.coded, true);
        sol["predicted"] = q.predicted;
        sol["desirability"] = q.desirability;
        sol["distance_coded"] = q.distance;
        list.push_back(std::move(sol));
      }
      j["solutions"] = std::move(list);
      json::Value ranges = json::Value::object();
      for (std::size_t i = 0; i < k; ++i) ranges[factors[i].name] = {opt->range_low(idx(i)), opt->range_high(idx(i))};
      j["solution_ranges"] = std::move(ranges);
    }
    fmt::print("{}\n", json::dump(j, json::Digits::shortest, json::Separators::compact));
    return;
  }

  // The table, as a Design-Expert user reads it.
  fmt::print("Response: {}    ({} runs from {})\n", o.response, s.y.size(), o.data);
  for (std::size_t i = 0; i < k; ++i)
    fmt::print("  Factor {}: {:<20} low (-1) {:<10g} centre (0) {:<10g} high (+1) {:g}\n", factor_letter(i),
               factors[i].name, factors[i].low, factors[i].centre(), factors[i].high);
  fmt::print("\nANOVA for Quadratic model (partial sum of squares, Type III)\n\n");
  std::size_t w = 12;
  for (const AnovaRow& a : s.anova) w = std::max(w, display_width(label(s, a.source)) + 2);
  fmt::print("{}{:>16} {:>4} {:>13} {:>10} {:>10}\n", pad("Source", w), "Sum of Squares", "df", "Mean Square",
             "F-value", "p-value");
  for (const AnovaRow& a : s.anova) {
    std::string note;
    if (a.source == "model" && a.p) note = *a.p < 0.05 ? "significant" : "not significant";
    if (a.source == "lack_of_fit" && a.p) note = *a.p < 0.05 ? "significant" : "not significant";
    fmt::print("{}{:>16} {:>4} {:>13} {:>10} {:>10}   {}\n", pad(label(s, a.source), w), de(a.ss), a.df,
               a.source == "total" ? "" : de(a.ms), a.f ? de(*a.f) : "", a.p ? de_p(*a.p) : "", note);
  }
  fmt::print("\n{:<12}{:>10}      {:<16}{:>10.4f}\n", "Std. Dev.", de(s.std_dev), "R²", s.r2);
  fmt::print("{:<12}{:>10}      {:<16}{:>10.4f}\n", "Mean", de(s.mean), "Adjusted R²", s.r2_adj);
  fmt::print("{:<12}{:>10.2f}      {:<16}{:>10}\n", "C.V. %", s.cv_percent, "Predicted R²",
             s.r2_pred ? fmt::format("{:.4f}", *s.r2_pred) : "N/A");
  fmt::print("{:<12}{:>10}      {:<16}{:>10.4f}\n", "PRESS", s.press ? de(*s.press) : "N/A", "Adeq Precision",
             s.adeq_precision);

  fmt::print("\nCoefficients in terms of coded factors\n\n{}{:>12} {:>4} {:>10} {:>11} {:>11}\n", pad("Factor", w),
             "Estimate", "df", "Std Error", "95% CI Low", "95% CI High");
  const double tq = [&] {  // two-sided 95 % t quantile by bisection on the F(1, df) tail: t² ~ F(1, df)
    double lo = 0.0, hi = 1e3;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f_upper_tail(mid * mid, 1, s.df_residual) > 0.05 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }();
  for (std::size_t t = 0; t < s.terms.size(); ++t) {
    const double c = s.coef_coded(idx(t)), se = s.std_error(idx(t));
    fmt::print("{}{:>12.4g} {:>4} {:>10.4g} {:>11.4g} {:>11.4g}\n",
               pad(t == 0 ? "Intercept" : label(s, s.terms[t].name), w), c, 1, se, c - tq * se, c + tq * se);
  }
  fmt::print("\nFinal equation in terms of coded factors:\n{}", equation(s, s.coef_coded, false));
  fmt::print("\nFinal equation in terms of actual factors:\n{}", equation(s, s.coef_actual, true));

  if (opt) {
    fmt::print("\nOptimisation: {} target {:g} (desirability limits {:g} to {:g}), factors in the design box\n",
               o.response, oo.target, oo.lower, oo.upper);
    if (!opt->target_met)
      fmt::print("  the target is not reached within the box; the most desirable point found:\n");
    else
      fmt::print("  {} of {} local searches reached the target: the target is met on a surface of factor\n"
                 "  settings, not at one point. Nearest the design centre:\n",
                 opt->solutions_found, oo.starts + 1);
    auto show = [&](const Solution& q) {
      std::string line = "   ";
      for (std::size_t i = 0; i < k; ++i) line += fmt::format(" {}={:<10.5g}", factors[i].name, q.actual(idx(i)));
      fmt::print("{} predicted {:.5g}  desirability {:.4f}  |coded| {:.3f}\n", line, q.predicted, q.desirability,
                 q.distance);
    };
    show(opt->best);
    if (opt->solutions.size() > 1) {
      fmt::print("  Other solutions (a spread over the solution set):\n");
      for (std::size_t i = 1; i < opt->solutions.size(); ++i) show(opt->solutions[i]);
      fmt::print("  Range of each factor over all solutions found:\n");
      std::size_t nw = 0;
      for (const Factor& fa : factors) nw = std::max(nw, fa.name.size());
      for (std::size_t i = 0; i < k; ++i)
        fmt::print("    {:<{}}  {:.5g} to {:.5g}\n", factors[i].name, nw, opt->range_low(idx(i)), opt->range_high(idx(i)));
    }
  }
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
  std::vector<std::size_t> by_run(n);
  for (std::size_t i = 0; i < n; ++i) by_run[run[i] - 1] = i;

  std::string csv = fmt::format("# terra rsm design --type {}: {} runs, {} factors", o.type, n, k);
  if (randomise) csv += fmt::format(", run order randomised with seed {}", o.seed);
  csv += "\n# coded = (actual - centre) / half-range;";
  for (const Factor& f : factors) csv += fmt::format(" {} {:g}:{:g}", f.name, f.low, f.high);
  csv += "\nstd_order,run_order";
  for (std::size_t j = 0; j < k; ++j) csv += fmt::format(",{}_coded", factor_letter(j));
  for (const Factor& f : factors) csv += "," + f.name;
  csv += "\n";
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t i = by_run[r];
    csv += fmt::format("{},{}", i + 1, r + 1);
    for (std::size_t j = 0; j < k; ++j) csv += fmt::format(",{:.10g}", coded(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    for (std::size_t j = 0; j < k; ++j) csv += fmt::format(",{:.10g}", actual(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    csv += "\n";
  }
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
