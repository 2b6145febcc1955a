// The model's pieces (MODEL.md §2–7) against hand calculations.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "support.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/bekker/stress.hpp"
#include "terra/bekker/tread.hpp"
#include "terra/bekker/wheel.hpp"
#include "terra/validate.hpp"

using namespace terra;

TEST_CASE("pressure laws", "[model]") {
  Soil<double> s;
  s.n = 1.1;
  s.k_c = 990.0;
  s.k_phi = 1528.43e3;
  const double b = 0.205;
  const double kp = bekker::pressure_coefficient(s, s.n, b);
  CHECK(kp == Approx(990.0 / 0.205 + 1528.43e3));
  CHECK(bekker::pressure(0.05, kp, s.n) == Approx(kp * std::pow(0.05, 1.1)));
  CHECK(bekker::pressure(0.0, kp, s.n) == 0.0);
  CHECK(bekker::pressure(-1e-3, kp, s.n) == 0.0);
  Soil<double> r;
  r.pressure_law = PressureLaw::reece;
  r.n = 1.703;
  r.k_c_prime = 0.0;
  r.k_phi_prime = 122.73;
  r.cohesion = 0.0;
  r.density = 1490.5;
  const double kr = bekker::pressure_coefficient(r, r.n, 0.1);
  const double z = 0.02;
  CHECK(bekker::pressure(z, kr, r.n) == Approx(1490.5 * standard_gravity * 0.1 * 122.73 * std::pow(z / 0.1, 1.703)));
}

TEST_CASE("Janosi shear in its sign form", "[model]") {
  const double c = 1000.0, tp = std::tan(0.5), iK = 1.0 / 0.02;
  CHECK(bekker::janosi_shear(2e4, 0.01, c, tp, iK) == Approx((c + 2e4 * tp) * (1 - std::exp(-0.5))));
  CHECK(bekker::janosi_shear(2e4, -0.01, c, tp, iK) == Approx(-(c + 2e4 * tp) * (1 - std::exp(-0.5))));
  CHECK(bekker::janosi_shear(2e4, 0.0, c, tp, iK) == 0.0);
  CHECK(bekker::janosi_shear(2e4, 10.0, c, tp, iK) == Approx(c + 2e4 * tp));
}

TEST_CASE("contact angles, sinkage and the effects act as MODEL.md §1 and §7 say", "[model]") {
  Model<double> m = test::default_model();
  m.contact = {0.43, 0.32, 0.1};
  const double i = 0.25, th = 0.4;
  const WheelState<double> base = bekker::state_at(bekker::at_slip(m, i), th, 1000.0);
  CHECK(base.theta_m == Approx((0.43 + 0.32 * i) * th));
  CHECK(base.theta2 == Approx(-0.1 * th));
  CHECK(base.sinkage == Approx(m.wheel.radius * (1 - std::cos(th))));
  CHECK(base.drawbar_pull == Approx(base.thrust - base.resistance));
  CHECK(base.efficiency == Approx(base.drawbar_pull * (1 - i) * m.wheel.radius / base.torque));

  Model<double> e = m;
  e.effects.stress_peak_shift = 0.2;
  CHECK(bekker::state_at(bekker::at_slip(e, i), th, 1000.0).theta_m == Approx((0.43 + 0.52 * i) * th));
  e = m;
  e.effects.exit_rebound = 0.15;
  CHECK(bekker::state_at(bekker::at_slip(e, i), th, 1000.0).theta2 == Approx(-0.25 * th));
  e = m;
  e.effects.bulldozing = 2e5;
  const WheelState<double> bd = bekker::state_at(bekker::at_slip(e, i), th, 1000.0);
  CHECK(bd.drawbar_pull == Approx(base.drawbar_pull - 2e5 * m.wheel.width * base.sinkage * base.sinkage));
  CHECK(bd.torque == Approx(base.torque));
  CHECK(bd.load_check == Approx(base.load_check));
  e = m;
  e.effects.tread_radius = 0.01;
  Model<double> bigger = m;
  bigger.wheel.radius += 0.01;
  const WheelState<double> tr = bekker::state_at(bekker::at_slip(e, i), th, 1000.0);
  const WheelState<double> br = bekker::state_at(bekker::at_slip(bigger, i), th, 1000.0);
  CHECK(tr.drawbar_pull == Approx(br.drawbar_pull));
  CHECK(tr.sinkage == Approx(br.sinkage));
  e = m;
  e.effects.slip_sinkage = 0.2;
  Model<double> n_shift = m;
  n_shift.soil.n += 0.2 * i;
  CHECK(bekker::state_at(bekker::at_slip(e, i), th, 1000.0).load_check ==
        Approx(bekker::state_at(bekker::at_slip(n_shift, i), th, 1000.0).load_check));
}

TEST_CASE("the lug thrust adds Rankine's passive pressure on the lug faces to H and r H to T, nothing to W",
          "[model][lug_thrust]") {
  Model<double> m = test::default_model();
  m.soil.cohesion = 600.0;
  m.soil.density = 1600.0;
  m.wheel.lug_height = 0.012;
  m.contact = {0.43, 0.32, 0.1};
  const double th = 0.45;
  for (const double i : {0.3, 0.0, -0.4}) {
    INFO("slip " << i);
    const bekker::SlipPoint<double> p0 = bekker::at_slip(m, i);
    const WheelState<double> base = bekker::state_at(p0, th, 1000.0);
    Model<double> e = m;
    e.effects.lug_thrust = 0.25;
    const WheelState<double> s = bekker::state_at(bekker::at_slip(e, i), th, 1000.0);
    // by hand, MODEL.md §7: H_g = k_g b L sigma_g m(j_e), L = r (theta1 - theta2)
    const double r = m.wheel.equivalent_radius(), b = m.wheel.width, phi = m.soil.friction_angle;
    const double n_phi = std::pow(std::tan(pi / 4 + phi / 2), 2);
    const double theta2 = -0.1 * th, z0 = r * (1 - std::cos(th));
    const double sigma_g = 0.5 * 1600.0 * standard_gravity * n_phi * (z0 + 0.012) + 2 * 600.0 * std::sqrt(n_phi);
    const double j = r * ((th - theta2) - (1 - i) * (std::sin(th) - std::sin(theta2)));
    const double mob = (j >= 0 ? 1.0 : -1.0) * (1 - std::exp(-std::abs(j) / m.soil.shear_modulus));
    const double hg = 0.25 * b * r * (th - theta2) * sigma_g * mob;
    CHECK(s.thrust - base.thrust == Approx(hg).epsilon(1e-12));
    CHECK(s.drawbar_pull - base.drawbar_pull == Approx(hg).epsilon(1e-12));
    CHECK(s.torque - base.torque == Approx(r * hg).epsilon(1e-12));
    CHECK(s.load_check == base.load_check);  // tangential at the rim: W and so theta1 unchanged
    CHECK(s.sinkage == base.sinkage);
    CHECK(s.resistance == base.resistance);
    if (i > 0.0) CHECK(hg > 0.0);   // driving: the lugs push the soil back
    if (i < -0.1) CHECK(hg < 0.0);  // skid: they hold the wheel back
  }
  // off: the state is the slick-rule state bit for bit
  const bekker::SlipPoint<double> off = bekker::at_slip(m, 0.3);
  CHECK(off.lug == 0.0);
  CHECK(off.lug_gamma == 0.0);
  // validation: >= 0, and only on a wheel with lugs
  Model<double> bad = m;
  bad.effects.lug_thrust = -0.1;
  REQUIRE(check_model(bad));
  CHECK(check_model(bad)->field == std::string("effects.lug_thrust"));
  bad.effects.lug_thrust = 0.1;
  bad.wheel.lug_height = 0.0;
  REQUIRE(check_model(bad));
  CHECK(std::string(check_model(bad)->rule).find("without lugs") != std::string::npos);
}

TEST_CASE("the lugs' thrown soil adds k_a b L rho v_s |v_s| to H and r times it to T, nothing to W", "[model][lug_inertia]") {
  Model<double> m = test::default_model();
  m.soil.density = 1500.0;
  m.wheel.lug_height = 0.01;
  m.contact = {0.43, 0.32, 0.1};
  m.speed = 4.0;
  const double th = 0.4, k = 0.02;
  // terra's i, with the slip speed v_s = omega r - v = v i / (1 - i) by hand; the lock: v_s = -v
  for (const double i : {0.8, 0.3, 0.0, -0.5, -std::numeric_limits<double>::infinity()}) {
    INFO("slip " << i);
    const Slip sl = std::isinf(i) ? Slip::from_skid(-1.0) : Slip::from_terra(i);
    const WheelState<double> base = bekker::state_at(bekker::at_slip(m, sl), th, 1000.0);
    Model<double> e = m;
    e.effects.lug_inertia = k;
    const WheelState<double> s = bekker::state_at(bekker::at_slip(e, sl), th, 1000.0);
    const double r = m.wheel.equivalent_radius(), b = m.wheel.width, theta2 = -0.1 * th;
    const double v_s = std::isinf(i) ? -4.0 : 4.0 * i / (1.0 - i);
    const double ha = k * b * r * (th - theta2) * 1500.0 * v_s * std::abs(v_s);
    CHECK(s.thrust - base.thrust == Approx(ha).margin(1e-9));
    CHECK(s.drawbar_pull - base.drawbar_pull == Approx(ha).margin(1e-9));
    CHECK(s.torque - base.torque == Approx(r * ha).margin(1e-9));
    CHECK(s.load_check == base.load_check);
    CHECK(s.sinkage == base.sinkage);
    if (i > 0.0) CHECK(ha > 0.0);
    if (i < 0.0) CHECK(ha < 0.0);
    // without a speed it does nothing
    e.speed = 0.0;
    Model<double> still = m;
    still.speed = 0.0;
    CHECK(bekker::state_at(bekker::at_slip(e, sl), th, 1000.0).drawbar_pull ==
          bekker::state_at(bekker::at_slip(still, sl), th, 1000.0).drawbar_pull);
  }
  // validation: >= 0, only on a wheel with lugs, and no slip 1 at a forward speed (v_s infinite)
  Model<double> bad = m;
  bad.effects.lug_inertia = -0.1;
  REQUIRE(check_model(bad));
  CHECK(check_model(bad)->field == std::string("effects.lug_inertia"));
  bad.effects.lug_inertia = 0.1;
  bad.wheel.lug_height = 0.0;
  REQUIRE(check_model(bad));
  CHECK(std::string(check_model(bad)->rule).find("without lugs") != std::string::npos);
  Model<double> spin = m;
  spin.effects.lug_inertia = 0.1;
  REQUIRE_FALSE(check_model(spin));
  REQUIRE(check_operating_point(spin, 1000.0, 1.0));
  CHECK(check_operating_point(spin, 1000.0, 1.0)->field == std::string("slip"));
  CHECK_FALSE(check_operating_point(spin, 1000.0, 0.99));
  spin.speed = 0.0;  // spinning in place without a forward speed: the effect is off, the point valid
  CHECK_FALSE(check_operating_point(spin, 1000.0, 1.0));
}

TEST_CASE("the rate effect scales k_p, c and tan(phi) by 1 + k_v v / v_ref, and is off at speed 0", "[model][rate]") {
  Model<double> m = test::default_model();
  m.soil.cohesion = 800.0;
  const double i = 0.3, th = 0.4;
  const bekker::SlipPoint<double> p0 = bekker::at_slip(m, i);
  Model<double> e = m;
  e.effects.rate = 0.7;
  // speed 0: the factor is 1, every field and resultant unchanged bit for bit
  const bekker::SlipPoint<double> off = bekker::at_slip(e, i);
  CHECK(off.k_p == p0.k_p);
  CHECK(off.cohesion == p0.cohesion);
  CHECK(off.tan_phi == p0.tan_phi);
  CHECK(bekker::state_at(off, th, 1000.0).drawbar_pull == bekker::state_at(p0, th, 1000.0).drawbar_pull);
  // v = 2 m/s: factor 1 + 0.7 * 2 / 1 = 2.4 on k_p and on the shear strength c + sigma tan(phi)
  e.speed = 2.0;
  const double f = 1.0 + 0.7 * 2.0 / rate_reference_speed;
  const bekker::SlipPoint<double> on = bekker::at_slip(e, i);
  CHECK(on.k_p == Approx(f * p0.k_p).epsilon(1e-14));
  CHECK(on.k_r == Approx(f * p0.k_r).epsilon(1e-14));
  CHECK(on.cohesion == Approx(f * p0.cohesion).epsilon(1e-14));
  CHECK(on.tan_phi == Approx(f * p0.tan_phi).epsilon(1e-14));
  CHECK(on.inv_K == p0.inv_K);
  // at a fixed theta1 the normal stress scales by f, the shear strength's friction part by f^2
  // and its cohesion by f: with c = 0 the load integral's sigma part and R scale by exactly f
  Model<double> nc = m, nce = e;
  nc.soil.cohesion = 0.0;
  nce.soil.cohesion = 0.0;
  const WheelState<double> a = bekker::state_at(bekker::at_slip(nc, i), th, 1000.0);
  const WheelState<double> b = bekker::state_at(bekker::at_slip(nce, i), th, 1000.0);
  CHECK(b.resistance == Approx(f * a.resistance).epsilon(1e-12));
  CHECK(b.sinkage == a.sinkage);
  // a speed without the effect does nothing either
  Model<double> v = m;
  v.speed = 5.0;
  CHECK(bekker::state_at(bekker::at_slip(v, i), th, 1000.0).torque == bekker::state_at(p0, th, 1000.0).torque);
}

TEST_CASE("the equivalent radius of a treaded wheel", "[model][tread]") {
  Wheel<double> w{0.316, 0.205, 0.008, 0.5};
  CHECK(w.equivalent_radius() == Approx(0.320));
  const double phi = 28.0 * pi / 180.0;
  const double k60 = bekker::equivalence_coefficient(0.316, 0.008, 60, phi);
  CHECK(k60 == Approx(0.536).margin(0.001));  // models/README.md table
  CHECK(bekker::equivalence_coefficient(0.316, 0.008, 20, phi) == 0.0);  // clamped
  CHECK(bekker::equivalence_coefficient(0.316, 0.008, 100, phi) == Approx(0.719).margin(0.001));
  // more lugs, more of the lug height counts; the limit of many lugs is k -> 1
  CHECK(bekker::equivalence_coefficient(0.316, 0.008, 40, phi) < k60);
  CHECK(bekker::equivalence_coefficient(0.316, 0.008, 5000, phi) > 0.99);
  CHECK(bekker::equivalence_coefficient(0.316, 0.0, 60, phi) == 0.0);
  // a higher friction angle steepens the failure plane's complement: k rises with phi
  CHECK(bekker::equivalence_coefficient(0.316, 0.008, 60, 35.0 * pi / 180.0) > k60);
}

TEST_CASE("Bekker's closed-form sinkage is the cold start and is close at low slip", "[model]") {
  const Model<double> m = test::default_model();
  const bekker::SlipPoint<double> sp = bekker::at_slip(m, 0.0);
  const double z_cf = bekker::closed_form_sinkage(sp, 1000.0);
  const WheelState<double> s = bekker::solve(m, 1000.0, 0.0);
  CHECK(z_cf > 0.5 * s.sinkage);
  CHECK(z_cf < 2.0 * s.sinkage);
}
