// The many-sphere engine (dem/engine.hpp): the cell list against brute force, periodic images,
// conservation laws of a free cluster, a poured bed that comes to rest, thread-count invariance,
// checkpoint/restart, and the bed files (LAMMPS data in, VTK out).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "terra/dem/bed_io.hpp"
#include "terra/dem/bench.hpp"
#include "terra/dem/engine.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/core/error.hpp"

namespace dem = terra::dem;
using dem::Vec3;

namespace {

// Soft sand-like spheres: E 2 MPa keeps the Rayleigh step long (the tests stay short).
auto soft_table(double restitution = 0.5, double friction = 0.5, double rolling = 0.1) -> dem::MaterialTable {
  dem::MaterialTable mt;
  mt.add({2e6, 0.3, 2500.0});
  mt.set_pair(0, 0, {restitution, friction, rolling});
  return mt;
}

auto settings(double lx, double ly, bool periodic, double skin, int threads = 1,
              dem::ForceScheme scheme = dem::ForceScheme::gather) -> dem::EngineSettings {
  dem::EngineSettings s;
  s.box = {{0.0, 0.0, 0.0}, {lx, ly, 1.0}, periodic, periodic};
  s.skin = skin;
  s.threads = threads;
  s.scheme = scheme;
  return s;
}

auto temp_path(const std::string& name) -> std::string {
  return (std::filesystem::temp_directory_path() / ("terra_dem_" + name)).string();
}

// A loose lattice of equal spheres above a floor, jittered: the bed of the pour test.
void fill_lattice(dem::Engine& e, int nx, int ny, int nz, double r, double spacing, double z0, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.04 * r, 0.04 * r);
  std::uniform_real_distribution<double> vel(-0.05, 0.05);
  std::uint32_t id = 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x{(i + 0.5) * spacing + jitter(rng), (j + 0.5) * spacing + jitter(rng), z0 + k * spacing + jitter(rng)};
        e.add_sphere(id++, x, r, 0, {vel(rng), vel(rng), vel(rng)});
      }
}

auto bed_engine(int threads, dem::ForceScheme scheme = dem::ForceScheme::gather, double rolling = 0.1) -> dem::Engine {
  const double r = 1e-3;
  const double spacing = 2.15e-3;
  auto s = settings(9 * spacing, 9 * spacing, true, 0.2 * r, threads, scheme);
  s.gravity = {0.0, 0.0, -9.81};
  dem::Engine e(soft_table(0.5, 0.5, rolling), s);
  fill_lattice(e, 9, 9, 6, r, spacing, 1.1 * r, 7);
  e.add_plane({}, {0.0, 0.0, 1.0}, 0);
  return e;
}

auto bed_dt(const dem::Engine& e) -> double {
  return dem::rayleigh_step(e.particles(), soft_table(), dem::rayleigh_fraction);
}

}  // namespace

TEST_CASE("engine: the cell list finds exactly the pairs brute force finds (polydisperse, periodic)") {
  for (const bool periodic : {true, false}) {
    const double lx = 0.012;
    const double ly = 0.010;
    const double skin = 2e-4;
    dem::Engine e(soft_table(), settings(lx, ly, periodic, skin));
    std::mt19937 rng(periodic ? 11 : 12);
    std::uniform_real_distribution<double> ux(0.0, lx);
    std::uniform_real_distribution<double> uy(0.0, ly);
    std::uniform_real_distribution<double> uz(0.0, 0.008);
    std::uniform_real_distribution<double> ur(0.2e-3, 0.8e-3);  // radii vary by a factor 4
    const int n = 700;
    std::vector<Vec3> x(n);
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
      x[i] = {ux(rng), uy(rng), uz(rng)};
      r[i] = ur(rng);
      e.add_sphere(static_cast<std::uint32_t>(i + 1), x[i], r[i], 0);
    }
    e.prepare();
    std::vector<dem::PairKey> brute;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        Vec3 d = x[i] - x[j];
        if (periodic) {
          d.x -= lx * std::round(d.x / lx);
          d.y -= ly * std::round(d.y / ly);
        }
        const double cut = r[i] + r[j] + skin;
        if (norm2(d) < cut * cut) brute.push_back({static_cast<std::uint32_t>(i + 1), static_cast<std::uint32_t>(j + 1)});
      }
    std::sort(brute.begin(), brute.end());
    const std::vector<dem::PairKey> cells = e.neighbor_pairs();
    INFO("periodic " << periodic << ": brute " << brute.size() << " pairs, cells " << cells.size());
    CHECK(brute.size() > 1000);
    CHECK(cells == brute);
  }
}

TEST_CASE("engine: a cluster across the periodic boundary feels the forces of its unwrapped image") {
  const double l = 0.02;
  const double r = 1e-3;
  auto make = [&](double cx) {
    dem::Engine e(soft_table(0.5, 0.5, 0.1), settings(l, l, true, 0.2 * r));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jit(-0.03 * r, 0.03 * r);
    std::uniform_real_distribution<double> vel(-0.2, 0.2);
    std::uint32_t id = 1;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          // overlapping (spacing 1.9 r) and drifting in −x at 0.5 m/s through x = 0
          Vec3 x{cx + (i - 1.5) * 1.9 * r + jit(rng), 0.01 + (j - 1) * 1.9 * r + jit(rng), 0.01 + (k - 1) * 1.9 * r};
          if (x.x < 0.0) x.x += l;
          e.add_sphere(id++, x, r, 0, {-0.5 + vel(rng), vel(rng), vel(rng)}, {vel(rng) / r, 0.0, vel(rng) / r});
        }
    return e;
  };
  dem::Engine wrapped = make(0.0);    // straddles x = 0 = L
  dem::Engine inside = make(0.01);    // the same cluster in the middle of the box
  wrapped.prepare();
  inside.prepare();
  REQUIRE(wrapped.stats().sphere_contacts == inside.stats().sphere_contacts);
  REQUIRE(wrapped.stats().sphere_contacts > 40);
  const double dt = dem::rayleigh_step(inside.particles(), soft_table(), dem::rayleigh_fraction);
  for (int step = 0; step <= 300; ++step) {
    if (step > 0) {
      wrapped.step(dt);
      inside.step(dt);
    }
    if (step % 100 != 0) continue;
    REQUIRE(wrapped.size() == 36);
    double fscale = 0.0;
    for (std::size_t i = 0; i < inside.size(); ++i) fscale = std::max(fscale, norm(inside.particles().force[i]));
    for (std::uint32_t id = 1; id <= 36; ++id) {
      const auto a = wrapped.index_of(id);
      const auto b = inside.index_of(id);
      const dem::ParticleStore& pa = wrapped.particles();
      const dem::ParticleStore& pb = inside.particles();
      INFO("step " << step << " id " << id);
      CHECK(norm(pa.force[a] - pb.force[b]) <= 1e-9 * fscale);
      CHECK(norm(pa.torque[a] - pb.torque[b]) <= 1e-9 * fscale * r);
      // positions agree modulo the box: dx ≡ −0.01 (mod l)
      Vec3 d = pa.position[a] - pb.position[b];
      d.x -= -0.01;
      d.x -= l * std::round(d.x / l);
      CHECK(norm(d) <= 1e-12);
      CHECK(pa.position[a].x >= -0.2 * r);  // wrapped back into the box at each rebuild
      CHECK(pa.position[a].x < l + 0.2 * r);
    }
  }
  CHECK(wrapped.stats().rebuilds > 2);
}

TEST_CASE("engine: a free cluster conserves linear and angular momentum") {
  // Friction on, no walls, no gravity, open box; the cluster collapses onto itself. Rolling
  // friction off: the seed's rolling law (each body's own spin, seed Eq. 26) does not conserve
  // L, as EDEM's does not (contact.hpp); sphere forces and tangential torques do.
  const double r = 1e-3;
  dem::Engine e(soft_table(0.5, 0.5, 0.0), settings(1.0, 1.0, false, 0.2 * r));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.012, 0.012);
  std::uniform_real_distribution<double> w(-200.0, 200.0);
  std::uint32_t id = 1;
  std::vector<Vec3> placed;
  while (e.size() < 250) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    if (norm(x) > 0.012) continue;
    if (std::any_of(placed.begin(), placed.end(), [&](const Vec3& y) { return norm(x - y) < 2.05 * r; })) continue;
    placed.push_back(x);
    const Vec3 v = -30.0 * x + Vec3{0.1, -0.05, 0.02};  // inward at up to 0.36 m/s, plus a drift
    e.add_sphere(id++, x, r, 0, v, {w(rng), w(rng), w(rng)});
  }
  e.prepare();
  const Vec3 p0 = e.momentum();
  const Vec3 l0 = e.angular_momentum();
  double pscale = 0.0;
  double lscale = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const dem::ParticleStore& p = e.particles();
    pscale += p.mass[i] * norm(p.velocity[i]);
    lscale += norm(p.position[i]) * p.mass[i] * norm(p.velocity[i]) + norm(p.angular_velocity[i]) / p.inv_inertia[i];
  }
  const double dt = dem::rayleigh_step(e.particles(), soft_table(), dem::rayleigh_fraction);
  std::size_t most = 0;
  for (int k = 0; k < 1500; ++k) {
    e.step(dt);
    most = std::max(most, e.stats().sphere_contacts);
  }
  INFO("contacts at most " << most << ", neighbour builds " << e.stats().rebuilds);
  CHECK(most > 150);
  CHECK(norm(e.momentum() - p0) <= 1e-12 * pscale);
  CHECK(norm(e.angular_momentum() - l0) <= 1e-10 * lscale);
}

TEST_CASE("engine: a poured bed of 486 spheres comes to rest on the floor") {
  // Without rolling resistance: the constant-directional-torque law (ConstantTorqueRolling, like
  // LIGGGHTS cdt) flips its torque every step once the relative spin is near zero, so a bed with
  // mu_r > 0 keeps a chatter of kinetic energy proportional to dt^2 (about 3e-5 n m g d at
  // 0.2 t_R here, 6e-7 at 0.05 t_R) instead of coming to rest.
  dem::Engine e = bed_engine(1, dem::ForceScheme::gather, 0.0);
  const double dt = bed_dt(e);
  const dem::ParticleStore& p = e.particles();
  const double m = p.mass[0];
  const double r = p.radius[0];
  const double scale = static_cast<double>(e.size()) * m * 9.81 * 2.0 * r;  // n m g d
  double ke = 0.0;
  int steps = 0;
  double lowest = 1.0;
  for (; steps < 16000; ++steps) {
    e.step(dt);
    if (steps % 250 == 0) {
      ke = e.kinetic_energy();
      for (std::size_t i = 0; i < e.size(); ++i) lowest = std::min(lowest, p.position[i].z - p.radius[i]);
      if (steps > 2000 && ke < 3e-6 * scale) break;
    }
  }
  INFO("steps " << steps << " (" << steps * dt << " s), KE / (n m g d) = " << ke / scale << ", lowest bottom "
                << lowest / r << " R, floor contacts " << e.stats().plane_contacts);
  CHECK(ke < 3e-6 * scale);  // v_rms below 0.4 mm/s, from 0.5 m/s at impact
  CHECK(lowest > -0.02 * r);  // no sphere through the floor (overlap under 2 % of R)
  double top = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    CHECK(p.position[i].z > 0.0);
    top = std::max(top, p.position[i].z);
  }
  CHECK(e.stats().plane_contacts >= 50);  // the first layer rests on the floor
  CHECK(top < 6 * 2.15e-3 + 1.1 * r);     // it settled (was at most this high at the start)
  CHECK(e.size() == 486);
}

TEST_CASE("engine: 1 and 2 threads give the same forces (gather: bit for bit, buffers: to rounding)") {
  // The gather scheme sums a sphere's reactions straight where one thread's rows make them all and
  // through per-entry slots elsewhere (thread boundaries, periodic images): 1, 2 and 3 threads, the
  // periodic bed, every step the same bits.
  dem::Engine a = bed_engine(1);
  dem::Engine b = bed_engine(2);
  dem::Engine b3 = bed_engine(3);
  const double dt = bed_dt(a);
  for (int k = 0; k < 250; ++k) {
    a.step(dt);
    b.step(dt);
    b3.step(dt);
  }
  REQUIRE(a.stats().sphere_contacts > 100);
  for (std::uint32_t id = 1; id <= 486; ++id) {
    const auto i = a.index_of(id);
    for (const dem::Engine* e : {&b, &b3}) {
      const auto j = e->index_of(id);
      REQUIRE(a.particles().position[i] == e->particles().position[j]);
      REQUIRE(a.particles().velocity[i] == e->particles().velocity[j]);
      REQUIRE(a.particles().force[i] == e->particles().force[j]);
      REQUIRE(a.particles().torque[i] == e->particles().torque[j]);
    }
  }
  // The buffers scheme on the same state (a's, through a checkpoint): equal to rounding, with 1
  // and 2 threads, and equal to the gather scheme's.
  const std::string path = temp_path("threads.bin");
  a.save_checkpoint(path);
  dem::Engine c = bed_engine(1, dem::ForceScheme::buffers);
  dem::Engine d = bed_engine(2, dem::ForceScheme::buffers);
  dem::Engine g = bed_engine(2, dem::ForceScheme::gather);
  for (dem::Engine* e : {&c, &d, &g}) {
    e->load_checkpoint(path);
    e->compute_forces();
  }
  std::filesystem::remove(path);
  REQUIRE(c.stats().sphere_contacts == a.stats().sphere_contacts);
  double fscale = 0.0;
  for (const Vec3& f : c.particles().force) fscale = std::max(fscale, norm(f));
  for (std::uint32_t id = 1; id <= 486; ++id) {
    const Vec3 fc = c.particles().force[c.index_of(id)];
    const Vec3 tc = c.particles().torque[c.index_of(id)];
    CHECK(norm(fc - d.particles().force[d.index_of(id)]) <= 1e-12 * fscale);
    CHECK(norm(fc - g.particles().force[g.index_of(id)]) <= 1e-12 * fscale);
    CHECK(norm(tc - d.particles().torque[d.index_of(id)]) <= 1e-12 * fscale * 1e-3);
  }
  for (std::size_t i = 0; i < c.size(); ++i) CHECK(c.particles().position[i] == d.particles().position[i]);
}

TEST_CASE("engine: a run restarted from a checkpoint continues the same trajectory") {
  const std::string path = temp_path("checkpoint.bin");
  dem::Engine a = bed_engine(1);
  const double dt = bed_dt(a);
  for (int k = 0; k < 600; ++k) a.step(dt);  // falling and colliding: histories in use
  REQUIRE(a.stats().sphere_contacts > 50);
  a.save_checkpoint(path);
  CHECK(!std::filesystem::exists(path + ".tmp"));
  for (int k = 0; k < 150; ++k) a.step(dt);

  dem::Engine b = bed_engine(2);  // a different thread count: the gather scheme does not care
  b.load_checkpoint(path);
  CHECK(b.time() == Approx(600 * dt));
  for (int k = 0; k < 150; ++k) b.step(dt);
  REQUIRE(b.size() == a.size());
  for (std::uint32_t id = 1; id <= 486; ++id) {
    const auto i = a.index_of(id);
    const auto j = b.index_of(id);
    REQUIRE(a.particles().position[i] == b.particles().position[j]);
    REQUIRE(a.particles().velocity[i] == b.particles().velocity[j]);
    REQUIRE(a.particles().angular_velocity[i] == b.particles().angular_velocity[j]);
  }
  std::filesystem::remove(path);

  // A file that is not a checkpoint is an io error.
  {
    std::ofstream f(path);
    f << "not a checkpoint\n";
  }
  try {
    b.load_checkpoint(path);
    FAIL("no error");
  } catch (const terra::error& err) {
    CHECK(err.code() == terra::errc::io);
  }
  std::filesystem::remove(path);
}

TEST_CASE("bed files: LAMMPS data (atom_style sphere) in, VTK out") {
  const std::string path = temp_path("bed.data");
  {
    std::ofstream f(path);
    f << "LAMMPS data file via write_data\n\n3 atoms\n1 atom types\n\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n0 0.1 zlo zhi\n\n"
         "Atoms # sphere\n\n"
         "3 1 0.004 2650 0.01 0.01 0.002 0 0 0\n1 1 0.004 2650 0.005 0.01 0.002 0 0 0\n2 1 0.002 2500 0.015 0.01 0.002 0 0 0\n\n"
         "Velocities\n\n1 0.1 0 0 0 0 0\n2 0 0 0 0 0 5\n3 0 0 0 0 0 0\n";
  }
  const dem::BedData bed = dem::read_lammps_data(path);
  REQUIRE(bed.atoms.size() == 3);
  CHECK(bed.hi.x == 0.02);
  CHECK(bed.hi.z == 0.1);
  CHECK(bed.atoms[0].id == 3);
  CHECK(bed.atoms[2].diameter == 0.002);
  CHECK(bed.atoms[2].density == 2500.0);
  CHECK(bed.atoms[1].v.x == 0.1);
  CHECK(bed.atoms[2].w.z == 5.0);
  const dem::BedData four = dem::replicate(bed, 2, 2);
  CHECK(four.atoms.size() == 12);
  CHECK(four.hi.x == Approx(0.04));
  CHECK(four.atoms[11].id == 12);
  CHECK(four.atoms[11].x.x == Approx(0.035));

  {
    std::ofstream f(path);
    f << "title\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 -0.004 2650 0 0 0\n";
  }
  try {
    (void)dem::read_lammps_data(path);
    FAIL("no error");
  } catch (const terra::error& err) {
    CHECK(err.code() == terra::errc::bad_input);
    const std::string m = err.what();
    CHECK(m.find(path + ":10") != std::string::npos);
    CHECK(m.find("diameter") != std::string::npos);
  }
  std::filesystem::remove(path);

  dem::Engine e = bed_engine(1);
  const std::string vtk = temp_path("bed.vtk");
  dem::write_vtk(vtk, e.particles(), e.ids(), 0.0);
  std::ifstream in(vtk);
  std::string first;
  std::getline(in, first);
  CHECK(first == "# vtk DataFile Version 3.0");
  std::string all;
  for (std::string line; std::getline(in, line);) all += line + "\n";
  CHECK(all.find("POINTS 486 double") != std::string::npos);
  CHECK(all.find("SCALARS radius double 1") != std::string::npos);
  CHECK(all.find("VECTORS velocity double") != std::string::npos);
  CHECK(!std::filesystem::exists(vtk + ".tmp"));
  std::filesystem::remove(vtk);
}

TEST_CASE("engine: wrapping into a periodic box keeps any finite position finite and inside") {
  // (a fuzz finding: x = -1.7e308 made (x - lo) / L overflow, and the wrapped position was +inf)
  const dem::Box box{{-0.01, 0.02, 0.0}, {0.04, 0.07, 1.0}, true, true};
  const double big = std::numeric_limits<double>::max();
  std::vector<Vec3> x{{-big, big, 0.5}, {big, -big, 0.5}, {1e300, -1e300, 0.5}, {-0.011, 0.0700001, 0.5},
                      {0.04, 0.02, 0.5}, {0.09, -0.08, 0.5}, {0.015, 0.045, 0.5}};
  const std::vector<Vec3> before = x;
  dem::CellGrid::wrap(box, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    CAPTURE(i, before[i].x, before[i].y, x[i].x, x[i].y);
    CHECK(std::isfinite(x[i].x));
    CHECK(std::isfinite(x[i].y));
    CHECK(x[i].x >= box.lo.x);
    CHECK(x[i].x < box.hi.x);
    CHECK(x[i].y >= box.lo.y);
    CHECK(x[i].y < box.hi.y);
    CHECK(x[i].z == before[i].z);
  }
  // the ordinary cases are exact periodic images
  CHECK(x[3].x == Approx(-0.011 + 0.05));
  CHECK(x[3].y == Approx(0.0700001 - 0.05));
  CHECK(x[4].x == Approx(-0.01));
  CHECK(std::remainder(x[5].x - 0.09, 0.05) == Approx(0.0).margin(1e-12));  // an image (at the top edge: rounding)
  CHECK(std::remainder(x[5].y + 0.08, 0.05) == Approx(0.0).margin(1e-12));
  CHECK(x[6].x == 0.015);
}

TEST_CASE("bench: validate names each bad field, its value and the rule, and run_bench calls it first", "[dem][bench]") {
  terra::dem::BenchSettings good;
  good.data = "bed.data";
  CHECK_NOTHROW(terra::dem::validate(good));
  struct Bad {
    const char* field;
    const char* value;
    void (*set)(terra::dem::BenchSettings&);
  };
  const std::vector<Bad> bad{
      {"data", "(none)", [](terra::dem::BenchSettings& s) { s.data.clear(); }},
      {"steps", "0", [](terra::dem::BenchSettings& s) { s.steps = 0; }},
      {"threads", "0", [](terra::dem::BenchSettings& s) { s.threads = 0; }},
      {"dt", "-1e-06", [](terra::dem::BenchSettings& s) { s.dt = -1e-6; }},
      {"dt", "nan", [](terra::dem::BenchSettings& s) { s.dt = std::nan(""); }},
      {"skin", "0", [](terra::dem::BenchSettings& s) { s.skin = 0.0; }},
      {"replicate_x", "0", [](terra::dem::BenchSettings& s) { s.replicate_x = 0; }},
      {"replicate_y", "65", [](terra::dem::BenchSettings& s) { s.replicate_y = 65; }},
      {"youngs_modulus", "inf", [](terra::dem::BenchSettings& s) { s.youngs_modulus = std::numeric_limits<double>::infinity(); }},
      {"poisson", "0.5", [](terra::dem::BenchSettings& s) { s.poisson = 0.5; }},
      {"restitution", "0", [](terra::dem::BenchSettings& s) { s.restitution = 0.0; }},
      {"friction", "-0.1", [](terra::dem::BenchSettings& s) { s.friction = -0.1; }},
      {"rolling_friction", "nan", [](terra::dem::BenchSettings& s) { s.rolling_friction = std::nan(""); }},
      {"gravity", "inf", [](terra::dem::BenchSettings& s) { s.gravity = std::numeric_limits<double>::infinity(); }},
      {"vtk", "/no/such/dir/state.vtk", [](terra::dem::BenchSettings& s) { s.vtk = "/no/such/dir/state.vtk"; }},
  };
  for (const Bad& b : bad) {
    terra::dem::BenchSettings s = good;
    b.set(s);
    const std::string expected = std::string("field '") + b.field + "' = " + b.value + ": must";
    CAPTURE(expected);
    try {
      terra::dem::validate(s);
      FAIL("accepted");
    } catch (const terra::error& e) {
      CHECK(e.code() == terra::errc::bad_input);
      CHECK_THAT(e.what(), Catch::Contains(expected));
    }
    // run_bench refuses it before reading the (missing) data file
    CHECK_THROWS_WITH(terra::dem::run_bench(s), Catch::Contains(expected));
  }
}
