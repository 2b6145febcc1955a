// The DEM contact law (seed §3.1, EDEM Hertz–Mindlin no-slip + constant-torque rolling) against the
// Chung & Ooi (2011, Granular Matter 13:643-656) oracles (models/MODEL.md §11) and closed-form motions.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "terra/dem/collision.hpp"
#include "terra/dem/contact.hpp"
#include "terra/dem/history.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/material.hpp"
#include "terra/dem/engine.hpp"
#include "terra/core/error.hpp"

namespace dem = terra::dem;
using dem::Vec3;

namespace {

constexpr double g0 = 9.81;

auto rel(double got, double want) -> double { return std::abs(got - want) / std::abs(want); }

auto normal_impact(double r, double e, double nu, double rho, double v, bool plane) -> dem::CollisionResult {
  dem::CollisionSetup s;
  s.radius = r;
  s.youngs_modulus = e;
  s.poisson = nu;
  s.density = rho;
  s.speed = v;
  s.plane = plane;
  return dem::collide(s);
}

// Alumina sphere of Chung & Ooi Tests 3 and 4 onto a rigid plane at 3.9 m/s.
auto alumina(double restitution, double friction, double angle_deg, int steps = dem::steps_per_contact)
    -> dem::CollisionResult {
  dem::CollisionSetup s;
  s.radius = 2.5e-3;
  s.youngs_modulus = 380e9;
  s.poisson = 0.23;
  s.density = 4000.0;
  s.speed = 3.9;
  s.plane = true;
  s.restitution = restitution;
  s.friction = friction;
  s.angle_deg = angle_deg;
  s.steps_per_contact = steps;
  return dem::collide(s);
}

// The normal impact in Hertz units (x = δ/δ0, s = t v/δ0) with the seed's damping reduces to
// u'' = −u^{3/2} − √5 |β| u^{1/4} u' for every material and speed. Integrated here by classical
// RK4, independently of the engine, it gives the exact restitution of the seed's model.
auto reference_restitution(double e) -> double {
  const double c = std::sqrt(5.0) * -dem::damping_ratio(e);
  auto acc = [c](double u, double v) {
    const double p = std::max(u, 0.0);
    return -p * std::sqrt(p) - c * std::sqrt(std::sqrt(p)) * v;
  };
  const double h = 2e-4;
  double u = 0.0;
  double v = 1.0;
  for (int k = 0; k < 1000000; ++k) {
    const double a1 = acc(u, v);
    const double a2 = acc(u + 0.5 * h * v, v + 0.5 * h * a1);
    const double a3 = acc(u + 0.5 * h * (v + 0.5 * h * a1), v + 0.5 * h * a2);
    const double a4 = acc(u + h * (v + 0.5 * h * a2), v + h * a3);
    const double un = u + h * (v + h / 6.0 * (a1 + a2 + a3));
    const double vn = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (k > 0 && un <= 0.0) return -(v + (vn - v) * u / (u - un));  // v where u crosses 0
    u = un;
    v = vn;
  }
  return 0.0;
}

// One sphere resting at its static Hertz overlap on the plane z = 0 under gravity.
struct OnPlane {
  dem::Engine sys;
  double height = 0.0;  // centre height R − δ0
};

// The engine's settings for a few spheres: a box periodic in x and y (a rolling sphere wraps), skin R/10.
auto few_spheres(double r, const Vec3& gravity, bool periodic) -> dem::EngineSettings {
  dem::EngineSettings es;
  es.box = {{-20.0 * r, -20.0 * r, -20.0 * r}, {20.0 * r, 20.0 * r, 20.0 * r}, periodic, periodic};
  es.gravity = gravity;
  es.skin = 0.1 * r;
  return es;
}

auto on_plane(double friction, double rolling, const Vec3& v, double omega_y_over_v) -> OnPlane {
  const double r = 5e-3, e = 1e8, nu = 0.3, rho = 2650.0;
  dem::MaterialTable mt;
  const auto ball = mt.add({e, nu, rho});
  const auto wall = mt.add(dem::Material::rigid());
  mt.set_pair(ball, wall, {0.5, friction, rolling});
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double estar = e / (1.0 - nu * nu);
  const double d0 = std::pow(3.0 * m * g0 / (4.0 * estar * std::sqrt(r)), 2.0 / 3.0);
  OnPlane p{dem::Engine(mt, few_spheres(r, {0.0, 0.0, -g0}, true)), r - d0};
  p.sys.add_sphere(1, {0.0, 0.0, p.height}, r, ball, v, {0.0, omega_y_over_v * v.x / p.height, 0.0});
  p.sys.add_plane({}, {0.0, 0.0, 1.0}, wall);
  return p;
}

auto rayleigh_dt() -> double { return dem::rayleigh_fraction * dem::rayleigh_time(5e-3, 2650.0, 1e8, 0.3); }

}  // namespace

TEST_CASE("Chung & Ooi Test 1: elastic normal impact of two spheres (glass, limestone)") {
  // R 10 mm, ±10 m/s. Measured at dt = t_c/50: 0.012-0.034 % from the table (validation/dem/README.md), which gives
  // 4-5 digits; asserted within 0.04 %.
  const dem::CollisionResult glass = normal_impact(0.01, 48e9, 0.20, 2800.0, 20.0, false);
  CHECK(rel(glass.max_overlap, 274.11e-6) < 4e-4);
  CHECK(rel(glass.max_force, 10.697e3) < 4e-4);
  CHECK(rel(glass.contact_time, 40.34e-6) < 4e-4);
  CHECK(glass.restitution == Approx(1.0).margin(1e-4));
  const dem::CollisionResult lime = normal_impact(0.01, 20e9, 0.25, 2500.0, 20.0, false);
  CHECK(rel(lime.max_overlap, 368.30e-6) < 4e-4);
  CHECK(rel(lime.max_force, 7.108e3) < 4e-4);
  CHECK(rel(lime.contact_time, 54.20e-6) < 4e-4);
}

TEST_CASE("Chung & Ooi Test 2: elastic normal impact of a sphere on a rigid plane (Al, Mg alloys)") {
  // R 0.1 m at 0.2 m/s. Measured: 0.012-0.027 % from the table; asserted within 0.04 %.
  const dem::CollisionResult al = normal_impact(0.1, 70e9, 0.33, 2700.0, 0.2, true);
  CHECK(rel(al.max_overlap, 49.31e-6) < 4e-4);
  CHECK(rel(al.max_force, 11.47e3) < 4e-4);
  CHECK(rel(al.contact_time, 725.6e-6) < 4e-4);
  const dem::CollisionResult mg = normal_impact(0.1, 40e9, 0.35, 1800.0, 0.2, true);
  CHECK(rel(mg.max_overlap, 52.12e-6) < 4e-4);
  CHECK(rel(mg.max_force, 7.233e3) < 4e-4);
  CHECK(rel(mg.contact_time, 767.0e-6) < 4e-4);
  // and the engine's own Hertz closed forms agree with the table (measured: to 1.5e-4, the table's
  // rounding), the integrated impact with them to the time step's 2.0e-4, 3.0e-4 and 1.2e-4
  for (const dem::CollisionResult* r : {&al, &mg}) {
    CHECK(rel(r->max_overlap, r->hertz_max_overlap) < 2.5e-4);
    CHECK(rel(r->max_force, r->hertz_max_force) < 3.5e-4);
    CHECK(rel(r->contact_time, r->hertz_contact_time) < 1.5e-4);
  }
  CHECK(rel(al.hertz_max_overlap, 49.31e-6) < 2e-4);
  CHECK(rel(al.hertz_max_force, 11.47e3) < 2e-4);
  CHECK(rel(al.hertz_contact_time, 725.6e-6) < 2e-4);
  CHECK(rel(mg.hertz_max_overlap, 52.12e-6) < 2e-4);
  CHECK(rel(mg.hertz_max_force, 7.233e3) < 2e-4);
  CHECK(rel(mg.hertz_contact_time, 767.0e-6) < 2e-4);
}

TEST_CASE("Chung & Ooi Test 3: restitution out against in (alumina on a plane, 3.9 m/s)") {
  // The seed's β(e) with the 2√(5/6)√(S_n m*) dashpot, S_n ∝ δ^{1/2}, is the Tsuji-scaled
  // Hertzian dashpot whose restitution is exactly e (Antypov & Elliott 2011, EPL 94:50004): in
  // Hertz units the damping is √5|β|, and the independent RK4 reference below returns e to 1e-5.
  // What remains is the time-integration error of velocity Verlet (first order here: the
  // δ^{1/4} damping is not smooth at first contact), measured at dt = t_c/50:
  //   e_in   0.2     0.3     0.4     0.5     0.6     0.7     0.8     0.9     1.0
  //   e_out  0.1970  0.2980  0.3989  0.4997  0.6027  0.7024  0.8004  0.9006  1.0000
  // largest relative miss 1.5 % (e = 0.2), falling to 0.09 % at dt = t_c/1000. Tolerances: 2 % at
  // t_c/50 (the production rule; the curve's worst point plus a third), 0.15 % at t_c/1000
  // (convergence to the exact map), 1e-5 for the reference.
  for (int k = 2; k <= 10; ++k) {
    const double e = 0.1 * k;
    INFO("e_in = " << e);
    CHECK(reference_restitution(e) == Approx(e).epsilon(1e-5));
    const double out = alumina(e, 0.0, 0.0).restitution;
    CHECK(rel(out, e) < 0.02);
    const double fine = alumina(e, 0.0, 0.0, 1000).restitution;
    CHECK(rel(fine, e) < 1.5e-3);
  }
  // Velocity independence (the reduced equation has no speed in it).
  dem::CollisionSetup s;
  s.radius = 2.5e-3;
  s.youngs_modulus = 380e9;
  s.poisson = 0.23;
  s.density = 4000.0;
  s.plane = true;
  s.restitution = 0.5;
  s.speed = 0.39;
  const double slow = dem::collide(s).restitution;
  s.speed = 39.0;
  CHECK(dem::collide(s).restitution == Approx(slow).epsilon(1e-9));
}

TEST_CASE("Chung & Ooi Test 4: oblique impact in gross sliding (alumina, e 0.98, mu 0.092)") {
  // Theory: e_t = 1 − μ(1+e)/tan θ, ω' = 5μ(1+e)V_n/(2R). Measured against the table: e_t
  // 0.0016 % and 0.0025 %, ω' 0.18 % and 0.08 % (45°, 80°), e 0.98007; asserted with a third more.
  const dem::CollisionResult a45 = alumina(0.98, 0.092, 45.0);
  CHECK(rel(a45.tangential_restitution, 0.8178) < 5e-5);
  CHECK(rel(a45.spin_out, 502.3) < 2.5e-3);
  const dem::CollisionResult a80 = alumina(0.98, 0.092, 80.0);
  CHECK(rel(a80.tangential_restitution, 0.9679) < 5e-5);
  CHECK(rel(a80.spin_out, 123.4) < 1.1e-3);
  CHECK(a45.restitution == Approx(0.98).epsilon(1e-4));
}

TEST_CASE("Chung & Ooi Test 7: spinning spheres in a normal impact (R 0.1 m, +-0.2 m/s, mu 0.4, e 0.5)") {
  // Both spheres spin alike at ω0 = 6 rad/s (above the critical 4.2 rad/s): the contact slides
  // throughout, V't = μ(1+e)V = 0.12 m/s and ω' = ω0 − 5 V't/(2R) = 3 rad/s. Measured: 0.1225 and
  // 2.939. The 2 % excess is physical for this law: the Tsuji dashpot pulls (F_n < 0) at the end
  // of a strongly damped contact, where the Coulomb cap is zero, so the tangential impulse is μ
  // times the compressive impulse, which exceeds the net normal impulse m*(1+e)V. Tolerance 3 %.
  dem::CollisionSetup s;
  s.radius = 0.1;
  s.youngs_modulus = 70e9;
  s.poisson = 0.33;
  s.density = 2700.0;
  s.speed = 0.4;
  s.restitution = 0.5;
  s.friction = 0.4;
  s.spin = 6.0;
  const dem::CollisionResult r = dem::collide(s);
  CHECK(rel(r.tangential_velocity_out, 0.12) < 0.03);
  CHECK(rel(r.spin_out, 3.0) < 0.03);
  CHECK(r.restitution == Approx(0.5).epsilon(0.01));
}

TEST_CASE("A sphere rolling on a plane under rolling friction decelerates at (5/7) mu_r g") {
  const double mur = 0.1;
  OnPlane p = on_plane(0.5, mur, {1.0, 0.0, 0.0}, 1.0);  // rolling without slip at 1 m/s
  const double dt = rayleigh_dt();
  // least-squares slope of v_x(t) over 0.05 s .. 0.5 s (after the tangential spring has loaded)
  double st = 0, sv = 0, stt = 0, stv = 0, n = 0;
  while (p.sys.time() < 0.5) {
    p.sys.step(dt);
    const double t = p.sys.time();
    if (t < 0.05) continue;
    const double v = p.sys.particles().velocity[0].x;
    st += t;
    sv += v;
    stt += t * t;
    stv += t * v;
    n += 1;
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  CHECK(rel(-slope, 5.0 / 7.0 * mur * g0) < 2e-4);  // measured 0.013 %
  CHECK(std::abs(p.sys.particles().position[0].z - p.height) < 1e-9);  // still resting on the plane
}

TEST_CASE("A sphere launched sliding on a plane rolls from t = 2 u0/(7 mu g) at 5 u0/7") {
  const double mu = 0.5;
  const double u0 = 1.0;
  OnPlane p = on_plane(mu, 0.0, {u0, 0.0, 0.0}, 0.0);
  const double dt = rayleigh_dt();
  const double t_roll = 2.0 * u0 / (7.0 * mu * g0);
  double t_stick = -1.0;
  while (p.sys.time() < 2.5 * t_roll) {
    p.sys.step(dt);
    const dem::ParticleStore& s = p.sys.particles();
    const double slip = s.velocity[0].x - s.angular_velocity[0].y * p.height;
    if (t_stick < 0.0 && slip < 1e-3 * u0) t_stick = p.sys.time();
  }
  CHECK(rel(t_stick, t_roll) < 3e-4);  // measured 0.022 % (the step is 0.03 % of t_roll)
  CHECK(rel(p.sys.particles().velocity[0].x, 5.0 / 7.0 * u0) < 2e-4);  // measured 0.013 %
  CHECK(rel(p.sys.particles().angular_velocity[0].y * p.height, 5.0 / 7.0 * u0) < 2e-4);
}

TEST_CASE("Material mixing, damping ratio and time scales") {
  CHECK(dem::damping_ratio(1.0) == 0.0);
  CHECK(dem::damping_ratio(0.0) == -1.0);
  CHECK(dem::damping_ratio(0.5) == Approx(std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + 9.8696044)));
  dem::MaterialTable mt;
  const auto glass = mt.add({48e9, 0.2, 2800.0});
  const auto wall = mt.add(dem::Material::rigid());
  mt.set_pair(glass, wall, {0.6, 0.5, 0.05});
  CHECK(mt.pair(glass, glass).youngs_eff == Approx(48e9 / (2.0 * (1.0 - 0.04))));
  CHECK(mt.pair(glass, wall).youngs_eff == Approx(48e9 / (1.0 - 0.04)));
  CHECK(mt.pair(wall, glass).friction == 0.5);
  CHECK(mt.pair(glass, glass).friction == 0.0);  // never set: elastic, frictionless
  CHECK(mt.pair(glass, glass).shear_eff == Approx(48e9 / (4.0 * (2.0 - 0.2) * 1.2)));
  CHECK_THROWS_AS(mt.add({-1.0, 0.2, 2800.0}), terra::error);
  CHECK_THROWS_AS(mt.set_pair(glass, glass, {0.0, 0.1, 0.0}), terra::error);
  // Rayleigh time πR√(ρ/G)/(0.1631ν + 0.8766): 39.8 µs for R 2 mm, E 0.2 GPa, ν 0.3, ρ 2650
  CHECK(dem::rayleigh_time(2e-3, 2650.0, 0.2e9, 0.3) == Approx(39.8e-6).epsilon(2e-3));
}

TEST_CASE("Contact history: keyed by pair, merged pass by pass, cleared on separation") {
  dem::ContactHistoryMap h;
  h.begin_pass();
  h.touch({0, 3}).tangential_overlap = {1.0, 0.0, 0.0};
  h.touch({0, 1}).tangential_overlap = {2.0, 0.0, 0.0};  // out of order: sorted at end_pass
  h.end_pass();
  REQUIRE(h.size() == 2);
  REQUIRE(h.find({0, 1}) != nullptr);
  CHECK(h.find({0, 1})->tangential_overlap.x == 2.0);
  h.begin_pass();
  CHECK(h.touch({0, 3}).tangential_overlap.x == 1.0);  // carried
  CHECK(h.touch({2, 5}).tangential_overlap.x == 0.0);  // new contact starts from zero
  h.end_pass();
  CHECK(h.find({0, 1}) == nullptr);  // not touched: separated
  CHECK(h.size() == 2);
}

TEST_CASE("Tangential history is rotated into the new tangent plane with its length kept") {
  dem::ContactGeometry g;
  g.normal = {0.0, std::sin(0.1), std::cos(0.1)};
  g.overlap = 1e-6;
  g.radius_eff = 1e-3;
  g.mass_eff = 1e-3;
  dem::PairCoefficients p;
  p.youngs_eff = 1e9;
  p.shear_eff = 4e8;
  p.friction = 1e6;  // never caps
  dem::ContactHistory h{{0.0, 1e-7, 0.0}};
  const Vec3 f = dem::MindlinTangential{}(g, p, 1.0, dem::NoDamping{}, h, 1e-6);
  CHECK(std::abs(dot(h.tangential_overlap, g.normal)) < 1e-20);
  CHECK(norm(h.tangential_overlap) == Approx(1e-7));
  CHECK(dot(f, h.tangential_overlap) < 0.0);
}

TEST_CASE("Rolling torque of seed Eq. 26: each body's own spin direction, lever arm R_k, and the cdt variant uses the relative spin") {
  dem::ContactGeometry g;
  g.normal = {0.0, 0.0, 1.0};
  g.arm_i = 2e-3;
  g.arm_j = 3e-3;
  g.spin_i = {0.0, 4.0, 0.0};
  g.spin_j = {0.0, 0.0, -2.0};
  dem::PairCoefficients p;
  p.rolling_friction = 0.25;
  const double fn = 8.0;
  const dem::RollingTorque t = dem::ConstantTorqueRolling{}(g, p, fn);
  CHECK(t.i.y == Approx(-0.25 * fn));  // −μr F_sn ω̂_i
  CHECK(t.i.x == 0.0);
  CHECK(t.j.z == Approx(0.25 * fn));   // −μr F_sn ω̂_j, ω̂_j = −z
  CHECK(t.j.y == 0.0);
  g.radius_eff = 1.2e-3;  // R* of R 2 and 3 mm
  const dem::RollingTorque r = dem::CdtRolling{.torsion = true}(g, p, fn);  // ω_rel = (0, 4, 2)
  CHECK(g.arm_i * r.i.y == Approx(-0.25 * fn * g.radius_eff * 4.0 / std::sqrt(20.0)));
  CHECK(g.arm_i * r.i.z == Approx(-0.25 * fn * g.radius_eff * 2.0 / std::sqrt(20.0)));
  CHECK(norm(g.arm_i * r.i + g.arm_j * r.j) < 1e-18);  // equal and opposite torques
  const dem::RollingTorque q = dem::CdtRolling{}(g, p, fn);  // torsion off: the normal (z) part removed
  CHECK(g.arm_i * q.i.y == Approx(-0.25 * fn * g.radius_eff * 4.0 / std::sqrt(20.0)));
  CHECK(q.i.z == 0.0);
  g.spin_j = {};
  CHECK(norm(dem::ConstantTorqueRolling{}(g, p, fn).j) == 0.0);  // a body at rest gets none
  // composed: torque_k = arm_k (τ_k − n × F_τ); with no tangential force, arm_k τ_k
  using RollOnly = dem::Contact<dem::HertzNormal, dem::NoTangential, dem::NoDamping, dem::ConstantTorqueRolling>;
  g.overlap = 1e-6;
  g.radius_eff = 1e-3;
  g.mass_eff = 1e-3;
  g.spin_j = {0.0, 0.0, -2.0};
  p.youngs_eff = 1e9;
  dem::ContactHistory h;
  const dem::ContactForce c = RollOnly{}(g, p, h, 1e-6);
  CHECK(c.torque_i.y == Approx(-g.arm_i * 0.25 * c.normal_elastic));
  CHECK(c.torque_j.z == Approx(g.arm_j * 0.25 * c.normal_elastic));
}

TEST_CASE("The rolling law chosen per run (--rolling-law) is each law bit for bit, and its names parse (bad ones refused)") {
  dem::ContactGeometry g;
  g.normal = {0.6, 0.0, 0.8};
  g.arm_i = 2e-3;
  g.arm_j = 3e-3;
  g.radius_eff = 1.2e-3;
  g.spin_i = {1.0, 4.0, -0.5};
  g.spin_j = {0.3, -2.0, 2.0};
  dem::PairCoefficients p;
  p.rolling_friction = 0.283;
  const double fn = 3.7;
  auto same = [](const dem::RollingTorque& a, const dem::RollingTorque& b) {
    return a.i.x == b.i.x && a.i.y == b.i.y && a.i.z == b.i.z && a.j.x == b.j.x && a.j.y == b.j.y && a.j.z == b.j.z;
  };
  CHECK(same(dem::chosen_contact({}).rolling(g, p, fn), dem::ConstantTorqueRolling{}(g, p, fn)));
  CHECK(same(dem::chosen_contact({.rolling = dem::RollingLaw::cdt}).rolling(g, p, fn), dem::CdtRolling{}(g, p, fn)));
  CHECK(same(dem::chosen_contact({.rolling = dem::RollingLaw::cdt, .torsion = true}).rolling(g, p, fn),
             dem::CdtRolling{.torsion = true}(g, p, fn)));
  CHECK_FALSE(same(dem::CdtRolling{}(g, p, fn), dem::CdtRolling{.torsion = true}(g, p, fn)));  // the flag is read
  CHECK(dem::parse_rolling_law("eq26", "f") == dem::RollingLaw::eq26);
  CHECK(dem::parse_rolling_law("cdt", "f") == dem::RollingLaw::cdt);
  CHECK_THROWS_WITH(dem::parse_rolling_law("CDT", "--rolling-law"), Catch::Contains("'--rolling-law'") && Catch::Contains("eq26"));
  CHECK(dem::parse_tangential_cap("liggghts", "f") == dem::TangentialCap::liggghts);
  CHECK_THROWS_WITH(dem::parse_tangential_cap("spring", "--tangential-cap"), Catch::Contains("'--tangential-cap'"));
  CHECK_THROWS_WITH(dem::check_contact({.torsion = true}), Catch::Contains("rolling_torsion"));
  CHECK_NOTHROW(dem::check_contact({.rolling = dem::RollingLaw::cdt, .torsion = true}));
  // the defaults' store keys are those of the runs stored before the law could be chosen
  CHECK(dem::contact_key({}).empty());
  CHECK(dem::contact_key({.rolling = dem::RollingLaw::cdt}) == "; rolling cdt");
  CHECK(dem::contact_key({.rolling = dem::RollingLaw::cdt, .torsion = true, .tangential = dem::TangentialCap::liggghts}) ==
        "; rolling cdt torsion; tangential liggghts");
  // terra.meta round trip; a deck from before the keys ran cdt, torsion on, LIGGGHTS' cap
  const dem::ContactChoice c{dem::RollingLaw::cdt, false, dem::TangentialCap::liggghts};
  const dem::ContactChoice back = dem::read_contact_meta(dem::contact_meta(c), "terra.meta");
  CHECK((back.rolling == c.rolling && back.torsion == c.torsion && back.tangential == c.tangential));
  const dem::ContactChoice old = dem::read_contact_meta({}, "terra.meta");
  CHECK((old.rolling == dem::RollingLaw::cdt && old.torsion && old.tangential == dem::TangentialCap::liggghts));
  CHECK_THROWS_WITH(dem::read_contact_meta({{"tangential_cap", "x"}}, "d/terra.meta"),
                    Catch::Contains("tangential_cap") && Catch::Contains("d/terra.meta"));
}

TEST_CASE("LIGGGHTS' tangential cap: the spring alone against mu_s |F_n|, no damping while sliding, the spring projected") {
  dem::ContactGeometry g;
  g.normal = {0.0, 0.0, 1.0};
  g.overlap = 1e-6;
  g.radius_eff = 1e-3;
  g.mass_eff = 1e-3;
  g.velocity = {0.02, 0.0, 0.0};
  dem::PairCoefficients p;
  p.shear_eff = 4e8;
  p.beta = -0.2;
  const double kt = 8.0 * p.shear_eff * std::sqrt(g.radius_eff * g.overlap);
  const double gt = dem::ViscousDamping{}(p.beta, kt, g.mass_eff);
  const double dt = 1e-6;
  // sticking: spring + damping, δ_τ advanced and projected (its normal part dropped, length not kept)
  p.friction = 1e6;
  dem::ContactHistory h{{1e-7, 0.0, 1e-8}};
  const Vec3 f = dem::LiggghtsTangential{}(g, p, 1.0, dem::ViscousDamping{}, h, dt);
  CHECK(h.tangential_overlap.x == Approx(1e-7 + 0.02 * dt));
  CHECK(h.tangential_overlap.z == 0.0);
  CHECK(f.x == Approx(-kt * (1e-7 + 0.02 * dt) - gt * 0.02));
  // sliding: |F| = mu_s |F_n| along -δ_τ (no damping), also under net tension; δ_τ truncated to it
  p.friction = 0.3;
  for (const double fn : {0.05, -0.05}) {
    dem::ContactHistory s{{1e-6, 1e-6, 0.0}};
    const Vec3 fs = dem::LiggghtsTangential{}(g, p, fn, dem::ViscousDamping{}, s, dt);
    CHECK(norm(fs) == Approx(0.3 * 0.05));
    CHECK(norm(fs + kt * s.tangential_overlap) < 1e-15);
    const Vec3 xi{1e-6 + 0.02 * dt, 1e-6, 0.0};
    CHECK(norm(cross(fs, xi)) < 1e-12 * norm(fs) * norm(xi));  // along the spring, not the damping
  }
  // the default cap (total): spring + damping capped at mu_s max(F_n, 0): none under tension
  dem::ContactHistory t{{1e-6, 1e-6, 0.0}};
  CHECK(norm(dem::MindlinTangential{}(g, p, -0.05, dem::ViscousDamping{}, t, dt)) == 0.0);
}

TEST_CASE("Momentum: an oblique, spinning, frictional two-sphere collision conserves P and L") {
  // The seed's rolling law (each body's own spin) does not conserve L, as EDEM's does not; the
  // relative-spin law (LIGGGHTS cdt, with its torsion) does, and checks the rest of the law and the torques.
  using Law = dem::HertzMindlinCdt;
  dem::MaterialTable mt;
  const auto a = mt.add({48e9, 0.2, 2800.0});
  mt.set_pair(a, a, {0.5, 0.4, 0.1});
  dem::BasicEngine<Law> sys(mt, few_spheres(0.01, {}, false), Law{.rolling = {.torsion = true}});
  sys.add_sphere(1, {0.0, 0.0, 0.01}, 0.01, a, {1.0, 0.3, -2.0}, {5.0, 20.0, -3.0});
  sys.add_sphere(2, {0.002, 0.0, -0.01}, 0.01, a, {-1.0, 0.0, 2.0}, {0.0, -20.0, 1.0});
  auto totals = [&sys]() {
    const dem::ParticleStore& s = sys.particles();
    Vec3 p{}, l{};
    for (std::size_t i = 0; i < s.size(); ++i) {
      p += s.mass[i] * s.velocity[i];
      l += s.mass[i] * cross(s.position[i], s.velocity[i]) + (1.0 / s.inv_inertia[i]) * s.angular_velocity[i];
    }
    return std::pair{p, l};
  };
  const auto [p0, l0] = totals();
  bool touched = false;
  for (int k = 0; k < 4000; ++k) {
    sys.step(2e-8);
    touched = touched || sys.stats().sphere_contacts > 0;
  }
  CHECK(touched);
  const auto [p1, l1] = totals();
  CHECK(norm(p1 - p0) < 1e-12 * (1.0 + norm(p0)));
  CHECK(norm(l1 - l0) < 1e-12 * (1.0 + norm(l0)));
}

TEST_CASE("Laws compose at compile time: a frictionless, undamped Hertz law") {
  using Elastic = dem::HertzElastic;
  dem::MaterialTable mt;
  const auto a = mt.add({48e9, 0.2, 2800.0});
  mt.set_pair(a, a, {0.2, 0.5, 0.1});  // ignored by this law
  dem::BasicEngine<Elastic> sys(mt, few_spheres(0.01, {}, false));
  sys.add_sphere(1, {0.0, 0.0, 0.01}, 0.01, a, {0.0, 0.0, -10.0});
  sys.add_sphere(2, {0.0, 0.0, -0.01}, 0.01, a, {0.0, 0.0, 10.0});
  const double dt = dem::hertz_contact_time(sys.particles().mass[0] / 2.0, 0.005, 48e9 / (2.0 * 0.96), 20.0) / 200.0;
  for (int k = 0; k < 400; ++k) sys.step(dt);
  CHECK(sys.stats().sphere_contacts == 0);
  CHECK(sys.particles().velocity[sys.index_of(1)].z == Approx(10.0).epsilon(1e-6));
}

// Two spheres with fixed centres and a fixed overlap, μs = 0, no gravity: the rolling laws alone
// turn them, and each stops (or not) where the constant torque says. Integrated through the
// composed law as the engine calls it (torque_i, torque_j), explicit Euler at T/20000.
namespace {
template <class Law>
struct SpinPair {
  double r = 2e-3, overlap = 1e-5, mu_r = 0.3;
  double inertia = 0.4 * (2650.0 * 4.0 / 3.0 * 3.141592653589793 * 8e-9) * 4e-6;  // 2/5 m r², r = 2 mm
  bool wall = false;  // j a plane: R* = R_i, arm_j = 0, ω_j = 0
  Law law{};

  struct Run {
    double stop_i = -1.0, stop_j = -1.0;  // the first time ω·axis crosses 0 (-1: never)
    Vec3 spin_i, spin_j;                  // at the end
    double force = 0.0, arm = 0.0, radius_eff = 0.0;
  };
  auto run(Vec3 wi, Vec3 wj, double duration, double dt) const -> Run {
    dem::ContactGeometry g;
    g.normal = {1.0, 0.0, 0.0};
    g.overlap = overlap;
    g.radius_eff = wall ? r : r / 2.0;
    g.mass_eff = 1e-4;
    g.arm_i = r - (wall ? overlap : overlap / 2.0);
    g.arm_j = wall ? 0.0 : r - overlap / 2.0;
    dem::PairCoefficients p;
    p.youngs_eff = 1e8;
    p.shear_eff = 4e7;
    p.friction = 0.0;
    p.rolling_friction = mu_r;
    dem::ContactHistory h;
    const Vec3 ai = wi, aj = wj;  // the initial axes
    Run out;
    out.arm = g.arm_i;
    out.radius_eff = g.radius_eff;
    for (double t = 0.0; t < duration; t += dt) {
      g.spin_i = wi;
      g.spin_j = wall ? Vec3{} : wj;
      const dem::ContactForce c = law(g, p, h, dt);
      out.force = c.normal_elastic;
      const Vec3 wi1 = wi + (dt / inertia) * c.torque_i;
      const Vec3 wj1 = wall ? wj : wj + (dt / inertia) * c.torque_j;
      if (out.stop_i < 0.0 && dot(wi, ai) > 0.0 && dot(wi1, ai) <= 0.0) out.stop_i = t + dt;
      if (out.stop_j < 0.0 && dot(wj, aj) > 0.0 && dot(wj1, aj) <= 0.0) out.stop_j = t + dt;
      wi = wi1;
      wj = wj1;
    }
    out.spin_i = wi;
    out.spin_j = wj;
    return out;
  }
};
using Eq26 = dem::Contact<dem::HertzNormal, dem::MindlinTangential, dem::ViscousDamping, dem::ConstantTorqueRolling>;
using Cdt = dem::Contact<dem::HertzNormal, dem::MindlinTangential, dem::ViscousDamping, dem::CdtRolling>;
}  // namespace

TEST_CASE("Rolling laws, analytic stops: the same spin, opposite spins, a torsional spin, a sphere on a plane") {
  const double w0 = 50.0;  // rad/s
  const Vec3 y{0.0, w0, 0.0}, x{w0, 0.0, 0.0};
  SpinPair<Eq26> eq26;
  SpinPair<Cdt> cdt;
  SpinPair<Cdt> cdt_torsion;
  cdt_torsion.law.rolling.torsion = true;
  // Eq. 26's stop, I ω0 / (μr F a), from the contact's own force and arm
  const auto probe = eq26.run(y, y, 1e-12, 1e-12);
  const double t26 = eq26.inertia * w0 / (eq26.mu_r * probe.force * probe.arm);
  const double dt = t26 / 20000.0;
  REQUIRE(probe.force > 0.0);

  SECTION("the same spin: Eq. 26 stops each at I w0/(mu_r F a); cdt never brakes them") {
    const auto a = eq26.run(y, y, 1.5 * t26, dt);
    CHECK(a.stop_i == Approx(t26).epsilon(0.01));
    CHECK(a.stop_j == Approx(t26).epsilon(0.01));
    const auto b = cdt.run(y, y, 3.0 * t26, dt);
    CHECK(b.stop_i < 0.0);
    CHECK(b.spin_i == y);
    CHECK(b.spin_j == y);
  }
  SECTION("opposite spins: cdt's stop is a/R* times Eq. 26's, both at once") {
    const auto a = eq26.run(y, -y, 1.5 * t26, dt);
    CHECK(a.stop_i == Approx(t26).epsilon(0.01));
    CHECK(a.stop_j == Approx(t26).epsilon(0.01));
    const auto b = cdt.run(y, -y, 3.0 * t26, dt);
    const double expected = t26 * probe.arm / probe.radius_eff;  // ≈ 2 t26 between equal spheres
    CHECK(expected == Approx(2.0 * t26).epsilon(0.01));
    CHECK(b.stop_i == Approx(expected).epsilon(0.01));
    CHECK(b.stop_j == Approx(expected).epsilon(0.01));
  }
  SECTION("a torsional spin: Eq. 26 brakes the one turning; cdt with torsion shares it, both ending at w0/2") {
    const auto a = eq26.run(x, Vec3{}, 1.5 * t26, dt);
    CHECK(a.stop_i == Approx(t26).epsilon(0.01));
    CHECK(norm(a.spin_j) == 0.0);
    const double t_share = eq26.inertia * (w0 / 2.0) / (eq26.mu_r * probe.force * probe.radius_eff);
    const auto b = cdt_torsion.run(x, Vec3{}, 2.0 * t_share, t_share / 20000.0);
    CHECK(b.spin_i.x == Approx(w0 / 2.0).epsilon(0.01));
    CHECK(b.spin_j.x == Approx(w0 / 2.0).epsilon(0.01));
    CHECK(b.spin_i.x + b.spin_j.x == Approx(w0).epsilon(1e-12));  // angular momentum kept
    const auto c = cdt.run(x, Vec3{}, 2.0 * t_share, t_share / 20000.0);  // LIGGGHTS' default: no torsion torque
    CHECK(c.spin_i == x);
    CHECK(norm(c.spin_j) == 0.0);
  }
  SECTION("a sphere spinning on a plane: Eq. 26 with the arm a, cdt with R* = R") {
    eq26.wall = cdt.wall = true;
    const auto pa = eq26.run(y, Vec3{}, 1e-12, 1e-12);
    const double ta = eq26.inertia * w0 / (eq26.mu_r * pa.force * pa.arm);
    const auto a = eq26.run(y, Vec3{}, 1.5 * ta, ta / 20000.0);
    CHECK(a.stop_i == Approx(ta).epsilon(0.01));
    const double tc = cdt.inertia * w0 / (cdt.mu_r * pa.force * cdt.r);
    const auto b = cdt.run(y, Vec3{}, 1.5 * tc, tc / 20000.0);
    CHECK(b.stop_i == Approx(tc).epsilon(0.01));
  }
}
