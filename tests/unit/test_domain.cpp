// Domain-wide properties of the model (issue 8): over random soils (both pressure laws), wheels,
// contact rules, all five effects at once, loads and slips drawn from the whole valid domain of
// terra/validate.hpp — not just the bundled soils — a solve either
//   - returns finite outputs whose W(theta1) meets the load to 1e-9 W, with theta1 in (0, pi/2],
//     W increasing through it, and W(theta) below the load everywhere before theta1 (the first
//     crossing: equilibrium.hpp, skid_scan_points), on a grid independent of the solver's, or
//   - raises the documented error: wheel_buried (no entry angle up to pi/2 carries the load;
//     the finite capacity at pi/2 in the message) — never no_convergence, a NaN or an infinity.
// Inputs outside the domain are refused by validate() with bad_input, and never reach the solve.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "terra/autodiff.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/validate.hpp"

using namespace terra;

namespace {

struct Draw {
  Model<double> model;
  double load = 0.0;
  Slip slip{};
};

auto log_uniform(std::mt19937_64& rng, double lo, double hi) -> double {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

/// A draw over the whole valid domain, edges included on purpose: n up to 3, φ up to 60°,
/// c up to 1, slips within 1e-6 of ±1, loads over eight decades, negative k_c.
auto draw(std::mt19937_64& rng) -> Draw {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](double p) { return u(rng) < p; };
  Draw d;
  Soil<double>& s = d.model.soil;
  Wheel<double>& w = d.model.wheel;
  w.radius = log_uniform(rng, 0.02, 2.0);
  w.width = log_uniform(rng, 0.01, 1.5);
  if (pick(0.3)) {
    w.lug_height = w.radius * (pick(0.1) ? 0.999 : 0.3 * u(rng));
    w.equivalence_coefficient = pick(0.2) ? (pick(0.5) ? 0.0 : 1.0) : u(rng);
  }
  s.pressure_law = pick(0.5) ? PressureLaw::bekker : PressureLaw::reece;
  s.n = pick(0.1) ? 3.0 : (pick(0.1) ? log_uniform(rng, 0.01, 0.1) : 0.05 + 2.95 * u(rng));
  s.cohesion = pick(0.3) ? 0.0 : log_uniform(rng, 1.0, 1e5);
  s.friction_angle = (pick(0.05) ? 0.0 : (pick(0.1) ? 59.999 : 60.0 * u(rng))) * pi / 180.0;
  s.shear_modulus = log_uniform(rng, 1e-4, 0.3);
  s.density = pick(0.2) ? 0.0 : 3000.0 * u(rng);
  if (s.pressure_law == PressureLaw::bekker) {
    s.k_phi = pick(0.1) ? 0.0 : log_uniform(rng, 10.0, 1e8);
    s.k_c = pick(0.4) ? 0.0 : (pick(0.5) ? 1.0 : -0.9) * log_uniform(rng, 1.0, 1e6);
  } else {
    s.density = 100.0 + 2900.0 * u(rng);
    s.k_c_prime = pick(0.3) ? 0.0 : log_uniform(rng, 1.0, 1e4);
    s.k_phi_prime = pick(0.1) ? 0.0 : log_uniform(rng, 1.0, 1e4);
  }
  // the slip: half in the skid convention over [-1, 1] (the locked wheel and spinning in place
  // exactly, and near), half in terra's down to i = -20 (deep skid) and up to 1
  if (pick(0.5)) {
    const double x = pick(0.2) ? -1.0 : (pick(0.05) ? 1.0 : (pick(0.1) ? -1.0 + 1e-6 : (pick(0.05) ? 0.0 : -1.0 + 2.0 * u(rng))));
    d.slip = Slip::from_skid(x);
  } else {
    const double x = pick(0.05) ? 1.0 : (pick(0.1) ? 1.0 - 1e-6 : (pick(0.3) ? -20.0 * u(rng) : -1.0 + 2.0 * u(rng)));
    d.slip = Slip::from_terra(x);
  }
  d.model.contact.braked_shear = pick(0.5) ? BrakedShear::wong : BrakedShear::janosi;
  Contact<double>& c = d.model.contact;
  c.b = pick(0.3) ? 0.0 : -0.5 + 1.5 * u(rng);
  c.a = u(rng);
  c.c = pick(0.4) ? 0.0 : (pick(0.1) ? 1.0 : u(rng));
  Effects<double>& e = d.model.effects;
  if (pick(0.3)) e.slip_sinkage = (u(rng) - 0.5) * 2.0 * s.n;
  if (pick(0.3)) e.stress_peak_shift = u(rng) - 0.5;
  if (pick(0.3)) e.exit_rebound = u(rng) - c.c;
  if (pick(0.3)) e.bulldozing = log_uniform(rng, 1.0, 1e7);
  if (pick(0.3)) e.tread_radius = (u(rng) - 0.3) * 0.2 * w.radius;
  if (pick(0.2)) e.two_sided_sinkage = (u(rng) - 0.3) * s.n;
  if (pick(0.2)) e.skid_sinkage = (u(rng) - 0.3) * s.n;
  if (pick(0.2)) e.skid_bulldozing = log_uniform(rng, 1.0, 1e7);
  if (pick(0.2)) e.rim_friction = u(rng);
  if (pick(0.2)) e.slip_excavation = 3.0 * u(rng);
  // the thrown soil: on lugs, at a forward speed (refused at slip 1 with a speed, and without lugs)
  if (pick(0.2)) e.lug_inertia = 0.5 * u(rng);
  if (pick(0.3)) d.model.speed = 30.0 * u(rng);
  d.load = log_uniform(rng, 1e-2, 1e6);
  return d;
}

auto finite_state(const WheelState<double>& s) -> bool {
  for (double x : {s.theta1, s.theta_m, s.theta2, s.sinkage, s.drawbar_pull, s.torque, s.thrust, s.resistance,
                   s.load_check, s.dp_over_w})
    if (!std::isfinite(x)) return false;
  return !s.has_efficiency || std::isfinite(s.efficiency);
}

}  // namespace

TEST_CASE("over the whole valid domain a solve is finite and meets the load, or says 'wheel buried'", "[domain]") {
  std::mt19937_64 rng(20261215);
  int solved = 0, buried = 0, refused = 0, locked_solved = 0;
  for (int k = 0; k < 40000; ++k) {
    const Draw d = draw(rng);
    const Model<double>& m = d.model;
    if (check_model(m) || check_operating_point(m, d.load, d.slip)) {
      // outside the domain: validate() refuses it with bad_input, naming the field
      ++refused;
      try {
        validate(m, d.load, d.slip);
        FAIL("validate accepted a model check_model/check_operating_point refused");
      } catch (const terra::error& e) {
        CHECK(e.code() == errc::bad_input);
        CHECK(std::string(e.what()).find("field '") != std::string::npos);
      }
      continue;
    }
    const bekker::SlipPoint<double> sp = bekker::at_slip(m, d.slip);
    const bekker::Solution<double> sol = bekker::solve_status(sp, d.load);
    INFO("case " << k << ": law " << (m.soil.pressure_law == PressureLaw::bekker ? "bekker" : "reece") << " n "
                 << m.soil.n << " k_c " << m.soil.k_c << " k_phi " << m.soil.k_phi << " kc' " << m.soil.k_c_prime
                 << " kphi' " << m.soil.k_phi_prime << " c " << m.soil.cohesion << " phi " << m.soil.friction_angle
                 << " K " << m.soil.shear_modulus << " rho " << m.soil.density << " r " << m.wheel.radius << " b "
                 << m.wheel.width << " a " << m.contact.a << " bb " << m.contact.b << " cc " << m.contact.c
                 << " effects " << m.effects.slip_sinkage << "," << m.effects.stress_peak_shift << ","
                 << m.effects.exit_rebound << "," << m.effects.bulldozing << "," << m.effects.tread_radius << ","
                 << m.effects.two_sided_sinkage << "," << m.effects.skid_sinkage << "," << m.effects.skid_bulldozing
                 << "," << m.effects.rim_friction << "," << m.effects.slip_excavation << "," << m.effects.lug_inertia
                 << " speed " << m.speed << " lugs " << m.wheel.lug_height << " braked "
                 << to_string(m.contact.braked_shear) << " load " << d.load << " slip i " << d.slip.i << " s "
                 << d.slip.s);
    REQUIRE(sol.status != bekker::SolveStatus::no_convergence);
    if (sol.status == bekker::SolveStatus::wheel_buried) {
      ++buried;
      REQUIRE(std::isfinite(sol.max_load));
      CHECK(sol.max_load < d.load);
      // no entry angle carries the load (a grid finer than the solver's scan)
      const bekker::LoadBound bound(sp, bekker::theta1_max);
      for (int q = 0; q < 4 * bekker::skid_scan_points; ++q) {
        const double t = bekker::theta1_max * (q + 0.5) / (4 * bekker::skid_scan_points);
        const double wb = bekker::resultants(sp, t).load;
        CHECK(wb < d.load);
        CHECK(wb <= bound.at(t));
      }
      try {
        (void)bekker::solve(m, d.load, d.slip);
        FAIL("no exception for a buried wheel");
      } catch (const terra::error& e) {
        CHECK(e.code() == errc::wheel_buried);
      }
      continue;
    }
    ++solved;
    locked_solved += d.slip.locked() ? 1 : 0;
    const WheelState<double>& s = sol.state;
    REQUIRE(finite_state(s));
    // the same by an independent evaluation (the generic path, not the solver's fast one: the two
    // agree to 1e-12 of |W| + |H|, test_quadrature.cpp, which matters where the shear cancels);
    // the solve meets 1e-9 W but where W is a small difference of large shear terms (a tiny load
    // on a strongly cohesive soil), where the round-off of those terms is the limit
    const bekker::Resultants<double> gen = bekker::resultants(sp, s.theta1);
    CHECK(std::abs(s.load_check - d.load) <= 1e-9 * d.load + 1e-12 * (std::abs(gen.load) + std::abs(gen.thrust)));
    CHECK(std::abs(gen.load - d.load) <= 1e-9 * d.load + 1e-12 * (std::abs(gen.load) + std::abs(gen.thrust)));
    CHECK(s.theta1 > 0.0);
    CHECK(s.theta1 <= bekker::theta1_max);
    CHECK(s.sinkage >= 0.0);
    // the first crossing: W below the load everywhere before theta1, on an independent grid
    // (uniform and geometric towards 0) finer than the solver's scan
    constexpr int grid = 4 * bekker::skid_scan_points;
    const bekker::LoadBound bound(sp, s.theta1);
    double bound_before = 0.0;
    for (int q = 0; q < grid; ++q) {
      // the certificate needs the bound increasing in theta1 (the uniform grid ascends)
      const double b_here = bound.at(s.theta1 * (q + 0.5) / grid);
      CHECK(b_here >= bound_before);
      bound_before = b_here;
      for (const double frac : {(q + 0.5) / grid, std::ldexp(1.0, -q / 4 - 1) * (1.0 - 0.1 * (q % 4))}) {
        const double wb = bekker::resultants(sp, s.theta1 * frac).load;
        REQUIRE(std::isfinite(wb));
        CHECK(wb < d.load * (1.0 + 1e-9));
        // the first-crossing certificate's bound holds wherever it is used
        CHECK(wb <= bound.at(s.theta1 * frac));
      }
    }
    CHECK(sol.dload_dtheta1 >= 0.0);
  }
  // the draw really covers the domain: all three outcomes in quantity, and the locked wheel solved
  CHECK(solved > 10000);
  CHECK(buried > 1000);
  CHECK(refused > 1000);
  CHECK(locked_solved > 150);
}

TEST_CASE("exact derivatives are finite wherever the solve succeeds", "[domain][autodiff]") {
  std::mt19937_64 rng(7);
  int tested = 0;
  while (tested < 3000) {
    const Draw d = draw(rng);
    if (check_model(d.model) || check_operating_point(d.model, d.load, d.slip)) continue;
    const bekker::Solution<double> sol = bekker::solve_status(bekker::at_slip(d.model, d.slip), d.load);
    if (sol.status != bekker::SolveStatus::ok) continue;
    ++tested;
    Model<Gradient<3>> ma = to_gradient<3>(d.model);
    ma.soil.n = seed<3>(d.model.soil.n, 2);
    // the slip's derivative in terra's i where it is finite; at the lock the slip carries none
    const WheelState<Gradient<3>> s = d.slip.locked() ? bekker::solve(ma, seed<3>(d.load, 1), d.slip)
                                                      : bekker::solve(ma, seed<3>(d.load, 1), seed<3>(d.slip.i, 0));
    INFO("case " << tested << " load " << d.load << " slip i " << d.slip.i << " s " << d.slip.s << " theta1 "
                 << sol.state.theta1);
    for (const Gradient<3>* x : {&s.theta1, &s.sinkage, &s.drawbar_pull, &s.torque}) {
      REQUIRE(std::isfinite(x->value()));
      for (int j = 0; j < 3; ++j) REQUIRE(std::isfinite(x->derivatives()[j]));
    }
  }
}
