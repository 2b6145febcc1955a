// terra launch: a quarter vehicle launching on soft soil under a torque step, a torque ramp and a
// PI slip controller (terra/dynamics/launch.hpp): a summary table, a CSV and a PNG.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/dynamics/launch.hpp"

namespace terra::cli {
namespace {

struct LaunchOptions {
  ModelOptions model;
  double mass = 400.0;
  double inertia = 1.5;
  double load = 0.0;  // 0: mass * g (--load not given)
  double torque = 1000.0;
  double ramp = 1.0;
  std::string ramp_from = "creep";
  // On the default dry sand at W = 3924 N, DP < 0 below i = 0.36: a target of 0.2 cannot launch
  // the vehicle (it slows to a standstill). 0.6 is about the slip of best tractive efficiency there.
  double target_slip = 0.3;
  double kp = 2000.0;   // N m per unit slip
  double ki = 20000.0;  // N m per unit slip and second
  double v0 = 0.1;
  double power = 30000.0;
  double duration = 4.0;
  double dt_out = 0.001;
  std::string cases = "step,ramp,controller";
  std::string out;
  std::string plot;
  bool quiet = false;
  SlipConvention convention = SlipConvention::terra;  // of the slips written (the controller's target is a driven slip)
};

auto g(double x) -> std::string { return fmt::format("{:g}", x); }

void require(bool ok, const char* option, double value, const char* rule) {
  if (!ok) raise_field(option, g(value), rule);
}

/// The finished run of one case.
struct CaseRun {
  std::string name;
  std::vector<dynamics::Sample> samples;
  double wall_s = 0.0;
};

auto split_cases(const std::string& spec) -> std::vector<std::string> {
  std::vector<std::string> names;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    if (item != "step" && item != "ramp" && item != "controller")
      raise_field("--case", item.empty() ? "''" : item, "must be a list of step, ramp, controller");
    for (const std::string& n : names)
      if (n == item) raise_field("--case", item, "names a case twice");
    names.push_back(item);
  }
  if (names.empty()) raise_field("--case", "''", "must name at least one of step, ramp, controller");
  return names;
}

void run_launch(const LaunchOptions& o, bool load_given) {
  // the samples' slips (terra's i) in the convention asked for
  const auto slip_in = [&o](double i) { return o.convention == SlipConvention::skid ? skid_from_terra(i) : i; };
  using detail::finite;
  require(finite(o.mass) && o.mass > 0.0, "--mass", o.mass, "must be > 0 (kg)");
  require(finite(o.inertia) && o.inertia > 0.0, "--inertia", o.inertia, "must be > 0 (kg m^2)");
  if (load_given) require(finite(o.load) && o.load > 0.0, "--load", o.load, "must be > 0 (N)");
  require(finite(o.torque) && o.torque > 0.0, "--torque", o.torque, "must be > 0 (N m)");
  require(finite(o.ramp) && o.ramp > 0.0, "--ramp", o.ramp, "must be > 0 (s)");
  require(finite(o.target_slip) && o.target_slip > 0.0 && o.target_slip < 1.0, "--target-slip", o.target_slip,
          "must satisfy 0 < target slip < 1");
  require(finite(o.kp) && o.kp >= 0.0, "--kp", o.kp, "must be >= 0 (N m)");
  require(finite(o.ki) && o.ki >= 0.0, "--ki", o.ki, "must be >= 0 (N m/s)");
  require(o.kp > 0.0 || o.ki > 0.0, "--kp", o.kp, "must be > 0 when --ki is 0");
  require(finite(o.v0) && o.v0 > 0.0, "--v0", o.v0, "must be > 0 (m/s)");
  require(finite(o.power) && o.power >= 0.0, "--power", o.power, "must be >= 0 (W; 0: no limit)");
  require(finite(o.duration) && o.duration > 0.0, "--duration", o.duration, "must be > 0 (s)");
  require(finite(o.dt_out) && o.dt_out > 0.0 && o.dt_out <= o.duration, "--dt-out", o.dt_out,
          "must satisfy 0 < dt-out <= duration (s)");
  const std::vector<std::string> names = split_cases(o.cases);

  // Default: LETE sand, a dry sand firm enough for a car. The bundled default soil (LLL dry sand)
  // sinks a 205/55 R16 at a quarter car's 3924 N by 131 mm and gives DP < 0 below 36 % slip: a car
  // is stuck there whatever its torque does (README, "wheel dynamics").
  ModelOptions mo = o.model;
  if (mo.files.empty()) {
    const std::string d = models_dir();
    mo.files = {d + "/soils/lete_sand.toml", d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"};
  }
  const io::ModelSpec spec = load(mo);
  dynamics::VehicleParams vp;
  vp.mass = o.mass;
  vp.inertia = o.inertia;
  vp.load = load_given ? o.load : 0.0;
  vp.v0 = o.v0;
  vp.motor_power = o.power;
  const double W = vp.vertical_load();
  spec.check_operating_point(W, 0.0);

  double ramp_from = 0.0;
  if (o.ramp_from == "creep") {
    ramp_from = dynamics::creep_torque(spec.model, W);
  } else {
    const std::vector<double> v = parse_list(o.ramp_from, "--ramp-from");
    if (v.size() != 1) raise_field("--ramp-from", o.ramp_from, "must be one torque (N m) or 'creep'");
    ramp_from = v.front();
  }
  require(finite(ramp_from) && ramp_from >= 0.0 && ramp_from <= o.torque, "--ramp-from", ramp_from,
          "must satisfy 0 <= ramp-from <= torque (N m)");

  dynamics::IntegrationOptions integ;
  integ.duration = o.duration;
  integ.dt_out = o.dt_out;

  std::vector<CaseRun> runs;
  std::vector<std::string> failures;
  std::optional<errc> failure_code;
  for (const std::string& name : names) {
    CaseRun run{name, {}, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (name == "step") {
        run.samples = dynamics::simulate(dynamics::Launch(spec.model, vp, dynamics::TorqueStep{o.torque}), integ);
      } else if (name == "ramp") {
        run.samples = dynamics::simulate(
            dynamics::Launch(spec.model, vp, dynamics::TorqueRamp{o.torque, o.ramp, ramp_from}), integ);
      } else {
        run.samples = dynamics::simulate(
            dynamics::Launch(spec.model, vp, dynamics::SlipController{o.target_slip, o.torque, o.kp, o.ki}), integ);
      }
    } catch (const terra::error& e) {
      failures.push_back(fmt::format("{}: {}", name, e.what()));
      if (!failure_code) failure_code = e.code();
      continue;
    }
    run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    runs.push_back(std::move(run));
  }

  if (!o.quiet) {
    fmt::print("# {} — launch: m = {:g} kg, I = {:g} kg m^2, W = {:g} N, T_max = {:g} N m, v0 = {:g} m/s\n",
               describe(spec), o.mass, o.inertia, W, o.torque, o.v0);
    fmt::print("# ramp {:g} s from {:.1f} N m; controller: target slip {:g}, kp = {:g} N m, ki = {:g} N m/s\n", o.ramp,
               ramp_from, o.target_slip, o.kp, o.ki);
    fmt::print("{:>11} {:>10} {:>10} {:>10} {:>10} {:>12} {:>9}\n", "case", "peak slip", "final v", "distance",
               "final w", "|i-target|", "wall");
    fmt::print("{:>11} {:>10} {:>10} {:>10} {:>10} {:>12} {:>9}\n", "", "[-]", "[m/s]", "[m]", "[rad/s]",
               "last half", "[ms]");
    for (const CaseRun& r : runs) {
      double peak = -1.0;
      for (const dynamics::Sample& q : r.samples) peak = std::max(peak, slip_in(q.slip));
      std::string err = "-";
      if (r.name == "controller") {
        double sum = 0.0;
        int n = 0;
        for (const dynamics::Sample& q : r.samples) {
          if (q.t < 0.5 * o.duration) continue;
          sum += std::abs(q.slip - o.target_slip);
          ++n;
        }
        err = fmt::format("{:.3g}", sum / n);
      }
      const dynamics::Sample& end = r.samples.back();
      fmt::print("{:>11} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.2f} {:>12} {:>9.1f}\n", r.name, peak, end.v, end.x,
                 end.omega, err, r.wall_s * 1e3);
    }
  }
  if (!o.out.empty()) {
    std::string csv = slip_convention_comment(o.convention) + "\n";
    csv += "case,time_s,speed_mps,wheel_speed_radps,slip,drawbar_pull_N,soil_torque_Nm,motor_torque_Nm,sinkage_m\n";
    for (const CaseRun& r : runs)
      for (const dynamics::Sample& q : r.samples)
        csv += fmt::format("{},{:.6g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", r.name, q.t, q.v,
                           q.omega, slip_in(q.slip), q.drawbar_pull, q.soil_torque, q.motor_torque, q.sinkage);
    runtime::write_durably(o.out, csv);
    if (!o.quiet) fmt::print("wrote {}\n", o.out);
  }
  if (!o.plot.empty()) {
    plot::Figure fig;
    fig.title = describe(spec) + fmt::format(" — launch, W = {:g} N", W);
    fig.xlabel = "time t [s]";
    fig.panels = {{"speed v [m/s]", {}}, {slip_label(o.convention), {}}, {"drawbar pull DP [N]", {}}, {"sinkage z0 [mm]", {}}};
    for (const CaseRun& r : runs) {
      plot::Series v{r.name, {}, {}};
      plot::Series i = v;
      plot::Series dp = v;
      plot::Series z = v;
      for (const dynamics::Sample& q : r.samples) {
        v.x.push_back(q.t);
        v.y.push_back(q.v);
        i.x.push_back(q.t);
        i.y.push_back(slip_in(q.slip));
        dp.x.push_back(q.t);
        dp.y.push_back(q.drawbar_pull);
        z.x.push_back(q.t);
        z.y.push_back(q.sinkage * 1e3);
      }
      fig.panels[0].series.push_back(std::move(v));
      fig.panels[1].series.push_back(std::move(i));
      fig.panels[2].series.push_back(std::move(dp));
      fig.panels[3].series.push_back(std::move(z));
    }
    plot::write_png(fig, o.plot);
    if (!o.quiet) fmt::print("wrote {}\n", o.plot);
  }
  if (!failures.empty()) {
    std::string m = fmt::format("{} of {} cases stopped:", failures.size(), names.size());
    for (const std::string& f : failures) m += "\n  " + f;
    raise(*failure_code, m);
  }
}

}  // namespace

void setup_launch(CLI::App& app) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* sub = app.add_subcommand(
      "launch", "Launch a quarter vehicle on soft soil: torque step, ramp and slip controller; CSV (--out), PNG (--plot)");
  add_model_options(*sub, o->model);
  sub->add_option("--mass", o->mass, "Vehicle mass on this wheel, kg (1600 kg on 4 wheels)")->capture_default_str();
  sub->add_option("--inertia", o->inertia, "Wheel and driveline inertia at the wheel, kg m^2")->capture_default_str();
  CLI::Option* load_opt = sub->add_option("--load", o->load, "Vertical load, N (default: mass * 9.81)");
  sub->add_option("--torque", o->torque, "Motor torque limit T_max at the wheel, N m")->capture_default_str();
  sub->add_option("--ramp", o->ramp, "Ramp case: time to reach T_max, s")->capture_default_str();
  sub->add_option("--ramp-from", o->ramp_from,
                  "Ramp case: torque at t = 0, N m, or 'creep' (the soil torque at slip 0: keeps the creeping wheel "
                  "turning)")
      ->capture_default_str();
  sub->add_option("--target-slip", o->target_slip, "Controller case: slip to hold, in (0, 1)")->capture_default_str();
  sub->add_option("--kp", o->kp, "Controller case: proportional gain, N m per unit slip")->capture_default_str();
  sub->add_option("--ki", o->ki, "Controller case: integral gain, N m per unit slip and second")
      ->capture_default_str();
  sub->add_option("--power", o->power, "Motor power at this wheel, W: torque at most P / omega (0: no limit)")
      ->capture_default_str();
  sub->add_option("--v0", o->v0, "Initial (creeping) speed, m/s; the wheel starts at slip 0")->capture_default_str();
  sub->add_option("--duration", o->duration, "Simulated time, s")->capture_default_str();
  sub->add_option("--dt-out", o->dt_out, "Output interval, s")->capture_default_str();
  sub->add_option("--case", o->cases, "Cases to run: step,ramp,controller (any of them)")->capture_default_str();
  sub->add_option("--out", o->out,
                  "Write the samples as CSV (case,time_s,speed_mps,wheel_speed_radps,slip,drawbar_pull_N,"
                  "soil_torque_Nm,motor_torque_Nm,sinkage_m)");
  sub->add_option("--plot", o->plot, "Write a PNG of speed, slip, drawbar pull and sinkage against time");
  sub->add_flag("--quiet", o->quiet, "Do not print the summary");
  add_slip_convention(*sub, o->convention);
  sub->callback([o, load_opt] { run_launch(*o, load_opt->count() > 0); });
}

}  // namespace terra::cli
