// Property tests: the fast path against the GSL reference path (QAGS + Brent) on thousands of
// random operating points across the envelope (issue: all soils in models/, slip -0.9..0.9,
// sinkage 1-40 % of radius). Tolerances: theta1 and sinkage 1e-6 relative, DP 1e-6 (W + |DP|),
// T 1e-6 (W r + |T|).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "support.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/reference.hpp"
#include "terra/validate.hpp"

using namespace terra;

TEST_CASE("fast solve agrees with the reference integrals on 3000 random operating points", "[reference][property]") {
  // The load is the reference W at a chosen theta1, so the exact root is that theta1: the fast
  // solve must find it, and its DP and T must match the reference integrals there.
  std::mt19937_64 rng(7);
  int tested = 0;
  int unloadable = 0;
  double e_theta = 0.0, e_z = 0.0, e_dp = 0.0, e_t = 0.0;
  while (tested < 3000) {
    const test::Case c = test::random_case(rng);
    if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
    const bekker::SlipPoint<double> sp = bekker::at_slip(c.model, c.slip);
    const WheelState<double> ref = reference::state_at(c.model, c.theta1, c.slip, 1.0);
    const double W = ref.load_check;
    if (!(W > 0.0)) {  // skid so strong that the shear lifts the wheel: no load to solve for
      ++unloadable;
      continue;
    }
    ++tested;
    const bekker::Solution<double> sol = bekker::solve_status(sp, W);
    INFO("soil " << c.soil << " r " << c.model.wheel.radius << " b " << c.model.wheel.width << " slip " << c.slip
                 << " theta1 " << c.theta1 << " W " << W);
    REQUIRE(sol.status == bekker::SolveStatus::ok);
    const WheelState<double>& s = sol.state;
    const double r = sp.radius;
    const double dt = std::abs(s.theta1 - c.theta1) / c.theta1;
    const double zr = r * (1.0 - std::cos(c.theta1));
    const double dz = std::abs(s.sinkage - zr) / zr;
    const double ddp = std::abs(s.drawbar_pull - (ref.drawbar_pull)) / (W + std::abs(ref.drawbar_pull));
    const double dtq = std::abs(s.torque - ref.torque) / (W * r + std::abs(ref.torque));
    e_theta = std::max(e_theta, dt);
    e_z = std::max(e_z, dz);
    e_dp = std::max(e_dp, ddp);
    e_t = std::max(e_t, dtq);
    REQUIRE(dt <= 1e-6);
    REQUIRE(dz <= 1e-6);
    REQUIRE(ddp <= 1e-6);
    REQUIRE(dtq <= 1e-6);
    REQUIRE(std::abs(s.load_check - W) <= 1e-9 * W);
  }
  std::printf("fast vs reference, %d points (%d skipped: W <= 0): max theta1 %.2e, sinkage %.2e, DP %.2e, T %.2e\n",
              tested, unloadable, e_theta, e_z, e_dp, e_t);
  CHECK(unloadable < tested / 10);
}

TEST_CASE("fast solve agrees with the reference Brent solve", "[reference][property]") {
  std::mt19937_64 rng(11);
  int tested = 0;
  while (tested < 30) {
    const test::Case c = test::random_case(rng);
    if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
    const double W = bekker::resultants(bekker::at_slip(c.model, c.slip), c.theta1).load;
    if (!(W > 0.0)) continue;
    ++tested;
    const WheelState<double> ref = reference::solve(c.model, W, c.slip);
    const WheelState<double> s = bekker::solve(c.model, W, c.slip);
    INFO("soil " << c.soil << " slip " << c.slip << " W " << W);
    CHECK(std::abs(s.theta1 - ref.theta1) <= 1e-6 * ref.theta1);
    CHECK(std::abs(s.drawbar_pull - ref.drawbar_pull) <= 1e-6 * (W + std::abs(ref.drawbar_pull)));
    CHECK(std::abs(s.torque - ref.torque) <= 1e-6 * (W * c.model.wheel.radius + std::abs(ref.torque)));
  }
}

TEST_CASE("with the rate effect on, the fast path agrees with the reference integrals", "[reference][rate]") {
  // the reference path applies k(v) = k (1 + k_v v / v_ref) in its own pressure and shear (MODEL.md §7)
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0;
  while (tested < 300) {
    test::Case c = test::random_case(rng);
    c.model.effects.rate = 3.0 * u(rng) - 0.2;
    c.model.speed = 3.0 * u(rng);
    if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
    const bekker::SlipPoint<double> sp = bekker::at_slip(c.model, c.slip);
    const WheelState<double> ref = reference::state_at(c.model, c.theta1, c.slip, 1.0);
    const double W = ref.load_check;
    if (!(W > 0.0)) continue;
    ++tested;
    const WheelState<double> fast = bekker::state_at(sp, c.theta1, 1.0);
    INFO("soil " << c.soil << " slip " << c.slip << " theta1 " << c.theta1 << " k_v " << c.model.effects.rate
                 << " v " << c.model.speed);
    REQUIRE(std::abs(fast.load_check - W) <= 1e-6 * W);
    REQUIRE(std::abs(fast.drawbar_pull - ref.drawbar_pull) <= 1e-6 * (W + std::abs(ref.drawbar_pull)));
    REQUIRE(std::abs(fast.torque - ref.torque) <= 1e-6 * (W * sp.radius + std::abs(ref.torque)));
  }
}

TEST_CASE("the reference path reports a buried wheel", "[reference]") {
  const Model<double> m = test::default_model();
  REQUIRE_THROWS_AS(reference::solve(m, 1e7, 0.2), terra::error);
}

TEST_CASE("the reference wheel state follows MODEL.md from its own integrals (the step it shares with the fast path)",
          "[reference]") {
  // reference::state_at turns its own integrals into a wheel state through the fast path's
  // bekker::at_slip and bekker::assemble (reference.hpp). That step is written out here from
  // MODEL.md §1, §4, §5 and §7, on random models with every effect, in skid and driving.
  std::mt19937_64 rng(23);
  int tested = 0;
  int skid = 0;
  int bulldozed = 0;
  while (tested < 300) {
    test::Case c = test::random_case(rng);
    if (tested % 3 == 0) c.model.effects.bulldozing = 4e5;  // R_b on a third of the points at least
    if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
    const Model<double>& m = c.model;
    const double i = c.slip;
    const double t1 = c.theta1;
    const double load = 1000.0;
    const bekker::Resultants<double> q = reference::resultants(m, t1, i);
    const WheelState<double> s = reference::state_at(m, t1, i, load);
    ++tested;
    skid += i < 0.0 ? 1 : 0;
    bulldozed += m.effects.bulldozing > 0.0 ? 1 : 0;
    // §5 and §7: the radius the stresses act at; §1: the angles and the sinkage
    const double r = m.wheel.radius + m.wheel.equivalence_coefficient * m.wheel.lug_height + m.effects.tread_radius;
    const double z0 = r * (1.0 - std::cos(t1));
    const double rb = m.effects.bulldozing * m.wheel.width * z0 * z0;  // §7: R_b = k_b b z0²
    const double dp = q.thrust - q.resistance - rb;                    // §4, §7
    INFO("soil " << c.soil << " slip " << i << " theta1 " << t1 << " k_b " << m.effects.bulldozing);
    const double e = 1e-13;
    CHECK(s.theta1 == t1);
    CHECK(s.slip == i);
    CHECK(s.load == load);
    CHECK(s.theta_m == Approx((m.contact.a + (m.contact.b + m.effects.stress_peak_shift) * i) * t1).epsilon(e));
    CHECK(s.theta2 == Approx(-(m.contact.c + m.effects.exit_rebound) * t1).epsilon(e).margin(1e-300));
    CHECK(s.sinkage == Approx(z0).epsilon(e));
    CHECK(s.load_check == q.load);
    CHECK(s.thrust == q.thrust);
    CHECK(s.torque == q.torque);
    CHECK(s.resistance == Approx(q.resistance + rb).epsilon(e));
    CHECK(s.drawbar_pull == Approx(dp).epsilon(e).margin(e * (std::abs(q.thrust) + std::abs(q.resistance) + rb)));
    CHECK(s.dp_over_w == Approx(dp / load).epsilon(e).margin(e * (std::abs(q.thrust) + std::abs(q.resistance) + rb) / load));
    // §4: η for a driven wheel only
    const bool driven = i >= 0.0 && q.torque > 0.0;
    CHECK(s.has_efficiency == driven);
    const double scale = e * (std::abs(q.thrust) + std::abs(q.resistance) + rb) * (1.0 - i) * r / std::abs(q.torque);
    if (driven) CHECK(s.efficiency == Approx(dp * (1.0 - i) * r / q.torque).epsilon(e).margin(scale));
  }
  CHECK(skid > 50);
  CHECK(bulldozed >= 100);
}
