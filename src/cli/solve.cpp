// terra solve: one operating point (MODEL.md §10).
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "terra/io/state_columns.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/reference.hpp"
#include "terra/validate.hpp"

namespace terra::cli {
namespace {

struct SolveOptions {
  ModelOptions model;
  double load = 1000.0;
  double slip = 0.2;
  bool json = false;
  bool exact = false;
  bool reference = false;
  double speed = 0.0;  ///< --speed: the forward speed v that the rate and lug_inertia effects read
  SlipConvention convention = SlipConvention::terra;
};

void run_solve(const SolveOptions& o) {
  io::ModelSpec spec = load(o.model);
  spec.model.speed = o.speed;
  if (const auto v = check_model(spec.model)) raise(errc::bad_input, describe(*v, "--speed"));
  const Slip slip = Slip::from(o.convention, o.slip);
  spec.check_operating_point(o.load, slip);
  const WheelState<double> s = o.reference ? reference::solve(spec.model, o.load, slip)
                                           : bekker::solve(spec.model, o.load, slip);
  if (o.json) {
    fmt::print("{}\n", io::state_json(s, o.convention, o.exact));
    return;
  }
  constexpr double deg = 180.0 / pi;
  if (o.convention == SlipConvention::skid) {
    fmt::print("{} at load {} N, slip {} (skid convention; terra's i = {})\n", describe(spec), o.load, o.slip,
               slip.i);
  } else {
    fmt::print("{} at load {} N, slip {}\n", describe(spec), o.load, o.slip);
  }
  fmt::print("  entry angle      theta1   {:>12.6f} rad  ({:.3f} deg)\n", s.theta1, s.theta1 * deg);
  fmt::print("  peak-stress angle theta_m {:>12.6f} rad  ({:.3f} deg)\n", s.theta_m, s.theta_m * deg);
  fmt::print("  exit angle       theta2   {:>12.6f} rad  ({:.3f} deg)\n", s.theta2, s.theta2 * deg);
  fmt::print("  sinkage          z0       {:>12.3f} mm\n", s.sinkage * 1e3);
  fmt::print("  drawbar pull     DP       {:>12.3f} N\n", s.drawbar_pull);
  fmt::print("  driving torque   T        {:>12.3f} N m\n", s.torque);
  fmt::print("  thrust           H        {:>12.3f} N\n", s.thrust);
  fmt::print("  resistance       R        {:>12.3f} N\n", s.resistance);
  fmt::print("  load check       W(theta1){:>12.3f} N  (asked {} N, residual {:.1e})\n", s.load_check, s.load,
             std::abs(s.load_check - s.load) / s.load);
  fmt::print("  DP/W                      {:>12.4f}\n", s.dp_over_w);
  if (s.has_efficiency) {
    fmt::print("  tractive efficiency       {:>12.4f}\n", s.efficiency);
  } else {
    fmt::print("  tractive efficiency       {:>12}  (defined for driving, 0 <= slip <= 1)\n", "-");
  }
}

}  // namespace

void setup_solve(CLI::App& app) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand("solve", "Solve one operating point: theta1 for the load, then DP, torque, sinkage");
  add_model_options(*sub, o->model);
  sub->add_option("--load", o->load, "Vertical load per wheel W, N")->required();
  sub->add_option("--slip", o->slip,
                  "Slip: i = 1 - v/(omega r) <= 1 (negative: braking), or with --slip-convention skid "
                  "(omega r - v)/max(v, omega r) in [-1, 1] (-1: locked)")
      ->required();
  add_slip_convention(*sub, o->convention);
  sub->add_option("--speed", o->speed,
                  "Forward speed v, m/s (default 0: quasi-static), read by the effects rate and lug_inertia (MODEL.md §7)");
  CLI::Option* json = sub->add_flag("--json", o->json, "Print one JSON object keyed like the sweep's CSV columns");
  sub->add_flag("--exact", o->exact,
                "With --json: every number as the shortest text that reads back to the same double (default: 12 "
                "significant digits)")
      ->needs(json);
  sub->add_flag("--reference", o->reference,
                "Use the slow reference path (GSL adaptive quadrature and Brent) instead of the fast one");
  sub->callback([o] { run_solve(*o); });
}

}  // namespace terra::cli
