// The diagnosis for people: the text report of `terra diagnose` and its three figures (measured
// against the base and the final model, the residuals, the candidates' RMSE), built here and only
// drawn by the caller (src/plot for the CLI).
#include "terra/diagnose/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "terra/diagnose/batch.hpp"
#include "terra/diagnose/report.hpp"

namespace terra::diagnose {
namespace {

// Solve a model along a dense slip grid (lo..hi in convention `conv`) at a load (the plot's lines).
auto curve(const Model<double>& m, double load, double lo, double hi, std::size_t c, SlipConvention conv)
    -> plot::Series {
  plot::Series s;
  Dataset grid;
  grid.convention = conv;
  for (int k = 0; k <= 60; ++k) {
    Row r;
    r.slip = Slip::from(conv, lo + (hi - lo) * k / 60.0);
    r.load = load;
    grid.rows.push_back(r);
  }
  const auto states = predict(m, grid, all_rows(grid));
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (!states[k]) continue;
    s.x.push_back(grid.slip_of(grid.rows[k]));
    s.y.push_back(channel_value(*states[k], c) * (c == static_cast<std::size_t>(Channel::sinkage) ? 1e3 : 1.0));
  }
  return s;
}

// The chosen set in words: every named effect, then each base refit the selection took.
}  // namespace

auto chosen_names(const Diagnosis& dg) -> std::string {
  std::string s;
  for (Param p : dg.effects()) s += (s.empty() ? "" : ", ") + std::string(info(p).name);
  for (Param p : dg.refits()) s += (s.empty() ? "" : ", ") + std::string(info(p).name) + " refit";
  return s.empty() ? "none" : s;
}

auto figures(const Diagnosis& dg, const Dataset& d, const std::string& title) -> Figures {
  const Model<double>& before = dg.base.fit.model;
  const Model<double>& after = dg.final_model().fit.model;
  const Scales& s = dg.noise.scales;
  const char* labels[] = {"drawbar pull DP [N]", "torque T [N m]", "sinkage z0 [mm]"};
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  for (const Row& r : d.rows) {
    lo = std::min(lo, d.slip_of(r));
    hi = std::max(hi, d.slip_of(r));
  }
  const Groups groups = group_rows(d);
  const std::vector<double>& loads = groups.level_load;  // one series per load level
  const std::string effect = chosen_names(dg);
  // the legend has room for one name; a longer set is in the title
  const std::string added = effect.size() <= 18 ? "+ " + effect : "final model";

  plot::Figure fit;
  fit.title = title;
  fit.xlabel = slip_axis_label(d.convention);
  plot::Figure res;
  res.title = "normalised residuals (measured − model) / s";
  res.xlabel = slip_axis_label(d.convention);
  for (std::size_t c = 0; c < channel_count; ++c) {
    if (d.count(static_cast<Channel>(c)) == 0) continue;
    const double unit = c == static_cast<std::size_t>(Channel::sinkage) ? 1e3 : 1.0;
    plot::Panel pf{labels[c], {}};
    plot::Panel pr{fmt::format("{} residual [-]", channel_names[c]), {}};
    for (std::size_t l = 0; l < loads.size(); ++l) {
      const double w = loads[l];
      const int colour = static_cast<int>(l);
      plot::Series meas{fmt::format("W {:g} N: measured", w), {}, {}, true};
      plot::Series rb{fmt::format("W {:g} N: base", w), {}, {}, true};
      plot::Series ra{fmt::format("W {:g} N: {}", w, added), {}, {}, true};
      meas.colour = colour;
      rb.colour = colour;
      ra.colour = colour + 4;
      Dataset one;
      one.convention = d.convention;
      for (std::size_t k = 0; k < d.rows.size(); ++k)
        if (groups.level_of[k] == l && d.rows[k].has[c]) one.rows.push_back(d.rows[k]);
      const auto sb = predict(before, one, all_rows(one));
      const auto sa = predict(after, one, all_rows(one));
      for (std::size_t k = 0; k < one.rows.size(); ++k) {
        const Row& r = one.rows[k];
        meas.x.push_back(d.slip_of(r));
        meas.y.push_back(r.value[c] * unit);
        if (sb[k]) {
          rb.x.push_back(d.slip_of(r));
          rb.y.push_back((r.value[c] - channel_value(*sb[k], c)) / s.of(r, c));
        }
        if (sa[k]) {
          ra.x.push_back(d.slip_of(r));
          ra.y.push_back((r.value[c] - channel_value(*sa[k], c)) / s.of(r, c));
        }
      }
      plot::Series cb = curve(before, w, lo, hi, c, d.convention);
      cb.label = fmt::format("W {:g} N: base model", w);
      cb.colour = colour;
      cb.line_style = 2;
      pf.series.push_back(meas);
      pf.series.push_back(cb);
      if (!dg.chosen().empty()) {
        plot::Series ca = curve(after, w, lo, hi, c, d.convention);
        ca.label = fmt::format("W {:g} N: {}", w, added);
        ca.colour = colour;
        pf.series.push_back(ca);
      }
      pr.series.push_back(rb);
      if (!dg.chosen().empty()) pr.series.push_back(ra);
    }
    fit.panels.push_back(pf);
    res.panels.push_back(pr);
  }
  fit.width_px = res.width_px = 1200;
  if (fit.panels.size() == 1) fit.height_px_per_panel = res.height_px_per_panel = 450;
  fit.legend_width = res.legend_width = 0.33;

  // The gap: normalised RMSE of the base model and of each candidate, in sample and held out.
  plot::Figure gap;
  gap.title = fmt::format("normalised RMSE: base and each first-step candidate (answer: {})", effect);
  gap.xticks.push_back("base");
  plot::Series in{"in sample", {}, {}, false, true, -0.18};
  plot::Series out{"held out", {}, {}, false, true, 0.18};
  in.x.push_back(0.0);
  in.y.push_back(dg.rmse_before());
  out.x.push_back(0.0);
  out.y.push_back(dg.holdout_before());
  const std::vector<Candidate> none;
  const std::vector<Candidate>& first = dg.steps.empty() ? none : dg.steps.front().candidates;
  for (std::size_t k = 0; k < first.size(); ++k) {
    const Candidate& c = first[k];
    gap.xticks.emplace_back(info(c.effect).name);
    in.x.push_back(static_cast<double>(k + 1));
    in.y.push_back(c.scored.fit.misfit.rmse());
    out.x.push_back(static_cast<double>(k + 1));
    // under the final noise model, like the base's bars
    out.y.push_back(normalised_rmse(c.scored.holdout_cells, d, dg.noise.scales));
    in.y.back() = normalised_rmse(c.scored.cells, d, dg.noise.scales);
  }
  gap.panels.push_back({"normalised RMSE [-]", {in, out}});
  gap.height_px_per_panel = 420;
  gap.width_px = 1200;
  return {std::move(fit), std::move(res), std::move(gap)};
}


auto to_text(const Diagnosis& dg, const Dataset& data, const TextContext& ctx) -> std::string {
  const Scored& fin = dg.final_model();
  std::string out;
  out += fmt::format("# terra diagnose — {} against {}\n", ctx.model, ctx.data_path);
  out += fmt::format("# {} rows, {} measured cells (drawbar pull {}, torque {}, sinkage {}); refitted: {}\n", data.rows.size(),
             data.cells(), data.count(Channel::drawbar_pull), data.count(Channel::torque), data.count(Channel::sinkage),
             ctx.fit.empty() ? "nothing" : ctx.fit);
  out += fmt::format("# held out: {}; test: weighted F at alpha {} / candidates of the step, and a held-out gain >= {:.0f} %\n",
             dg.folds, dg.alpha, 100.0 * dg.min_gain);
  out += fmt::format("# slips in the {} convention\n", to_string(data.convention));
  out += fmt::format("\nNoise model (1 sigma per channel, never from the model being judged; every figure below is "
             "normalised by it):\n");
  for (std::size_t c = 0; c < channel_count; ++c) {
    const NoiseSource src = dg.noise.source[c];
    if (src == NoiseSource::absent) continue;
    const std::string how = describe_noise(src, dg.noise.dof[c]);
    if (src == NoiseSource::column) out += fmt::format("  - {}: {}\n", channel_names[c], how);
    else out += fmt::format("  - {}: {:.4g} ({})\n", channel_names[c], dg.noise.scales.channel[c], how);
  }
  out += fmt::format("Is the model as given consistent with that noise (chi^2 per channel)?\n");
  for (const ChannelChi2& x : dg.chi2) {
    const auto c = static_cast<std::size_t>(x.channel);
    out += fmt::format("  - {}: chi^2 = {:.4g} for {} cells (p = {:.2g}: {}); after refitting {:.4g}, final {:.4g}\n",
               channel_names[c], x.given, x.cells, x.p_given, x.p_given < 0.01 ? "not consistent" : "consistent",
               x.base, x.final);
  }
  for (const std::string& r : dg.remarks) out += fmt::format("Note: {}\n", r);
  for (const Held& h : dg.held) out += fmt::format("Held for identifiability: {}\n", h.reason);
  out += fmt::format("\nWhere the model and the data disagree (model as given: normalised RMSE {:.4g}; after refitting: {:.4g}):\n",
             dg.rmse_given(), dg.rmse_before());
  for (const ChannelSummary& c : dg.before) out += fmt::format("  - {}\n", c.text);
  for (std::size_t k = 0; k < dg.steps.size(); ++k) {
    const Step& st = dg.steps[k];
    out += fmt::format("\nStep {}: candidates on top of {}; those that qualify ranked by F, then the others by p "
               "(p threshold {} / {} identifiable = {:.3g}; held out: only significant candidates are "
               "cross-validated):\n",
               k + 1, k == 0 ? std::string("the base model") : "the model of step " + std::to_string(k), dg.alpha,
               st.family, st.p_threshold);
    out += fmt::format("  {:<24} {:>26} {:>9} {:>9} {:>9} {:>9}\n", "candidate", "fitted value", "held out", "gain", "F", "p");
    for (const Candidate& c : st.candidates) {
      const std::string why = !c.plausible && c.identifiable ? "  (implausible: " + c.implausible + ")"
                              : c.significant && c.practical ? ""
                              : c.significant                ? "  (held-out gain too small)"
                              : !c.identifiable              ? "  (not identifiable: outside the family)"
                                                             : "  (not significant)";
      const std::string ho = std::isfinite(c.scored.holdout_rmse) ? fmt::format("{:.4g}", c.scored.holdout_rmse) : "-";
      const std::string gain = std::isfinite(c.gain) ? fmt::format("{:.1f}%", 100.0 * c.gain) : "-";
      out += fmt::format("  {:<24} {:>26} {:>9} {:>9} {:>9.3g} {:>9.2g}{}\n",
                 std::string(info(c.effect).name) + (info(c.effect).effect ? "" : " (refit)"),
                 value_with_se(c.value(), c.se(), c.at_bound()), ho, gain, c.f_statistic, c.p_value, why);
    }
    for (const std::string& sk : st.skipped) out += fmt::format("  not evaluated: {}\n", sk);
    if (st.chosen) {
      const Candidate& c = st.candidates[*st.chosen];
      out += fmt::format("  -> taken: {} = {}{} (p = {:.2g}; held-out error {:.1f} % lower{})\n", info(c.effect).name,
                 value_with_se(c.value(), c.se(), c.at_bound()), unit_of(c.effect), c.p_value, 100.0 * c.gain,
                 k == 0 && dg.alternative_taken ? "; not the largest F: its path predicts the held-out points best, below"
                                                : "");
    } else {
      out += fmt::format("  -> none taken (no candidate is significant, plausible and {:.0f} % better held out)\n",
                 100.0 * dg.min_gain);
    }
  }
  if (!dg.alternatives.empty()) {
    // the other first steps followed (diagnose.hpp: Diagnosis::alternatives)
    out += fmt::format("\nOther first steps followed (F at least half the largest), each path's final held-out error "
                       "(the path of the largest F: {:.4g}):\n", dg.usual_holdout);
    for (const Diagnosis::Alternative& a : dg.alternatives)
      out += fmt::format("  {:<24} {:>9.4g}  ({} step{}){}\n", info(a.first).name, a.holdout, a.steps,
                         a.steps == 1 ? "" : "s", dg.alternative_taken == a.first ? "  <- kept" : "");
    if (!dg.alternative_taken)
      out += fmt::format("  none {:.0f} % better than the path of the largest F: that path is kept\n", 100.0 * dg.min_gain);
  }
  const std::vector<Param> effects = dg.effects(), refits = dg.refits();
  std::string eff, ref, sug;
  for (Param p : effects) eff += eff.empty() ? std::string(info(p).name) : std::string(", ") + info(p).name;
  for (Param p : refits) ref += ref.empty() ? std::string(info(p).name) : std::string(", ") + info(p).name;
  for (Param p : dg.suggested_fit()) sug += sug.empty() ? std::string(info(p).name) : std::string(",") + info(p).name;
  out += fmt::format("\nMissing effect: {}\n", eff.empty() ? "none" : eff);
  if (!refits.empty()) out += fmt::format("Base parameter off: {} (refit it: --fit {})\n", ref, sug);
  for (std::size_t k = 0; k < fin.params.size(); ++k) {
    const ParamInfo& i = info(fin.params[k].id);
    out += fmt::format("  {} {} = {}{}\n", i.effect ? "fitted" : "refitted", i.key,
               value_with_se(fin.fit.value[k], fin.fit.se[k], fin.fit.at_bound[k]), unit_of(i.id));
  }
  for (const std::string& n : fin.notes) out += fmt::format("  note: {}\n", n);
  for (const Candidate* c : dg.chosen())
    out += fmt::format("In words: {}\n", explain(c->effect, get(fin.fit.model, c->effect), fin.fit.model, dg.base.fit.model));
  out += fmt::format("\nNormalised RMSE      before     after\n");
  out += fmt::format("  in sample      {:>10.4g} {:>9.4g}\n", dg.rmse_before(), dg.rmse_after());
  out += fmt::format("  held out       {:>10.4g} {:>9.4g}\n", dg.holdout_before(), dg.holdout_after());
  if (!dg.chosen().empty()) {
    out += fmt::format("\nAfter adding {}:\n", eff.empty() ? ref : ref.empty() ? eff : eff + ", " + ref);
    for (const ChannelSummary& c : dg.after) out += fmt::format("  - {}\n", c.text);
  }
  if (!ctx.out_model.empty()) out += fmt::format("wrote {}\n", ctx.out_model);
  if (!ctx.plot.empty()) {
    const std::filesystem::path p(ctx.plot);
    const std::string stem = (p.parent_path() / p.stem()).string();
    out += fmt::format("wrote {}, {}-residuals.png, {}-rmse.png\n", ctx.plot, stem, stem);
  }
  out += fmt::format("({:.2f} s)\n", ctx.seconds);
  return out;
}

}  // namespace terra::diagnose
