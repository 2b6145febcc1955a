// The vehicle cases and their reports (terra/dynamics/cases.hpp).
#include "terra/dynamics/cases.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/json.hpp"
#include "terra/io/csv.hpp"

namespace terra::dynamics {
namespace {

auto g(double x) -> std::string { return fmt::format("{:g}", x); }

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) raise_field(field, g(value), rule);
}

}  // namespace

auto parse_cases(const std::string& spec, std::span<const char* const> names) -> std::vector<std::size_t> {
  std::string list;
  for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + std::string(names[k]);
  std::vector<std::size_t> out;
  for (const std::string& item : spec.empty() ? std::vector<std::string>{} : io::csv_split(spec)) {
    std::size_t k = 0;
    while (k < names.size() && item != names[k]) ++k;
    if (k == names.size()) raise_field("case", item.empty() ? "''" : item, "must be a list of " + list);
    if (std::find(out.begin(), out.end(), k) != out.end()) raise_field("case", item, "names a case twice");
    out.push_back(k);
  }
  if (out.empty()) raise_field("case", "''", "must name at least one of " + list);
  return out;
}

void validate(const LaunchSettings& s) {
  using terra::detail::finite;
  const VehicleParams& v = s.vehicle;
  require(finite(v.mass) && v.mass > 0.0, "mass", v.mass, "must be > 0 (kg)");
  require(finite(v.inertia) && v.inertia > 0.0, "inertia", v.inertia, "must be > 0 (kg m^2)");
  require(finite(v.load) && v.load >= 0.0, "load", v.load, "must be > 0 (N)");
  require(finite(s.torque) && s.torque > 0.0, "torque", s.torque, "must be > 0 (N m)");
  require(finite(s.ramp) && s.ramp > 0.0, "ramp", s.ramp, "must be > 0 (s)");
  require(finite(s.target_slip) && s.target_slip > 0.0 && s.target_slip < 1.0, "target_slip", s.target_slip,
          "must satisfy 0 < target slip < 1");
  require(finite(s.kp) && s.kp >= 0.0, "kp", s.kp, "must be >= 0 (N m)");
  require(finite(s.ki) && s.ki >= 0.0, "ki", s.ki, "must be >= 0 (N m/s)");
  require(s.kp > 0.0 || s.ki > 0.0, "kp", s.kp, "must be > 0 when --ki is 0");
  require(finite(v.v0) && v.v0 > 0.0, "v0", v.v0, "must be > 0 (m/s)");
  require(finite(v.motor_power) && v.motor_power >= 0.0, "power", v.motor_power, "must be >= 0 (W; 0: no limit)");
  const IntegrationOptions& o = s.integration;
  require(finite(o.duration) && o.duration > 0.0, "duration", o.duration, "must be > 0 (s)");
  require(finite(o.dt_out) && o.dt_out > 0.0 && o.dt_out <= o.duration, "dt_out", o.dt_out,
          "must satisfy 0 < dt-out <= duration (s)");
  if (s.ramp_from)
    require(finite(*s.ramp_from) && *s.ramp_from >= 0.0 && *s.ramp_from <= s.torque, "ramp_from", *s.ramp_from,
            "must satisfy 0 <= ramp-from <= torque (N m)");
}

auto run_launch_cases(const Model<double>& m, const LaunchSettings& s, const std::vector<LaunchCaseKind>& kinds)
    -> LaunchRuns {
  validate(s);
  LaunchRuns out;
  out.load = s.vehicle.vertical_load();
  out.ramp_from = s.ramp_from ? *s.ramp_from : creep_torque(m, out.load);
  require(out.ramp_from <= s.torque, "ramp_from", out.ramp_from, "must satisfy 0 <= ramp-from <= torque (N m)");
  for (const LaunchCaseKind kind : kinds) {
    LaunchRun run{kind, {}, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    try {
      switch (kind) {
        case LaunchCaseKind::step: run.samples = simulate(Launch(m, s.vehicle, TorqueStep{s.torque}), s.integration); break;
        case LaunchCaseKind::ramp:
          run.samples = simulate(Launch(m, s.vehicle, TorqueRamp{s.torque, s.ramp, out.ramp_from}), s.integration);
          break;
        case LaunchCaseKind::controller:
          run.samples = simulate(Launch(m, s.vehicle, SlipController{s.target_slip, s.torque, s.kp, s.ki}), s.integration);
          break;
      }
    } catch (const terra::error& e) {
      out.failures.push_back(fmt::format("{}: {}", launch_case_names[static_cast<std::size_t>(kind)], e.what()));
      if (!out.failure_code) out.failure_code = e.code();
      continue;
    }
    run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.runs.push_back(std::move(run));
  }
  return out;
}

auto failure_message(const LaunchRuns& r, std::size_t cases) -> std::string {
  std::string m = fmt::format("{} of {} cases stopped:", r.failures.size(), cases);
  for (const std::string& f : r.failures) m += "\n  " + f;
  return m;
}

namespace {
auto slip_in(SlipConvention c, double i) -> double { return c == SlipConvention::skid ? skid_from_terra(i) : i; }
auto name_of(const LaunchRun& r) -> const char* { return launch_case_names[static_cast<std::size_t>(r.kind)]; }
auto name_of(const BrakeRun& r) -> const char* { return brake_case_names[static_cast<std::size_t>(r.kind)]; }
}  // namespace

auto launch_table(const LaunchRuns& lr, const LaunchSettings& s, const std::string& model, SlipConvention c) -> std::string {
  const VehicleParams& v = s.vehicle;
  std::string t = fmt::format("# {} — launch: m = {:g} kg, I = {:g} kg m^2, W = {:g} N, T_max = {:g} N m, v0 = {:g} m/s\n", model,
                              v.mass, v.inertia, lr.load, s.torque, v.v0);
  t += fmt::format("# ramp {:g} s from {:.1f} N m; controller: target slip {:g}, kp = {:g} N m, ki = {:g} N m/s\n", s.ramp,
                   lr.ramp_from, s.target_slip, s.kp, s.ki);
  t += fmt::format("{:>11} {:>10} {:>10} {:>10} {:>10} {:>12} {:>9}\n", "case", "peak slip", "final v", "distance", "final w",
                   "|i-target|", "wall");
  t += fmt::format("{:>11} {:>10} {:>10} {:>10} {:>10} {:>12} {:>9}\n", "", "[-]", "[m/s]", "[m]", "[rad/s]", "last half", "[ms]");
  for (const LaunchRun& r : lr.runs) {
    double peak = -1.0;
    for (const Sample& q : r.samples) peak = std::max(peak, slip_in(c, q.slip));
    std::string err = "-";
    if (r.kind == LaunchCaseKind::controller) {
      double sum = 0.0;
      int n = 0;
      for (const Sample& q : r.samples) {
        if (q.t < 0.5 * s.integration.duration) continue;
        sum += std::abs(q.slip - s.target_slip);
        ++n;
      }
      err = fmt::format("{:.3g}", sum / n);
    }
    const Sample& end = r.samples.back();
    t += fmt::format("{:>11} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.2f} {:>12} {:>9.1f}\n", name_of(r), peak, end.v, end.x, end.omega, err,
                     r.wall_s * 1e3);
  }
  return t;
}

auto launch_csv(const LaunchRuns& lr, SlipConvention c) -> std::string {
  std::string csv = std::string(slip_convention_line(c)) + "\n";
  csv += "case,time_s,speed_mps,wheel_speed_radps,slip,drawbar_pull_N,soil_torque_Nm,motor_torque_Nm,sinkage_m\n";
  for (const LaunchRun& r : lr.runs)
    for (const Sample& q : r.samples)
      csv += fmt::format("{},{:.6g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", name_of(r), q.t, q.v, q.omega,
                         slip_in(c, q.slip), q.drawbar_pull, q.soil_torque, q.motor_torque, q.sinkage);
  return csv;
}

namespace {
// Speed, slip, drawbar pull and sinkage against time, a series per run.
template <class Run, class Slip>
auto time_figure(const std::vector<Run>& runs, std::string title, const std::string& slip_label, Slip slip) -> plot::Figure {
  plot::Figure fig;
  fig.title = std::move(title);
  fig.xlabel = "time t [s]";
  fig.panels = {{"speed v [m/s]", {}}, {slip_label, {}}, {"drawbar pull DP [N]", {}}, {"sinkage z0 [mm]", {}}};
  for (const Run& r : runs) {
    plot::Series v{name_of(r), {}, {}};
    plot::Series i = v, dp = v, z = v;
    for (const auto& q : r.samples) {
      v.x.push_back(q.t);
      v.y.push_back(q.v);
      i.x.push_back(q.t);
      i.y.push_back(slip(q));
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
  return fig;
}
}  // namespace

auto launch_figure(const LaunchRuns& lr, const std::string& model, SlipConvention c) -> plot::Figure {
  return time_figure(lr.runs, model + fmt::format(" — launch, W = {:g} N", lr.load), slip_axis_label(c),
                     [c](const Sample& q) { return slip_in(c, q.slip); });
}

auto brake_figure(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> plot::Figure {
  return time_figure(runs, model + fmt::format(" — braking from {:g} m/s, W = {:g} N", s.vehicle.v0, s.vehicle.vertical_load()),
                     "slip s (skid convention) [-]", [](const BrakeSample& q) { return q.skid; });
}

auto brake_json(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> std::string {
  json::Value cases = json::Value::array();
  for (const BrakeRun& r : runs) {
    json::Value j;
    j["case"] = name_of(r);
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
  j["model"] = model;
  j["load_N"] = s.vehicle.vertical_load();
  j["v0_mps"] = s.vehicle.v0;
  j["dt_s"] = s.options.dt;
  j["slip_convention"] = "skid";
  j["cases"] = std::move(cases);
  return json::dump(j, json::Digits::g10);
}

auto brake_table(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> std::string {
  std::string t = fmt::format("# {} — braking: m = {:g} kg, I = {:g} kg m^2, W = {:g} N, v0 = {:g} m/s, T_brake = {:g} N m, dt = {:g} s\n",
                              model, s.vehicle.mass, s.vehicle.inertia, s.vehicle.vertical_load(), s.vehicle.v0, s.step.t_max,
                              s.options.dt);
  t += fmt::format("# ramp {:g} s; ABS: target skid {:g}, kp = {:g}, ki = {:g}, full brake below {:g} m/s\n", s.ramp.ramp_time,
                   s.abs.target_skid, s.abs.kp, s.abs.ki, s.abs.cutoff_speed);
  t += fmt::format("{:>6} {:>10} {:>9} {:>11} {:>11} {:>11} {:>9}\n", "case", "distance", "time", "peak decel", "peak sink",
                   "final sink", "locked");
  t += fmt::format("{:>6} {:>10} {:>9} {:>11} {:>11} {:>11} {:>9}\n", "", "[m]", "[s]", "[m/s^2]", "[mm]", "[mm]", "at [s]");
  for (const BrakeRun& r : runs) {
    const BrakeSummary& q = r.summary;
    t += fmt::format("{:>6} {:>10.4f} {:>9.4f} {:>11.3f} {:>11.2f} {:>11.2f} {:>9}{}\n", name_of(r), q.stopping_distance,
                     q.stopping_time, q.peak_deceleration, q.peak_sinkage * 1e3, q.final_sinkage * 1e3,
                     q.lock_time >= 0.0 ? fmt::format("{:.4f}", q.lock_time) : std::string("-"),
                     q.stopped ? "" : "  (not stopped within --max-time)");
  }
  return t;
}

}  // namespace terra::dynamics
