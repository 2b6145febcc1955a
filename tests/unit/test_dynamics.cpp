// Wheel dynamics (terra/dynamics/launch.hpp): the launch story on dry sand, the equations against
// direct solves, convergence of the adaptive integration, the RK4 fixed-step API, and the errors.
//
// The default vehicle: 400 kg on the 205/55 R16 slick on dry sand (W = 3924 N). On this soil the
// model gives DP < 0 below i = 0.36 and a torque capacity of about 596 N m, so 1000 N m spins the
// wheel (i -> 0.9965) and the controller is tested at i = 0.6, where DP > 0.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support.hpp"
#include "terra/io/model_file.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/dynamics/launch.hpp"

using namespace terra;
using namespace terra::dynamics;

namespace {

auto peak_slip(const std::vector<Sample>& s) -> double {
  double p = -1.0;
  for (const Sample& q : s) p = std::max(p, q.slip);
  return p;
}

/// Mean |slip − target| over the second half of the run.
auto mean_error_last_half(const std::vector<Sample>& s, double target) -> double {
  const double t_half = 0.5 * s.back().t;
  double sum = 0.0;
  int n = 0;
  for (const Sample& q : s) {
    if (q.t < t_half) continue;
    sum += std::abs(q.slip - target);
    ++n;
  }
  return sum / n;
}

auto code_of(const auto& f) -> errc {
  try {
    f();
  } catch (const terra::error& e) {
    return e.code();
  }
  return errc::ok;
}

auto message_of(const auto& f) -> std::string {
  try {
    f();
  } catch (const terra::error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("launch on dry sand: the step spins the wheel up, the ramp peaks lower, the controller holds", "[dynamics]") {
  // LETE sand (a dry sand firm enough for a car; the LLL dry sand leaves a car stuck, see below),
  // a 30 kW motor at the wheel: torque at most P / omega, as an electric motor above base speed.
  const std::string d = test::models_dir();
  const Model<double> m = io::load_model({d + "/soils/lete_sand.toml", d + "/wheels/205_55_R16_slick.toml",
                                          d + "/contact/seed_paper.toml"})
                              .model;
  VehicleParams vp;  // 400 kg, 1.5 kg m², W = m g, v0 = 0.1 m/s
  vp.motor_power = 30e3;
  const double W = vp.vertical_load();
  const IntegrationOptions o;  // 4 s, 1 ms samples, abs 1e-9, rel 1e-7

  const std::vector<Sample> step = simulate(Launch(m, vp, TorqueStep{1000.0}), o);
  const std::vector<Sample> ramp = simulate(Launch(m, vp, TorqueRamp{1000.0, 1.0, creep_torque(m, W)}), o);
  const double target = 0.3;
  const std::vector<Sample> ctrl = simulate(Launch(m, vp, SlipController{target, 1000.0, 2000.0, 20000.0}), o);

  REQUIRE(step.size() == 4001);
  REQUIRE(ramp.size() == 4001);
  REQUIRE(ctrl.size() == 4001);
  CHECK(step.back().t == Approx(4.0));

  // 1000 N m is above the ~667 N m the soil takes: the step spins the wheel at once, while the
  // vehicle still creeps; the ramp spins it later, at a higher speed, up to the motor's power
  // limit. Measured: peak slip step 0.943, ramp 0.842; controller 0.300.
  const double p_step = peak_slip(step);
  const double p_ramp = peak_slip(ramp);
  CHECK(p_step > 0.9);
  CHECK(p_ramp < p_step - 0.05);
  // The step is at slip > 0.9 by 50 ms; the ramp stays below 0.5 for its first 0.4 s
  // (measured: 0.93 at 50 ms; the ramp 0.13 at 0.3 s, 0.31 at 0.5 s).
  CHECK(step[50].slip > 0.9);
  for (std::size_t k = 1; k <= 400; ++k) CHECK(ramp[k].slip < 0.5);

  // Measured: mean |i − 0.3| over the last half 7.4e-10 (validation/README.md §3: 7e-10), the largest 1.4e-8.
  CHECK(mean_error_last_half(ctrl, target) < 2e-9);
  double worst = 0.0;
  for (const Sample& q : ctrl)
    if (q.t >= 2.0) worst = std::max(worst, std::abs(q.slip - target));
  CHECK(worst < 5e-8);
  // The controller never leaves [0, T_max], nor the motor its power.
  for (const Sample& q : ctrl) CHECK((q.motor_torque >= 0.0 && q.motor_torque <= 1000.0));
  for (const Sample& q : step) CHECK(q.motor_torque * q.omega <= 30e3 * (1.0 + 1e-12));

  // DP > 0 from small slips on LETE sand: the step's speed rises monotonically after 10 ms.
  for (std::size_t k = 11; k < step.size(); ++k) CHECK(step[k].v > step[k - 1].v);
}

TEST_CASE("launch on LLL dry sand: a car's wheel is stuck below 36 % slip", "[dynamics]") {
  const Model<double> m = test::default_model();
  const VehicleParams vp;
  const IntegrationOptions o;
  const std::vector<Sample> step = simulate(Launch(m, vp, TorqueStep{1000.0}), o);
  const std::vector<Sample> ctrl = simulate(Launch(m, vp, SlipController{0.6, 1000.0, 2000.0, 20000.0}), o);
  REQUIRE(step.size() == 4001);
  // Measured: DP(0.2) = −91 N (a controller at 0.2 stops the vehicle); at 0.6 DP = +65 N.
  CHECK_THROWS_AS(simulate(Launch(m, vp, SlipController{0.2, 1000.0, 2000.0, 20000.0}), o), terra::error);
  CHECK(mean_error_last_half(ctrl, 0.6) < 0.02);
  CHECK(step.back().v > ctrl.back().v);  // spinning gives more DP here (no slip sinkage in the model)
  CHECK(step.back().x > 0.0);
}

TEST_CASE("launch: m dv/dt and I domega/dt are DP and T_motor − T_soil of a direct solve", "[dynamics]") {
  const Model<double> m = test::default_model();
  const VehicleParams vp;
  const double W = vp.vertical_load();
  const Launch sys(m, vp, TorqueStep{800.0});
  for (double i : {-0.5, -0.1, 0.0, 0.2, 0.36, 0.6, 0.9, 0.99}) {
    const double v = 1.3;
    const State s{v, v / ((1.0 - i) * sys.radius()), 2.0, 0.0};
    CHECK(sys.slip(s) == Approx(i).margin(1e-12));
    State d{};
    sys(s, d, 0.5);
    const WheelState<double> direct = bekker::solve(m, W, i);
    // Both solves meet the load to 5e-10 W from different starts (warm here, cold there): the
    // outputs agree to that order, DP within 1e-9 W (2e-7 N measured where DP crosses zero).
    CHECK(vp.mass * d[v_index] == Approx(direct.drawbar_pull).epsilon(1e-7).margin(1e-9 * W));
    CHECK(vp.inertia * d[omega_index] == Approx(800.0 - direct.torque).epsilon(1e-7));
    CHECK(d[x_index] == v);
    CHECK(d[z_index] == 0.0);
  }

  // Imposed constant slip: once the controller holds i = 0.6, m dv/dt over the last half of the
  // run equals DP(0.6) of a direct solve (measured: 65.315467 N both, to 1e-8 relative).
  const double target = 0.6;
  const std::vector<Sample> ctrl = simulate(Launch(m, vp, SlipController{target, 1000.0, 2000.0, 20000.0}));
  const Sample& a = ctrl[2000];
  const Sample& b = ctrl.back();
  const double accel_force = vp.mass * (b.v - a.v) / (b.t - a.t);
  CHECK(accel_force == Approx(bekker::solve(m, W, target).drawbar_pull).epsilon(1e-4));
  // Position is the integral of speed (trapezoid over the 1 ms samples).
  double x = 0.0;
  for (std::size_t k = 1; k < ctrl.size(); ++k) x += 0.5 * (ctrl[k].v + ctrl[k - 1].v) * (ctrl[k].t - ctrl[k - 1].t);
  CHECK(ctrl.back().x == Approx(x).epsilon(1e-6));
}

TEST_CASE("launch: halving the tolerances and RK4 at 1 ms agree with the adaptive integration", "[dynamics]") {
  const Model<double> m = test::default_model();
  const VehicleParams vp;
  const double W = vp.vertical_load();
  IntegrationOptions tight;
  tight.abs_tol = 0.5e-9;
  tight.rel_tol = 0.5e-7;

  SECTION("step") {
    const Launch sys(m, vp, TorqueStep{1000.0});
    const std::vector<Sample> a = simulate(sys);
    const std::vector<Sample> b = simulate(sys, tight);
    // Measured: |Δv(4 s)| = 1.7e-10 m/s, |Δomega| = 1.2e-8 rad/s.
    CHECK(std::abs(a.back().v - b.back().v) < 1e-6);
    CHECK(std::abs(a.back().omega - b.back().omega) < 1e-4);

    State s = sys.initial_state();
    for (int k = 0; k < 4000; ++k) sys.step(s, 1e-3 * k, 1e-3);
    // Measured: RK4 1 ms against dopri5: |Δv| = 2.4e-5 m/s, |Δomega| = 1.7e-3 rad/s (of 1078),
    // |Δx| = 1e-4 m.
    CHECK(std::abs(s[v_index] - a.back().v) < 1e-4);
    CHECK(std::abs(s[omega_index] - a.back().omega) < 1e-2);
    CHECK(std::abs(s[x_index] - a.back().x) < 5e-4);
  }
  SECTION("ramp") {
    const Launch sys(m, vp, TorqueRamp{1000.0, 1.0, creep_torque(m, W)});
    const std::vector<Sample> a = simulate(sys);
    const std::vector<Sample> b = simulate(sys, tight);
    CHECK(std::abs(a.back().v - b.back().v) < 1e-6);
    State s = sys.initial_state();
    for (int k = 0; k < 4000; ++k) sys.step(s, 1e-3 * k, 1e-3);
    CHECK(std::abs(s[v_index] - a.back().v) < 1e-4);  // measured 4e-10 m/s
  }
  SECTION("controller") {
    const Launch sys(m, vp, SlipController{0.6, 1000.0, 2000.0, 20000.0});
    const std::vector<Sample> a = simulate(sys);
    const std::vector<Sample> b = simulate(sys, tight);
    CHECK(std::abs(a.back().v - b.back().v) < 1e-6);  // measured 2.7e-8 m/s
    State s = sys.initial_state();
    for (int k = 0; k < 4000; ++k) sys.step(s, 1e-3 * k, 1e-3);
    // Measured 5.9e-4 m/s (0.08 % of 0.736 m/s; 1.4e-5 at 0.5 ms): the error is made in the first
    // milliseconds, where the slip's time constant at creep speed is about 1 ms (RK4 at 2 ms is
    // unstable there and leaves the domain) and the PI output saturates.
    CHECK(std::abs(s[v_index] - a.back().v) < 2e-3);
    CHECK(sys.slip(s) == Approx(0.6).margin(1e-4));
  }
}

TEST_CASE("launch: leaving the slip domain stops with an error naming time, slip and load", "[dynamics]") {
  const Model<double> m = test::default_model();
  const VehicleParams vp;
  // A ramp from 0: the soil brakes the creeping wheel (476 N m at i = 0), the vehicle stops.
  const std::string ramp = message_of([&] { (void)simulate(Launch(m, vp, TorqueRamp{1000.0, 1.0})); });
  CHECK_THAT(ramp, Catch::Contains("at t = ") && Catch::Contains("slip") && Catch::Contains("load_N = 3924"));
  // Holding i = 0.2 where DP < 0: the vehicle slows to a standstill (never clamped).
  const std::string low = message_of([&] { (void)simulate(Launch(m, vp, SlipController{0.2, 1000.0, 2000.0, 20000.0})); });
  CHECK_THAT(low, Catch::Contains("at t = ") && Catch::Contains("load_N = 3924"));
  // A load the soil cannot carry: buried at the first solve.
  VehicleParams heavy = vp;
  heavy.load = 1e6;
  CHECK(code_of([&] { (void)simulate(Launch(m, heavy, TorqueStep{1000.0})); }) == errc::wheel_buried);
  // The fixed-step API throws too.
  const Launch sys(m, vp, TorqueStep{1000.0});
  State s{0.1, -1.0, 0.0, 0.0};
  CHECK(code_of([&] { sys.step(s, 0.0, 1e-3); }) == errc::bad_input);
}

TEST_CASE("launch: invalid parameters throw bad_input naming the field", "[dynamics]") {
  const Model<double> m = test::default_model();
  const auto bad = [&](const VehicleParams& vp, const auto& cmd, const char* field) {
    const std::string msg = message_of([&] { (void)Launch(m, vp, cmd); });
    INFO(msg);
    CHECK(code_of([&] { (void)Launch(m, vp, cmd); }) == errc::bad_input);
    CHECK_THAT(msg, Catch::Contains(std::string("field '") + field + "'"));
  };
  const VehicleParams ok;
  VehicleParams vp = ok;
  vp.mass = 0.0;
  bad(vp, TorqueStep{}, "mass");
  vp = ok;
  vp.inertia = -1.0;
  bad(vp, TorqueStep{}, "inertia");
  vp = ok;
  vp.v0 = 0.0;
  bad(vp, TorqueStep{}, "v0");
  vp = ok;
  vp.load = -5.0;
  bad(vp, TorqueStep{}, "load");
  vp = ok;
  vp.mass = std::nan("");
  bad(vp, TorqueStep{}, "mass");
  bad(ok, TorqueStep{0.0}, "torque");
  bad(ok, TorqueRamp{1000.0, 0.0}, "ramp");
  bad(ok, TorqueRamp{1000.0, 1.0, 2000.0}, "ramp_from");
  bad(ok, SlipController{0.0, 1000.0, 1.0, 1.0}, "target_slip");
  bad(ok, SlipController{1.0, 1000.0, 1.0, 1.0}, "target_slip");
  bad(ok, SlipController{0.2, 1000.0, -1.0, 1.0}, "kp");
  bad(ok, SlipController{0.2, 1000.0, 1.0, -1.0}, "ki");
  Model<double> broken = m;
  broken.soil.n = -1.0;
  CHECK_THAT(message_of([&] { (void)Launch(broken, ok, TorqueStep{}); }), Catch::Contains("field 'soil.n'"));

  const Launch sys(m, ok, TorqueStep{});
  IntegrationOptions o;
  o.duration = 0.0;
  CHECK_THAT(message_of([&] { (void)simulate(sys, o); }), Catch::Contains("field 'duration'"));
  o = {};
  o.dt_out = -1.0;
  CHECK_THAT(message_of([&] { (void)simulate(sys, o); }), Catch::Contains("field 'dt_out'"));
}
