// Quadrature: the Gauss–Legendre tables, the power map, and the convergence study that fixes the
// default order (bekker::default_order, default_power) and the accuracy stated in models/MODEL.md §12.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "support.hpp"
#include "terra/bekker/fast.hpp"
#include "terra/bekker/wheel.hpp"
#include "terra/numerics/simd.hpp"
#include "terra/numerics/gauss_legendre.hpp"
#include "terra/reference.hpp"
#include "terra/validate.hpp"

using namespace terra;

namespace {

template <std::size_t N>
void check_exactness() {
  constexpr auto r = numerics::rule01<N>;
  double wsum = 0.0;
  for (double w : r.w) wsum += w;
  CHECK(wsum == Approx(1.0).epsilon(1e-15));
  for (std::size_t k = 0; k + 1 < N; ++k) CHECK(r.x[k] < r.x[k + 1]);
  for (int deg = 0; deg <= static_cast<int>(2 * N - 1); ++deg) {
    double s = 0.0;
    for (std::size_t k = 0; k < N; ++k) s += r.w[k] * std::pow(r.x[k], deg);
    INFO("N = " << N << ", degree " << deg);
    CHECK(s == Approx(1.0 / (deg + 1)).epsilon(1e-14));
  }
}

template <std::size_t N, int P>
auto power_error(double n) -> double {
  constexpr auto r = numerics::rule01<N, P>;
  double s = 0.0;
  for (std::size_t k = 0; k < N; ++k) s += r.w[k] * std::pow(r.x[k], n);
  return std::abs(s - 1.0 / (n + 1.0)) * (n + 1.0);
}

struct Panel {
  std::vector<bekker::SlipPoint<double>> points;
  std::vector<double> theta1;
  std::vector<bekker::Resultants<double>> ref;
};

// A fixed panel of random operating points across the envelope, with their reference integrals.
auto panel() -> const Panel& {
  static const Panel p = [] {
    Panel q;
    std::mt19937_64 rng(20261212);
    while (q.points.size() < 400) {
      const test::Case c = test::random_case(rng);
      if (check_model(c.model) || check_operating_point(c.model, 1.0, c.slip)) continue;
      q.points.push_back(bekker::at_slip(c.model, c.slip));
      q.theta1.push_back(c.theta1);
      q.ref.push_back(reference::resultants(c.model, c.theta1, c.slip));
    }
    return q;
  }();
  return p;
}

// Largest error over the panel, in the units of the acceptance test: W, H, R relative to |W|,
// T relative to |W| r.
template <std::size_t N, int P>
auto panel_error() -> double {
  const Panel& q = panel();
  double worst = 0.0;
  for (std::size_t k = 0; k < q.points.size(); ++k) {
    const bekker::Resultants<double> r = bekker::resultants<N, P>(q.points[k], q.theta1[k]);
    const bekker::Resultants<double>& e = q.ref[k];
    const double w = std::abs(e.load);
    worst = std::max({worst, std::abs(r.load - e.load) / w, std::abs(r.thrust - e.thrust) / w,
                      std::abs(r.resistance - e.resistance) / w,
                      std::abs(r.torque - e.torque) / (w * q.points[k].radius)});
  }
  return worst;
}

}  // namespace

TEST_CASE("Gauss–Legendre rules integrate polynomials of degree 2N-1 exactly", "[quadrature]") {
  check_exactness<1>();
  check_exactness<2>();
  check_exactness<5>();
  check_exactness<12>();
  check_exactness<20>();
  constexpr auto r2 = numerics::rule01<2>;
  CHECK(r2.x[0] == Approx(0.5 - 0.5 / std::sqrt(3.0)).epsilon(1e-15));
}

TEST_CASE("the power map removes the s^n endpoint singularity", "[quadrature]") {
  for (double n : {0.2, 0.5, 0.79, 1.1, 1.7}) {
    INFO("n = " << n);
    CHECK(power_error<12, 3>(n) < power_error<12, 1>(n));
    CHECK(power_error<12, 2>(n) < power_error<12, 1>(n));
    CHECK(power_error<12, 3>(n) < 1e-7);
    CHECK(power_error<24, 3>(n) < power_error<12, 3>(n) + 1e-15);
  }
}

TEST_CASE("convergence of the rim quadrature picks the default order", "[quadrature][convergence]") {
  // Max error over 400 random operating points (all bundled soils, slip -0.9..0.9, sinkage
  // 1-40 % of r, effects on and off) against QAGS at 1e-12, in units of W (T: of W r).
  const double e4 = panel_error<4, 2>();
  const double e6 = panel_error<6, 2>();
  const double e8 = panel_error<8, 2>();
  const double e10 = panel_error<10, 2>();
  const double e14 = panel_error<14, 2>();
  const double e20 = panel_error<20, 2>();
  const double e28 = panel_error<28, 2>();
  const double p1 = panel_error<14, 1>();
  const double p3 = panel_error<14, 3>();
  std::printf("rim quadrature, max error over the panel (map u^2): N=4 %.2e  N=6 %.2e  N=8 %.2e  N=10 %.2e  "
              "N=14 %.2e  N=20 %.2e  N=28 %.2e;  N=14 with u^1 %.2e, u^3 %.2e\n",
              e4, e6, e8, e10, e14, e20, e28, p1, p3);
  // converges: errors fall steadily with N
  CHECK(e6 < e4 / 5.0);
  CHECK(e10 < e6 / 5.0);
  CHECK(e14 < e10 / 3.0);
  CHECK(e28 < e14 / 3.0);
  // the map earns its keep: u^1 (plain Gauss–Legendre) is far worse; u^3 resolves the singular
  // ends better but the rear region's far-end shear layer worse (a measured trade-off)
  CHECK(e14 < p1 / 10.0);
  // the default order meets the stated accuracy (models/MODEL.md §12: 5e-8 of W) with margin for the 1e-6 goal
  REQUIRE(bekker::default_order == 14);
  REQUIRE(bekker::default_power == 2);
  CHECK(e14 < 5e-8);
}

TEST_CASE("the fast path of the resultants agrees with the generic one", "[quadrature][fast]") {
  // bekker::fast_resultants(_dual), fast_load_dual, FastRim (four rim points at a time, libmvec) against resultants<N, P>()
  // with double and Dual: the same sums in another order and libmvec's last bits, so to round-off
  // (1e-12 of |W| + |H|, the derivatives of |dW| + |dH|: cancellation in the sums costs up to a few
  // hundred ulp), on the panel and at 24 entry angles over (0, pi/2] each.
  INFO("AVX2 fast path on this CPU: " << numerics::simd::available());
  const Panel& q = panel();
  double worst = 0.0;
  double worst_d = 0.0;
  for (std::size_t k = 0; k < q.points.size(); ++k) {
    const bekker::SlipPoint<double>& p = q.points[k];
    const bekker::FastRim<> rim(p);  // the solver's evaluations (driving: nodes made once, scaled)
    for (int a = 0; a <= 24; ++a) {
      const double t = a == 24 ? q.theta1[k] : 1.5707963267948966 * (a + 0.5) / 24.0;
      const auto g = bekker::resultants(p, Dual(t, 1.0));
      const auto f = bekker::fast_resultants_dual(p, t);
      const auto v = bekker::fast_resultants(p, t);
      const auto l = bekker::fast_load_dual(p, t);  // the solver's: dW only, H, R, T values
      const double scale = std::abs(g.load.v) + std::abs(g.thrust.v);
      const double scale_d = std::abs(g.load.d) + std::abs(g.thrust.d);
      for (const auto& [x, y] : {std::pair{g.load, f.load}, std::pair{g.thrust, f.thrust},
                                 std::pair{g.resistance, f.resistance}, std::pair{g.torque / p.radius, f.torque / p.radius}}) {
        worst = std::max(worst, std::abs(x.v - y.v) / scale);
        worst_d = std::max(worst_d, std::abs(x.d - y.d) / scale_d);
      }
      worst = std::max({worst, std::abs(v.load - f.load.v) / scale, std::abs(v.thrust - f.thrust.v) / scale,
                        std::abs(v.resistance - f.resistance.v) / scale,
                        std::abs(v.torque - f.torque.v) / (scale * p.radius), std::abs(l.load.v - g.load.v) / scale,
                        std::abs(l.thrust - g.thrust.v) / scale, std::abs(l.resistance - g.resistance.v) / scale,
                        std::abs(l.torque - g.torque.v) / (scale * p.radius)});
      worst_d = std::max(worst_d, std::abs(l.load.d - g.load.d) / scale_d);
      const auto ru = rim.load_dual(t);
      const auto rv = rim.values(t);
      worst = std::max({worst, std::abs(ru.load.v - g.load.v) / scale, std::abs(ru.thrust - g.thrust.v) / scale,
                        std::abs(ru.resistance - g.resistance.v) / scale,
                        std::abs(ru.torque - g.torque.v) / (scale * p.radius), std::abs(rv.load - g.load.v) / scale,
                        std::abs(rv.thrust - g.thrust.v) / scale, std::abs(rv.resistance - g.resistance.v) / scale,
                        std::abs(rv.torque - g.torque.v) / (scale * p.radius)});
      worst_d = std::max(worst_d, std::abs(ru.load.d - g.load.d) / scale_d);
    }
  }
  std::printf("fast vs generic resultants: max difference %.2e (values), %.2e (dtheta1)\n", worst, worst_d);
  CHECK(worst < 1e-12);
  CHECK(worst_d < 1e-12);
}
