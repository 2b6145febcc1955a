#include "terra/diagnose/report.hpp"

#include <fmt/format.h>
#include "common/json.hpp"

#include <cmath>

namespace terra::diagnose {
namespace {

using json::Value;

auto json_summary(const std::vector<ChannelSummary>& v) -> Value {
  Value list = Value::array();
  for (const ChannelSummary& c : v) {
    Value j;
    j["channel"] = channel_columns[static_cast<std::size_t>(c.channel)];
    j["cells"] = c.cells;
    j["rmse"] = c.rmse;
    j["bias"] = c.bias;
    j["slip_trend"] = c.slip_trend;
    j["load_trend"] = c.load_trend;
    j["chi2"] = c.chi2;
    j["dof"] = c.dof;
    j["p_fit"] = c.p_fit;
    j["consistent"] = c.consistent;
    j["text"] = c.text;
    list.push_back(std::move(j));
  }
  return list;
}

auto json_candidates(const std::vector<Candidate>& v) -> Value {
  Value list = Value::array();
  for (const Candidate& c : v) {
    Value j;
    j["name"] = info(c.effect).name;
    j["kind"] = info(c.effect).effect ? "effect" : "base parameter";
    j["holdout_rmse"] = c.scored.holdout_rmse;
    j["holdout_current"] = c.holdout_current;
    j["gain"] = c.gain;
    j["rmse"] = std::sqrt(c.scored.fit.misfit.rss / static_cast<double>(std::max<std::size_t>(c.scored.fit.misfit.cells, 1)));
    j["aicc"] = c.scored.aicc;
    j["f_statistic"] = c.f_statistic;
    j["p_value"] = c.p_value;
    j["identifiable"] = c.identifiable;
    j["significant"] = c.significant;
    j["practical"] = c.practical;
    j["plausible"] = c.plausible;
    if (!c.plausible) j["implausible"] = c.implausible;
    j["improves_holdout"] = c.gain > 0.0;
    j["value"] = c.value();
    j["se"] = c.se();
    j["at_bound"] = c.at_bound();
    list.push_back(std::move(j));
  }
  return list;
}

auto json_names(const std::vector<Param>& v) -> Value {
  Value list = Value::array();
  for (Param p : v) list.push_back(info(p).name);
  return list;
}

}  // namespace

auto explain(Param p, double v, const Model<double>& m, const Model<double>& given) -> std::string {
  constexpr double deg = 180.0 / pi;
  const double r = m.wheel.equivalent_radius();
  switch (p) {
    case Param::slip_sinkage:
      return fmt::format("the sinkage exponent grows with slip: n(i) = {:.3g} {:+.3g} i ({:.3g} at i = 0.5)", m.soil.n, v,
                         m.soil.n + 0.5 * v);
    case Param::two_sided_sinkage:
      return fmt::format("the sinkage exponent grows with the slip's size either way: n = {:.3g} {:+.3g} |s| ({:.3g} locked "
                         "and spinning)", m.soil.n, v, m.soil.n + v);
    case Param::skid_sinkage:
      return fmt::format("a braked wheel digs in: n = {:.3g} {:+.3g} i_s on the skid side ({:.3g} at the lock)", m.soil.n, v,
                         m.soil.n + v);
    case Param::slip_excavation:
      return fmt::format("the slipping rim carries soil away and lowers the wheel: the sinkage {:.3g} times the contact's "
                         "at |s| = 1 ({:.3g} at |s| = 0.5)", 1.0 + v, 1.0 + 0.5 * v);
    case Param::stress_peak_shift:
      return fmt::format("the normal stress peak moves with slip: theta_m / theta1 = {:.3g} + {:.3g} i", m.contact.a,
                         m.contact.b + v);
    case Param::exit_rebound:
      return fmt::format("the soil rebounds behind the axle: a rear contact theta2 = -{:.3g} theta1", m.contact.c + v);
    case Param::bulldozing:
      return fmt::format("soil pushed ahead of the wheel: a resistance {:.3g} N at 10 mm sinkage", v * m.wheel.width * 1e-4);
    case Param::skid_bulldozing:
      return fmt::format("the bow wave of a braked wheel: at the lock a resistance {:.3g} N at 10 mm sinkage",
                         v * m.wheel.width * 1e-4);
    case Param::tread_radius:
      return fmt::format("the stresses act at a radius {:.4g} mm ({:+.3g} mm, {:+.2g} % of r)", 1e3 * (r + v), 1e3 * v,
                         100.0 * v / r);
    case Param::slip_shear_modulus:
      return fmt::format("the soil's shear stiffens less with slip: K(i) = {:.3g} mm x (1 {:+.3g} i), {:.3g} mm at i = 0.5",
                         1e3 * m.soil.shear_modulus, v, 1e3 * m.soil.shear_modulus * (1.0 + 0.5 * v));
    case Param::rate:
      return fmt::format("the soil stiffens with speed: the moduli x (1 {:+.3g} v / (1 m/s))", v);
    case Param::lug_thrust:
      return fmt::format("the lugs' faces push on {:.3g} of the contact's area (b_L / pitch is the geometric share)", v);
    case Param::lug_inertia:
      return fmt::format("the lugs throw soil rearward at the rim's slip speed v_s: a thrust {:.3g} b L rho v_s^2 (the "
                         "acceleration term of a cutting blade; {:.3g} N per m of arc and (m/s)^2 on this wheel)", v,
                         v * m.wheel.width * m.soil.density);
    case Param::rim_friction:
      return fmt::format("the rim-soil interface shears at tan delta = {:.3g} (delta = {:.1f} deg), below the soil's phi = "
                         "{:.1f} deg (tan phi {:.3g})", v, std::atan(v) * deg, m.soil.friction_angle * deg,
                         std::tan(m.soil.friction_angle));
    case Param::friction_angle:
      return fmt::format("the soil's friction angle is {:.1f} deg, not the given {:.1f} deg", v, given.soil.friction_angle * deg);
    case Param::cohesion:
      return fmt::format("the soil's cohesion is {:.3g} kPa, not the given {:.3g} kPa", v / 1e3, given.soil.cohesion / 1e3);
    case Param::shear_modulus:
      return fmt::format("Janosi's K is {:.3g} mm, not the given {:.3g} mm", 1e3 * v, 1e3 * given.soil.shear_modulus);
    case Param::n:
      return fmt::format("the sinkage exponent is {:.3g}, not the given {:.3g}", v, given.soil.n);
    default:
      return fmt::format("{} = {:.4g} (given {:.4g})", info(p).name, v, get(given, p));
  }
}

auto to_json(const Diagnosis& dg, const Dataset& data, double seconds) -> std::string {
  const Scored& fin = dg.final_model();
  Value params = Value::object(), ses = Value::object();
  for (std::size_t k = 0; k < fin.params.size(); ++k) {
    params[info(fin.params[k].id).name] = fin.fit.value[k];
    ses[info(fin.params[k].id).name] = fin.fit.se[k];
  }
  Value noise = Value::object();
  for (std::size_t c = 0; c < channel_count; ++c) {
    const NoiseSource src = dg.noise.source[c];
    if (src == NoiseSource::absent) continue;
    Value n;
    n["source"] = to_string(src);
    n["sigma"] = src == NoiseSource::column ? Value(nullptr) : Value(dg.noise.scales.channel[c]);
    n["dof"] = std::isfinite(dg.noise.dof[c]) ? Value(dg.noise.dof[c]) : Value(nullptr);
    noise[channel_columns[c]] = std::move(n);
  }
  Value chi2 = Value::array();
  for (const ChannelChi2& x : dg.chi2) {
    Value j;
    j["channel"] = channel_columns[static_cast<std::size_t>(x.channel)];
    j["cells"] = x.cells;
    j["given"] = x.given;
    j["base"] = x.base;
    j["final"] = x.final;
    j["p_given"] = x.p_given;
    chi2.push_back(std::move(j));
  }
  Value held = Value::array();
  for (const auto& h : dg.held) {
    Value j;
    j["name"] = info(h.param).name;
    j["fitted_value"] = h.value;
    j["se"] = h.se;
    j["reason"] = h.reason;
    held.push_back(std::move(j));
  }
  Value steps = Value::array();
  std::vector<std::string> skipped;
  for (std::size_t k = 0; k < dg.steps.size(); ++k) {
    const Step& st = dg.steps[k];
    const Candidate* c = st.chosen ? &st.candidates[*st.chosen] : nullptr;
    Value j;
    j["step"] = k + 1;
    j["family"] = st.family;
    j["p_threshold"] = st.p_threshold;
    j["chosen"] = c ? Value(info(c->effect).name) : Value(nullptr);
    j["gain"] = c ? Value(c->gain) : Value(nullptr);
    j["p_value"] = c ? Value(c->p_value) : Value(nullptr);
    j["candidates"] = json_candidates(st.candidates);
    steps.push_back(std::move(j));
    skipped.insert(skipped.end(), st.skipped.begin(), st.skipped.end());
  }
  std::string suggested;
  for (Param p : dg.suggested_fit()) suggested += suggested.empty() ? std::string(info(p).name) : std::string(",") + info(p).name;
  std::vector<std::string> notes = dg.remarks;
  notes.insert(notes.end(), dg.base.notes.begin(), dg.base.notes.end());
  if (&fin != &dg.base) notes.insert(notes.end(), fin.notes.begin(), fin.notes.end());
  Value j;
  j["effect"] = dg.effect_name();
  j["effects"] = json_names(dg.effects());
  j["refits"] = json_names(dg.refits());
  j["suggested_fit"] = suggested;
  j["held"] = std::move(held);
  j["parameters"] = std::move(params);
  j["standard_errors"] = std::move(ses);
  j["rmse_before"] = dg.rmse_before();
  j["rmse_after"] = dg.rmse_after();
  j["holdout_rmse_before"] = dg.holdout_before();
  j["holdout_rmse_after"] = dg.holdout_after();
  j["rmse_given"] = dg.rmse_given();
  j["noise"] = std::move(noise);
  j["chi2"] = std::move(chi2);
  j["steps"] = std::move(steps);
  // the other first steps followed, each path's final held-out error; the first step of the path kept
  Value alts = Value::array();
  for (const Diagnosis::Alternative& a : dg.alternatives) {
    Value x = Value::object();
    x["first"] = info(a.first).name;
    x["holdout_rmse"] = a.holdout;
    x["steps"] = static_cast<double>(a.steps);
    alts.push_back(std::move(x));
  }
  j["alternatives"] = std::move(alts);
  j["alternative_taken"] = dg.alternative_taken ? Value(info(*dg.alternative_taken).name) : Value(nullptr);
  j["greedy_holdout_rmse"] = dg.usual_holdout;
  j["candidates"] = dg.steps.empty() ? Value::array() : json_candidates(dg.steps.front().candidates);
  j["ranking"] = "F among the candidates that qualify";
  j["test"] =
      "extra-sum-of-squares F under the fixed noise model (1 extra parameter), Bonferroni over the step's identifiable "
      "candidates, every fitted value in its physical range, and held-out gain >= min_gain";
  j["slip_convention"] = to_string(data.convention);
  j["operating_points"] = group_rows(data).points.size();
  j["alpha"] = dg.alpha;
  j["min_gain"] = dg.min_gain;
  j["p_threshold"] = dg.steps.empty() ? dg.alpha : dg.steps.front().p_threshold;
  j["folds"] = dg.folds;
  j["fold_count"] = dg.fold_count;
  j["cells"] = data.cells();
  j["notes"] = notes;
  {
    Value words = Value::array();
    for (const Candidate* c : dg.chosen())
      words.push_back(explain(c->effect, get(fin.fit.model, c->effect), fin.fit.model, dg.base.fit.model));
    j["in_words"] = std::move(words);
  }
  j["summary_before"] = json_summary(dg.before);
  j["summary_after"] = json_summary(dg.after);
  j["skipped"] = skipped;
  j["seconds"] = seconds;
  return json::dump(j, json::Digits::g10);
}

}  // namespace terra::diagnose
