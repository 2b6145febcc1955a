// The soil bin (dem/sand_bed.hpp, dem/tire.hpp): the smoke bed settles to rest at a loose random
// packing and is reused from its checkpoint; bad settings are named; the tire meshes are closed,
// outward, of the stated size and volume. The driven tire itself: tests/dem/test_bin_cli.py.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "terra/dem/bin.hpp"
#include "terra/dem/detail/point_store.hpp"
#include "terra/dem/sand_bed.hpp"
#include "terra/dem/tire.hpp"
#include "terra/core/error.hpp"

namespace dem = terra::dem;

namespace {
auto temp_path(const std::string& name) -> std::string {
  return (std::filesystem::temp_directory_path() / ("terra_test_bin_" + name)).string();
}
}  // namespace

TEST_CASE("bin: an interrupted settling resumes from its partial checkpoint and ends with the same bed", "[dem][bin]") {
  dem::SandBedSettings s = dem::SandBedSettings::smoke();
  s.length *= 0.5;  // a smaller bed: the test settles it twice
  const std::string a = temp_path("whole.ckpt"), b = temp_path("resumed.ckpt");
  for (const std::string& f : {a, b})
    for (const char* x : {"", ".key", ".partial", ".partial.key"}) std::filesystem::remove(f + x);
  const dem::SettledBed whole = dem::settle_bed(s, 3, a);
  CHECK_FALSE(std::filesystem::exists(a + ".partial"));  // removed once the bed is settled
  REQUIRE(whole.settle_time_s > 2.5 * dem::partial_checkpoint_interval_s);
  // a run killed after two partial checkpoints (the callback throws as a kill stops it)
  struct Killed {};
  try {
    (void)dem::settle_bed(s, 3, b, [&](std::string_view, double t) {
      if (t > 2.2 * dem::partial_checkpoint_interval_s) throw Killed{};
    });
    FAIL("not interrupted");
  } catch (const Killed&) {
  }
  REQUIRE(std::filesystem::exists(b + ".partial"));
  CHECK_FALSE(std::filesystem::exists(b));
  const dem::SettledBed resumed = dem::settle_bed(s, 3, b);
  CHECK(resumed.resumed_at_s == Approx(2.0 * dem::partial_checkpoint_interval_s).margin(1e-3));
  CHECK(resumed.settle_time_s == whole.settle_time_s);
  CHECK(resumed.surface_z_m == whole.surface_z_m);
  auto bytes = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
  };
  CHECK(bytes(a) == bytes(b));  // the same bed bit for bit
  for (const std::string& f : {a, b})
    for (const char* x : {"", ".key", ".partial", ".partial.key"}) std::filesystem::remove(f + x);
}

TEST_CASE("bin: the smoke sand bed settles to its depth, and a second call reuses the checkpoint", "[dem][bin]") {
  const dem::SandBedSettings s = dem::SandBedSettings::smoke();
  const std::string path = temp_path("bed.ckpt");
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".key");
  const dem::SettledBed a = dem::settle_bed(s, 7, path);
  CHECK_FALSE(a.from_cache);
  CHECK(a.particles == dem::sand_bed_count(s));
  // The bed's solid fraction below its surface (less half a radius: the surface is the highest
  // grain tops) is that of a loose random packing of very frictional spheres, 0.45–0.64.
  const double solid = s.length * s.width * s.depth * s.bulk_fraction;
  const double phi = solid / (s.length * s.width * (a.surface_z_m - 0.5 * s.radius));
  CAPTURE(a.surface_z_m, phi);
  CHECK(phi > 0.45);
  CHECK(phi < 0.64);
  const dem::SettledBed b = dem::settle_bed(s, 7, path);
  CHECK(b.from_cache);
  CHECK(b.surface_z_m == a.surface_z_m);
  CHECK(b.settle_time_s == a.settle_time_s);
  // another seed is another bed
  const dem::SettledBed c = dem::settle_bed(s, 8, path);
  CHECK_FALSE(c.from_cache);
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".key");

  dem::SandBedSettings bad = s;
  bad.width = 0.01;
  try {
    (void)dem::sand_bed_count(bad);
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(std::string(e.what()).find("field 'width'") != std::string::npos);
  }
}

TEST_CASE("bin: the 205/55 R16 slick and transverse-grooved meshes are closed, outward, of the stated size and volume",
          "[dem][bin][tire]") {
  const dem::TireGeometry gs = dem::TireGeometry::slick();
  dem::TireGeometry gt = dem::TireGeometry::slick();  // transverse grooves alone: T60x8
  gt.grooves = 60;
  const dem::TriangleMesh slick = dem::make_tire(gs);
  const dem::TriangleMesh treaded = dem::make_tire(gt);
  for (const dem::TriangleMesh* m : {&slick, &treaded}) {
    const dem::MeshTopology t = dem::build_topology(*m, "tire");
    for (const auto& tri : t.triangles) CHECK(tri.has_neighbour == 7);  // closed: no free edge
    CHECK(t.non_manifold_edges == 0);
    double rmax = 0.0;
    double ymax = 0.0;
    for (const dem::Vec3& v : m->vertices) {
      rmax = std::max(rmax, std::hypot(v.x, v.z));
      ymax = std::max(ymax, std::abs(v.y));
    }
    CHECK(rmax == Approx(0.316).epsilon(1e-12));
    CHECK(ymax == Approx(0.1025).epsilon(1e-12));
  }
  // Volume: π ∫ ρ(y)² dy over the rounded profile (midpoint rule, 20 000 strips).
  const double R = gs.outer_radius, h = 0.5 * gs.width, rs = gs.shoulder_radius;
  double exact = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double y = -h + (k + 0.5) * 2.0 * h / n;
    const double off = std::max(0.0, std::abs(y) - (h - rs));
    const double rho = R - rs + std::sqrt(rs * rs - off * off);
    exact += std::numbers::pi * rho * rho * 2.0 * h / n;
  }
  const double vs = dem::mesh_volume(slick);
  CHECK(vs == Approx(exact).epsilon(2e-3));  // faceting: chords of ≤ 6 mm on a 0.316 m radius
  // The grooves take out about grooves × (trapezoid cross-section) × width.
  const double lean = gt.groove_depth * std::tan(gt.draft_deg * std::numbers::pi / 180.0);
  const double groove = gt.groove_depth * (gt.groove_width - lean) * gs.width;
  const double vt = dem::mesh_volume(treaded);
  CHECK(vs - vt == Approx(gt.grooves * groove).epsilon(0.1));
  // An impossible groove is refused, naming it.
  dem::TireGeometry bad = gt;
  bad.groove_width = 0.05;
  CHECK_THROWS_WITH(dem::make_tire(bad), Catch::Contains("field 'groove_width'"));
}

TEST_CASE("bin: a passenger pattern (circumferential and lateral grooves) is closed, outward, of the stated volume",
          "[dem][bin][tire]") {
  dem::TireGeometry g = dem::TireGeometry::slick();
  g.circ_grooves = 4;
  g.circ_groove_width = 0.010;
  g.circ_groove_depth = 0.008;
  const dem::TriangleMesh ribbed = dem::make_tire(g);  // circumferential grooves alone
  g.grooves = 66;
  g.groove_width = 0.006;
  g.groove_depth = 0.008;
  const dem::TriangleMesh passenger = dem::make_tire(g);
  for (const dem::TriangleMesh* m : {&ribbed, &passenger}) {
    const dem::MeshTopology t = dem::build_topology(*m, "tire");
    for (const auto& tri : t.triangles) CHECK(tri.has_neighbour == 7);
    CHECK(t.non_manifold_edges == 0);
    CHECK(dem::mesh_volume(*m) > 0.0);
  }
  const double lean = 0.008 * std::tan(g.draft_deg * std::numbers::pi / 180.0);
  const double vs = dem::mesh_volume(dem::make_tire(dem::TireGeometry::slick()));
  // 4 rings of trapezoid cross-section at radius ~R − depth / 2
  const double rings = 4.0 * 0.008 * (0.010 - lean) * 2.0 * std::numbers::pi * (0.316 - 0.004);
  CHECK(vs - dem::mesh_volume(ribbed) == Approx(rings).epsilon(0.05));
  // the lateral grooves take out their trapezoids over the width less the crossings already cut
  const double lateral = 66.0 * 0.008 * (0.006 - lean) * (g.width - 4.0 * (0.010 - lean));
  CHECK(dem::mesh_volume(ribbed) - dem::mesh_volume(passenger) == Approx(lateral).epsilon(0.12));
  // treaded() is this pattern (the calibrated P4x66 of validation/dem/bin), on the slick's carcass
  const dem::TireGeometry t = dem::TireGeometry::treaded();
  CHECK(t.grooves == 66);
  CHECK(t.circ_grooves == 4);
  CHECK(dem::mesh_volume(dem::make_tire(t)) == Approx(dem::mesh_volume(passenger)).epsilon(1e-12));
  dem::TireGeometry bad = g;
  bad.circ_groove_width = 0.05;  // 4 × 50 mm does not fit the 155 mm crown
  CHECK_THROWS_WITH(dem::make_tire(bad), Catch::Contains("field 'circ_groove_width'"));
}

TEST_CASE("bin: the 95 % t quantile matches its table and the large-dof series", "[dem][bin]") {
  CHECK(dem::t_quantile_975(1.0) == Approx(12.706).margin(1e-3));
  CHECK(dem::t_quantile_975(10.0) == Approx(2.228).margin(1e-3));
  CHECK(dem::t_quantile_975(10.7) == Approx(2.228).margin(1e-3));  // floor: the conservative side
  CHECK(dem::t_quantile_975(40.0) == Approx(2.021).margin(1e-3));
  CHECK(dem::t_quantile_975(120.0) == Approx(1.980).margin(1e-3));
  CHECK_THROWS_AS(dem::t_quantile_975(0.5), terra::error);
}

TEST_CASE("bin: the steady-state test passes a level noisy series and fails a drifting one", "[dem][bin]") {
  // 12 interval means over a 0.57 m window (the default scale's steady phase), noise sd 20 N.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 20.0);
  std::vector<double> x(12);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.63 + 0.57 * static_cast<double>(i) / 11.0;
  int level_steady = 0, drift_steady = 0, small_drift_steady = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> flat(x.size()), drift(x.size()), small(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double n = noise(rng);
      flat[i] = 300.0 + n;
      drift[i] = 300.0 - 200.0 * (x[i] - 0.63) + n;  // 114 N over the window: > 5 sd
      small[i] = 300.0 - 5.0 * (x[i] - 0.63) + n;     // 3 N over the window: inside the noise
    }
    const dem::DriftTest a = dem::drift_test(x, flat);
    level_steady += a.steady ? 1 : 0;
    drift_steady += dem::drift_test(x, drift).steady ? 1 : 0;
    small_drift_steady += dem::drift_test(x, small).steady ? 1 : 0;
    CHECK(a.samples == 12);
    CHECK(a.drift_ci > 0.0);
  }
  // The test's false-alarm rate is at most 5 % for white noise (95 % interval; less where a
  // chance lag-1 correlation widens it): allow up to 10 % of 200.
  CHECK(level_steady >= 180);
  // power against a drift of 5.7 noise sd: at least 98 % (a chance lag-1 correlation of 12
  // samples can widen the interval)
  CHECK(drift_steady <= 4);
  CHECK(small_drift_steady >= 170);
  // The drift and slope are exact on a noiseless line.
  const std::vector<double> y{1.0, 2.0, 3.0, 4.0};
  const std::vector<double> xs{0.0, 0.5, 1.0, 1.5};
  const dem::DriftTest l = dem::drift_test(xs, y);
  CHECK(l.slope == Approx(2.0));
  CHECK(l.drift == Approx(3.0));
  CHECK_FALSE(l.steady);  // a drift with no noise is never within it
  CHECK_FALSE(dem::drift_test({0.0, 1.0}, {1.0, 1.0}).steady);  // under 3 samples: not steady
}

TEST_CASE("bin: autocorrelated noise widens the steady-state test's interval", "[dem][bin]") {
  // AR(1) residuals with rho 0.8 (the tire's bounce sampled every 0.01 s) against white noise of
  // the same marginal sd: n_eff and so the interval must account for the correlation.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 40;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i);
  double ci_white = 0.0, ci_red = 0.0, neff_red = 0.0;
  const int trials = 100;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> w(n), r(n);
    double prev = noise(rng);
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = noise(rng);
      prev = 0.8 * prev + std::sqrt(1.0 - 0.64) * noise(rng);
      r[i] = prev;
    }
    ci_white += dem::drift_test(x, w).drift_ci / trials;
    const dem::DriftTest t = dem::drift_test(x, r);
    ci_red += t.drift_ci / trials;
    neff_red += t.n_eff / trials;
  }
  CAPTURE(ci_white, ci_red, neff_red);
  CHECK(neff_red < 0.35 * static_cast<double>(n));
  CHECK(ci_red > 1.5 * ci_white);
}

TEST_CASE("point store: rows read back exactly, a torn last row dropped, NaN, other settings and bad rows refused",
          "[dem][bin]") {
  const std::string path = temp_path("points.csv");
  std::filesystem::remove(path);
  const std::vector<std::string> cols{"slip", "drawbar_pull_N"};
  {
    dem::PointStore s(path, "k1", cols);
    CHECK(s.rows().empty());
    s.append({0.1, 123.456789012345678});
    s.append({0.3, -1e-300});
  }
  auto text_of = [&] {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  auto write = [&](const std::string& t) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << t;
  };
  auto message_of = [&](const std::string& key) -> std::string {
    try {
      dem::PointStore s(path, key, cols);
    } catch (const terra::error& e) {
      CHECK(e.code() == terra::errc::bad_input);
      return e.what();
    }
    return {};
  };
  const std::string whole = text_of();
  {
    write(whole + "0.5,7");  // a killed append: no newline
    dem::PointStore s(path, "k1", cols);
    REQUIRE(s.rows().size() == 2);
    CHECK(s.rows()[0] == std::vector<double>{0.1, 123.456789012345678});
    CHECK(s.rows()[1] == std::vector<double>{0.3, -1e-300});
    CHECK(text_of() == whole);  // rewritten without the torn row
  }
  CHECK_THAT(message_of("k2"), Catch::Matchers::Contains(path) && Catch::Matchers::Contains("other settings"));
  for (const char* bad : {"0.5,nan\n", "0.5,inf\n", "-nan,1\n", "0.5,1e999\n"}) {
    write(whole + bad);
    const std::string m = message_of("k1");
    CAPTURE(bad, m);
    CHECK_THAT(m, Catch::Matchers::Contains(path) && Catch::Matchers::Contains("row 3") &&
                      Catch::Matchers::Contains("must be a finite number"));
  }
  write(whole + "0.5,nan\n");
  CHECK_THAT(message_of("k1"), Catch::Matchers::Contains("column 'drawbar_pull_N'") && Catch::Matchers::Contains("= nan"));
  for (const std::string& bad : std::vector<std::string>{"0.5\n", "0.5,1,2\n", "0.5,1x\n", std::string("0.5,1\0z\n", 8)}) {
    write(whole + bad);
    CHECK_THAT(message_of("k1"), Catch::Matchers::Contains(path) && Catch::Matchers::Contains("must hold 2 numbers"));
  }
  std::filesystem::remove(path);
}
