// The virtual bevameter (dem/bevameter.hpp): the fits recover known parameters from synthetic
// curves, the meshes are closed, bad settings are named, and the smoke-scale run shows the
// physics that could fail (pressure rising with sinkage, the plate-width effect agreeing with the
// sign of k_c, 0 < n < 2, the shear strength rising with the normal stress, a plausible φ).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "terra/dem/bevameter.hpp"
#include "terra/core/error.hpp"

namespace dem = terra::dem;

namespace {

auto temp_path(const std::string& name) -> std::string {
  return (std::filesystem::temp_directory_path() / ("terra_test_bevameter_" + name)).string();
}

/// Deterministic noise in [-1, 1].
auto wobble(std::size_t k) -> double { return std::sin(12.9898 * static_cast<double>(k) + 78.233 * std::sin(0.7 * static_cast<double>(k))); }

auto message_of(const dem::BevameterSettings& s) -> std::string {
  try {
    dem::validate(s);
  } catch (const terra::error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("bevameter: the Bekker, Janosi and Mohr-Coulomb fits recover known parameters", "[dem][bevameter]") {
  SECTION("Bekker: p = (k_c / b + k_phi) z^n over two widths, 2 % noise") {
    const double n = 0.8;
    const double kc = 2.0e4;
    const double kphi = 1.5e6;
    std::vector<dem::SinkageCurve> plates(2);
    plates[0].width_m = 0.05;
    plates[1].width_m = 0.10;
    std::size_t k = 0;
    for (dem::SinkageCurve& c : plates)
      for (double z = 0.0015; z <= 0.04; z += 0.0015) {
        c.sinkage_m.push_back(z);
        c.pressure_Pa.push_back((kc / c.width_m + kphi) * std::pow(z, n) * (1.0 + 0.02 * wobble(k++)));
      }
    const dem::BekkerFit f = dem::fit_bekker(plates, 0.006, 0.04);
    CAPTURE(f.n, f.n_se, f.k_c, f.k_c_se, f.k_phi, f.k_phi_se);
    CHECK(f.n == Approx(n).margin(0.02));
    CHECK(f.k_c == Approx(kc).epsilon(0.15));
    CHECK(f.k_phi == Approx(kphi).epsilon(0.05));
    CHECK(std::abs(f.n - n) < 4.0 * f.n_se);
    CHECK(std::abs(f.k_c - kc) < 4.0 * f.k_c_se);
    CHECK(std::abs(f.k_phi - kphi) < 4.0 * f.k_phi_se);
    CHECK(f.rms_log_residual < 0.03);
    CHECK(f.points == 2 * plates[0].fit_points);
    for (const dem::SinkageCurve& c : plates) CHECK(c.n == Approx(n).margin(0.03));  // each plate alone
    // a negative k_c (the wider plate needs more pressure) is recovered as well
    for (dem::SinkageCurve& c : plates)
      for (std::size_t q = 0; q < c.sinkage_m.size(); ++q) c.pressure_Pa[q] = (-3.0e4 / c.width_m + kphi) * std::pow(c.sinkage_m[q], n);
    CHECK(dem::fit_bekker(plates, 0.006, 0.04).k_c == Approx(-3.0e4).epsilon(1e-6));
  }
  SECTION("Janosi: tau = tau_max (1 - exp(-j/K)), one K, 3 % noise") {
    const double K = 0.006;
    const std::vector<double> tmax{3000.0, 6000.0, 12000.0};
    std::vector<dem::ShearCurve> curves(3);
    std::size_t k = 0;
    for (std::size_t i = 0; i < 3; ++i)
      for (double j = 0.00075; j <= 0.06; j += 0.0015) {
        curves[i].displacement_m.push_back(j);
        curves[i].shear_stress_Pa.push_back(tmax[i] * -std::expm1(-j / K) + 0.03 * tmax[i] * wobble(k++));
      }
    const dem::JanosiFit f = dem::fit_janosi(curves);
    CAPTURE(f.K, f.K_se);
    CHECK(f.K == Approx(K).epsilon(0.05));
    CHECK(std::abs(f.K - K) < 4.0 * f.K_se);
    CHECK_FALSE(f.on_bound);
    for (std::size_t i = 0; i < 3; ++i) CHECK(f.tau_max[i] == Approx(tmax[i]).epsilon(0.02));
    const dem::JanosiFit g = dem::fit_janosi(curves, &tmax);  // the plateaus given
    CHECK(g.fixed_tau_max);
    CHECK(g.K == Approx(K).epsilon(0.05));
    // The given plateaus are used as they are, not refitted: with the true ones the residual is
    // the noise's (3 % of each tau_max times the wobble's RMS, about 0.7: ~170 Pa), with plateaus
    // 10 % low it is several times that.
    CAPTURE(g.rms_residual_Pa, f.rms_residual_Pa);
    CHECK(g.rms_residual_Pa < 0.03 * 12000.0);
    std::vector<double> low;
    for (double t : tmax) low.push_back(0.9 * t);
    const dem::JanosiFit h = dem::fit_janosi(curves, &low);
    CAPTURE(h.rms_residual_Pa, h.K);
    CHECK(h.rms_residual_Pa > 2.0 * g.rms_residual_Pa);
  }
  SECTION("Mohr-Coulomb: c + sigma tan phi, and c held at 0 when the line cuts below the origin") {
    const double deg = std::numbers::pi / 180.0;
    const std::vector<double> sigma{5e3, 10e3, 20e3};
    std::vector<double> tau;
    for (double s : sigma) tau.push_back(500.0 + s * std::tan(35.0 * deg));
    const dem::CoulombFit f = dem::fit_coulomb(sigma, tau, {});
    CHECK(f.c == Approx(500.0).epsilon(1e-9));
    CHECK(f.phi_deg == Approx(35.0).epsilon(1e-9));
    CHECK_FALSE(f.c_on_bound);
    tau = {2800.0, 6600.0, 14100.0};  // a line through −600 Pa at sigma = 0
    const dem::CoulombFit g = dem::fit_coulomb(sigma, tau, {{1e4, 0, 0}, {0, 1e4, 0}, {0, 0, 1e4}});
    CHECK(g.c_on_bound);
    CHECK(g.c == 0.0);
    CHECK(std::isnan(g.c_se));
    CHECK(g.c_free < 0.0);
    double st = 0.0;
    double ss = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      st += sigma[i] * tau[i];
      ss += sigma[i] * sigma[i];
    }
    CHECK(g.phi_deg == Approx(std::atan(st / ss) / deg).epsilon(1e-9));
    CHECK(g.phi_se_deg > 0.0);
  }
}

TEST_CASE("bevameter: the plate and the shear tray are closed meshes, and bad settings are named", "[dem][bevameter]") {
  const dem::BevameterSettings s = dem::BevameterSettings::default_scale();
  const dem::ShearTray tray = dem::make_shear_tray(s, 0.06);
  for (const dem::TriangleMesh* m : {&tray.body, &tray.front, &tray.sides}) {
    const dem::MeshTopology t = dem::build_topology(*m, "tray");
    for (const auto& tri : t.triangles) CHECK(tri.has_neighbour == 7);  // every edge shared: closed
  }
  // three grousers between the end walls at the default scale, and the skins reach the grouser tips
  CHECK(tray.body.triangles.size() == 12 * (5 + 3));
  double low = 0.0;
  for (const dem::Vec3& v : tray.front.vertices) low = std::min(low, v.z);
  CHECK(low == Approx(-s.grouser_height));

  auto bad = [&](auto change, const std::string& field) {
    dem::BevameterSettings b = s;
    change(b);
    const std::string m = message_of(b);
    CAPTURE(m);
    CHECK(m.find(field) != std::string::npos);
    CHECK(m.find("must") != std::string::npos);
  };
  bad([](dem::BevameterSettings& b) { b.plate_widths = {0.05}; }, "plate widths");
  bad([](dem::BevameterSettings& b) { b.plate_widths = {0.05, 0.051}; }, "plate widths");
  bad([](dem::BevameterSettings& b) { b.plate_widths = {0.05, 0.3}; }, "plate width");  // l = 0.6 m > the bin's width
  bad([](dem::BevameterSettings& b) { b.sinkage_speed = -1.0; }, "sinkage speed");
  bad([](dem::BevameterSettings& b) { b.max_sinkage = 0.5; }, "max sinkage");
  bad([](dem::BevameterSettings& b) { b.fit_min_sinkage = 0.03; }, "fit min sinkage");
  bad([](dem::BevameterSettings& b) { b.normal_stresses = {5e3}; }, "normal stresses");
  bad([](dem::BevameterSettings& b) { b.normal_stresses = {5e3, -1.0}; }, "normal stress");
  bad([](dem::BevameterSettings& b) { b.grouser_spacing = 0.001; }, "grouser spacing");
  bad([](dem::BevameterSettings& b) { b.shear_length = 0.8; }, "shear length");
  bad([](dem::BevameterSettings& b) { b.threads = 0; }, "threads");
  bad([](dem::BevameterSettings& b) { b.bed.width = 0.01; }, "field 'width'");
  CHECK(message_of(s).empty());
  CHECK(message_of(dem::BevameterSettings::smoke()).empty());
  CHECK(message_of(dem::BevameterSettings::paper_scale()).empty());
}

TEST_CASE("bevameter: the smoke-scale virtual bevameter", "[dem][bevameter]") {
  dem::BevameterSettings s = dem::BevameterSettings::smoke();
  s.threads = 2;
  const std::string path = temp_path("bed.ckpt");
  const dem::BevameterResult r = dem::run_bevameter(s, 1, path);
  {
    // Deterministic for any thread count (the engine's gather scheme): a short push, 1 and 2 threads.
    dem::BevameterSettings q = s;
    q.max_sinkage = 0.012;
    const dem::SettledBed bed = dem::settle_bed(q.bed, 1, path);
    CAPTURE(r.bed.from_cache, r.bed.checkpoint, bed.checkpoint, dem::bed_key(q.bed, 1));
    CHECK(bed.from_cache);
    const std::vector<dem::PlateSpec> plate{{0.07, q.sinkage_speed, 0.4}};
    const std::vector<dem::SinkageCurve> one = dem::run_plates(q, bed, plate, 1);
    const std::vector<dem::SinkageCurve> two = dem::run_plates(q, bed, plate, 2);
    REQUIRE(one.size() == 1);
    CHECK(one[0].sinkage_m == two[0].sinkage_m);
    CHECK(one[0].pressure_Pa == two[0].pressure_Pa);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".key");
  REQUIRE(r.plates.size() == 2);
  REQUIRE(r.shears.size() == 3);

  // Pressure rises with sinkage: over the fitted range every plate's pressure in the last third
  // is above that in the first third, and each plate's own n is positive.
  for (const dem::SinkageCurve& c : r.plates) {
    double first = 0.0;
    double last = 0.0;
    int nf = 0;
    int nl = 0;
    const double third = (s.max_sinkage - s.fit_min_sinkage) / 3.0;
    for (std::size_t k = 0; k < c.sinkage_m.size(); ++k) {
      if (c.sinkage_m[k] >= s.fit_min_sinkage && c.sinkage_m[k] < s.fit_min_sinkage + third) {
        first += c.pressure_Pa[k];
        ++nf;
      } else if (c.sinkage_m[k] > s.max_sinkage - third && c.sinkage_m[k] <= s.max_sinkage) {
        last += c.pressure_Pa[k];
        ++nl;
      }
    }
    REQUIRE(nf > 0);
    REQUIRE(nl > 0);
    CAPTURE(c.width_m, first / nf, last / nl, c.n);
    CHECK(last / nl > 1.2 * first / nf);
    CHECK(c.n > 0.0);
    CHECK(c.max_inertial_number < 1e-2);  // quasi-static by the stated rule
  }
  // n in (0, 2); the narrow plate needs more pressure than the wide one at the same sinkage exactly
  // when k_c > 0: the fit's sign agrees with the data's mean ln(p_narrow / p_wide).
  CAPTURE(r.bekker.n, r.bekker.k_c, r.bekker.k_phi);
  CHECK(r.bekker.n > 0.0);
  CHECK(r.bekker.n < 2.0);
  CHECK(r.bekker.k_phi > 0.0);
  const dem::SinkageCurve& narrow = r.plates[0].width_m < r.plates[1].width_m ? r.plates[0] : r.plates[1];
  const dem::SinkageCurve& wide = r.plates[0].width_m < r.plates[1].width_m ? r.plates[1] : r.plates[0];
  double log_ratio = 0.0;
  int common = 0;
  for (std::size_t k = 0; k < narrow.sinkage_m.size(); ++k)
    for (std::size_t q = 0; q < wide.sinkage_m.size(); ++q)
      if (std::abs(narrow.sinkage_m[k] - wide.sinkage_m[q]) < 1e-9 && narrow.sinkage_m[k] >= s.fit_min_sinkage &&
          narrow.sinkage_m[k] <= s.max_sinkage && narrow.pressure_Pa[k] > 0.0 && wide.pressure_Pa[q] > 0.0) {
        log_ratio += std::log(narrow.pressure_Pa[k] / wide.pressure_Pa[q]);
        ++common;
      }
  REQUIRE(common > 3);
  CAPTURE(log_ratio / common);
  CHECK((log_ratio > 0.0) == (r.bekker.k_c > 0.0));

  // The servo holds the normal stress; the shear strength rises with it; phi is plausible.
  for (std::size_t i = 0; i < r.shears.size(); ++i) {
    const dem::ShearCurve& c = r.shears[i];
    CAPTURE(i, c.target_normal_stress_Pa, c.normal_stress_Pa, c.peak_shear_stress_Pa);
    CHECK(c.normal_stress_Pa == Approx(c.target_normal_stress_Pa).epsilon(0.03));
    CHECK(c.peak_shear_stress_Pa > 0.0);
    if (i > 0) CHECK(c.peak_shear_stress_Pa > r.shears[i - 1].peak_shear_stress_Pa);
  }
  CAPTURE(r.coulomb.c, r.coulomb.phi_deg, r.janosi.K);
  CHECK(r.coulomb.phi_deg > 20.0);
  CHECK(r.coulomb.phi_deg < 60.0);
  // The Mohr-Coulomb fit is the least-squares line through the three peaks (recomputed here),
  // with c held at 0 exactly when that line cuts below the origin.
  {
    const double n = static_cast<double>(r.shears.size());
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (const dem::ShearCurve& c : r.shears) {
      sx += c.normal_stress_Pa;
      sy += c.peak_shear_stress_Pa;
      sxx += c.normal_stress_Pa * c.normal_stress_Pa;
      sxy += c.normal_stress_Pa * c.peak_shear_stress_Pa;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double intercept = (sy - slope * sx) / n;
    CAPTURE(r.coulomb.c_free, intercept, r.coulomb.phi_free_deg);
    CHECK(r.coulomb.c_free == Approx(intercept).margin(1e-6 * sy / n));
    CHECK(r.coulomb.phi_free_deg == Approx(std::atan(slope) * 180.0 / std::numbers::pi).epsilon(1e-9));
    CHECK(r.coulomb.c_on_bound == (intercept < 0.0));
    CHECK(r.coulomb.c == (r.coulomb.c_on_bound ? 0.0 : r.coulomb.c_free));
  }
  CHECK(r.janosi.K > 0.0);
  CHECK(r.janosi.K < s.shear_travel);
  CHECK(r.bulk_density_kg_m3 > 1000.0);
  CHECK(r.bulk_density_kg_m3 < 1900.0);
}

TEST_CASE("bevameter: a stored run reads back exactly, and NaN, another key and a damaged file are refused",
          "[dem][bevameter]") {
  std::vector<dem::SinkageCurve> plates(2);
  for (std::size_t i = 0; i < 2; ++i) {
    plates[i].width_m = 0.05 * static_cast<double>(i + 1);
    plates[i].sinkage_m = {0.001, 1.0 / 3.0, 2e-300};
    plates[i].pressure_Pa = {1.0 / 7.0, -0.0, 1e300};
    plates[i].steps = 123456789012ULL;
  }
  std::vector<dem::ShearCurve> shears(1);
  shears[0].displacement_m = {0.5};
  shears[0].bulldozing_fraction = std::nan("");  // as run_shears writes a tray whose body carried nothing
  const std::string text = dem::format_run("key 1", {}, plates);
  const std::vector<dem::SinkageCurve> back = dem::parse_plate_run(text, "a.run", "key 1", 2);
  REQUIRE(back.size() == 2);
  CHECK(back[1].width_m == plates[1].width_m);
  CHECK(back[1].sinkage_m == plates[1].sinkage_m);
  CHECK(back[1].pressure_Pa == plates[1].pressure_Pa);
  CHECK(back[1].steps == plates[1].steps);
  CHECK(dem::format_run("key 1", {}, back) == text);
  const std::vector<dem::ShearCurve> sb = dem::parse_shear_run(dem::format_run("k", shears, {}), "s.run", "k", 1);
  REQUIRE(sb.size() == 1);
  CHECK(std::isnan(sb[0].bulldozing_fraction));

  auto refusal = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const terra::error& e) {
      CHECK(e.code() == terra::errc::bad_input);
      return e.what();
    }
    return {};
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(refusal([&] { (void)dem::parse_plate_run(text, "a.run", "key 2", 2); }), Contains("a.run") && Contains("key"));
  CHECK_THAT(refusal([&] { (void)dem::parse_plate_run(text, "a.run", "key 1", 3); }), Contains("a.run"));
  CHECK_THAT(refusal([&] { (void)dem::parse_plate_run(text.substr(0, text.size() - 2), "a.run", "key 1", 2); }),
             Contains("a.run") && Contains("end"));
  for (const char* bad : {" nan", " inf", " -nan", " 1e999"}) {
    std::string t = text;
    const std::size_t at = t.find("pressure_Pa ") + std::string("pressure_Pa").size();
    t.insert(at, bad);
    const std::string m = refusal([&] { (void)dem::parse_plate_run(t, "a.run", "key 1", 2); });
    CAPTURE(bad, m);
    CHECK_THAT(m, Contains("a.run") && Contains("pressure_Pa") && Contains("not a finite number"));
  }
  std::string t = dem::format_run("k", shears, {});
  t.insert(t.find("rise_m") + 6, " nan");  // a NaN where the run never writes one
  CHECK_THAT(refusal([&] { (void)dem::parse_shear_run(t, "s.run", "k", 1); }), Contains("rise_m"));
}
