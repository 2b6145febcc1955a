// The angle-of-repose workflow (dem/repose.hpp, dem/fill.hpp): the fill's particle count is the
// seed's N = π r² h ρ_bulk / m, the random fill does not overlap and stays in the cylinder, a run
// is bit-for-bit repeatable for a seed (and the same with 2 threads), seeds differ, and bad
// settings name their field. The angle's rise with rolling friction is tested on the command
// line (test_repose_cli.py).
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "terra/dem/fill.hpp"
#include "terra/dem/liggghts.hpp"
#include "terra/dem/repose.hpp"
#include "terra/core/error.hpp"

namespace dem = terra::dem;

namespace {

// A small heap for the repeatability checks: 4 mm spheres, 50 mm cylinder filled to 50 mm
// (about 210 spheres), soft (E 5 MPa) like coarse().
auto small() -> dem::ReposeSettings {
  dem::ReposeSettings s = dem::ReposeSettings::coarse();
  s.radius = 0.004;
  return s;
}

// The text of the LIGGGHTS repose deck (in.repose) exported for `s` into `dir` (emptied first).
// The deck of a cdt run of s (LIGGGHTS has no Eq. 26: an Eq. 26 run is refused, tested below).
auto repose_deck(dem::ReposeSettings s, const std::filesystem::path& dir) -> std::string {
  std::filesystem::remove_all(dir);
  s.contact.rolling = dem::RollingLaw::cdt;
  s.contact.tangential = dem::TangentialCap::liggghts;
  (void)dem::export_liggghts_repose(s, 1, dir.string());
  std::ifstream in(dir / "in.repose");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("repose: the fill holds the seed's N = pi r^2 h rho_bulk / m spheres, without overlap",
          "[dem][repose]") {
  for (const dem::ReposeSettings& s : {dem::ReposeSettings{}, dem::ReposeSettings::coarse()}) {
    const double rc = 0.5 * s.cylinder_diameter;
    const double m = s.density * 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3);
    const double n = std::numbers::pi * rc * rc * s.fill_height * (s.bulk_fraction * s.density) / m;
    CHECK(dem::repose_particle_count(s) == static_cast<std::size_t>(std::llround(n)));
  }
  CHECK(dem::repose_particle_count(dem::ReposeSettings{}) == 5098);  // 50 mm x 150 mm, R 2 mm, phi 0.58
  CHECK(dem::repose_particle_count(dem::ReposeSettings::coarse()) == 870);

  const dem::CylinderRegion region{0.0, 0.0, 0.025, 0.0, 0.12};
  const std::vector<dem::FillSphere> f = dem::fill_cylinder(region, 870, 0.0025, 0.1, 42);
  REQUIRE(f.size() == 870);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const dem::FillSphere& a = f[i];
    CHECK(std::hypot(a.x.x, a.x.y) <= region.radius - a.radius);
    CHECK(a.x.z >= a.radius);
    CHECK(a.x.z <= region.height - a.radius);
    CHECK(a.radius >= 0.0025 * 0.9);
    CHECK(a.radius <= 0.0025 * 1.1);
    for (std::size_t j = 0; j < i; ++j) {
      const double d = dem::norm(a.x - f[j].x);
      if (d < a.radius + f[j].radius) FAIL("spheres " << i << " and " << j << " overlap");
    }
  }
  // Deterministic per seed, different across seeds.
  const std::vector<dem::FillSphere> g = dem::fill_cylinder(region, 870, 0.0025, 0.1, 42);
  CHECK(g[869].x == f[869].x);
  const std::vector<dem::FillSphere> h = dem::fill_cylinder(region, 870, 0.0025, 0.1, 43);
  CHECK_FALSE(h[0].x == f[0].x);
  // Too dense for random sequential addition: named as such.
  REQUIRE_THROWS_AS(dem::fill_cylinder({0.0, 0.0, 0.01, 0.0, 0.01}, 500, 0.002, 0.0, 1, 2000), terra::error);
}

TEST_CASE("repose: a run is repeatable bit for bit for a seed, also with 2 threads", "[dem][repose]") {
  dem::ReposeSettings s = small();
  const dem::ReposeResult a = dem::run_repose(s, 5);
  const dem::ReposeResult b = dem::run_repose(s, 5);
  CHECK(a.angle_deg == b.angle_deg);
  CHECK(a.steps == b.steps);
  CHECK(a.positions == b.positions);
  s.threads = 2;
  const dem::ReposeResult c = dem::run_repose(s, 5);
  CHECK(c.angle_deg == a.angle_deg);
  CHECK(c.positions == a.positions);
  // A heap, not a puddle: the angle, the fit and the result fields are sensible.
  CHECK(a.angle_deg > 5.0);
  CHECK(a.angle_deg < 45.0);
  CHECK(a.fit_points >= 5);
  CHECK(a.heap_height_m > 2.0 * s.radius);
  CHECK(a.heap_radius_m > 0.5 * s.cylinder_diameter);
  CHECK(a.fill_height_m > 0.8 * s.fill_height);
  CHECK(a.particles == dem::repose_particle_count(s));
  CHECK(a.radii.size() == a.particles);
  CHECK(a.positions.size() == 3 * a.particles);
  CHECK(a.surface_r.size() == a.surface_z.size());
  CHECK(a.time_step_s > 0.0);
}

TEST_CASE("repose: bad settings name their field", "[dem][repose]") {
  auto message = [](const dem::ReposeSettings& s) -> std::string {
    try {
      dem::validate(s);
    } catch (const terra::error& e) {
      CHECK(e.code() == terra::errc::bad_input);
      return e.what();
    }
    return "";
  };
  dem::ReposeSettings s;
  s.restitution = 1.5;
  CHECK(message(s).find("restitution") != std::string::npos);
  s = {};
  s.rolling_friction = -0.1;
  CHECK(message(s).find("rolling_friction") != std::string::npos);
  s = {};
  s.fill_height = 0.3;
  CHECK(message(s).find("fill_height") != std::string::npos);
  s = {};
  s.threads = 0;
  CHECK(message(s).find("threads") != std::string::npos);
  s = {};
  s.floor_static_friction = -0.5;
  CHECK(message(s).find("floor_static_friction") != std::string::npos);
  s = {};
  s.floor_rolling_friction = std::numeric_limits<double>::quiet_NaN();
  CHECK(message(s).find("floor_rolling_friction") != std::string::npos);
  s = {};
  s.lift_energy_ratio = 0.0;
  CHECK(message(s).find("lift_energy_ratio") != std::string::npos);
  s = {};
  s.lift_time = s.max_time;  // the lift must start before the cap
  CHECK(message(s).find("lift_time") != std::string::npos);
  s.lift_time = 0.0;
  CHECK(message(s).empty());
  CHECK(message(dem::ReposeSettings{}).empty());
  s = {};
  s.max_time = 0.01;  // not at rest by then: no_convergence, never a silent answer
  s = small();
  s.max_time = 0.05;
  try {
    (void)dem::run_repose(s, 1);
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::no_convergence);
    CHECK(std::string(e.what()).find("max_time") != std::string::npos);
  }
}

TEST_CASE("repose: the side silhouette of a packed cone gives its angle", "[dem][repose]") {
  // Spheres of radius R on a square lattice (spacing 2R) filling a cone of half-base a and height
  // a tan(alpha) (every lattice point below the surface), for 25 and 35 degrees: the silhouette
  // angle over 4 views must be the cone's within 0.75 degrees at a = 30 diameters (the lattice's
  // steps are one diameter: at a = 15 diameters the 25-degree cone reads 27.0).
  const double R = 0.002, d = 2.0 * R, a = 0.12;
  auto packed_cone = [&](double alpha, std::vector<double>& pos, std::vector<double>& rad) {
    const double t = std::tan(alpha * std::numbers::pi / 180.0);
    const int m = static_cast<int>(a / d) + 1;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j)
        for (int k = 0; k * d < a * t; ++k) {
          const double x = i * d, y = j * d, z = R + k * d;
          if (z + R > t * (a - std::hypot(x, y))) continue;
          pos.insert(pos.end(), {x, y, z});
          rad.push_back(R);
        }
  };
  for (const double alpha : {25.0, 35.0}) {
    std::vector<double> pos, rad;
    packed_cone(alpha, pos, rad);
    const dem::SilhouetteAngle s = dem::silhouette_angle(pos, rad, d, 0.3, 0.85);
    CAPTURE(alpha, s.mean_deg, s.sd_deg, s.flanks, rad.size());
    CHECK(s.flanks == 8);
    CHECK(std::abs(s.mean_deg - alpha) < 0.75);
  }
  // Grains lying on the floor are not heap, however large: a row of spheres 10 % larger than the
  // bin's diameter (a polydisperse sand's run-out) from the 25-degree cone's foot out to twice its
  // radius, along x, must leave the angle within 0.75 degrees (the foot is where the silhouette
  // drops below the largest grain's diameter, not below the bin's).
  {
    std::vector<double> pos, rad;
    packed_cone(25.0, pos, rad);
    for (double x = a - 2.0 * d; x < 2.0 * a; x += 1.2 * R) {
      pos.insert(pos.end(), {x, 0.0, 1.1 * R});
      rad.push_back(1.1 * R);
    }
    const dem::SilhouetteAngle s = dem::silhouette_angle(pos, rad, d, 0.3, 0.85);
    CAPTURE(s.mean_deg, s.sd_deg, s.flanks);
    CHECK(s.flanks == 8);
    CHECK(std::abs(s.mean_deg - 25.0) < 0.75);
  }
  // Nothing, or a single layer: no flank.
  CHECK(dem::silhouette_angle({}, {}, d, 0.3, 0.85).flanks == 0);
  CHECK(dem::silhouette_angle({0.0, 0.0, 0.5 * R}, {0.5 * R}, d, 0.3, 0.85).flanks == 0);
}

TEST_CASE("repose: counted from the settled height, the coarse fill settles to its target", "[dem][repose]") {
  // The coarse fill of N = pi r^2 h phi / m settles ~11 mm above its 50 mm (looser than phi); counted
  // from that settled height, the second fill must settle within one grain diameter of 50 mm.
  dem::ReposeSettings s = dem::ReposeSettings::coarse();
  s.fill_from_settled = true;
  const dem::ReposeResult r = dem::run_repose(s, 1);
  CAPTURE(r.particles, r.first_fill_height_m, r.fill_height_m);
  CHECK(r.first_fill_height_m > s.fill_height + 2.0 * s.radius);  // the seed's count overfills
  CHECK(r.particles < dem::repose_particle_count(s));
  CHECK(std::abs(r.fill_height_m - s.fill_height) < 2.0 * s.radius);
  CHECK(r.angle_deg > 15.0);
  CHECK(r.angle_deg < 45.0);
}

TEST_CASE("repose: a column prepared with less friction packs denser", "[dem][repose]") {
  // Filled and settled with mu_s 0.3 and no rolling friction, then lifted with the sand's own:
  // counted from the settled height the column holds more spheres (708 -> ~850 at the coarse
  // scale, seed 1) in the same 50 mm. The sand's own values given explicitly change nothing.
  dem::ReposeSettings s = dem::ReposeSettings::coarse();
  s.fill_from_settled = true;
  const dem::ReposeResult own = dem::run_repose(s, 1);
  dem::ReposeSettings same = s;
  same.fill_static_friction = s.static_friction;
  same.fill_rolling_friction = s.rolling_friction;
  CHECK(dem::run_repose(same, 1).angle_deg == own.angle_deg);
  dem::ReposeSettings dense = s;
  dense.fill_static_friction = 0.3;
  dense.fill_rolling_friction = 0.0;
  const dem::ReposeResult r = dem::run_repose(dense, 1);
  CAPTURE(own.particles, r.particles, r.fill_height_m, r.angle_deg);
  CHECK(static_cast<double>(r.particles) > 1.1 * static_cast<double>(own.particles));
  CHECK(std::abs(r.fill_height_m - s.fill_height) < 2.0 * s.radius);
  CHECK(r.angle_deg > 15.0);
  dense.fill_from_settled = false;  // the LIGGGHTS deck prepares with the sand's own friction only
  CHECK_THROWS_AS(dem::export_liggghts_repose(dense, 1, (std::filesystem::temp_directory_path() / "terra_no_deck").string()),
                  terra::error);
}

TEST_CASE("repose: the LIGGGHTS deck starts the lift as the run does", "[dem][repose]") {
  // At rest by the lift's own energy criterion by default, at a stated time with lift_time >= 0,
  // and at once (no settling loop entered) with lift_time = 0.
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("terra_repose_deck_{}", ::getpid());
  auto deck = [&](const dem::ReposeSettings& settings) { return repose_deck(settings, dir); };
  dem::ReposeSettings s = dem::ReposeSettings::coarse();
  const std::string rest = deck(s);
  CHECK(rest.find("variable settled equal \"(v_tnow>=") != std::string::npos);
  s.lift_energy_ratio = 1e-2;  // 100 x the rest criterion: the settle threshold is 100 x higher
  const std::string loose = deck(s);
  auto threshold = [](const std::string& d) {
    const auto at = d.find("&&(v_kin<");
    REQUIRE(at != std::string::npos);
    return std::stod(d.substr(at + 9));
  };
  CHECK(threshold(loose) == Approx(100.0 * threshold(rest)).epsilon(1e-9));
  s.lift_time = 0.1;
  const std::string timed = deck(s);
  CHECK(timed.find("variable settled equal \"v_tnow>=0.1") != std::string::npos);
  CHECK(timed.find("jump SELF settled\n") == std::string::npos);
  s.lift_time = 0.0;
  CHECK(deck(s).find("jump SELF settled\n") != std::string::npos);
  // the law as run: torsion off (LIGGGHTS' default) or on; an Eq. 26 run has no LIGGGHTS counterpart
  CHECK(rest.find("rolling_friction cdt torsionTorque off\n") != std::string::npos);
  CHECK(rest.find("torsionTorque on") == std::string::npos);
  dem::ReposeSettings twist = dem::ReposeSettings::coarse();
  twist.contact = {dem::RollingLaw::cdt, true, dem::TangentialCap::liggghts};
  CHECK(deck(twist).find("torsionTorque off") == std::string::npos);
  std::filesystem::remove_all(dir);
  CHECK_THROWS_WITH(dem::export_liggghts_repose(dem::ReposeSettings::coarse(), 1, dir.string()),
                    Catch::Contains("'rolling_law' = eq26") && Catch::Contains("--rolling-law cdt"));
  CHECK_FALSE(std::filesystem::exists(dir / "in.repose"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("repose: a floor of the same sand has the sand's own contact, in the run and the deck", "[dem][repose]") {
  // Floor::sand is a steel floor whose sand contact is the sand's own e, mu_s, mu_r: with the
  // sand's restitution set to the wall's (so that only the floor's frictions can differ), it is the
  // steel floor given the sand's two frictions, bit for bit.
  dem::ReposeSettings s = dem::ReposeSettings::coarse();
  s.restitution = s.wall_restitution;
  dem::ReposeSettings sand = s;
  sand.floor_contact = dem::ReposeSettings::Floor::sand;
  dem::ReposeSettings stated = s;
  stated.floor_static_friction = s.static_friction;
  stated.floor_rolling_friction = s.rolling_friction;
  const dem::PairProperties fp = dem::repose_floor_pair(sand);
  CHECK(fp.restitution == s.restitution);
  CHECK(fp.friction == s.static_friction);
  CHECK(fp.rolling_friction == s.rolling_friction);
  CHECK(dem::repose_floor_pair(s).friction == s.floor_static_friction);
  CHECK(dem::run_repose(sand, 1).angle_deg == dem::run_repose(stated, 1).angle_deg);

  // The LIGGGHTS deck: the floor is its own atom type 3, with the sand-floor pair in the matrices.
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("terra_repose_floor_{}", ::getpid());
  auto deck = [&](const dem::ReposeSettings& settings) { return repose_deck(settings, dir); };
  dem::ReposeSettings calibrated = dem::ReposeSettings::coarse();
  calibrated.floor_contact = dem::ReposeSettings::Floor::sand;
  const std::string text = deck(calibrated);
  CHECK(text.find("primitive type 3 zplane 0.0") != std::string::npos);
  CHECK(text.find("coefficientFriction peratomtypepair 3 1.89 0.5 1.89 0.5 0.5 0.5 1.89 0.5 0.5\n") != std::string::npos);
  CHECK(text.find("coefficientRestitution peratomtypepair 3 0.638 0.6 0.638 ") != std::string::npos);
  const std::string steel = deck(dem::ReposeSettings::coarse());
  CHECK(steel.find("coefficientFriction peratomtypepair 3 1.89 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5\n") != std::string::npos);
  std::filesystem::remove_all(dir);

  // Each scale's floor is the one whose Table 2 lies nearer the seed's (validation/dem/repose).
  CHECK(dem::ReposeSettings{}.floor_contact == dem::ReposeSettings::Floor::sand);
  CHECK(dem::ReposeSettings::coarse().floor_contact == dem::ReposeSettings::Floor::steel);
  dem::ReposeSettings bad = dem::ReposeSettings::coarse();
  bad.floor_contact = static_cast<dem::ReposeSettings::Floor>(7);
  CHECK_THROWS_WITH(dem::validate(bad), Catch::Contains("floor_contact"));
}
