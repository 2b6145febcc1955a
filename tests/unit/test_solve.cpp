// The theta1 solve: residual, warm starts, the buried wheel, skid, and the monotonicity of W(theta1)
// that the bracketed solve relies on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "support.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/validate.hpp"

using namespace terra;

TEST_CASE("the solve meets the load to 5e-10 W (MODEL.md asks 1e-9) and warm starts change nothing", "[solve]") {
  std::mt19937_64 rng(3);
  int tested = 0;
  while (tested < 2000) {
    const test::Case c = test::random_case(rng);
    if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
    const bekker::SlipPoint<double> sp = bekker::at_slip(c.model, c.slip);
    const double W = bekker::resultants(sp, c.theta1).load;
    if (!(W > 0.0)) continue;
    ++tested;
    const bekker::Solution<double> cold = bekker::solve_status(sp, W);
    REQUIRE(cold.status == bekker::SolveStatus::ok);
    CHECK(std::abs(cold.state.load_check - W) <= 5e-10 * W);  // the stopping rule of models/MODEL.md §12
    CHECK(cold.state.iterations <= 12);
    for (double g : {0.5 * c.theta1, 0.9 * c.theta1, 1.1 * c.theta1, std::min(1.5 * c.theta1, bekker::theta1_max)}) {
      bekker::SolveOptions o;
      o.theta1_guess = g;
      const bekker::Solution<double> warm = bekker::solve_status(sp, W, o);
      REQUIRE(warm.status == bekker::SolveStatus::ok);
      CHECK(warm.state.theta1 == Approx(cold.state.theta1).epsilon(1e-9));
      CHECK(std::isfinite(warm.state.drawbar_pull));
    }
  }
}

TEST_CASE("a warm start from the previous slip of a sweep needs few iterations", "[solve]") {
  const Model<double> m = test::default_model();
  double guess = 0.0;
  int total = 0;
  int n = 0;
  for (double i = 0.0; i <= 0.6 + 1e-12; i += 0.01) {
    bekker::SolveOptions o;
    o.theta1_guess = guess;
    const bekker::Solution<double> s = bekker::solve_status(bekker::at_slip(m, i), 1000.0, o);
    REQUIRE(s.status == bekker::SolveStatus::ok);
    if (n > 0) total += s.state.iterations;
    guess = s.state.theta1;
    ++n;
  }
  CHECK(static_cast<double>(total) / (n - 1) <= 3.0);
}

TEST_CASE("a WarmStart cuts a sweep to about 2 evaluations a solve and changes no answer", "[solve][warm]") {
  // Along the benchmark's sweeps (driving 0..0.6, skid -0.6..-0.01, step 0.01) the guess extrapolated
  // from the last three roots leaves one Newton step, whose evaluation meets the tolerance.
  const Model<double> m = test::default_model();
  for (const double sign : {1.0, -1.0}) {
    bekker::WarmStart warm;
    int total = 0;
    int n = 0;
    for (int k = 0; k <= 60; ++k) {
      const double i = sign > 0.0 ? 0.01 * k : -0.01 * (61 - k);
      if (i < -0.6 - 1e-12) continue;
      const bekker::SlipPoint<double> sp = bekker::at_slip(m, i);
      const bekker::Solution<double> s = bekker::solve_status(sp, 1000.0, warm);
      const bekker::Solution<double> cold = bekker::solve_status(sp, 1000.0);
      REQUIRE(s.status == bekker::SolveStatus::ok);
      CHECK(std::abs(s.state.load_check - 1000.0) <= 5e-10 * 1000.0);
      CHECK(s.state.theta1 == Approx(cold.state.theta1).epsilon(1e-9));
      if (warm.count == 3 && k >= 3) {
        total += s.state.iterations;
        ++n;
      }
    }
    INFO("slip sign " << sign);
    REQUIRE(n > 50);
    // measured: 2.00 driving, 2.07 skid (where theta1 bends most, near slip 0, a few take 3)
    CHECK(static_cast<double>(total) / n <= (sign > 0.0 ? 2.0 : 2.1));
  }
}

TEST_CASE("a warm start's slope is only a guess, and the slope a solve reports is W' at its root", "[solve][warm]") {
  // Driving, the warm solve's first step is a chord step with the slope the WarmStart extrapolates:
  // any positive slope still gives the cold answer (more steps where it is far off), and the slope
  // the solve reports (a secant of its last two value passes) is within 1e-5 of a derivative pass.
  const Model<double> m = test::default_model();
  bekker::WarmStart warm;
  double worst_slope = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const double i = 0.01 * k;
    const bekker::SlipPoint<double> sp = bekker::at_slip(m, i);
    const bekker::WarmStart::Guess g = warm.start(1000.0, i);
    const bekker::Solution<double> cold = bekker::solve_status(sp, 1000.0);
    REQUIRE(cold.status == bekker::SolveStatus::ok);
    if (g.theta1 > 0.0) {
      REQUIRE(g.dload_dtheta1 > 0.0);
      for (const double f : {1e-3, 0.1, 0.5, 0.999, 1.001, 2.0, 10.0, 1e3}) {
        bekker::SolveOptions o;
        o.theta1_guess = g.theta1;
        o.dload_dtheta1_guess = f * g.dload_dtheta1;
        const bekker::Solution<double> s = bekker::solve_status(sp, 1000.0, o);
        INFO("slip " << i << ", slope x " << f);
        REQUIRE(s.status == bekker::SolveStatus::ok);
        CHECK(std::abs(s.state.load_check - 1000.0) <= 5e-10 * 1000.0);
        CHECK(s.state.theta1 == Approx(cold.state.theta1).epsilon(1e-9));
        CHECK(s.dload_dtheta1 > 0.0);
      }
    }
    const bekker::Solution<double> s = bekker::solve_status(sp, 1000.0, warm);
    REQUIRE(s.status == bekker::SolveStatus::ok);
    CHECK(s.state.theta1 == Approx(cold.state.theta1).epsilon(1e-9));
    const double exact = bekker::fast_load_dual(sp, s.state.theta1).load.d;
    if (k >= 3) worst_slope = std::max(worst_slope, std::abs(s.dload_dtheta1 - exact) / exact);
  }
  std::printf("warm sweep: reported slope vs a derivative pass at the root, max relative %.2e\n", worst_slope);
  CHECK(worst_slope < 1e-5);
}

TEST_CASE("cold solves take 4 evaluations or fewer on the benchmark's sweeps", "[solve][cold]") {
  // Bekker's closed form, then two Newton steps on log W against log theta1 (models/MODEL.md §12, θ1 solve:
  // measured 3.82 driving, 3.98 skid; 5 with plain Newton steps)
  const Model<double> m = test::default_model();
  for (const double sign : {1.0, -1.0}) {
    int total = 0;
    int n = 0;
    for (int k = sign > 0.0 ? 0 : 1; k <= 60; ++k) {
      const bekker::Solution<double> s = bekker::solve_status(bekker::at_slip(m, sign * 0.01 * k), 1000.0);
      REQUIRE(s.status == bekker::SolveStatus::ok);
      CHECK(std::abs(s.state.load_check - 1000.0) <= 5e-10 * 1000.0);
      total += s.state.iterations;
      ++n;
    }
    INFO("slip sign " << sign);
    CHECK(static_cast<double>(total) / n <= 4.0);
  }
}

TEST_CASE("the first-crossing bound certifies the benchmark's skid scan at most slips", "[solve][certificate]") {
  // models/MODEL.md §12, θ1 solve: with the shear's mobilisation mu the bound certifies all 19 scan points at
  // 53 of the 60 slips -0.6..-0.01 (7 grid points left to evaluate over the sweep; 88 without mu).
  const Model<double> m = test::default_model();
  int left = 0;
  for (int k = 1; k <= 60; ++k) {
    const bekker::SlipPoint<double> sp = bekker::at_slip(m, -0.01 * k);
    const bekker::Solution<double> s = bekker::solve_status(sp, 1000.0);
    REQUIRE(s.status == bekker::SolveStatus::ok);
    const double root = s.state.theta1;
    const bekker::LoadBound bound(sp, root);
    int first = 1;  // the first grid point the bound does not certify, as in the solver's scan
    for (int q = 1; q < bekker::skid_scan_points; ++q) {
      const double u = static_cast<double>(q) / bekker::skid_scan_points;
      const double t = root * 0.5 * u * (1.0 + u);
      if (bound.at(t) < 1000.0) {
        first = q + 1;
        CHECK(bekker::resultants(sp, t).load < 1000.0);  // what it certifies holds
      }
    }
    left += bekker::skid_scan_points - first;
  }
  CHECK(left <= 7);
}

TEST_CASE("a WarmStart on a random path of slips and loads gives the cold answers", "[solve][warm]") {
  // Random walks (small and large steps, repeated and reversed slips, loads changing) on random
  // models: the guess is only a guess, every answer is the cold solve's (the same crossing).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int solves = 0;
  for (int path = 0; path < 60; ++path) {
    const test::Case c = test::random_case(rng);
    if (check_model(c.model)) continue;
    bekker::WarmStart warm;
    double slip = c.slip;
    const double w0 = bekker::resultants(bekker::at_slip(c.model, slip), c.theta1).load;
    if (!(w0 > 0.0)) continue;
    double load = w0;
    for (int k = 0; k < 40; ++k) {
      const double r = u(rng);
      const double step = r < 0.3 ? 1e-6 * (u(rng) - 0.5) : (r < 0.6 ? 0.02 * (u(rng) - 0.5) : (r < 0.7 ? 0.0 : 0.3 * (u(rng) - 0.5)));
      slip = std::clamp(slip + step, -0.9, 0.9);
      if (u(rng) < 0.3) load = w0 * (0.8 + 0.4 * u(rng));
      if (check_operating_point(c.model, load, slip)) continue;
      const bekker::SlipPoint<double> sp = bekker::at_slip(c.model, slip);
      const bekker::Solution<double> s = bekker::solve_status(sp, load, warm);
      const bekker::Solution<double> cold = bekker::solve_status(sp, load);
      REQUIRE(s.status == cold.status);
      if (cold.status != bekker::SolveStatus::ok) continue;
      ++solves;
      CHECK(std::abs(s.state.load_check - load) <= 5e-10 * load);
      CHECK(s.state.theta1 == Approx(cold.state.theta1).epsilon(1e-8));
    }
  }
  CHECK(solves > 1000);
}

TEST_CASE("a load the soil cannot carry is 'wheel buried', never a clamped answer", "[solve][errors]") {
  const Model<double> m = test::default_model();
  const bekker::SlipPoint<double> sp = bekker::at_slip(m, 0.2);
  const double w_max = bekker::resultants(sp, bekker::theta1_max).load;
  const bekker::Solution<double> ok = bekker::solve_status(sp, 0.999 * w_max);
  CHECK(ok.status == bekker::SolveStatus::ok);
  const bekker::Solution<double> buried = bekker::solve_status(sp, 1.001 * w_max);
  CHECK(buried.status == bekker::SolveStatus::wheel_buried);
  CHECK(buried.max_load == Approx(w_max).epsilon(1e-12));
  try {
    (void)bekker::solve(m, 1.001 * w_max, 0.2);
    FAIL("no exception");
  } catch (const terra::error& e) {
    CHECK(e.code() == errc::wheel_buried);
    CHECK(std::string(e.what()).find("wheel buried") != std::string::npos);
  }
}

TEST_CASE("W(theta1) increases wherever it is positive, for the bundled soils across slip", "[solve][monotone]") {
  // The bracketed solve needs one crossing of each load W > 0. In strong skid on cohesive soils
  // the shear lifts a barely sunk wheel (W < 0 at small theta1); past that, W must rise.
  const auto& soils = test::bundled_soils();
  for (std::size_t k = 0; k < soils.models.size(); ++k) {
    for (const char* contact : {"seed_paper", "wong_reece"}) {
      Model<double> m = soils.models[k];
      m.contact = io::load_model({test::soil_files()[k], test::models_dir() + "/wheels/205_55_R16_slick.toml",
                                  test::models_dir() + "/contact/" + contact + ".toml"})
                      .model.contact;
      for (double i = -0.9; i <= 0.9 + 1e-12; i += 0.1) {
        if (check_operating_point(m, 1.0, i)) continue;
        const bekker::SlipPoint<double> sp = bekker::at_slip(m, i);
        double prev = 0.0;
        for (int t = 1; t <= 200; ++t) {
          const double th = bekker::theta1_max * t / 200.0;
          const double w = bekker::resultants(sp, th).load;
          INFO(soils.names[k] << " " << contact << " slip " << i << " theta1 " << th);
          if (w > 0.0 || prev > 0.0) REQUIRE(w > prev);
          prev = w;
        }
      }
    }
  }
}

TEST_CASE("skid: negative slip brakes the wheel and bounds the shear", "[solve]") {
  const Model<double> m = test::default_model();
  const WheelState<double> drive = bekker::solve(m, 1000.0, 0.3);
  const WheelState<double> skid = bekker::solve(m, 1000.0, -0.3);
  CHECK(drive.drawbar_pull > 0.0);
  CHECK(drive.torque > 0.0);
  CHECK(drive.has_efficiency);
  CHECK(skid.drawbar_pull < 0.0);
  CHECK(skid.torque < 0.0);
  CHECK_FALSE(skid.has_efficiency);
  // |tau| <= c + sigma tan(phi): the braking torque is bounded by the shear strength
  CHECK(std::abs(skid.torque) < 2.0 * drive.torque + 1000.0 * m.wheel.radius);
}
