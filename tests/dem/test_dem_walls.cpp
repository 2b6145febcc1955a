// Engine walls (dem/walls.hpp, dem/engine.hpp): the cylinder's contact geometry (face, rim edge,
// spheres below the rim free), a sphere resting in a tube (force balance and the wall monitor),
// restitution against a static and a moving tube (Galilean invariance), friction with a tube
// moving along its axis (a sphere set rolling at 2u/7), a moving plane, a restart with a moving
// cylinder (its per-(wall, sphere) histories carried bit for bit), and the CSV monitor.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "terra/dem/engine.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/monitor.hpp"
#include "terra/dem/walls.hpp"
#include "terra/core/error.hpp"
#include "wall_support.hpp"

namespace dem = terra::dem;
using dem::Vec3;

namespace {

using namespace wall_support;

}  // namespace

TEST_CASE("walls: cylinder geometry — inner face, outer face, rim edge, free below the rim", "[dem][walls]") {
  dem::CylinderWall c;
  c.point = {0.0, 0.0, 0.0};
  c.axis = {0.0, 0.0, 1.0};
  c.radius = 0.01;
  c.length = 0.05;
  Vec3 n;
  double delta = 0.0;
  double arm = 0.0;
  SECTION("inside, touching the face: normal inward, overlap r - (R - rho)") {
    REQUIRE(dem::sphere_cylinder_contact({0.0085, 0.0, 0.02}, r0, c, n, delta, arm));
    CHECK(n.x == Approx(-1.0));
    CHECK(delta == Approx(r0 - 0.0015));
    CHECK(arm == Approx(0.0015));
  }
  SECTION("inside, clear of the face: no contact") {
    CHECK_FALSE(dem::sphere_cylinder_contact({0.0079, 0.0, 0.02}, r0, c, n, delta, arm));
  }
  SECTION("outside, touching: pushed outward (a thin tube has two faces)") {
    REQUIRE(dem::sphere_cylinder_contact({0.0, 0.0115, 0.02}, r0, c, n, delta, arm));
    CHECK(n.y == Approx(1.0));
    CHECK(delta == Approx(r0 - 0.0015));
  }
  SECTION("below the rim, against the edge: normal from the rim point to the centre") {
    // centre 1 mm inside and 1 mm below the rim: distance √2 mm from the edge, normal (−1, 0, −1)/√2
    REQUIRE(dem::sphere_cylinder_contact({0.009, 0.0, -0.001}, r0, c, n, delta, arm));
    CHECK(n.x == Approx(-std::sqrt(0.5)));
    CHECK(n.z == Approx(-std::sqrt(0.5)));
    CHECK(arm == Approx(std::sqrt(2.0) * 1e-3));
    CHECK(delta == Approx(r0 - std::sqrt(2.0) * 1e-3));
  }
  SECTION("below the rim, farther than r from the edge: free") {
    CHECK_FALSE(dem::sphere_cylinder_contact({0.0095, 0.0, -0.0021}, r0, c, n, delta, arm));
    CHECK_FALSE(dem::sphere_cylinder_contact({0.005, 0.0, -0.0005}, r0, c, n, delta, arm));
  }
  SECTION("a general axis: the same contact rotated") {
    dem::CylinderWall t = c;
    t.axis = {1.0, 0.0, 0.0};  // horizontal tube along x
    REQUIRE(dem::sphere_cylinder_contact({0.02, 0.0, -0.0085}, r0, t, n, delta, arm));
    CHECK(n.z == Approx(1.0));
    CHECK(delta == Approx(r0 - 0.0015));
  }
}

TEST_CASE("walls: a sphere resting in a horizontal tube — Hertz overlap, and the monitor carries its weight",
          "[dem][walls]") {
  const dem::MaterialTable mt = table(0.3, 0.5);
  dem::Engine e = engine(mt, {0.0, 0.0, -g0});
  const double rc = 0.01;
  e.add_sphere(1, {0.0, 0.0, -(rc - r0) + 1e-5}, r0, 0);
  dem::CylinderWall t;
  t.point = {-0.05, 0.0, 0.0};
  t.axis = {2.0, 0.0, 0.0};  // normalised by the engine
  t.radius = rc;
  t.length = 0.1;
  t.material = 1;
  const std::size_t k = e.add_cylinder(t);
  CHECK(e.cylinders()[k].axis.x == Approx(1.0));
  const double dt = dem::rayleigh_step(e.particles(), mt, dem::rayleigh_fraction);
  for (int s = 0; s < 40000; ++s) e.step(dt);
  const double m = mass();
  const dem::WallLoad& w = e.cylinder_load(k);
  REQUIRE(w.contacts == 1);
  CHECK(w.force.z == Approx(-m * g0).epsilon(1e-6));  // the force on the wall is the sphere's weight
  CHECK(std::abs(w.force.x) < 1e-9 * m * g0);
  CHECK(e.particles().force[0].z == Approx(0.0).margin(1e-6 * m * g0));  // force balance on the sphere
  // Hertz against a flat rigid wall (the tube's curvature is neglected): m g = (4/3) E* √R δ^{3/2}
  const double estar = 1.0 / ((1.0 - 0.25 * 0.25) / 2e6 + (1.0 - 0.09) / 7e10);
  const double delta = std::pow(0.75 * m * g0 / (estar * std::sqrt(r0)), 2.0 / 3.0);
  CHECK(e.particles().position[0].z == Approx(-(rc - r0) - delta).epsilon(1e-6));
  // The moment about the rim centre (−0.05, 0, 0) of the downward force m g at x = 0:
  // r × F = (0.05, 0, z) × (0, 0, −m g) = (0, 0.05 m g, 0)
  CHECK(w.torque.y == Approx(0.05 * m * g0).epsilon(1e-5));
}

TEST_CASE("walls: restitution against a static and a moving tube (the same in the wall's frame)", "[dem][walls]") {
  const double e_in = 0.6;
  const double v = 0.5;
  auto bounce = [&](double wall_speed) {
    const dem::MaterialTable mt = table(e_in, 0.0);
    dem::Engine e = engine(mt, {});
    const double rc = 0.01;
    // the sphere 0.1 mm from the wall at +x, moving at v toward it; the wall moves at −wall_speed
    e.add_sphere(1, {rc - r0 - 1e-4, 0.0, 0.02}, r0, 0, {v, 0.0, 0.0});
    dem::CylinderWall t;
    t.radius = rc;
    t.length = 0.05;
    t.material = 1;
    t.velocity = {-wall_speed, 0.0, 0.0};
    e.add_cylinder(t);
    const double tc = dem::hertz_contact_time(mass(), r0, 1.0 / ((1.0 - 0.0625) / 2e6 + 0.91 / 7e10), v + wall_speed);
    const double dt = tc / 200.0;
    // The wall is reached after 1e-4 / (v + u); run until well after the contact.
    const auto steps = static_cast<int>((1e-4 / (v + wall_speed) + 3.0 * tc) / dt);
    for (int s = 0; s < steps; ++s) e.step(dt);
    CHECK(e.stats().cylinder_contacts == 0);
    return (e.particles().velocity[0].x + wall_speed) / -(v + wall_speed);  // relative rebound / approach
  };
  const double e_static = bounce(0.0);
  CHECK(e_static == Approx(e_in).epsilon(0.02));
  const double e_moving = bounce(0.3);
  CHECK(e_moving == Approx(bounce(0.0)).epsilon(0.02));
  CHECK(e_moving == Approx(e_in).epsilon(0.02));
}

TEST_CASE("walls: a tube moving along its axis sets a resting sphere rolling at 2u/7 (friction with a moving wall)",
          "[dem][walls]") {
  // The sphere rests at the bottom of a horizontal tube; the tube starts moving along its axis at
  // u. Friction (Coulomb while slipping, then the tangential spring of the wall history) drives it
  // like a sphere on a belt: it slips for t = 2u/(7 μ g) and then rolls without slipping at
  // v = 2u/7 (m v = J, I ω = R J, v + ω R = u), after which the wall load along the axis is ~0.
  const double mu = 0.5;
  const dem::MaterialTable mt = table(0.3, mu);
  dem::Engine e = engine(mt, {0.0, 0.0, -g0});
  const double rc = 0.01;
  e.add_sphere(1, {0.0, 0.0, -(rc - r0)}, r0, 0);
  dem::CylinderWall t;
  t.point = {-0.05, 0.0, 0.0};
  t.axis = {1.0, 0.0, 0.0};
  t.radius = rc;
  t.length = 0.1;
  t.material = 1;
  const std::size_t k = e.add_cylinder(t);
  const double dt = dem::rayleigh_step(e.particles(), mt, dem::rayleigh_fraction);
  for (int s = 0; s < 10000; ++s) e.step(dt);  // at rest in the tube
  const double u = 0.1;
  e.set_cylinder_velocity(k, {u, 0.0, 0.0});
  const double t0 = e.time();
  const double t_slip = 2.0 * u / (7.0 * mu * g0);
  while (e.time() - t0 < 0.5 * t_slip) e.step(dt);
  CHECK(e.particles().velocity[0].x == Approx(mu * g0 * (e.time() - t0)).epsilon(0.02));  // slipping: a = μ g
  CHECK(e.cylinder_load(k).force.x == Approx(-mu * mass() * g0).epsilon(0.02));  // the wall feels −μ m g
  while (e.time() - t0 < 3.0 * t_slip) e.step(dt);
  CHECK(e.particles().velocity[0].x == Approx(2.0 * u / 7.0).epsilon(0.02));
  CHECK(std::abs(e.particles().angular_velocity[0].y) * r0 == Approx(5.0 * u / 7.0).epsilon(0.02));
  CHECK(std::abs(e.cylinder_load(k).force.x) < 0.02 * mu * mass() * g0);
  CHECK(e.cylinders()[k].point.x == Approx(-0.05 + u * (e.time() - t0)).epsilon(1e-9));
}

TEST_CASE("walls: a plane with prescribed motion lifts a resting sphere, its monitor reads the weight",
          "[dem][walls]") {
  const dem::MaterialTable mt = table(0.3, 0.5);
  dem::Engine e = engine(mt, {0.0, 0.0, -g0});
  e.add_sphere(1, {0.0, 0.0, r0}, r0, 0);
  const std::size_t p = e.add_plane({}, {0.0, 0.0, 1.0}, 1);
  const double dt = dem::rayleigh_step(e.particles(), mt, dem::rayleigh_fraction);
  for (int s = 0; s < 20000; ++s) e.step(dt);
  const double m = mass();
  CHECK(e.plane_load(p).force.z == Approx(-m * g0).epsilon(1e-6));
  CHECK(e.plane_load(p).contacts == 1);
  const double z0 = e.particles().position[0].z;
  e.set_plane_velocity(p, {0.0, 0.0, 0.01});
  const double t0 = e.time();
  for (int s = 0; s < 10000; ++s) e.step(dt);
  CHECK(e.particles().position[0].z - z0 == Approx(0.01 * (e.time() - t0)).epsilon(1e-3));
  CHECK(e.planes()[p].point.z == Approx(0.01 * (e.time() - t0)).epsilon(1e-9));
  REQUIRE_THROWS_AS(e.set_plane_velocity(7, {}), terra::error);
  dem::CylinderWall bad;
  bad.radius = -1.0;
  bad.length = 1.0;
  REQUIRE_THROWS_AS(e.add_cylinder(bad), terra::error);
}

TEST_CASE("walls: a restart with a moving cylinder continues bit for bit", "[dem][walls]") {
  const dem::MaterialTable mt = table(0.5, 0.5, 0.05);
  auto make = [&] {
    dem::Engine e = engine(mt, {0.0, 0.0, -g0});
    std::uint32_t id = 1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 4; ++k)
          e.add_sphere(id++, {(i - 1) * 2.2 * r0, (j - 1) * 2.2 * r0 + 0.1 * r0 * k, r0 * (1.05 + 2.2 * k)}, r0, 0);
    e.add_plane({}, {0.0, 0.0, 1.0}, 1);
    dem::CylinderWall t;
    t.radius = 4.5 * r0;
    t.length = 0.05;
    t.material = 1;
    e.add_cylinder(t);
    return e;
  };
  const std::string path = (std::filesystem::temp_directory_path() / "terra_dem_walls_checkpoint.bin").string();
  dem::Engine a = make();
  const double dt = dem::rayleigh_step(a.particles(), mt, dem::rayleigh_fraction);
  for (int s = 0; s < 3000; ++s) a.step(dt);
  a.set_cylinder_velocity(0, {0.0, 0.0, 0.2});
  for (int s = 0; s < 300; ++s) a.step(dt);
  a.save_checkpoint(path);
  dem::Engine b = make();
  b.load_checkpoint(path);
  CHECK(b.cylinders()[0].point.z == a.cylinders()[0].point.z);
  CHECK(b.cylinders()[0].velocity.z == 0.2);
  for (int s = 0; s < 500; ++s) {
    a.step(dt);
    b.step(dt);
  }
  for (std::uint32_t id = 1; id <= 36; ++id) {
    CHECK(a.particles().position[a.index_of(id)] == b.particles().position[b.index_of(id)]);
  }
  CHECK(a.cylinder_load(0).force == b.cylinder_load(0).force);
  std::filesystem::remove(path);
}

TEST_CASE("walls: CSV monitor rows, and a resume that keeps finished rows and drops a half-written one",
          "[dem][walls][monitor]") {
  const std::string path = (std::filesystem::temp_directory_path() / "terra_test_monitor.csv").string();
  const std::vector<std::string> walls{"floor", "tire"};
  dem::WallLoad a;
  a.force = {1.0, 2.0, -3.0};
  a.contacts = 4;
  const std::array<dem::WallLoad, 2> loads{a, dem::WallLoad{}};
  {
    dem::MonitorCsv m(path, walls);
    for (int k = 1; k <= 3; ++k) m.record(0.01 * k, loads);
    CHECK(m.rows() == 3);
    CHECK_THROWS_AS(m.record(0.04, std::span<const dem::WallLoad>(loads.data(), 1)), terra::error);
  }
  auto lines = [&] {
    std::ifstream f(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(f, l);) out.push_back(l);
    return out;
  };
  REQUIRE(lines().size() == 4);
  CHECK(lines()[0].rfind("t_s,floor_fx_N,floor_fy_N,floor_fz_N", 0) == 0);
  CHECK(lines()[1] == "0.01,1,2,-3,0,0,0,4,0,0,0,0,0,0,0");
  {
    std::ofstream f(path, std::ios::app);
    f << "0.04,1,2";  // a killed run's half row
  }
  {
    dem::MonitorCsv m(path, walls, 0.02);  // restarted from a checkpoint at t = 0.02
    CHECK(m.rows() == 2);
    m.record(0.03, loads);
  }
  const auto after = lines();
  REQUIRE(after.size() == 4);
  CHECK(after[2].rfind("0.02,", 0) == 0);
  CHECK(after[3].rfind("0.03,", 0) == 0);
  {
    dem::MonitorCsv m(path, {"other"}, 0.02);  // other columns: a new series
    CHECK(m.rows() == 0);
  }
  CHECK(lines().size() == 1);
  std::filesystem::remove(path);
}
