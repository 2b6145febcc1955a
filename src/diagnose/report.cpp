#include "terra/diagnose/report.hpp"

#include <fmt/format.h>
#include "common/json.hpp"

#include <cmath>

namespace terra::diagnose {
namespace {

auto jnum(double v) -> std::string { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }
auto jstr(const std::string& s) -> std::string { return json::quote(s); }

auto json_summary(const std::vector<ChannelSummary>& v) -> std::string {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) {
    const ChannelSummary& c = v[k];
    s += fmt::format("{}{{\"channel\": {}, \"cells\": {}, \"rmse\": {}, \"bias\": {}, \"slip_trend\": {}, "
                     "\"load_trend\": {}, \"text\": {}}}",
                     k ? ", " : "", jstr(channel_columns[static_cast<std::size_t>(c.channel)]), c.cells, jnum(c.rmse),
                     jnum(c.bias), jnum(c.slip_trend), jnum(c.load_trend), jstr(c.text));
  }
  return s + "]";
}

auto json_candidates(const std::vector<Candidate>& v) -> std::string {
  std::string cands = "[";
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Candidate& c = v[k];
    cands += fmt::format(
        "{}{{\"name\": {}, \"kind\": {}, \"holdout_rmse\": {}, \"holdout_current\": {}, \"gain\": {}, \"rmse\": {}, "
        "\"aicc\": {}, \"f_statistic\": {}, \"p_value\": {}, \"identifiable\": {}, \"significant\": {}, \"practical\": {}, "
        "\"improves_holdout\": {}, \"value\": {}, \"se\": {}, \"at_bound\": {}}}",
        k ? ", " : "", jstr(info(c.effect).name), jstr(info(c.effect).effect ? "effect" : "base parameter"),
        jnum(c.scored.holdout_rmse), jnum(c.holdout_current), jnum(c.gain),
        jnum(std::sqrt(c.scored.fit.misfit.rss / static_cast<double>(std::max<std::size_t>(c.scored.fit.misfit.cells, 1)))),
        jnum(c.scored.aicc), jnum(c.f_statistic), jnum(c.p_value), c.identifiable, c.significant, c.practical,
        c.gain > 0.0,
        jnum(c.value()), jnum(c.se()), c.at_bound());
  }
  return cands + "]";
}

auto json_names(const std::vector<Param>& v) -> std::string {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + jstr(info(v[k]).name);
  return s + "]";
}

auto json_strings(const std::vector<std::string>& v) -> std::string {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + jstr(v[k]);
  return s + "]";
}

}  // namespace

auto to_json(const Diagnosis& dg, const Dataset& data, double seconds) -> std::string {
  const Scored& fin = dg.final_model();
  std::string params = "{", ses = "{";
  for (std::size_t k = 0; k < fin.params.size(); ++k) {
    params += fmt::format("{}{}: {}", k ? ", " : "", jstr(info(fin.params[k].id).name), jnum(fin.fit.value[k]));
    ses += fmt::format("{}{}: {}", k ? ", " : "", jstr(info(fin.params[k].id).name), jnum(fin.fit.se[k]));
  }
  params += "}";
  ses += "}";
  std::string noise = "{";
  for (std::size_t c = 0; c < channel_count; ++c) {
    const NoiseSource src = dg.noise.source[c];
    if (src == NoiseSource::absent) continue;
    noise += fmt::format("{}{}: {{\"source\": {}, \"sigma\": {}}}", noise.size() > 1 ? ", " : "",
                         jstr(channel_columns[c]), jstr(to_string(src)),
                         src == NoiseSource::column ? std::string("null") : jnum(dg.noise.scales.channel[c]));
  }
  noise += "}";
  std::string chi2 = "[";
  for (std::size_t k = 0; k < dg.chi2.size(); ++k) {
    const ChannelChi2& x = dg.chi2[k];
    chi2 += fmt::format("{}{{\"channel\": {}, \"cells\": {}, \"given\": {}, \"base\": {}, \"final\": {}, "
                        "\"p_given\": {}}}",
                        k ? ", " : "", jstr(channel_columns[static_cast<std::size_t>(x.channel)]), x.cells,
                        jnum(x.given), jnum(x.base), jnum(x.final), jnum(x.p_given));
  }
  chi2 += "]";
  std::string held = "[";
  for (std::size_t k = 0; k < dg.held.size(); ++k)
    held += fmt::format("{}{{\"name\": {}, \"fitted_value\": {}, \"se\": {}, \"reason\": {}}}", k ? ", " : "",
                        jstr(info(dg.held[k].param).name), jnum(dg.held[k].value), jnum(dg.held[k].se),
                        jstr(dg.held[k].reason));
  held += "]";
  std::string steps = "[";
  std::vector<std::string> skipped;
  for (std::size_t k = 0; k < dg.steps.size(); ++k) {
    const Step& st = dg.steps[k];
    const Candidate* c = st.chosen ? &st.candidates[*st.chosen] : nullptr;
    steps += fmt::format("{}{{\"step\": {}, \"family\": {}, \"p_threshold\": {}, \"chosen\": {}, \"gain\": {}, "
                         "\"p_value\": {}, \"candidates\": {}}}",
                         k ? ", " : "", k + 1, st.family, jnum(st.p_threshold), c ? jstr(info(c->effect).name) : "null",
                         c ? jnum(c->gain) : "null", c ? jnum(c->p_value) : "null", json_candidates(st.candidates));
    skipped.insert(skipped.end(), st.skipped.begin(), st.skipped.end());
  }
  steps += "]";
  std::string suggested;
  for (Param p : dg.suggested_fit()) suggested += suggested.empty() ? std::string(info(p).name) : std::string(",") + info(p).name;
  std::vector<std::string> notes = dg.remarks;
  notes.insert(notes.end(), dg.base.notes.begin(), dg.base.notes.end());
  if (&fin != &dg.base) notes.insert(notes.end(), fin.notes.begin(), fin.notes.end());
  const std::string first = dg.steps.empty() ? "[]" : json_candidates(dg.steps.front().candidates);
  return fmt::format(
      "{{\"effect\": {}, \"effects\": {}, \"refits\": {}, \"suggested_fit\": {}, \"held\": {}, \"parameters\": {}, "
      "\"standard_errors\": {}, \"rmse_before\": {}, \"rmse_after\": {}, \"holdout_rmse_before\": {}, "
      "\"holdout_rmse_after\": {}, \"rmse_given\": {}, \"noise\": {}, \"chi2\": {}, \"steps\": {}, \"candidates\": {}, "
      "\"ranking\": \"F among the candidates that qualify\", \"test\": \"weighted F (1 extra parameter; residual dof "
      "less one per estimated variance beyond the first), Bonferroni over the step's identifiable candidates, and "
      "held-out gain >= min_gain\", "
      "\"alpha\": {}, \"min_gain\": {}, \"p_threshold\": {}, \"folds\": {}, \"fold_count\": {}, \"cells\": {}, "
      "\"notes\": {}, \"summary_before\": {}, \"summary_after\": {}, \"skipped\": {}, \"seconds\": {}}}",
      jstr(dg.effect_name()), json_names(dg.effects()), json_names(dg.refits()), jstr(suggested), held, params, ses,
      jnum(dg.rmse_before()), jnum(dg.rmse_after()), jnum(dg.holdout_before()), jnum(dg.holdout_after()),
      jnum(dg.rmse_given()), noise, chi2, steps, first, jnum(dg.alpha), jnum(dg.min_gain),
      jnum(dg.steps.empty() ? dg.alpha : dg.steps.front().p_threshold), jstr(dg.folds), dg.fold_count, data.cells(),
      json_strings(notes), json_summary(dg.before), json_summary(dg.after), json_strings(skipped), jnum(seconds));
}

}  // namespace terra::diagnose
