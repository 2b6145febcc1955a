// terra launch: a quarter vehicle launching on soft soil under a torque step, a torque ramp and a
// PI slip controller (terra/dynamics/cases.hpp runs and reports them): a summary table, a CSV and
// a PNG.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/dynamics/cases.hpp"

namespace terra::cli {
namespace {

struct LaunchOptions {
  ModelOptions model;
  dynamics::LaunchSettings settings;
  std::string ramp_from = "creep";
  std::string cases = "step,ramp,controller";
  std::string out;
  std::string plot;
  bool quiet = false;
  SlipConvention convention = SlipConvention::terra;  // of the slips written (the controller's target is a driven slip)
};

void run_launch(LaunchOptions o, bool load_given) {
  dynamics::LaunchSettings& s = o.settings;
  if (load_given && !(s.vehicle.load > 0.0)) raise_field("--load", fmt::format("{:g}", s.vehicle.load), "must be > 0 (N)");
  if (!load_given) s.vehicle.load = 0.0;
  if (o.ramp_from != "creep") {
    const std::vector<double> v = parse_list(o.ramp_from, "--ramp-from");
    if (v.size() != 1) raise_field("--ramp-from", o.ramp_from, "must be one torque (N m) or 'creep'");
    s.ramp_from = v.front();
  }
  dynamics::validate(s);
  std::vector<dynamics::LaunchCaseKind> kinds;
  for (std::size_t k : dynamics::parse_cases(o.cases, dynamics::launch_case_names))
    kinds.push_back(static_cast<dynamics::LaunchCaseKind>(k));
  const io::ModelSpec spec = vehicle_model(o.model);
  spec.check_operating_point(s.vehicle.vertical_load(), 0.0);
  const dynamics::LaunchRuns runs = dynamics::run_launch_cases(spec.model, s, kinds);
  if (!o.quiet) fmt::print("{}", dynamics::launch_table(runs, s, describe(spec), o.convention));
  if (!o.out.empty()) {
    runtime::write_durably(o.out, dynamics::launch_csv(runs, o.convention));
    if (!o.quiet) fmt::print("wrote {}\n", o.out);
  }
  if (!o.plot.empty()) {
    plot::write_png(dynamics::launch_figure(runs, describe(spec), o.convention), o.plot);
    if (!o.quiet) fmt::print("wrote {}\n", o.plot);
  }
  if (!runs.failures.empty()) raise(*runs.failure_code, dynamics::failure_message(runs, kinds.size()));
}

}  // namespace

void setup_launch(CLI::App& app) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* sub = app.add_subcommand(
      "launch", "Launch a quarter vehicle on soft soil: torque step, ramp and slip controller; CSV (--out), PNG (--plot)");
  add_model_options(*sub, o->model);
  sub->add_option("--mass", o->settings.vehicle.mass, "Vehicle mass on this wheel, kg (1600 kg on 4 wheels)")->capture_default_str();
  sub->add_option("--inertia", o->settings.vehicle.inertia, "Wheel and driveline inertia at the wheel, kg m^2")->capture_default_str();
  CLI::Option* load_opt = sub->add_option("--load", o->settings.vehicle.load, "Vertical load, N (default: mass * 9.81)");
  sub->add_option("--torque", o->settings.torque, "Motor torque limit T_max at the wheel, N m")->capture_default_str();
  sub->add_option("--ramp", o->settings.ramp, "Ramp case: time to reach T_max, s")->capture_default_str();
  sub->add_option("--ramp-from", o->ramp_from,
                  "Ramp case: torque at t = 0, N m, or 'creep' (the soil torque at slip 0: keeps the creeping wheel "
                  "turning)")
      ->capture_default_str();
  sub->add_option("--target-slip", o->settings.target_slip, "Controller case: slip to hold, in (0, 1)")->capture_default_str();
  sub->add_option("--kp", o->settings.kp, "Controller case: proportional gain, N m per unit slip")->capture_default_str();
  sub->add_option("--ki", o->settings.ki, "Controller case: integral gain, N m per unit slip and second")
      ->capture_default_str();
  sub->add_option("--power", o->settings.vehicle.motor_power, "Motor power at this wheel, W: torque at most P / omega (0: no limit)")
      ->capture_default_str();
  sub->add_option("--v0", o->settings.vehicle.v0, "Initial (creeping) speed, m/s; the wheel starts at slip 0")->capture_default_str();
  sub->add_option("--duration", o->settings.integration.duration, "Simulated time, s")->capture_default_str();
  sub->add_option("--dt-out", o->settings.integration.dt_out, "Output interval, s")->capture_default_str();
  sub->add_option("--case", o->cases, "Cases to run: step,ramp,controller (any of them)")->capture_default_str();
  sub->add_option("--out", o->out,
                  "Write the samples as CSV (case,time_s,speed_mps,wheel_speed_radps,slip,drawbar_pull_N,"
                  "soil_torque_Nm,motor_torque_Nm,sinkage_m)");
  sub->add_option("--plot", o->plot, "Write a PNG of speed, slip, drawbar pull and sinkage against time");
  sub->add_flag("--quiet", o->quiet, "Do not print the summary");
  add_slip_convention(*sub, o->convention);
  sub->callback(naming_flags({{"mass", "--mass"}, {"inertia", "--inertia"}, {"torque", "--torque"}, {"ramp", "--ramp"},
                              {"ramp_from", "--ramp-from"}, {"target_slip", "--target-slip"}, {"kp", "--kp"}, {"ki", "--ki"},
                              {"v0", "--v0"}, {"power", "--power"}, {"duration", "--duration"}, {"dt_out", "--dt-out"},
                              {"case", "--case"}},
                             [o, load_opt] { run_launch(*o, load_opt->count() > 0); }));
}

}  // namespace terra::cli
