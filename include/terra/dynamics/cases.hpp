// terra::dynamics the vehicle cases as `terra launch` and `terra brake` run and report them: the
// list of cases parsed, the launch's settings and their rules, each case run (a stopped case
// reported beside the others), and the reports: the summary table, the samples as CSV, the JSON
// object and the figure (as data for terra/plot). Target terra::vehicle (compiled; fmt).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "terra/core/error.hpp"
#include "terra/core/slip.hpp"
#include "terra/dynamics/braking.hpp"
#include "terra/dynamics/launch.hpp"
#include "terra/plot/figure.hpp"

namespace terra::dynamics {

/// A comma list of case names ("step,ramp"), each one of `names`, none twice, at least one: their
/// indices in `names`. Throws bad_input naming `case`.
auto parse_cases(const std::string& spec, std::span<const char* const> names) -> std::vector<std::size_t>;

// --- launch ---------------------------------------------------------------------------------------

/// The three launch cases: a torque step, a torque ramp and a PI slip controller.
enum class LaunchCaseKind { step, ramp, controller };
inline constexpr std::array<const char*, 3> launch_case_names{"step", "ramp", "controller"};

/// Every setting of a launch: the vehicle, the three commands and the integration. Errors name
/// these members (mass, inertia, torque, ramp, ramp_from, target_slip, kp, ki, v0, power,
/// duration, dt_out).
struct LaunchSettings {
  VehicleParams vehicle = [] {
    VehicleParams v;
    v.motor_power = 30000.0;
    return v;
  }();
  double torque = 1000.0;               ///< T_max of every case, N m
  double ramp = 1.0;                    ///< the ramp's time to T_max, s
  std::optional<double> ramp_from;      ///< the ramp's torque at t = 0, N m; none: the creep torque
  // On the default dry sand at W = 3924 N, DP < 0 below i = 0.36: a target of 0.2 cannot launch
  // the vehicle (it slows to a standstill). 0.6 is about the slip of best tractive efficiency there.
  double target_slip = 0.3;
  double kp = 2000.0;   ///< N m per unit slip
  double ki = 20000.0;  ///< N m per unit slip and second
  IntegrationOptions integration{};
};

/// Throws bad_input naming the first setting that breaks its rule.
void validate(const LaunchSettings& s);

/// One finished case.
struct LaunchRun {
  LaunchCaseKind kind = LaunchCaseKind::step;
  std::vector<Sample> samples;
  double wall_s = 0.0;
};

/// The finished cases and the stopped ones (their errors, the first one's code).
struct LaunchRuns {
  std::vector<LaunchRun> runs;
  std::vector<std::string> failures;
  std::optional<errc> failure_code;
  double ramp_from = 0.0;  ///< as run (the creep torque where none was given)
  double load = 0.0;       ///< W, N
};

/// validate(s), the ramp's start, then each case; a case that stops (a buried wheel, ...) is
/// recorded in failures and the others still run. Throws bad_input for bad settings.
auto run_launch_cases(const Model<double>& m, const LaunchSettings& s, const std::vector<LaunchCaseKind>& kinds)
    -> LaunchRuns;
/// "N of M cases stopped:" and each failure on a line of its own.
auto failure_message(const LaunchRuns& r, std::size_t cases) -> std::string;

/// The summary table: peak slip, final speed, distance, final spin, the controller's mean
/// |i − target| over the last half, the wall time. `model` describes the model for the header.
auto launch_table(const LaunchRuns& r, const LaunchSettings& s, const std::string& model, SlipConvention c) -> std::string;
/// The samples as CSV, the slips in convention c (a first line naming it).
auto launch_csv(const LaunchRuns& r, SlipConvention c) -> std::string;
/// Speed, slip, drawbar pull and sinkage against time, a series per case.
auto launch_figure(const LaunchRuns& r, const std::string& model, SlipConvention c) -> plot::Figure;

// --- braking --------------------------------------------------------------------------------------

/// The summary table, the JSON object and the figure of `terra brake`.
auto brake_table(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> std::string;
auto brake_json(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> std::string;
auto brake_figure(const std::vector<BrakeRun>& runs, const BrakeSettings& s, const std::string& model) -> plot::Figure;

}  // namespace terra::dynamics
