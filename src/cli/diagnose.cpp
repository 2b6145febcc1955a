// terra diagnose: where the model and measured data disagree, which MODEL.md §7 effect is missing,
// the model with it added (--out-model) and the gap before and after (MODEL.md §10).
// terra synth: measured-format data from a model with a chosen effect, noise and missing channels.
#include <fmt/format.h>

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "common/json.hpp"
#include "common.hpp"
#include "terra/diagnose/batch.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "plot.hpp"
#include "terra/diagnose/report.hpp"
#include "terra/diagnose/synth.hpp"
#include "terra/core/error.hpp"

namespace terra::cli {
namespace {

using namespace terra::diagnose;

struct DiagnoseCli {
  ModelOptions model;
  std::vector<std::string> data;
  std::string batch;
  bool progress = false;
  std::string fit;
  std::string out_model;
  std::string plot;
  double alpha = 0.01;
  double min_gain = 0.10;
  int max_steps = 3;
  int folds = 5;
  std::string sigma;
  std::string speed;  ///< --speed V, m/s: every row's forward speed (data without a speed_m_s column)
  bool json = false;
  std::optional<SlipConvention> convention;  ///< --slip-convention (else the file's, else terra)
};

// The data at --speed when it is given.
auto apply_speed(Dataset d, const std::string& speed) -> Dataset {
  if (speed.empty()) return d;
  const std::vector<double> v = parse_list(speed, "--speed");
  if (v.size() != 1) raise_field("--speed", speed, "must be one speed, m/s (a file with several has a speed_m_s column)");
  return with_speed(std::move(d), v.front(), "--speed");
}

// --sigma drawbar_pull_N=1,sinkage_m=0.001: a stated 1-sigma reading uncertainty per channel.
auto parse_sigma(const std::string& spec) -> std::array<double, channel_count> {
  std::array<double, channel_count> out{};
  if (spec.empty()) return out;
  for (std::size_t pos = 0; pos <= spec.size();) {
    const std::size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    const auto eq = item.find('=');
    std::size_t c = channel_count;
    for (std::size_t k = 0; k < channel_count && eq != std::string::npos; ++k)
      if (item.substr(0, eq) == channel_columns[k]) c = k;
    if (c == channel_count)
      raise_field("--sigma", item, "must be CHANNEL=VALUE with CHANNEL one of drawbar_pull_N, torque_Nm, sinkage_m");
    const std::string v = item.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x) || !(x > 0.0))
      raise_field("--sigma", item, "the value must be a finite number > 0 (the channel's 1-sigma, in its unit)");
    if (out[c] > 0.0) raise_field("--sigma", item, "names the channel twice");
    out[c] = x;
  }
  return out;
}

auto parse_params(const std::string& spec) -> std::vector<Param> {
  std::vector<Param> out;
  if (spec.empty()) return out;
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t comma = spec.find(',', pos);
    const std::string name = spec.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    const auto p = find_parameter(name);
    if (!p) {
      std::string known;
      for (const ParamInfo& i : parameters)
        if (!i.effect) known += (known.empty() ? "" : ", ") + std::string(i.name);
      raise_field("--fit", name, "is not a base parameter (one of: " + known + ")");
    }
    if (std::find(out.begin(), out.end(), *p) != out.end()) raise_field("--fit", name, "is named twice");
    out.push_back(*p);
  }
  return out;
}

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
auto chosen_names(const Diagnosis& dg) -> std::string {
  std::string s;
  for (Param p : dg.effects()) s += (s.empty() ? "" : ", ") + std::string(info(p).name);
  for (Param p : dg.refits()) s += (s.empty() ? "" : ", ") + std::string(info(p).name) + " refit";
  return s.empty() ? "none" : s;
}

void write_plots(const Diagnosis& dg, const Dataset& d, const std::string& title, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string stem = (p.parent_path() / p.stem()).string();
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
  fit.xlabel = slip_label(d.convention);
  plot::Figure res;
  res.title = "normalised residuals (measured − model) / s";
  res.xlabel = slip_label(d.convention);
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
  plot::write_png(fit, path);
  plot::write_png(res, stem + "-residuals.png");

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
  plot::write_png(gap, stem + "-rmse.png");
}

auto diagnose_options(const DiagnoseCli& o) -> DiagnoseOptions {
  DiagnoseOptions opt;
  opt.fit = parse_params(o.fit);
  opt.alpha = o.alpha;
  opt.min_gain = o.min_gain;
  opt.max_steps = o.max_steps;
  opt.sigma = parse_sigma(o.sigma);
  if (o.folds < 2) raise_field("--folds", std::to_string(o.folds), "must be >= 2");
  opt.folds = o.folds;
  return opt;
}

void run_batch(const DiagnoseCli& o);

void run_diagnose(const DiagnoseCli& o) {
  if (!o.batch.empty()) {
    run_batch(o);
    return;
  }
  if (o.data.size() != 1)
    raise_field("--data", fmt::format("{} files", o.data.size()), "takes one file; several need --batch DIR");
  const std::string& data_path = o.data.front();
  const auto t0 = std::chrono::steady_clock::now();
  const io::ModelSpec spec = load(o.model);
  const Dataset data = apply_speed(read_dataset(data_path, o.convention), o.speed);
  const DiagnoseOptions opt = diagnose_options(o);
  const Diagnosis dg = diagnose::diagnose(spec.model, data, opt);
  const Scored& fin = dg.final_model();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!o.out_model.empty()) runtime::write_durably(o.out_model, fitted_model_toml(spec, dg, data_path));
  if (!o.plot.empty()) {
    write_plots(dg, data,
                fmt::format("{}: measured and model (missing effect: {})",
                            std::filesystem::path(data_path).filename().string(), chosen_names(dg)),
                o.plot);
  }

  if (o.json) {
    fmt::print("{}\n", to_json(dg, data, seconds));
    return;
  }

  fmt::print("# terra diagnose — {} against {}\n", describe(spec), data_path);
  fmt::print("# {} rows, {} measured cells (drawbar pull {}, torque {}, sinkage {}); refitted: {}\n", data.rows.size(),
             data.cells(), data.count(Channel::drawbar_pull), data.count(Channel::torque), data.count(Channel::sinkage),
             o.fit.empty() ? "nothing" : o.fit);
  fmt::print("# held out: {}; test: weighted F at alpha {} / candidates of the step, and a held-out gain >= {:.0f} %\n",
             dg.folds, dg.alpha, 100.0 * dg.min_gain);
  fmt::print("# slips in the {} convention\n", to_string(data.convention));
  fmt::print("\nNoise model (1 sigma per channel, never from the model being judged; every figure below is "
             "normalised by it):\n");
  for (std::size_t c = 0; c < channel_count; ++c) {
    const NoiseSource src = dg.noise.source[c];
    if (src == NoiseSource::absent) continue;
    const std::string how = describe_noise(src, dg.noise.dof[c]);
    if (src == NoiseSource::column) fmt::print("  - {}: {}\n", channel_names[c], how);
    else fmt::print("  - {}: {:.4g} ({})\n", channel_names[c], dg.noise.scales.channel[c], how);
  }
  fmt::print("Is the model as given consistent with that noise (chi^2 per channel)?\n");
  for (const ChannelChi2& x : dg.chi2) {
    const auto c = static_cast<std::size_t>(x.channel);
    fmt::print("  - {}: chi^2 = {:.4g} for {} cells (p = {:.2g}: {}); after refitting {:.4g}, final {:.4g}\n",
               channel_names[c], x.given, x.cells, x.p_given, x.p_given < 0.01 ? "not consistent" : "consistent",
               x.base, x.final);
  }
  for (const std::string& r : dg.remarks) fmt::print("Note: {}\n", r);
  for (const Held& h : dg.held) fmt::print("Held for identifiability: {}\n", h.reason);
  fmt::print("\nWhere the model and the data disagree (model as given: normalised RMSE {:.4g}; after refitting: {:.4g}):\n",
             dg.rmse_given(), dg.rmse_before());
  for (const ChannelSummary& c : dg.before) fmt::print("  - {}\n", c.text);
  for (std::size_t k = 0; k < dg.steps.size(); ++k) {
    const Step& st = dg.steps[k];
    fmt::print("\nStep {}: candidates on top of {}; those that qualify ranked by F, then the others by p "
               "(p threshold {} / {} identifiable = {:.3g}; held out: only significant candidates are "
               "cross-validated):\n",
               k + 1, k == 0 ? std::string("the base model") : "the model of step " + std::to_string(k), dg.alpha,
               st.family, st.p_threshold);
    fmt::print("  {:<24} {:>26} {:>9} {:>9} {:>9} {:>9}\n", "candidate", "fitted value", "held out", "gain", "F", "p");
    for (const Candidate& c : st.candidates) {
      const std::string why = !c.plausible && c.identifiable ? "  (implausible: " + c.implausible + ")"
                              : c.significant && c.practical ? ""
                              : c.significant                ? "  (held-out gain too small)"
                              : !c.identifiable              ? "  (not identifiable: outside the family)"
                                                             : "  (not significant)";
      const std::string ho = std::isfinite(c.scored.holdout_rmse) ? fmt::format("{:.4g}", c.scored.holdout_rmse) : "-";
      const std::string gain = std::isfinite(c.gain) ? fmt::format("{:.1f}%", 100.0 * c.gain) : "-";
      fmt::print("  {:<24} {:>26} {:>9} {:>9} {:>9.3g} {:>9.2g}{}\n",
                 std::string(info(c.effect).name) + (info(c.effect).effect ? "" : " (refit)"),
                 value_with_se(c.value(), c.se(), c.at_bound()), ho, gain, c.f_statistic, c.p_value, why);
    }
    for (const std::string& sk : st.skipped) fmt::print("  not evaluated: {}\n", sk);
    if (st.chosen) {
      const Candidate& c = st.candidates[*st.chosen];
      fmt::print("  -> taken: {} = {}{} (p = {:.2g}; held-out error {:.1f} % lower)\n", info(c.effect).name,
                 value_with_se(c.value(), c.se(), c.at_bound()), unit_of(c.effect), c.p_value, 100.0 * c.gain);
    } else {
      fmt::print("  -> none taken (no candidate is significant, plausible and {:.0f} % better held out)\n",
                 100.0 * dg.min_gain);
    }
  }
  const std::vector<Param> effects = dg.effects(), refits = dg.refits();
  std::string eff, ref, sug;
  for (Param p : effects) eff += eff.empty() ? std::string(info(p).name) : std::string(", ") + info(p).name;
  for (Param p : refits) ref += ref.empty() ? std::string(info(p).name) : std::string(", ") + info(p).name;
  for (Param p : dg.suggested_fit()) sug += sug.empty() ? std::string(info(p).name) : std::string(",") + info(p).name;
  fmt::print("\nMissing effect: {}\n", eff.empty() ? "none" : eff);
  if (!refits.empty()) fmt::print("Base parameter off: {} (refit it: --fit {})\n", ref, sug);
  for (std::size_t k = 0; k < fin.params.size(); ++k) {
    const ParamInfo& i = info(fin.params[k].id);
    fmt::print("  {} {} = {}{}\n", i.effect ? "fitted" : "refitted", i.key,
               value_with_se(fin.fit.value[k], fin.fit.se[k], fin.fit.at_bound[k]), unit_of(i.id));
  }
  for (const std::string& n : fin.notes) fmt::print("  note: {}\n", n);
  for (const Candidate* c : dg.chosen())
    fmt::print("In words: {}\n", explain(c->effect, get(fin.fit.model, c->effect), fin.fit.model, dg.base.fit.model));
  fmt::print("\nNormalised RMSE      before     after\n");
  fmt::print("  in sample      {:>10.4g} {:>9.4g}\n", dg.rmse_before(), dg.rmse_after());
  fmt::print("  held out       {:>10.4g} {:>9.4g}\n", dg.holdout_before(), dg.holdout_after());
  if (!dg.chosen().empty()) {
    fmt::print("\nAfter adding {}:\n", eff.empty() ? ref : ref.empty() ? eff : eff + ", " + ref);
    for (const ChannelSummary& c : dg.after) fmt::print("  - {}\n", c.text);
  }
  if (!o.out_model.empty()) fmt::print("wrote {}\n", o.out_model);
  if (!o.plot.empty()) {
    const std::filesystem::path p(o.plot);
    const std::string stem = (p.parent_path() / p.stem()).string();
    fmt::print("wrote {}, {}-residuals.png, {}-rmse.png\n", o.plot, stem, stem);
  }
  fmt::print("({:.2f} s)\n", seconds);
}

// ---- Batch mode: many data files, one result per file kept the moment it is done (batch.hpp) -----

void run_batch(const DiagnoseCli& o) {
  if (!o.out_model.empty()) raise_field("--out-model", o.out_model, "is not used with --batch (each file's model is DIR/NAME.toml)");
  if (!o.plot.empty()) raise_field("--plot", o.plot, "is not used with --batch (plot one file without --batch)");
  if (o.data.empty()) raise_field("--data", "(none)", "--batch needs at least one data file");
  Progress line(o.progress);
  BatchSpec b;
  b.model = load(o.model);
  b.options = diagnose_options(o);
  b.settings = {{"fit", o.fit},
                {"alpha", fmt::format("{}", o.alpha)},
                {"min_gain", fmt::format("{}", o.min_gain)},
                {"max_steps", fmt::format("{}", o.max_steps)},
                {"sigma", o.sigma},
                {"speed", o.speed},
                {"folds", fmt::format("{}", o.folds)},
                {"slip_convention", o.convention ? to_string(*o.convention) : ""}};
  b.dir = o.batch;
  // Every file read and checked before any work: bad input stops the batch before it starts.
  for (const std::string& path : o.data) {
    const std::string text = runtime::read_text(path);
    BatchFile f{path, batch_file_name(path, text), apply_speed(parse_dataset(text, path, o.convention), o.speed)};
    for (const BatchFile& e : b.files)
      if (e.name == f.name) raise_field("--data", path, "is given twice (the same file name and bytes as an earlier --data)");
    b.files.push_back(std::move(f));
  }
  const BatchResult r = diagnose::run_batch(b, [&](std::size_t k, std::size_t n, const std::string& path, const std::string& effect,
                                                   bool resumed, double seconds) {
    if (resumed) line.say(fmt::format("diagnose batch: {}/{} {} (done before)", k + 1, n, path), true);
    else line.say(fmt::format("diagnose batch: {}/{} {}: {} ({:.2f} s)", k + 1, n, path, effect, seconds), true);
  });
  line.clear();
  const double seconds = line.seconds();
  if (o.json) {
    json::Value j;
    j["batch"] = o.batch;
    j["files"] = b.files.size();
    j["resumed"] = r.resumed;
    j["summary"] = r.summary;
    j["results"] = r.results;
    j["seconds"] = seconds;
    fmt::print("{}\n", json::dump(j, json::Digits::shortest));
    return;
  }
  fmt::print("# terra diagnose --batch {} — {}; {} files, {} done before this run\n", o.batch, describe(b.model),
             b.files.size(), r.resumed);
  fmt::print("{}\n", batch_columns);
  for (const std::string& row : r.rows) fmt::print("{}\n", row);
  fmt::print("wrote {}\n({:.2f} s)\n", r.summary, seconds);
}

struct SynthCli {
  ModelOptions model;
  std::vector<std::string> effects;
  std::string loads = "1000";
  std::string slips = "0:0.6:0.05";
  std::string channels = "drawbar_pull,torque,sinkage";
  double noise = 0.02;
  std::uint64_t seed = 1;
  double missing = 0.0;
  std::string speeds;
  bool no_sigma = false;
  std::string out;
  SlipConvention convention = SlipConvention::terra;
  int replicates = 1;
  double load_scatter = 0.0;
};

void run_synth(const SynthCli& o) {
  ModelOptions mo = o.model;
  for (const std::string& e : o.effects) {
    const auto eq = e.find('=');
    const std::string name = e.substr(0, eq);
    const auto p = find_parameter(name);
    if (eq == std::string::npos || !p || !info(*p).effect)
      raise_field("--effect", e, "must be NAME=VALUE with NAME one of the effects of MODEL.md §7 (slip_sinkage, "
                                 "stress_peak_shift, exit_rebound, bulldozing, tread_radius, slip_shear_modulus, rate, "
                                 "lug_thrust, two_sided_sinkage, skid_sinkage, skid_bulldozing, rim_friction)");
    mo.overrides.push_back(fmt::format("effects.{}", e));
  }
  const io::ModelSpec spec = load(mo);
  SynthOptions so;
  so.loads = parse_list(o.loads, "load_N");
  so.slips = o.slips.find(',') != std::string::npos ? parse_list(o.slips, "slip") : parse_range(o.slips, "slip");
  so.noise = o.noise;
  so.seed = o.seed;
  so.missing = o.missing;
  if (!o.speeds.empty()) so.speeds = parse_list(o.speeds, "--speed");
  so.write_sigma = !o.no_sigma;
  so.convention = o.convention;
  so.replicates = o.replicates;
  so.load_scatter = o.load_scatter;
  std::vector<std::string> names;
  for (std::size_t pos = 0; pos <= o.channels.size();) {
    const std::size_t comma = std::min(o.channels.find(',', pos), o.channels.size());
    names.push_back(o.channels.substr(pos, comma - pos));
    pos = comma + 1;
  }
  so.channels = parse_channels(names, "--channels");
  Dataset d = synthesize(spec.model, so);
  d.comments.push_back(fmt::format("synthetic data from terra synth: {}", describe(spec)));
  std::string effects;
  for (std::size_t k = 0; k < diagnose::candidates.size(); ++k) {
    const Param p = diagnose::candidates[k];
    if (get(spec.model, p) != 0.0) effects += fmt::format(" {}={}", info(p).name, get(spec.model, p));
  }
  d.comments.push_back(fmt::format("effects:{}; noise {} of each channel's RMS (1 sigma), seed {}, missing {}{}",
                                   effects.empty() ? " none" : effects, o.noise, o.seed, o.missing,
                                   o.replicates > 1 || o.load_scatter > 0.0
                                       ? fmt::format(", {} trials per point, load scatter {}", o.replicates, o.load_scatter)
                                       : std::string()));
  const std::string csv = to_csv(d);
  if (o.out.empty()) {
    fmt::print("{}", csv);
  } else {
    runtime::write_durably(o.out, csv);
  }
}

}  // namespace

void setup_diagnose(CLI::App& app) {
  auto o = std::make_shared<DiagnoseCli>();
  CLI::App* sub = app.add_subcommand(
      "diagnose", "Find where the model and measured data disagree, name the missing effect (MODEL.md §7), add it");
  add_model_options(*sub, o->model);
  sub->add_option("--data", o->data, "Measured data CSV (MODEL.md §8); several with --batch")->required();
  sub->add_option("--batch", o->batch,
                  "Diagnose every --data file into DIR (one result per file, kept when done; a rerun resumes)");
  sub->add_flag("--progress", o->progress, "Progress lines on stderr in --batch even when it is not a terminal");
  sub->add_option("--fit", o->fit, "Base parameters to refit, e.g. k_phi,n (soil.*, contact a/b/c, equivalence_coefficient)");
  sub->add_option("--out-model", o->out_model, "Write the model with the effect and its fitted parameter (TOML)");
  sub->add_option("--plot", o->plot, "Write F.png (measured and model), F-residuals.png and F-rmse.png");
  sub->add_option("--alpha", o->alpha, "Family-wise level of the F-test at each step (Bonferroni over its candidates)")
      ->capture_default_str();
  sub->add_option("--min-gain", o->min_gain, "Least held-out improvement (fraction) for a candidate to be taken")
      ->capture_default_str();
  sub->add_option("--max-steps", o->max_steps, "Forward-selection steps at most (candidates taken)")
      ->capture_default_str();
  sub->add_option("--sigma", o->sigma,
                  "Stated 1-sigma noise per channel, e.g. drawbar_pull_N=1,sinkage_m=0.001 (default: the sigma "
                  "columns, else estimated per channel)");
  sub->add_option("--speed", o->speed,
                  "Forward speed V, m/s, of every row (data without a speed_m_s column; the rate effect's v)");
  sub->add_option("--folds", o->folds, "Slip folds for cross-validation when the data hold fewer than 3 loads")
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object (fields of MODEL.md §10)");
  sub->add_option_function<std::string>(
         "--slip-convention",
         [o](const std::string& v) {
           const auto c = parse_slip_convention(v);
           if (!c) raise_field("--slip-convention", v, "must be terra (i = 1 - v/(omega r)) or skid ((omega r - v)/max(v, omega r))");
           o->convention = *c;
         },
         "Convention of the data's slip column: terra or skid (default: the file's '# slip_convention:' line, else terra)")
      ->type_name("terra|skid");
  sub->callback([o] { run_diagnose(*o); });
}

void setup_synth(CLI::App& app) {
  auto o = std::make_shared<SynthCli>();
  CLI::App* sub = app.add_subcommand("synth", "Generate measured-format data (MODEL.md §8) from a model with a chosen "
                                              "effect, noise and missing channels");
  add_model_options(*sub, o->model);
  sub->add_option("--effect", o->effects, "Hidden effect NAME=VALUE (MODEL.md §7), repeatable");
  sub->add_option("--load", o->loads, "Load(s), N: N or N,N,...")->capture_default_str();
  sub->add_option("--slip", o->slips, "Slips START:STOP:STEP (inclusive), or a list S,S,...")->capture_default_str();
  sub->add_option("--channels", o->channels, "Channels to write")->capture_default_str();
  sub->add_option("--noise", o->noise, "1-sigma noise as a fraction of each channel's RMS")->capture_default_str();
  sub->add_option("--seed", o->seed, "Random seed (GSL mt19937)")->capture_default_str();
  sub->add_option("--missing", o->missing, "Probability that a cell is left empty")->capture_default_str();
  sub->add_option("--speed", o->speeds, "Forward speed(s), m/s: V or V,V,... (writes a speed_m_s column)");
  sub->add_flag("--no-sigma", o->no_sigma, "Do not write the sigma_* columns");
  add_slip_convention(*sub, o->convention);
  sub->add_option("--replicates", o->replicates, "Trials per operating point, each with its own noise")
      ->capture_default_str();
  sub->add_option("--load-scatter", o->load_scatter,
                  "1-sigma scatter of each trial's load, a fraction of the nominal (a rig that does not hold it)")
      ->capture_default_str();
  sub->add_option("--out", o->out, "Write the CSV here (default: standard output)");
  sub->callback([o] { run_synth(*o); });
}

}  // namespace terra::cli
