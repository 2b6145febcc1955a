// terra diagnose: where the model and measured data disagree, which MODEL.md §7 effect is missing,
// the model with it added (--out-model) and the gap before and after (MODEL.md §10).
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
#include "terra/diagnose/text.hpp"
#include "terra/core/error.hpp"
#include "terra/core/number.hpp"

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

// The request of the options: --fit NAME,... and --sigma CHANNEL=VALUE,... split (the library
// checks the names and the values).
auto diagnose_options(const DiagnoseCli& o) -> DiagnoseOptions {
  DiagnoseRequest r;
  for (std::size_t pos = 0; !o.fit.empty() && pos <= o.fit.size();) {
    const std::size_t comma = std::min(o.fit.find(',', pos), o.fit.size());
    r.fit.push_back(o.fit.substr(pos, comma - pos));
    pos = comma + 1;
  }
  for (std::size_t pos = 0; !o.sigma.empty() && pos <= o.sigma.size();) {
    const std::size_t comma = std::min(o.sigma.find(',', pos), o.sigma.size());
    const std::string item = o.sigma.substr(pos, comma - pos);
    pos = comma + 1;
    const auto eq = item.find('=');
    const auto x = eq == std::string::npos ? std::nullopt : parse_number(std::string_view(item).substr(eq + 1));
    if (eq == std::string::npos)
      raise_field("--sigma", item, "must be CHANNEL=VALUE with CHANNEL one of drawbar_pull_N, torque_Nm, sinkage_m");
    if (!x) raise_field("--sigma", item, "the value must be a finite number > 0 (the channel's 1-sigma, in its unit)");
    r.sigma.emplace_back(item.substr(0, eq), *x);
  }
  r.alpha = o.alpha;
  r.min_gain = o.min_gain;
  r.max_steps = o.max_steps;
  r.folds = o.folds;
  return diagnose::diagnose_options(r);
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
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!o.out_model.empty()) runtime::write_durably(o.out_model, fitted_model_toml(spec, dg, data_path));
  if (!o.plot.empty()) {
    const Figures f = figures(dg, data, fmt::format("{}: measured and model (missing effect: {})",
                                                    std::filesystem::path(data_path).filename().string(), chosen_names(dg)));
    const std::filesystem::path p(o.plot);
    const std::string stem = (p.parent_path() / p.stem()).string();
    plot::write_png(f.fit, o.plot);
    plot::write_png(f.residuals, stem + "-residuals.png");
    plot::write_png(f.rmse, stem + "-rmse.png");
  }

  if (o.json) {
    fmt::print("{}\n", to_json(dg, data, seconds));
    return;
  }

  fmt::print("{}", to_text(dg, data, TextContext{describe(spec), data_path, o.fit, o.out_model, o.plot, seconds}));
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
  if (o.json) fmt::print("{}\n", batch_json(b, r, seconds));
  else fmt::print("{}", batch_text(b, r, seconds));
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
  sub->callback(naming_flags({{"fit", "--fit"}, {"sigma", "--sigma"}, {"folds", "--folds"}}, [o] { run_diagnose(*o); }));
}

}  // namespace terra::cli
