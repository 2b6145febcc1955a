// terra brake: a quarter vehicle braking on soft soil from v0 under a brake-torque step (to the
// lock), a ramp and an ABS-like slip controller (terra/dynamics/braking.hpp): a summary table, a
// CSV, a PNG and JSON.
#include <fmt/format.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/dynamics/braking.hpp"

namespace terra::cli {
namespace {

struct BrakeOptions {
  ModelOptions model;
  dynamics::BrakeSettings settings;
  double load = 0.0;
  std::string cases = "step,ramp,abs";
  std::string out;
  std::string plot;
  bool json = false;
  bool quiet = false;
};

auto parse_cases(const std::string& spec) -> std::vector<dynamics::BrakeCaseKind> {
  std::vector<dynamics::BrakeCaseKind> out;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t k = 0;
    while (k < dynamics::brake_case_names.size() && item != dynamics::brake_case_names[k]) ++k;
    if (k == dynamics::brake_case_names.size()) raise_field("--case", item.empty() ? "''" : item, "must be a list of step, ramp, abs");
    const auto kind = static_cast<dynamics::BrakeCaseKind>(k);
    for (auto e : out)
      if (e == kind) raise_field("--case", item, "names a case twice");
    out.push_back(kind);
  }
  if (out.empty()) raise_field("--case", "''", "must name at least one of step, ramp, abs");
  return out;
}

void run_brake(BrakeOptions o, bool load_given) {
  if (load_given && !(o.load > 0.0)) raise_field("--load", fmt::format("{}", o.load), "must be > 0 (N)");
  o.settings.vehicle.load = load_given ? o.load : 0.0;
  const std::vector<dynamics::BrakeCaseKind> kinds = parse_cases(o.cases);
  ModelOptions mo = o.model;
  if (mo.files.empty()) {  // as terra launch: LETE sand, firm enough for a car
    const std::string d = models_dir();
    mo.files = {d + "/soils/lete_sand.toml", d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"};
  }
  const io::ModelSpec spec = load(mo);
  std::vector<dynamics::BrakeRun> runs;
  for (const auto kind : kinds) runs.push_back(dynamics::run_brake_case(spec.model, o.settings, kind));
  const double W = o.settings.vehicle.vertical_load();
  if (!o.out.empty()) runtime::write_durably(o.out, dynamics::brake_csv(runs));
  if (!o.plot.empty()) {
    plot::Figure fig;
    fig.title = describe(spec) + fmt::format(" — braking from {:g} m/s, W = {:g} N", o.settings.vehicle.v0, W);
    fig.xlabel = "time t [s]";
    fig.panels = {{"speed v [m/s]", {}}, {"slip s (skid convention) [-]", {}}, {"drawbar pull DP [N]", {}},
                  {"sinkage z0 [mm]", {}}};
    for (const dynamics::BrakeRun& r : runs) {
      plot::Series v{dynamics::brake_case_names[static_cast<std::size_t>(r.kind)], {}, {}};
      plot::Series s = v, dp = v, z = v;
      for (const dynamics::BrakeSample& q : r.samples) {
        v.x.push_back(q.t);
        v.y.push_back(q.v);
        s.x.push_back(q.t);
        s.y.push_back(q.skid);
        dp.x.push_back(q.t);
        dp.y.push_back(q.drawbar_pull);
        z.x.push_back(q.t);
        z.y.push_back(q.sinkage * 1e3);
      }
      fig.panels[0].series.push_back(std::move(v));
      fig.panels[1].series.push_back(std::move(s));
      fig.panels[2].series.push_back(std::move(dp));
      fig.panels[3].series.push_back(std::move(z));
    }
    plot::write_png(fig, o.plot);
  }
  if (o.json) {
    json::Value cases = json::Value::array();
    for (const dynamics::BrakeRun& r : runs) {
      json::Value j;
      j["case"] = dynamics::brake_case_names[static_cast<std::size_t>(r.kind)];
      j["stopped"] = r.summary.stopped;
      j["stopping_distance_m"] = r.summary.stopping_distance;
      j["stopping_time_s"] = r.summary.stopping_time;
      j["peak_deceleration_mps2"] = r.summary.peak_deceleration;
      j["peak_sinkage_m"] = r.summary.peak_sinkage;
      j["final_sinkage_m"] = r.summary.final_sinkage;
      j["lock_time_s"] = r.summary.lock_time >= 0.0 ? json::Value(r.summary.lock_time) : json::Value(nullptr);
      cases.push_back(std::move(j));
    }
    json::Value j;
    j["model"] = describe(spec);
    j["load_N"] = W;
    j["v0_mps"] = o.settings.vehicle.v0;
    j["dt_s"] = o.settings.options.dt;
    j["slip_convention"] = "skid";
    j["cases"] = std::move(cases);
    fmt::print("{}\n", json::dump(j, json::Digits::g10));
    return;
  }
  if (o.quiet) return;
  fmt::print("# {} — braking: m = {:g} kg, I = {:g} kg m^2, W = {:g} N, v0 = {:g} m/s, T_brake = {:g} N m, dt = {:g} s\n",
             describe(spec), o.settings.vehicle.mass, o.settings.vehicle.inertia, W, o.settings.vehicle.v0,
             o.settings.step.t_max, o.settings.options.dt);
  fmt::print("# ramp {:g} s; ABS: target skid {:g}, kp = {:g}, ki = {:g}, full brake below {:g} m/s\n",
             o.settings.ramp.ramp_time, o.settings.abs.target_skid, o.settings.abs.kp, o.settings.abs.ki,
             o.settings.abs.cutoff_speed);
  fmt::print("{:>6} {:>10} {:>9} {:>11} {:>11} {:>11} {:>9}\n", "case", "distance", "time", "peak decel",
             "peak sink", "final sink", "locked");
  fmt::print("{:>6} {:>10} {:>9} {:>11} {:>11} {:>11} {:>9}\n", "", "[m]", "[s]", "[m/s^2]", "[mm]", "[mm]", "at [s]");
  for (const dynamics::BrakeRun& r : runs) {
    const dynamics::BrakeSummary& s = r.summary;
    fmt::print("{:>6} {:>10.4f} {:>9.4f} {:>11.3f} {:>11.2f} {:>11.2f} {:>9}{}\n",
               dynamics::brake_case_names[static_cast<std::size_t>(r.kind)], s.stopping_distance, s.stopping_time,
               s.peak_deceleration, s.peak_sinkage * 1e3, s.final_sinkage * 1e3,
               s.lock_time >= 0.0 ? fmt::format("{:.4f}", s.lock_time) : std::string("-"),
               s.stopped ? "" : "  (not stopped within --max-time)");
  }
  if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  if (!o.plot.empty()) fmt::print("wrote {}\n", o.plot);
}

}  // namespace

void setup_brake(CLI::App& app) {
  auto o = std::make_shared<BrakeOptions>();
  CLI::App* sub = app.add_subcommand(
      "brake", "Brake a quarter vehicle on soft soil from v0: torque step (to the lock), ramp, ABS; CSV, PNG, JSON");
  add_model_options(*sub, o->model);
  dynamics::BrakeSettings& s = o->settings;
  sub->add_option("--mass", s.vehicle.mass, "Vehicle mass on this wheel, kg")->capture_default_str();
  sub->add_option("--inertia", s.vehicle.inertia, "Wheel and driveline inertia at the wheel, kg m^2")->capture_default_str();
  CLI::Option* load_opt = sub->add_option("--load", o->load, "Vertical load, N (default: mass * 9.81)");
  sub->add_option("--v0", s.vehicle.v0, "Initial speed, m/s (the wheel rolling at slip 0)")->capture_default_str();
  sub->add_option_function<double>(
         "--brake-torque", [o](double t) { o->settings.step.t_max = o->settings.ramp.t_max = o->settings.abs.t_max = t; },
         "Brake torque limit T_max, N m (every case)")
      ->default_str("3000");
  sub->add_option("--ramp", s.ramp.ramp_time, "Ramp case: time to reach T_max, s")->capture_default_str();
  sub->add_option("--target-skid", s.abs.target_skid, "ABS case: skid to hold, skid convention, in (-1, 0)")
      ->capture_default_str();
  sub->add_option("--kp", s.abs.kp, "ABS case: proportional gain, N m per unit slip")->capture_default_str();
  sub->add_option("--ki", s.abs.ki, "ABS case: integral gain, N m per unit slip and second")->capture_default_str();
  sub->add_option("--cutoff", s.abs.cutoff_speed, "ABS case: below this speed, m/s, full brake (the wheel locks)")
      ->capture_default_str();
  sub->add_option("--dt", s.options.dt, "Fixed RK4 step, s")->capture_default_str();
  sub->add_option("--max-time", s.options.max_time, "Longest simulated time, s")->capture_default_str();
  sub->add_option("--case", o->cases, "Cases to run: step,ramp,abs (any of them)")->capture_default_str();
  sub->add_option("--out", o->out, "Write the samples as CSV (case,time_s,speed_mps,...,sinkage_m,locked)");
  sub->add_option("--plot", o->plot, "Write a PNG of speed, slip, drawbar pull and sinkage against time");
  sub->add_flag("--json", o->json, "Print the summary as one JSON object");
  sub->add_flag("--quiet", o->quiet, "Do not print the summary");
  sub->callback([o, load_opt] { run_brake(*o, load_opt->count() > 0); });
}

}  // namespace terra::cli
