// terra::bevameter (terra/bevameter/{fit,data}.hpp): the Bekker, Janosi and Mohr–Coulomb fits
// recover known soils from synthetic curves — exactly without noise, within their standard
// errors with noise (and the SEs match the scatter over noise draws) — the CSV readers name bad
// cells, and the soil file reads back through terra::io.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "terra/bevameter/data.hpp"
#include "terra/bevameter/fit.hpp"
#include "terra/core/error.hpp"
#include "terra/io/model_file.hpp"

namespace bev = terra::bevameter;
using Catch::Matchers::Contains;

namespace {

// The known soil: Bekker n, k_c, k_phi; Mohr–Coulomb c, phi; Janosi K.
constexpr double n_true = 0.85;
constexpr double kc_true = 2.5e4;    // N/m^(n+1)
constexpr double kphi_true = 1.2e6;  // N/m^(n+2)
constexpr double c_true = 800.0;     // Pa
constexpr double phi_true = 31.0;    // deg
constexpr double K_true = 0.008;     // m
const std::vector<double> widths{0.05, 0.10, 0.15};
const std::vector<double> sigmas{5e3, 10e3, 20e3, 30e3};

auto tau_max_true(double sigma) -> double { return c_true + sigma * std::tan(phi_true * std::numbers::pi / 180.0); }

// Plate curves, z = 1..40 mm, with multiplicative noise exp(N(0, rel)) (the fit is in ln p).
auto plates(double rel, std::mt19937_64& rng) -> std::vector<bev::PlateCurve> {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<bev::PlateCurve> out;
  for (double b : widths) {
    bev::PlateCurve c{b, {}, {}};
    for (int k = 1; k <= 40; ++k) {
      const double z = 0.001 * k;
      c.sinkage_m.push_back(z);
      c.pressure_Pa.push_back((kc_true / b + kphi_true) * std::pow(z, n_true) * std::exp(rel * g(rng)));
    }
    out.push_back(std::move(c));
  }
  return out;
}

// Shear curves, j = 1..60 mm, with additive noise N(0, sd) Pa.
auto shears(double sd, std::mt19937_64& rng) -> std::vector<bev::ShearCurve> {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<bev::ShearCurve> out;
  for (double s : sigmas) {
    bev::ShearCurve c{s, {}, {}};
    for (int k = 1; k <= 60; ++k) {
      const double j = 0.001 * k;
      c.displacement_m.push_back(j);
      c.shear_stress_Pa.push_back(tau_max_true(s) * -std::expm1(-j / K_true) + sd * g(rng));
    }
    out.push_back(std::move(c));
  }
  return out;
}

struct Stat {
  double sum = 0.0, sum2 = 0.0, se2 = 0.0;
  int n = 0;
  void add(double estimate, double truth, double se) {
    sum += estimate - truth;
    sum2 += (estimate - truth) * (estimate - truth);
    se2 += se * se;
    ++n;
  }
  [[nodiscard]] auto scatter() const -> double { return std::sqrt(sum2 / n); }  // RMS error about the truth
  [[nodiscard]] auto rms_se() const -> double { return std::sqrt(se2 / n); }
};

}  // namespace

TEST_CASE("bevameter fit: exact curves give back the soil they were made from", "[bevameter]") {
  std::mt19937_64 rng(1);
  const bev::SoilFit f = bev::fit_soil(plates(0.0, rng), shears(0.0, rng));
  // The Bekker fit is linear least squares in ln p: exact to rounding. K: golden section to 1e-12
  // in ln K on an exact residual: 1e-6 relative stated (the residual is flat to rounding near
  // its minimum). c, phi: through the fitted tau_max.
  CHECK(f.bekker.n == Approx(n_true).epsilon(1e-10));
  CHECK(f.bekker.k_c == Approx(kc_true).epsilon(1e-8));
  CHECK(f.bekker.k_phi == Approx(kphi_true).epsilon(1e-9));
  CHECK(f.bekker.rms_log_residual < 1e-10);
  for (const bev::PlateFit& p : f.bekker.plates) CHECK(p.n == Approx(n_true).epsilon(1e-10));
  CHECK(f.janosi.K == Approx(K_true).epsilon(1e-6));
  CHECK_FALSE(f.janosi.on_bound);
  for (std::size_t i = 0; i < sigmas.size(); ++i) CHECK(f.janosi.tau_max[i] == Approx(tau_max_true(sigmas[i])).epsilon(1e-6));
  CHECK(f.coulomb.c == Approx(c_true).epsilon(1e-5));
  CHECK(f.coulomb.phi_deg == Approx(phi_true).epsilon(1e-6));
  CHECK_FALSE(f.coulomb.c_on_bound);
  // the laws evaluated with the fit are the ones sampled
  CHECK(bev::bekker_pressure(f.bekker, 0.1, 0.02) == Approx((kc_true / 0.1 + kphi_true) * std::pow(0.02, n_true)).epsilon(1e-9));
  CHECK(bev::coulomb_strength(f.coulomb, 1e4) == Approx(tau_max_true(1e4)).epsilon(1e-6));
  const bev::LawCurve j = bev::janosi_curve(f.janosi.tau_max[0], f.janosi.K, 0.06);
  CHECK(j.x.size() == 61);
  CHECK(j.y.front() == 0.0);
  CHECK(j.y.back() == Approx(tau_max_true(sigmas[0]) * -std::expm1(-0.06 / K_true)).epsilon(1e-6));
}

TEST_CASE("bevameter fit: with noise, the soil within its standard errors, and the SEs the scatter's size", "[bevameter]") {
  // 3 % multiplicative noise on p, 150 Pa on tau (1-2 % of the strengths). Over 60 draws: every
  // draw within 4.5 SE (a 7e-6 two-sided chance each, about 2e-3 over the 360 checks); the RMS error
  // over the draws within 0.6-1.5 of the RMS SE for n, k_c, k_phi and K (their SEs are the
  // least-squares ones); for c and phi the SE is the larger of the residual one and the one
  // propagated from the tau_max (conservative: the RMS error at most 1.5 of it, at least 0.3).
  std::mt19937_64 rng(20261217);
  Stat n, kc, kphi, K, c, phi;
  for (int draw = 0; draw < 60; ++draw) {
    const bev::SoilFit f = bev::fit_soil(plates(0.03, rng), shears(150.0, rng));
    CAPTURE(draw, f.bekker.n, f.bekker.n_se, f.bekker.k_c, f.bekker.k_c_se, f.bekker.k_phi, f.bekker.k_phi_se, f.janosi.K,
            f.janosi.K_se, f.coulomb.c, f.coulomb.c_se, f.coulomb.phi_deg, f.coulomb.phi_se_deg);
    REQUIRE_FALSE(f.coulomb.c_on_bound);
    CHECK(std::abs(f.bekker.n - n_true) < 4.5 * f.bekker.n_se);
    CHECK(std::abs(f.bekker.k_c - kc_true) < 4.5 * f.bekker.k_c_se);
    CHECK(std::abs(f.bekker.k_phi - kphi_true) < 4.5 * f.bekker.k_phi_se);
    CHECK(std::abs(f.janosi.K - K_true) < 4.5 * f.janosi.K_se);
    CHECK(std::abs(f.coulomb.c - c_true) < 4.5 * f.coulomb.c_se);
    CHECK(std::abs(f.coulomb.phi_deg - phi_true) < 4.5 * f.coulomb.phi_se_deg);
    n.add(f.bekker.n, n_true, f.bekker.n_se);
    kc.add(f.bekker.k_c, kc_true, f.bekker.k_c_se);
    kphi.add(f.bekker.k_phi, kphi_true, f.bekker.k_phi_se);
    K.add(f.janosi.K, K_true, f.janosi.K_se);
    c.add(f.coulomb.c, c_true, f.coulomb.c_se);
    phi.add(f.coulomb.phi_deg, phi_true, f.coulomb.phi_se_deg);
  }
  for (const Stat* s : {&n, &kc, &kphi, &K}) {
    CAPTURE(s->scatter(), s->rms_se());
    CHECK(s->scatter() > 0.6 * s->rms_se());
    CHECK(s->scatter() < 1.5 * s->rms_se());
  }
  for (const Stat* s : {&c, &phi}) {
    CAPTURE(s->scatter(), s->rms_se());
    CHECK(s->scatter() > 0.3 * s->rms_se());
    CHECK(s->scatter() < 1.5 * s->rms_se());
  }
  // and the fits are close: 3 % noise on 120 samples
  CHECK(std::abs(n.sum / n.n) < 0.01);
  CHECK(std::abs(K.sum / K.n) < 0.02 * K_true);
}

TEST_CASE("bevameter fit: the CSV readers group the rows into curves and name a bad cell", "[bevameter]") {
  const std::string ok =
      "# plate tests, 2026\n"
      "plate_width_m,sinkage_m,pressure_Pa,note\n"
      "0.05,0.01,1000,a\n0.05,0.02,1900,b\n0.1,0.01,800,c\n0.05,0.03,2700,\"x, y\"\n0.1,0.02,1500,d\n0.1,0.03,2200,e\n";
  const std::vector<bev::PlateCurve> p = bev::parse_plate_csv(ok, "plates.csv");
  REQUIRE(p.size() == 2);
  CHECK(p[0].width_m == 0.05);
  CHECK(p[0].sinkage_m == std::vector<double>{0.01, 0.02, 0.03});
  CHECK(p[1].pressure_Pa == std::vector<double>{800, 1500, 2200});
  auto fails = [](const std::string& text, const std::string& what) {
    CAPTURE(text);
    CHECK_THROWS_WITH(bev::parse_plate_csv(text, "p.csv"), Contains(what));
  };
  fails("plate_width_m,sinkage_m\n0.05,0.01\n", "p.csv:1: field 'header'");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01,abc\n", "p.csv:2: field 'pressure_Pa' = 'abc': must be a finite number");
  fails("plate_width_m,sinkage_m,pressure_Pa\n-0.05,0.01,1\n", "p.csv:2: field 'plate_width_m' = '-0.05': must be > 0 (m)");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,-0.01,1\n", "field 'sinkage_m' = '-0.01': must be >= 0 (m)");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01,nan\n", "field 'pressure_Pa' = 'nan'");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01\n", "p.csv: field 'line 2' = 2 cells: must have 3");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01,1\n0.05,0.02,2\n0.05,0.03,3\n",
        "field 'plate_width_m' = 1 distinct value: must have at least two distinct plate widths");
  fails("plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01,1\n0.05,0.02,2\n0.05,0.03,3\n0.1,0.01,1\n",
        "p.csv:5: field 'plate_width_m' = '0.1': must have at least 3 rows (1 found)");
  fails("", "field 'header'");
  CHECK_THROWS_WITH(bev::parse_shear_csv("normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n0,0.01,5\n", "s.csv"),
                    Contains("s.csv:2: field 'normal_stress_Pa' = '0': must be > 0 (Pa)"));
  CHECK_THROWS_WITH(bev::read_plate_csv("/nonexistent/p.csv"), Contains("/nonexistent/p.csv: cannot open"));
  try {
    (void)bev::parse_plate_csv("plate_width_m,sinkage_m,pressure_Pa\n0.05,x,1\n", "p.csv");
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::bad_input);
  }
  bev::FitOptions o;
  o.max_sinkage_m = 0.0;
  CHECK_THROWS_WITH(bev::validate(o), Contains("field 'max_sinkage' = 0: must be > min_sinkage"));
}

TEST_CASE("bevameter fit: the soil file reads back as the model's soil, with the SEs as comments", "[bevameter]") {
  std::mt19937_64 rng(3);
  const bev::SoilFit f = bev::fit_soil(plates(0.01, rng), shears(50.0, rng));
  const std::string text = bev::soil_toml(f, "test sand", "unit test", 1650.0);
  CHECK_THAT(text, Contains("# Joint fit p = (k_c/b + k_phi) z^n"));
  CHECK_THAT(text, Contains(fmt::format("# N/m^(n+1)   +- {:.3g}", f.bekker.k_c_se)));
  const std::string path = "test_bevameter_fit_soil.toml";
  std::ofstream(path) << text;
  const std::string m = TERRA_MODELS_DIR;
  const terra::io::ModelSpec spec =
      terra::io::load_model({path, m + "/wheels/205_55_R16_slick.toml", m + "/contact/seed_paper.toml"});
  std::remove(path.c_str());
  CHECK(spec.info.soil_name == "test sand");
  CHECK(spec.model.soil.n == f.bekker.n);  // the writer's numbers read back exactly
  CHECK(spec.model.soil.k_c == f.bekker.k_c);
  CHECK(spec.model.soil.k_phi == f.bekker.k_phi);
  CHECK(spec.model.soil.cohesion == f.coulomb.c);
  CHECK(spec.model.soil.friction_angle == Approx(f.coulomb.phi_deg * std::numbers::pi / 180.0).epsilon(1e-15));
  CHECK(spec.model.soil.shear_modulus == f.janosi.K);
  CHECK(spec.model.soil.density == 1650.0);
}
