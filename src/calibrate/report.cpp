// The response surface for people: the ANOVA report as Design-Expert prints it, its JSON, the
// run sheet of a design (terra/calibrate/report.hpp).
#include "terra/calibrate/report.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "common/json.hpp"
#include "terra/core/error.hpp"
#include "terra/calibrate/design.hpp"
#include "terra/calibrate/runs.hpp"

namespace terra::calibrate {
namespace {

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

}  // namespace

auto t_quantile_975(double df) -> double { return gsl_cdf_tdist_Pinv(0.975, df); }

auto surface_json(const Surface& s, const std::string& data, const std::string& response,
                  const std::optional<Optimum>& opt, const OptimizeOptions& oo) -> std::string {
  const std::vector<Factor>& factors = s.factors;
  const auto k = factors.size();
  auto idx = [](std::size_t i) { return static_cast<Eigen::Index>(i); };
  json::Value j;
  j["data"] = data;
  j["response"] = response;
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
  return json::dump(j, json::Digits::shortest, json::Separators::compact);
}

auto surface_text(const Surface& s, const std::string& data, const std::string& response,
                  const std::optional<Optimum>& opt, const OptimizeOptions& oo) -> std::string {
  const std::vector<Factor>& factors = s.factors;
  const auto k = factors.size();
  auto idx = [](std::size_t i) { return static_cast<Eigen::Index>(i); };
  std::string out;
  // The table, as a Design-Expert user reads it.
  out += fmt::format("Response: {}    ({} runs from {})\n", response, s.y.size(), data);
  for (std::size_t i = 0; i < k; ++i)
    out += fmt::format("  Factor {}: {:<20} low (-1) {:<10g} centre (0) {:<10g} high (+1) {:g}\n", factor_letter(i),
               factors[i].name, factors[i].low, factors[i].centre(), factors[i].high);
  out += fmt::format("\nANOVA for Quadratic model (partial sum of squares, Type III)\n\n");
  std::size_t w = 12;
  for (const AnovaRow& a : s.anova) w = std::max(w, display_width(label(s, a.source)) + 2);
  out += fmt::format("{}{:>16} {:>4} {:>13} {:>10} {:>10}\n", pad("Source", w), "Sum of Squares", "df", "Mean Square",
             "F-value", "p-value");
  for (const AnovaRow& a : s.anova) {
    std::string note;
    if (a.source == "model" && a.p) note = *a.p < 0.05 ? "significant" : "not significant";
    if (a.source == "lack_of_fit" && a.p) note = *a.p < 0.05 ? "significant" : "not significant";
    out += fmt::format("{}{:>16} {:>4} {:>13} {:>10} {:>10}   {}\n", pad(label(s, a.source), w), de(a.ss), a.df,
               a.source == "total" ? "" : de(a.ms), a.f ? de(*a.f) : "", a.p ? de_p(*a.p) : "", note);
  }
  out += fmt::format("\n{:<12}{:>10}      {:<16}{:>10.4f}\n", "Std. Dev.", de(s.std_dev), "R²", s.r2);
  out += fmt::format("{:<12}{:>10}      {:<16}{:>10.4f}\n", "Mean", de(s.mean), "Adjusted R²", s.r2_adj);
  out += fmt::format("{:<12}{:>10.2f}      {:<16}{:>10}\n", "C.V. %", s.cv_percent, "Predicted R²",
             s.r2_pred ? fmt::format("{:.4f}", *s.r2_pred) : "N/A");
  out += fmt::format("{:<12}{:>10}      {:<16}{:>10.4f}\n", "PRESS", s.press ? de(*s.press) : "N/A", "Adeq Precision",
             s.adeq_precision);

  out += fmt::format("\nCoefficients in terms of coded factors\n\n{}{:>12} {:>4} {:>10} {:>11} {:>11}\n", pad("Factor", w),
             "Estimate", "df", "Std Error", "95% CI Low", "95% CI High");
  const double tq = t_quantile_975(s.df_residual);
  for (std::size_t t = 0; t < s.terms.size(); ++t) {
    const double c = s.coef_coded(idx(t)), se = s.std_error(idx(t));
    out += fmt::format("{}{:>12.4g} {:>4} {:>10.4g} {:>11.4g} {:>11.4g}\n",
               pad(t == 0 ? "Intercept" : label(s, s.terms[t].name), w), c, 1, se, c - tq * se, c + tq * se);
  }
  out += fmt::format("\nFinal equation in terms of coded factors:\n{}", equation(s, s.coef_coded, false));
  out += fmt::format("\nFinal equation in terms of actual factors:\n{}", equation(s, s.coef_actual, true));

  if (opt) {
    out += fmt::format("\nOptimisation: {} target {:g} (desirability limits {:g} to {:g}), factors in the design box\n",
               response, oo.target, oo.lower, oo.upper);
    if (!opt->target_met)
      out += fmt::format("  the target is not reached within the box; the most desirable point found:\n");
    else
      out += fmt::format("  {} of {} local searches reached the target: the target is met on a surface of factor\n"
                 "  settings, not at one point. Nearest the design centre:\n",
                 opt->solutions_found, oo.starts + 1);
    auto show = [&](const Solution& q) {
      std::string line = "   ";
      for (std::size_t i = 0; i < k; ++i) line += fmt::format(" {}={:<10.5g}", factors[i].name, q.actual(idx(i)));
      out += fmt::format("{} predicted {:.5g}  desirability {:.4f}  |coded| {:.3f}\n", line, q.predicted, q.desirability,
                 q.distance);
    };
    show(opt->best);
    if (opt->solutions.size() > 1) {
      out += fmt::format("  Other solutions (a spread over the solution set):\n");
      for (std::size_t i = 1; i < opt->solutions.size(); ++i) show(opt->solutions[i]);
      out += fmt::format("  Range of each factor over all solutions found:\n");
      std::size_t nw = 0;
      for (const Factor& fa : factors) nw = std::max(nw, fa.name.size());
      for (std::size_t i = 0; i < k; ++i)
        out += fmt::format("    {:<{}}  {:.5g} to {:.5g}\n", factors[i].name, nw, opt->range_low(idx(i)), opt->range_high(idx(i)));
    }
  }
  return out;
}

auto run_sheet_csv(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded, const Eigen::MatrixXd& actual,
                   const std::vector<std::size_t>& run, const std::string& type, bool randomise, std::uint64_t seed)
    -> std::string {
  const std::size_t k = factors.size();
  const auto n = static_cast<std::size_t>(coded.rows());
  std::vector<std::size_t> by_run(n);
  for (std::size_t i = 0; i < n; ++i) by_run[run[i] - 1] = i;
  std::string csv = fmt::format("# terra rsm design --type {}: {} runs, {} factors", type, n, k);
  if (randomise) csv += fmt::format(", run order randomised with seed {}", seed);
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
  return csv;
}

auto design_runs(const std::vector<Factor>& factors, const DesignRequest& r) -> RunSheet {
  const std::size_t k = factors.size();
  if (r.centre_points < -1 || r.centre_points > 1000)
    raise_field("centre_points", std::to_string(r.centre_points), "must be 0 to 1000");
  if (r.levels < 0) raise_field("levels", std::to_string(r.levels), "must be >= 2");
  auto cp = [&](int def) { return static_cast<std::size_t>(r.centre_points < 0 ? def : r.centre_points); };
  Eigen::MatrixXd coded;
  bool randomise = true;
  if (r.type == "box-behnken") {
    coded = box_behnken(k, cp(5));
  } else if (r.type == "ccd") {
    if (!(r.alpha >= 0.0 && std::isfinite(r.alpha))) raise_field("alpha", fmt::format("{}", r.alpha), "must be > 0 (0: rotatable)");
    coded = central_composite(k, r.alpha > 0.0 ? r.alpha : rotatable_alpha(k), cp(6));
  } else if (r.type == "factorial") {
    coded = full_factorial(k, static_cast<std::size_t>(r.levels == 0 ? 2 : r.levels), cp(0));
  } else if (r.type == "steepest-ascent") {
    randomise = false;  // a path is run in order
    const auto levels = static_cast<std::size_t>(r.levels == 0 ? 6 : r.levels);
    if (levels < 2) raise_field("levels", std::to_string(levels), "a path needs at least 2 levels");
    Eigen::MatrixXd actual;
    if (r.gradient.empty()) {
      actual = steepest_ascent_path(factors, levels);
    } else {
      const std::vector<double>& g = r.gradient;
      if (g.size() != k)
        raise_field("gradient", fmt::format("{} coefficients", g.size()), fmt::format("needs one coefficient per factor ({})", k));
      actual = steepest_ascent_gradient(factors, Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(k)),
                                        r.step, levels);
    }
    coded = to_coded(factors, actual);
  } else {
    raise_field("type", r.type, "must be box-behnken, ccd, factorial or steepest-ascent");
  }
  const Eigen::MatrixXd actual = to_actual(factors, coded);
  const auto n = static_cast<std::size_t>(coded.rows());
  std::vector<std::size_t> run(n);
  if (randomise) run = random_run_order(n, r.seed);
  else
    for (std::size_t i = 0; i < n; ++i) run[i] = i + 1;
  const std::string csv = run_sheet_csv(factors, coded, actual, run, r.type, randomise, r.seed);
  return {csv, n};
}

}  // namespace terra::calibrate
