// terra synth: measured-format data (MODEL.md §8) from a model with chosen effects, noise, missing
// channels, repeats and a load measured per trial (terra/diagnose/synth.hpp).
#include <fmt/format.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "terra/diagnose/data.hpp"
#include "terra/diagnose/parameters.hpp"
#include "terra/core/error.hpp"
#include "terra/diagnose/synth.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::cli {
namespace {

using namespace terra::diagnose;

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
                                 "lug_thrust, two_sided_sinkage, skid_sinkage, skid_bulldozing, rim_friction, slip_excavation, lug_inertia)");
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
