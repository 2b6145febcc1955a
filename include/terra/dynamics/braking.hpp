// Wheel dynamics on Boost.Odeint, braking: a quarter vehicle on one braked wheel stopping on soft
// soil from a speed v0 (MODEL.md §1's skid convention throughout).
//
//   m dv/dt     = DP(s, W)                      (negative when braking: the soil's braking force)
//   I domega/dt = −T_brake(t, s, v, z) − T_soil(s, W)   while the wheel turns (omega > 0)
//   dx/dt       = v
//   dz/dt       = the brake command's integral state (the ABS controller's; 0 otherwise)
//   s = (omega r − v) / max(v, omega r),  r = wheel.equivalent_radius() + effects.tread_radius
//
// The soil is quasi-static (one theta1 solve per right-hand side, warm-started). A braked wheel's
// soil torque T_soil is negative: the soil drives the wheel forward and the brake holds it back.
//
// The locked wheel is a state of its own (the brake's static friction): when omega reaches 0 within
// a step the step is cut there (omega = 0 exactly, the lock's time by linear interpolation of
// omega) and the wheel stays locked, s = −1, while the brake torque can hold the soil's torque
// there (T_brake >= −T_soil(−1)); it turns again once it cannot. Nothing is clamped: omega = 0 is
// where the brake's sliding friction becomes static.
//
// The stop. A locked wheel decelerates at the constant DP(−1, W) / m (the quasi-static model does
// not depend on v), so the step in which v reaches 0 is cut at the exact stop: distance x + v² / (2a).
// A wheel still turning at v < stop_speed (5 cm/s) stops by the deceleration of that moment (at
// 5 cm/s and 1 m/s² the last 1.25 mm), since the slip's time constant vanishes as v → 0.
//
// Integration: fixed steps of odeint's runge_kutta4 (Braking::step, allocation-free, for a vehicle
// code at 1 kHz; simulate() loops it and samples every step). The stopping distance converges with
// the step as tests/unit/test_braking.cpp measures.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "terra/bekker/equilibrium.hpp"
#include "terra/bekker/sweep.hpp"
#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"
#include "terra/dynamics/launch.hpp"
#include "terra/validate.hpp"

namespace terra::dynamics {

// --- brake commands ----------------------------------------------------------------------------

/// A brake command: the brake torque (>= 0, against the wheel's spin) from time, the slip s in the
/// skid convention, the forward speed v and the integral state z, and dz/dt. Small function
/// objects, no hierarchy; brake_torque() must lie in [0, T_max].
template <class C>
concept BrakeCommand = requires(const C& c, double t, double s, double v, double z) {
  { c.brake_torque(t, s, v, z) } -> std::convertible_to<double>;
  { c.integral_rate(t, s, v, z) } -> std::convertible_to<double>;
  { c.check() } -> std::same_as<std::optional<Violation>>;
};

/// Full brake torque from t = 0 (to the lock where it exceeds the soil's torque there).
struct BrakeStep {
  double t_max = 3000.0;  ///< N m
  [[nodiscard]] auto brake_torque(double, double, double, double) const noexcept -> double { return t_max; }
  [[nodiscard]] auto integral_rate(double, double, double, double) const noexcept -> double { return 0.0; }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(terra::detail::finite(t_max) && t_max > 0.0)) return Violation{"brake_torque", t_max, "must be > 0 (N m)"};
    return std::nullopt;
  }
};

/// A linear rise from 0 at t = 0 to T_max at t = ramp_time, then T_max.
struct BrakeRamp {
  double t_max = 3000.0;   ///< N m
  double ramp_time = 1.0;  ///< s
  [[nodiscard]] auto brake_torque(double t, double, double, double) const noexcept -> double {
    return t >= ramp_time ? t_max : t_max * std::max(t, 0.0) / ramp_time;
  }
  [[nodiscard]] auto integral_rate(double, double, double, double) const noexcept -> double { return 0.0; }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(terra::detail::finite(t_max) && t_max > 0.0)) return Violation{"brake_torque", t_max, "must be > 0 (N m)"};
    if (!(terra::detail::finite(ramp_time) && ramp_time > 0.0)) return Violation{"ramp", ramp_time, "must be > 0 (s)"};
    return std::nullopt;
  }
};

/// An ABS-like slip controller: PI control of the skid-convention slip towards target_skid,
/// T_b = kp e + ki z with e = s − target (the wheel braked too little: e > 0, more torque), limited
/// to [0, T_max], with anti-windup by conditional integration. Below cutoff_speed it stops
/// regulating and brakes fully (the wheel locks, as an ABS lets it at walking pace).
struct AbsController {
  double target_skid = -0.15;   ///< (–), in (−1, 0)
  double t_max = 3000.0;        ///< N m
  double kp = 20000.0;          ///< N m per unit slip
  double ki = 200000.0;         ///< N m per unit slip and second
  double cutoff_speed = 2.0;    ///< m/s

  [[nodiscard]] auto unlimited(double s, double z) const noexcept -> double { return kp * (s - target_skid) + ki * z; }
  [[nodiscard]] auto brake_torque(double, double s, double v, double z) const noexcept -> double {
    if (v < cutoff_speed) return t_max;
    return std::clamp(unlimited(s, z), 0.0, t_max);
  }
  [[nodiscard]] auto integral_rate(double, double s, double v, double z) const noexcept -> double {
    if (v < cutoff_speed) return 0.0;
    const double e = s - target_skid;
    const double u = unlimited(s, z);
    if ((u >= t_max && e > 0.0) || (u <= 0.0 && e < 0.0)) return 0.0;
    return e;
  }
  [[nodiscard]] auto check() const noexcept -> std::optional<Violation> {
    if (!(terra::detail::finite(target_skid) && target_skid > -1.0 && target_skid < 0.0))
      return Violation{"target_skid", target_skid, "must satisfy -1 < target_skid < 0 (skid convention)"};
    if (!(terra::detail::finite(t_max) && t_max > 0.0)) return Violation{"brake_torque", t_max, "must be > 0 (N m)"};
    if (!(terra::detail::finite(kp) && kp >= 0.0)) return Violation{"kp", kp, "must be >= 0 (N m)"};
    if (!(terra::detail::finite(ki) && ki >= 0.0)) return Violation{"ki", ki, "must be >= 0 (N m/s)"};
    if (!(kp > 0.0 || ki > 0.0)) return Violation{"kp", kp, "must be > 0 when ki = 0"};
    if (!(terra::detail::finite(cutoff_speed) && cutoff_speed >= 0.0))
      return Violation{"cutoff_speed", cutoff_speed, "must be >= 0 (m/s)"};
    return std::nullopt;
  }
};

static_assert(BrakeCommand<BrakeStep> && BrakeCommand<BrakeRamp> && BrakeCommand<AbsController>);

/// The braked wheel's state: the odeint state (v, omega, x, z) and whether it is locked.
struct BrakeState {
  State s{};            ///< v, omega, x, z (launch.hpp's indices)
  double t = 0.0;       ///< s
  bool locked = false;  ///< omega = 0 held by the brake's static friction
  bool stopped = false; ///< v reached 0 (or a turning wheel fell below stop_speed): the run is over
};

/// One output sample.
struct BrakeSample {
  double t = 0.0;             ///< s
  double v = 0.0;             ///< forward speed, m/s
  double omega = 0.0;         ///< wheel spin, rad/s
  double x = 0.0;             ///< distance, m
  double skid = 0.0;          ///< slip, skid convention (−1: locked)
  double drawbar_pull = 0.0;  ///< DP, N (negative: braking)
  double soil_torque = 0.0;   ///< T_soil, N m (negative: the soil drives the wheel forward)
  double brake_torque = 0.0;  ///< applied (locked: the static torque holding the soil's, <= T_brake), N m
  double sinkage = 0.0;       ///< z0, m
  bool locked = false;
};

/// A run's figures.
struct BrakeSummary {
  double stopping_distance = 0.0;  ///< m
  double stopping_time = 0.0;      ///< s
  double peak_deceleration = 0.0;  ///< m/s², the largest −dv/dt
  double peak_sinkage = 0.0;       ///< m
  double final_sinkage = 0.0;      ///< at the stop, m
  double lock_time = -1.0;         ///< when the wheel first locked, s (−1: never)
  bool stopped = false;            ///< the vehicle stopped within the time allowed
};

/// The fixed step of simulate() and its limits.
struct BrakingOptions {
  double dt = 1e-3;            ///< RK4 step, s
  double max_time = 60.0;      ///< s: a run that has not stopped by then ends unstopped
  double stop_speed = 0.05;    ///< m/s: a wheel still turning below it stops by its deceleration then
  std::size_t sample_every = 1;  ///< keep every n-th step's sample
};

inline auto check_braking(const BrakingOptions& o) noexcept -> std::optional<Violation> {
  using terra::detail::finite;
  if (!(finite(o.dt) && o.dt > 0.0 && o.dt <= 0.1)) return Violation{"dt", o.dt, "must satisfy 0 < dt <= 0.1 (s)"};
  if (!(finite(o.max_time) && o.max_time > o.dt)) return Violation{"max_time", o.max_time, "must be > dt (s)"};
  if (!(finite(o.stop_speed) && o.stop_speed >= 0.0)) return Violation{"stop_speed", o.stop_speed, "must be >= 0 (m/s)"};
  if (o.sample_every < 1) return Violation{"sample_every", 0.0, "must be >= 1"};
  return std::nullopt;
}

/// The quarter vehicle braking on one wheel, as an Odeint system.
template <BrakeCommand Command>
class Braking {
 public:
  /// Validates the model, the vehicle and the command (terra::error, bad_input, naming the field).
  Braking(const Model<double>& model, const VehicleParams& vehicle, const Command& command)
      : model_(model), vehicle_(vehicle), command_(command) {
    check_quarter_vehicle(model, vehicle, command);
    radius_ = model.wheel.equivalent_radius() + model.effects.tread_radius;
    load_ = vehicle.vertical_load();
    for (const double s : {-1.0, 0.0})
      if (const auto v = check_operating_point(model, load_, Slip::from_skid(s))) raise(errc::bad_input, describe(*v));
  }

  [[nodiscard]] auto radius() const noexcept -> double { return radius_; }
  [[nodiscard]] auto load() const noexcept -> double { return load_; }

  /// v = v0, omega = v0 / r (s = 0), x = 0, z = 0, turning.
  [[nodiscard]] auto initial_state() const noexcept -> BrakeState {
    BrakeState b;
    b.s = {vehicle_.v0, vehicle_.v0 / radius_, 0.0, 0.0};
    return b;
  }

  /// The skid-convention slip of a state (−1 where omega <= 0).
  [[nodiscard]] auto skid(const State& s) const noexcept -> double {
    const double w = std::max(s[omega_index], 0.0) * radius_;
    const double v = s[v_index];
    return (w - v) / std::max(v, w);
  }

  /// Everything at a state: slip, the soil's DP, torque and sinkage, the brake torque.
  [[nodiscard]] auto evaluate(const State& s, double t, bool locked) const -> BrakeSample {
    BrakeSample q;
    q.t = t;
    q.v = s[v_index];
    q.omega = locked ? 0.0 : s[omega_index];
    q.x = s[x_index];
    q.locked = locked;
    q.skid = locked ? -1.0 : skid(s);
    const WheelState<double>& w = soil(q.skid, t);
    q.drawbar_pull = w.drawbar_pull;
    q.soil_torque = w.torque;
    q.sinkage = w.sinkage;
    const double demand = command_.brake_torque(t, q.skid, q.v, s[z_index]);
    q.brake_torque = locked ? std::min(demand, -q.soil_torque) : demand;
    return q;
  }

  /// The right-hand side (Odeint's system concept) of the turning wheel, or of the locked one
  /// (omega held at 0) while `locked_` is set.
  void operator()(const State& s, State& dsdt, double t) const {
    const bool locked = locked_ || !(s[omega_index] > 0.0);
    const double sk = locked ? -1.0 : skid(s);
    const WheelState<double>& w = soil(sk, t);
    dsdt[v_index] = w.drawbar_pull / vehicle_.mass;
    dsdt[omega_index] = locked_ ? 0.0 : (-command_.brake_torque(t, sk, s[v_index], s[z_index]) - w.torque) / vehicle_.inertia;
    dsdt[x_index] = s[v_index];
    dsdt[z_index] = command_.integral_rate(t, sk, s[v_index], s[z_index]);
  }

  /// One fixed step of dt (odeint's runge_kutta4 on each smooth piece): the lock and the stop
  /// inside the step are found and the step cut there. No allocation. Throws terra::error when a
  /// solve fails (the wheel buried), naming the time and the slip.
  void step(BrakeState& b, double dt, double stop_speed = 0.05) const {
    if (b.stopped) return;
    double left = dt;
    for (int piece = 0; piece < 3 && left > 0.0; ++piece) {
      if (b.locked && !holds(b)) b.locked = false;  // the brake can no longer hold the soil's torque
      locked_ = b.locked;
      State next = b.s;
      rk4_.do_step(std::cref(*this), next, b.t, left);
      if (b.locked) next[omega_index] = 0.0;
      // the stop: v reaches 0 (locked: at the exact time of the constant deceleration)
      if (!(next[v_index] > 0.0)) {
        const double a = (next[v_index] - b.s[v_index]) / left;  // < 0
        const double v0 = b.s[v_index];
        const double tau = a < 0.0 ? v0 / -a : left;
        b.s[x_index] += v0 * tau + 0.5 * a * tau * tau;
        b.s[v_index] = 0.0;
        b.t += tau;
        b.stopped = true;
        return;
      }
      // the lock: omega reaches 0 within the step; cut it there by linear interpolation of omega
      if (!b.locked && !(next[omega_index] > 0.0)) {
        const double w0 = b.s[omega_index];
        const double frac = w0 > 0.0 ? std::clamp(w0 / (w0 - next[omega_index]), 0.0, 1.0) : 0.0;
        const double cut = frac * left;
        State at = b.s;
        if (cut > 0.0) rk4_.do_step(std::cref(*this), at, b.t, cut);
        at[omega_index] = 0.0;
        b.s = at;
        b.t += cut;
        left -= cut;
        b.locked = true;
        continue;
      }
      b.s = next;
      b.t += left;
      left = 0.0;
      if (!b.locked && b.s[v_index] < stop_speed) {
        // a wheel still turning at walking pace's end: the rest by the deceleration now
        const double a = evaluate(b.s, b.t, false).drawbar_pull / vehicle_.mass;
        if (a < 0.0) {
          const double v0 = b.s[v_index];
          b.s[x_index] += v0 * v0 / (-2.0 * a);
          b.t += v0 / -a;
        }
        b.s[v_index] = 0.0;
        b.stopped = true;
      }
    }
  }

 private:
  // The brake holds the locked wheel: its torque at least the soil's there (the soil's torque on a
  // locked wheel is negative: it would spin the wheel forward).
  [[nodiscard]] auto holds(const BrakeState& b) const -> bool {
    const WheelState<double>& w = soil(-1.0, b.t);
    return command_.brake_torque(b.t, -1.0, b.s[v_index], b.s[z_index]) >= -w.torque;
  }

  // The quasi-static soil at a skid-convention slip; the locked wheel's state is solved once (it
  // does not change: the load is constant and the model has no speed dependence here).
  [[nodiscard]] auto soil(double sk, double t) const -> const WheelState<double>& {
    if (sk == -1.0 && lock_solved_) return lock_state_;
    const Slip slip = Slip::from_skid(sk);
    if (const auto v = check_operating_point(model_, load_, slip))
      raise(errc::bad_input, "at t = " + detail::fmt_g(t) + " s (slip " + detail::fmt_g(sk) + ", load_N = " +
                                 detail::fmt_g(load_) + "): " + describe(*v));
    const bekker::Solution<double> sol = bekker::solve_status(bekker::at_slip(model_, slip), load_, warm_);
    if (sol.status != bekker::SolveStatus::ok) {
      const bool buried = sol.status == bekker::SolveStatus::wheel_buried;
      raise(buried ? errc::wheel_buried : errc::no_convergence,
            "at t = " + detail::fmt_g(t) + " s (slip " + detail::fmt_g(sk) + ", load_N = " + detail::fmt_g(load_) +
                "): " + bekker::failure_reason(sol));
    }
    if (sk == -1.0) {
      lock_state_ = sol.state;
      lock_solved_ = true;
      return lock_state_;
    }
    last_ = sol.state;
    return last_;
  }

  Model<double> model_;
  VehicleParams vehicle_;
  Command command_;
  double radius_ = 0.0;
  double load_ = 0.0;
  mutable bool locked_ = false;
  mutable bool lock_solved_ = false;
  mutable WheelState<double> lock_state_{};
  mutable WheelState<double> last_{};
  mutable bekker::WarmStart warm_{};
  mutable boost::numeric::odeint::runge_kutta4<State> rk4_{};
};

/// Brake from the initial state until the vehicle stops (or o.max_time), a sample every
/// o.sample_every steps and at the stop. Throws terra::error as Braking::step does.
template <BrakeCommand Command>
auto simulate(const Braking<Command>& sys, const BrakingOptions& o = {}) -> std::vector<BrakeSample> {
  if (const auto v = check_braking(o)) raise(errc::bad_input, describe(*v));
  std::vector<BrakeSample> out;
  BrakeState b = sys.initial_state();
  out.push_back(sys.evaluate(b.s, b.t, b.locked));
  const auto steps = static_cast<std::size_t>(std::ceil(o.max_time / o.dt));
  for (std::size_t k = 1; k <= steps && !b.stopped; ++k) {
    sys.step(b, o.dt, o.stop_speed);
    if (b.stopped || k % o.sample_every == 0) {
      BrakeSample q = sys.evaluate(b.s, b.t, b.locked);
      if (b.stopped) q.v = 0.0;
      out.push_back(q);
    }
  }
  return out;
}

/// A run's stopping distance and time, peak deceleration and sinkage.
inline auto summarise(const std::vector<BrakeSample>& run, double mass) -> BrakeSummary {
  BrakeSummary s;
  if (run.empty()) return s;
  for (const BrakeSample& q : run) {
    s.peak_deceleration = std::max(s.peak_deceleration, -q.drawbar_pull / mass);
    s.peak_sinkage = std::max(s.peak_sinkage, q.sinkage);
    if (q.locked && s.lock_time < 0.0) s.lock_time = q.t;
  }
  const BrakeSample& end = run.back();
  s.stopping_distance = end.x;
  s.stopping_time = end.t;
  s.final_sinkage = end.sinkage;
  s.stopped = end.v == 0.0;
  return s;
}

/// The three braking cases of `terra brake` (and Python's terra.brake, the C API's terra_brake).
enum class BrakeCaseKind { step, ramp, abs };
inline constexpr std::array<const char*, 3> brake_case_names{"step", "ramp", "abs"};

/// Every setting of a braking run: the vehicle, the three commands and the integration.
struct BrakeSettings {
  VehicleParams vehicle = [] {
    VehicleParams v;
    v.v0 = 10.0;
    return v;
  }();
  BrakeStep step{};
  BrakeRamp ramp{};
  AbsController abs{};
  BrakingOptions options{};
};

/// One finished case.
struct BrakeRun {
  BrakeCaseKind kind = BrakeCaseKind::step;
  std::vector<BrakeSample> samples;
  BrakeSummary summary;
};

/// Run one case. Throws terra::error (bad input naming the field; a buried wheel).
inline auto run_brake_case(const Model<double>& m, const BrakeSettings& s, BrakeCaseKind kind) -> BrakeRun {
  BrakeRun r;
  r.kind = kind;
  switch (kind) {
    case BrakeCaseKind::step: r.samples = simulate(Braking<BrakeStep>(m, s.vehicle, s.step), s.options); break;
    case BrakeCaseKind::ramp: r.samples = simulate(Braking<BrakeRamp>(m, s.vehicle, s.ramp), s.options); break;
    case BrakeCaseKind::abs: r.samples = simulate(Braking<AbsController>(m, s.vehicle, s.abs), s.options); break;
  }
  r.summary = summarise(r.samples, s.vehicle.mass);
  return r;
}

/// The samples of finished runs as CSV: a first line naming the slip convention, then
/// case,time_s,speed_mps,wheel_speed_radps,skid,drawbar_pull_N,soil_torque_Nm,brake_torque_Nm,sinkage_m,locked.
inline auto brake_csv(const std::vector<BrakeRun>& runs) -> std::string {
  std::string out = std::string(slip_convention_line(SlipConvention::skid)) +
      "\ncase,time_s,speed_mps,wheel_speed_radps,skid,drawbar_pull_N,soil_torque_Nm,brake_torque_Nm,sinkage_m,locked\n";
  char buf[320];
  for (const BrakeRun& r : runs)
    for (const BrakeSample& q : r.samples) {
      std::snprintf(buf, sizeof buf, "%s,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n",
                    brake_case_names[static_cast<std::size_t>(r.kind)], q.t, q.v, q.omega, q.skid, q.drawbar_pull,
                    q.soil_torque, q.brake_torque, q.sinkage, q.locked ? 1 : 0);
      out += buf;
    }
  return out;
}

}  // namespace terra::dynamics
