// Wheel dynamics on Boost.Odeint: a quarter vehicle on one driven wheel launching on soft soil.
//
//   m dv/dt     = DP(i, W)                        (drawbar pull of a quasi-static solve)
//   I domega/dt = T_motor(t, i, z) − T_soil(i, W) (the soil's resisting torque)
//   dx/dt       = v
//   dz/dt       = the torque command's integral state (the slip controller's; 0 otherwise)
//   i = 1 − v / (omega r),  r = wheel.equivalent_radius() + effects.tread_radius (MODEL.md §1)
//
// Flat ground, no resistance but the soil's (no grade, no aerodynamic drag). The soil is
// quasi-static: every right-hand side evaluation is one warm-started theta1 solve (the last theta1
// is kept in a mutable member). The slip must stay inside the model's domain, −0.99 < i < 0.999,
// with v > 0 and omega > 0; when it leaves it, or a solve fails (wheel buried), integration stops
// with terra::error naming the time, the slip and the load: nothing is clamped.
//
// Two ways to integrate:
//  - simulate(): Runge–Kutta–Dormand–Prince 5(4) with step-size control and dense output
//    (odeint's make_dense_output(abs_tol, rel_tol, max_dt, runge_kutta_dopri5<State>())), sampled at
//    a fixed output interval. Tolerances default to abs 1e-9, rel 1e-7 on every state component.
//  - Launch::step(): one fixed RK4 step (odeint's runge_kutta4<State>), allocation-free, for a
//    vehicle code calling 4 wheels x 1 kHz.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "terra/bekker/equilibrium.hpp"
#include "terra/bekker/sweep.hpp"
#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"
#include "terra/validate.hpp"

namespace terra::dynamics {

/// The state: forward speed v (m/s), wheel spin omega (rad/s), position x (m), and the torque
/// command's integral state z (the slip controller's integral of the slip error, s).
using State = std::array<double, 4>;
enum : std::size_t { v_index = 0, omega_index = 1, x_index = 2, z_index = 3 };

/// The slip domain of the dynamics: the model's −1 < i < 1, kept away from the ends where the
/// slip's time constant vanishes (omega r → v at i → −1, v → 0 at i → 1).
inline constexpr double min_slip = -0.99;
inline constexpr double max_slip = 0.999;

/// The quarter vehicle.
struct VehicleParams {
  double mass = 400.0;    ///< m, kg: the vehicle's share on this wheel (1600 kg on 4 wheels)
  double inertia = 1.5;   ///< I, kg m²: wheel plus driveline, at the wheel
  double load = 0.0;      ///< W, N; 0: m g (g = terra::standard_gravity)
  double v0 = 0.1;        ///< initial forward speed, m/s (> 0); omega0 = v0 / r, so i = 0 at t = 0
  double motor_power = 0.0;  ///< P, W at this wheel; the motor gives at most P / omega (constant power above
                             ///< its base speed, as an electric motor does); 0: no limit

  [[nodiscard]] auto vertical_load() const noexcept -> double { return load > 0.0 ? load : mass * standard_gravity; }
};

/// Sampling and tolerances of simulate().
struct IntegrationOptions {
  double duration = 4.0;   ///< s
  double dt_out = 1e-3;    ///< output interval, s (also the largest step the controller may take)
  double abs_tol = 1e-9;   ///< absolute error tolerance per state component
  double rel_tol = 1e-7;   ///< relative error tolerance per state component
};

// --- torque commands --------------------------------------------------------------------------

/// A torque command: the motor torque from time, slip and the integral state z, and dz/dt.
/// Small function objects, no hierarchy; torque() must lie in [0, T_max].
template <class C>
concept TorqueCommand = requires(const C& c, double t, double slip, double z) {
  { c.torque(t, slip, z) } -> std::convertible_to<double>;
  { c.integral_rate(t, slip, z) } -> std::convertible_to<double>;
  { c.check() } -> std::same_as<std::optional<Violation>>;
};

/// Full torque from t = 0.
struct TorqueStep {
  double t_max = 1000.0;  ///< N m
  [[nodiscard]] auto torque(double /*t*/, double /*slip*/, double /*z*/) const noexcept -> double { return t_max; }
  [[nodiscard]] auto integral_rate(double, double, double) const noexcept -> double { return 0.0; }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(detail::finite(t_max) && t_max > 0.0)) return Violation{"torque", t_max, "must be > 0 (N m)"};
    return std::nullopt;
  }
};

/// A linear rise from t_start at t = 0 to T_max at t = ramp_time, then T_max. With t_start = 0 a
/// creeping wheel is braked by the soil at first (its torque at i = 0 is not 0): start the ramp at
/// creep_torque() (the soil torque at slip 0, below) to keep it rolling.
struct TorqueRamp {
  double t_max = 1000.0;    ///< N m
  double ramp_time = 1.0;   ///< s
  double t_start = 0.0;     ///< N m, torque at t = 0, in [0, T_max]
  [[nodiscard]] auto torque(double t, double /*slip*/, double /*z*/) const noexcept -> double {
    return t >= ramp_time ? t_max : t_start + (t_max - t_start) * std::max(t, 0.0) / ramp_time;
  }
  [[nodiscard]] auto integral_rate(double, double, double) const noexcept -> double { return 0.0; }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(detail::finite(t_max) && t_max > 0.0)) return Violation{"torque", t_max, "must be > 0 (N m)"};
    if (!(detail::finite(ramp_time) && ramp_time > 0.0)) return Violation{"ramp", ramp_time, "must be > 0 (s)"};
    if (!(detail::finite(t_start) && t_start >= 0.0 && t_start <= t_max))
      return Violation{"ramp_from", t_start, "must satisfy 0 <= ramp_from <= torque (N m)"};
    return std::nullopt;
  }
};

/// PI control of the slip: u = kp e + ki z with e = target − i and dz/dt = e, the output limited to
/// [0, T_max]. Anti-windup by conditional integration: z is frozen while the output is saturated
/// in the direction of the error (at T_max with e > 0, at 0 with e < 0).
struct SlipController {
  double target_slip = 0.2;  ///< (–), in (0, 1)
  double t_max = 1000.0;     ///< N m
  double kp = 2000.0;        ///< N m per unit slip
  double ki = 20000.0;       ///< N m per unit slip and second

  [[nodiscard]] auto unlimited(double slip, double z) const noexcept -> double {
    return kp * (target_slip - slip) + ki * z;
  }
  [[nodiscard]] auto torque(double /*t*/, double slip, double z) const noexcept -> double {
    return std::clamp(unlimited(slip, z), 0.0, t_max);
  }
  [[nodiscard]] auto integral_rate(double /*t*/, double slip, double z) const noexcept -> double {
    const double e = target_slip - slip;
    const double u = unlimited(slip, z);
    if ((u >= t_max && e > 0.0) || (u <= 0.0 && e < 0.0)) return 0.0;
    return e;
  }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(detail::finite(target_slip) && target_slip > 0.0 && target_slip < 1.0))
      return Violation{"target_slip", target_slip, "must satisfy 0 < target_slip < 1"};
    if (!(detail::finite(t_max) && t_max > 0.0)) return Violation{"torque", t_max, "must be > 0 (N m)"};
    if (!(detail::finite(kp) && kp >= 0.0)) return Violation{"kp", kp, "must be >= 0 (N m)"};
    if (!(detail::finite(ki) && ki >= 0.0)) return Violation{"ki", ki, "must be >= 0 (N m/s)"};
    if (!(kp > 0.0 || ki > 0.0)) return Violation{"kp", kp, "must be > 0 when ki = 0"};
    return std::nullopt;
  }
};

static_assert(TorqueCommand<TorqueStep> && TorqueCommand<TorqueRamp> && TorqueCommand<SlipController>);

/// One output sample.
struct Sample {
  double t = 0.0;             ///< s
  double v = 0.0;             ///< forward speed, m/s
  double omega = 0.0;         ///< wheel spin, rad/s
  double x = 0.0;             ///< distance, m
  double slip = 0.0;          ///< i (–)
  double drawbar_pull = 0.0;  ///< DP, N
  double soil_torque = 0.0;   ///< T_soil, N m
  double motor_torque = 0.0;  ///< T_motor, N m
  double sinkage = 0.0;       ///< z0, m
};

/// The soil's torque on a wheel rolling at slip 0 under the load (N m): what keeps a creeping wheel
/// turning (on soft soil it is far from 0). Throws terra::error when the model or load is invalid
/// or the wheel is buried.
inline auto creep_torque(const Model<double>& model, double load) -> double {
  validate(model, load, 0.0);
  return bekker::solve(model, load, 0.0).torque;
}

/// Check the vehicle (everything but the model and the command).
inline auto check_vehicle(const VehicleParams& p) noexcept -> std::optional<Violation> {
  using detail::finite;
  if (!(finite(p.mass) && p.mass > 0.0)) return Violation{"mass", p.mass, "must be > 0 (kg)"};
  if (!(finite(p.inertia) && p.inertia > 0.0)) return Violation{"inertia", p.inertia, "must be > 0 (kg m^2)"};
  if (!(finite(p.load) && p.load >= 0.0)) return Violation{"load", p.load, "must be > 0 (N), or 0 for mass * g"};
  if (!(finite(p.v0) && p.v0 > 0.0)) return Violation{"v0", p.v0, "must be > 0 (m/s)"};
  if (!(finite(p.motor_power) && p.motor_power >= 0.0))
    return Violation{"power", p.motor_power, "must be >= 0 (W; 0: no limit)"};
  return std::nullopt;
}

/// Check the integration options.
inline auto check_integration(const IntegrationOptions& o) noexcept -> std::optional<Violation> {
  using detail::finite;
  if (!(finite(o.duration) && o.duration > 0.0)) return Violation{"duration", o.duration, "must be > 0 (s)"};
  if (!(finite(o.dt_out) && o.dt_out > 0.0 && o.dt_out <= o.duration))
    return Violation{"dt_out", o.dt_out, "must satisfy 0 < dt_out <= duration (s)"};
  if (!(finite(o.abs_tol) && o.abs_tol > 0.0)) return Violation{"abs_tol", o.abs_tol, "must be > 0"};
  if (!(finite(o.rel_tol) && o.rel_tol >= 0.0)) return Violation{"rel_tol", o.rel_tol, "must be >= 0"};
  return std::nullopt;
}

namespace detail {

/// Thrown by the right-hand side when the state leaves the model's domain; simulate() first takes
/// it as a rejected step (a trial stage may overshoot), and reports it only when the accepted
/// trajectory itself reaches the boundary.
struct domain_exit {
  errc code;
  std::string what;
};

inline auto fmt_g(double x) -> std::string {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace detail

/// The model, the vehicle and the command of a quarter vehicle (Launch, Braking): throws
/// terra::error(bad_input) naming the first field that breaks its rule.
template <class Command>
void check_quarter_vehicle(const Model<double>& model, const VehicleParams& vehicle, const Command& command) {
  if (const auto v = check_model(model)) raise(errc::bad_input, describe(*v));
  if (const auto v = check_vehicle(vehicle)) raise(errc::bad_input, describe(*v));
  if (const auto v = command.check()) raise(errc::bad_input, describe(*v));
}

/// The quarter vehicle with its torque command, as an Odeint system.
template <TorqueCommand Command>
class Launch {
 public:
  /// Validates the model, the vehicle and the command (terra::error, bad_input, naming the field).
  Launch(const Model<double>& model, const VehicleParams& vehicle, const Command& command)
      : model_(model), vehicle_(vehicle), command_(command) {
    check_quarter_vehicle(model, vehicle, command);
    radius_ = model.wheel.equivalent_radius() + model.effects.tread_radius;
    load_ = vehicle.vertical_load();
    if (const auto v = check_operating_point(model, load_, 0.0)) raise(errc::bad_input, describe(*v));
  }

  [[nodiscard]] auto radius() const noexcept -> double { return radius_; }
  [[nodiscard]] auto load() const noexcept -> double { return load_; }
  [[nodiscard]] auto vehicle() const noexcept -> const VehicleParams& { return vehicle_; }
  [[nodiscard]] auto command() const noexcept -> const Command& { return command_; }

  /// v = v0, omega = v0 / r (i = 0), x = 0, z = 0.
  [[nodiscard]] auto initial_state() const noexcept -> State { return {vehicle_.v0, vehicle_.v0 / radius_, 0.0, 0.0}; }

  /// i = 1 − v / (omega r).
  [[nodiscard]] auto slip(const State& s) const noexcept -> double { return 1.0 - s[v_index] / (s[omega_index] * radius_); }

  /// The right-hand side (Odeint's system concept). Throws detail::domain_exit.
  void operator()(const State& s, State& dsdt, double t) const {
    const Sample q = evaluate_or_exit(s, t);
    dsdt[v_index] = q.drawbar_pull / vehicle_.mass;
    dsdt[omega_index] = (q.motor_torque - q.soil_torque) / vehicle_.inertia;
    dsdt[x_index] = s[v_index];
    dsdt[z_index] = command_.integral_rate(t, q.slip, s[z_index]);
  }

  /// Everything at a state: slip, the soil's DP, torque and sinkage, the motor torque.
  /// Throws terra::error (bad_input for a slip out of the domain, wheel_buried, no_convergence).
  [[nodiscard]] auto evaluate(const State& s, double t) const -> Sample {
    try {
      return evaluate_or_exit(s, t);
    } catch (const detail::domain_exit& e) {
      raise(e.code, e.what);
    }
  }

  /// One fixed RK4 step of dt from t (odeint's runge_kutta4): no allocation, for real-time use.
  /// Throws terra::error when a stage leaves the domain or a solve fails.
  void step(State& s, double t, double dt) const {
    try {
      rk4_.do_step(std::cref(*this), s, t, dt);
    } catch (const detail::domain_exit& e) {
      raise(e.code, e.what);
    }
  }

 private:
  [[nodiscard]] auto evaluate_or_exit(const State& s, double t) const -> Sample {
    Sample q;
    q.t = t;
    q.v = s[v_index];
    q.omega = s[omega_index];
    q.x = s[x_index];
    if (!(q.omega > 0.0) || !(q.v > 0.0)) {
      throw detail::domain_exit{errc::bad_input, "at t = " + detail::fmt_g(t) + " s the " +
                                       (q.omega > 0.0 ? "vehicle" : "wheel") + " stopped (v = " + detail::fmt_g(q.v) +
                                       " m/s, omega = " + detail::fmt_g(q.omega) + " rad/s, load_N = " +
                                       detail::fmt_g(load_) + "): the slip leaves the model's domain"};
    }
    q.slip = slip(s);
    if (!(q.slip > min_slip && q.slip < max_slip)) {
      throw detail::domain_exit{errc::bad_input, "at t = " + detail::fmt_g(t) + " s the slip " + detail::fmt_g(q.slip) +
                                       " (load_N = " + detail::fmt_g(load_) + ") leaves the domain " +
                                       detail::fmt_g(min_slip) + " < slip < " + detail::fmt_g(max_slip)};
    }
    if (const auto v = check_operating_point(model_, load_, q.slip)) {
      throw detail::domain_exit{errc::bad_input, "at t = " + detail::fmt_g(t) + " s (slip " + detail::fmt_g(q.slip) +
                                       ", load_N = " + detail::fmt_g(load_) + "): " + describe(*v)};
    }
    const bekker::Solution<double> sol = bekker::solve_status(bekker::at_slip(model_, q.slip), load_, warm_);
    if (sol.status != bekker::SolveStatus::ok) {
      const bool buried = sol.status == bekker::SolveStatus::wheel_buried;
      throw detail::domain_exit{
          buried ? errc::wheel_buried : errc::no_convergence, "at t = " + detail::fmt_g(t) + " s (slip " + detail::fmt_g(q.slip) + ", load_N = " + detail::fmt_g(load_) +
                 "): " + bekker::failure_reason(sol)};
    }
    q.drawbar_pull = sol.state.drawbar_pull;
    q.soil_torque = sol.state.torque;
    q.sinkage = sol.state.sinkage;
    q.motor_torque = command_.torque(t, q.slip, s[z_index]);
    if (vehicle_.motor_power > 0.0) q.motor_torque = std::min(q.motor_torque, vehicle_.motor_power / q.omega);
    return q;
  }

  Model<double> model_;
  VehicleParams vehicle_;
  Command command_;
  double radius_ = 0.0;
  double load_ = 0.0;
  mutable bekker::WarmStart warm_{};  ///< the last roots: the next solve's guess
  mutable boost::numeric::odeint::runge_kutta4<State> rk4_{};
};

/// Integrate a launch from its initial state over o.duration with Dormand–Prince 5(4), adaptive
/// with dense output, and sample it every o.dt_out (t = 0, dt_out, 2 dt_out, ..., duration).
/// Throws terra::error when the slip leaves the domain or a solve fails: the message names the
/// time, the slip and the load. A trial stage outside the domain only shrinks the step; the error is
/// raised when the step that would cross the boundary has shrunk below 1e-9 s.
template <TorqueCommand Command>
auto simulate(const Launch<Command>& sys, const IntegrationOptions& o = {}) -> std::vector<Sample> {
  namespace odeint = boost::numeric::odeint;
  if (const auto v = check_integration(o)) raise(errc::bad_input, describe(*v));
  const auto n_out = static_cast<std::size_t>(std::floor(o.duration / o.dt_out + 1e-9));
  std::vector<Sample> out;
  out.reserve(n_out + 1);

  // max_dt = dt_out: no step jumps over a feature of the torque command (the ramp's corner).
  auto stepper = odeint::make_dense_output(o.abs_tol, o.rel_tol, o.dt_out, odeint::runge_kutta_dopri5<State>());
  constexpr double min_dt = 1e-9;
  stepper.initialize(sys.initial_state(), 0.0, std::min(1e-5, o.dt_out));
  out.push_back(sys.evaluate(sys.initial_state(), 0.0));
  std::size_t k = 1;
  State s{};
  while (k <= n_out) {
    try {
      stepper.do_step(std::cref(sys));
    } catch (const detail::domain_exit& e) {
      const double dt = stepper.current_time_step() * 0.25;
      if (dt < min_dt) {
        // The accepted trajectory reaches the boundary: report it at the state the step starts from
        // (evaluate() names the time and slip) or, when that is still inside, the exit itself.
        (void)sys.evaluate(stepper.current_state(), stepper.current_time());
        raise(e.code, e.what);
      }
      stepper.initialize(stepper.current_state(), stepper.current_time(), dt);
      continue;
    }
    while (k <= n_out && static_cast<double>(k) * o.dt_out <= stepper.current_time()) {
      const double tk = static_cast<double>(k) * o.dt_out;
      stepper.calc_state(tk, s);
      out.push_back(sys.evaluate(s, tk));
      ++k;
    }
  }
  return out;
}

}  // namespace terra::dynamics
