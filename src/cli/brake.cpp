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
#include "terra/dynamics/cases.hpp"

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

void run_brake(BrakeOptions o, bool load_given) {
  if (load_given && !(o.load > 0.0)) raise_field("--load", fmt::format("{}", o.load), "must be > 0 (N)");
  o.settings.vehicle.load = load_given ? o.load : 0.0;
  std::vector<dynamics::BrakeCaseKind> kinds;
  for (std::size_t k : dynamics::parse_cases(o.cases, dynamics::brake_case_names))
    kinds.push_back(static_cast<dynamics::BrakeCaseKind>(k));
  const io::ModelSpec spec = vehicle_model(o.model);
  std::vector<dynamics::BrakeRun> runs;
  for (const auto kind : kinds) runs.push_back(dynamics::run_brake_case(spec.model, o.settings, kind));
  if (!o.out.empty()) runtime::write_durably(o.out, dynamics::brake_csv(runs));
  if (!o.plot.empty()) plot::write_png(dynamics::brake_figure(runs, o.settings, describe(spec)), o.plot);
  if (o.json) {
    fmt::print("{}\n", dynamics::brake_json(runs, o.settings, describe(spec)));
    return;
  }
  if (o.quiet) return;
  fmt::print("{}", dynamics::brake_table(runs, o.settings, describe(spec)));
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
  sub->callback(naming_flags({{"case", "--case"}}, [o, load_opt] { run_brake(*o, load_opt->count() > 0); }));
}

}  // namespace terra::cli
