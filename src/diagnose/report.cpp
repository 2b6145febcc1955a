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
  j["summary_before"] = json_summary(dg.before);
  j["summary_after"] = json_summary(dg.after);
  j["skipped"] = skipped;
  j["seconds"] = seconds;
  return json::dump(j, json::Digits::g10);
}

}  // namespace terra::diagnose
