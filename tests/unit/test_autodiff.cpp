// Exact derivatives through the model and the theta1 root with Eigen's AutoDiffScalar, checked
// against central finite differences of the double path (1e-6 relative, per the issue).
#include <catch2/catch.hpp>

#include <cmath>

#include "support.hpp"
#include "terra/autodiff.hpp"
#include "terra/bekker/equilibrium.hpp"

using namespace terra;

namespace {

struct Point {
  const char* soil;
  double load, slip;
};

auto load_soil(const std::string& name) -> Model<double> {
  const std::string d = test::models_dir();
  return io::load_model({d + "/soils/" + name + ".toml", d + "/wheels/205_55_R16_slick.toml",
                         d + "/contact/wong_reece.toml"})
      .model;
}

auto tight() -> bekker::SolveOptions {
  bekker::SolveOptions o;
  o.load_tolerance = 1e-15;
  return o;
}

}  // namespace

TEST_CASE("AutoDiff gives dDP/dslip, dsinkage/dW and dDP/dk_phi equal to central differences", "[autodiff]") {
  const Point points[] = {{"dry_sand", 1000.0, 0.2},  {"dry_sand", 3000.0, -0.3}, {"lete_sand", 2500.0, 0.45},
                          {"sandy_loam", 800.0, 0.05}, {"lunar_nominal", 250.0, 0.6}, {"snow", 150.0, -0.1}};
  for (const Point& pt : points) {
    const Model<double> m = load_soil(pt.soil);
    Model<Gradient<3>> ma = to_gradient<3>(m);
    ma.soil.k_phi = seed<3>(m.soil.k_phi, 2);
    const WheelState<Gradient<3>> s = bekker::solve(ma, seed<3>(pt.load, 1), seed<3>(pt.slip, 0));

    auto f = [&](double slip, double load, double k_phi) {
      Model<double> mm = m;
      mm.soil.k_phi = k_phi;
      return bekker::solve(mm, load, slip, tight());
    };
    const double hs = 1e-5;
    const double hw = 1e-4 * pt.load;
    const double hk = 1e-5 * m.soil.k_phi;
    const double fd_slip =
        (f(pt.slip + hs, pt.load, m.soil.k_phi).drawbar_pull - f(pt.slip - hs, pt.load, m.soil.k_phi).drawbar_pull) /
        (2 * hs);
    const double fd_load =
        (f(pt.slip, pt.load + hw, m.soil.k_phi).sinkage - f(pt.slip, pt.load - hw, m.soil.k_phi).sinkage) / (2 * hw);
    const double fd_kphi = (f(pt.slip, pt.load, m.soil.k_phi + hk).drawbar_pull -
                            f(pt.slip, pt.load, m.soil.k_phi - hk).drawbar_pull) /
                           (2 * hk);
    INFO(pt.soil << " W " << pt.load << " i " << pt.slip);
    CHECK(s.drawbar_pull.value() == Approx(f(pt.slip, pt.load, m.soil.k_phi).drawbar_pull).epsilon(1e-9));
    CHECK(s.drawbar_pull.derivatives()[0] == Approx(fd_slip).epsilon(1e-6));
    CHECK(s.sinkage.derivatives()[1] == Approx(fd_load).epsilon(1e-6));
    CHECK(s.drawbar_pull.derivatives()[2] == Approx(fd_kphi).epsilon(1e-6));
    // sinkage does not depend on the slip's seed slot through anything but the root: finite too
    CHECK(std::isfinite(s.sinkage.derivatives()[0]));
  }
}

TEST_CASE("the forward model differentiates through every effect", "[autodiff]") {
  Model<double> m = load_soil("dry_sand");
  m.wheel.lug_height = 0.008;  // the lug_thrust effect needs lugs
  const double theta1 = 0.5;
  const double slip = 0.3;
  const char* names[] = {"slip_sinkage", "stress_peak_shift", "exit_rebound", "bulldozing", "tread_radius",
                         "slip_shear_modulus", "rate", "lug_thrust", "lug_thrust at 0", "lug_inertia",
                         "lug_inertia at 0"};
  for (int e = 0; e < 11; ++e) {
    Model<Gradient<1>> ma = to_gradient<1>(m);
    ma.speed = 2.0;  // the rate effect's v and lug_inertia's (v_s = v i / (1 - i))
    Gradient<1>* fields[] = {&ma.effects.slip_sinkage, &ma.effects.stress_peak_shift, &ma.effects.exit_rebound,
                             &ma.effects.bulldozing,   &ma.effects.tread_radius,      &ma.effects.slip_shear_modulus,
                             &ma.effects.rate,         &ma.effects.lug_thrust,        &ma.effects.lug_thrust,
                             &ma.effects.lug_inertia,  &ma.effects.lug_inertia};
    // "at 0": the derivative at k = 0, where the plain-double path skips the term
    const double x0[] = {0.1, 0.1, 0.1, 1e5, 0.005, 0.5, 0.4, 0.2, 0.0, 0.01, 0.0};
    *fields[e] = seed<1>(x0[e], 0);
    const WheelState<Gradient<1>> s =
        bekker::state_at(bekker::at_slip(ma, constant<1>(slip)), constant<1>(theta1), constant<1>(1000.0));
    auto fdp = [&](double x) {
      Model<double> mm = m;
      mm.speed = 2.0;
      double* f[] = {&mm.effects.slip_sinkage, &mm.effects.stress_peak_shift, &mm.effects.exit_rebound,
                     &mm.effects.bulldozing,   &mm.effects.tread_radius,      &mm.effects.slip_shear_modulus,
                     &mm.effects.rate,         &mm.effects.lug_thrust,        &mm.effects.lug_thrust,
                     &mm.effects.lug_inertia,  &mm.effects.lug_inertia};
      *f[e] = x;
      return bekker::state_at(bekker::at_slip(mm, slip), theta1, 1000.0).drawbar_pull;
    };
    const double h = x0[e] != 0.0 ? 1e-5 * x0[e] : 1e-6;
    INFO(names[e]);
    const double fd = x0[e] != 0.0 ? (fdp(x0[e] + h) - fdp(x0[e] - h)) / (2 * h) : (fdp(h) - fdp(0.0)) / h;
    CHECK(s.drawbar_pull.derivatives()[0] == Approx(fd).epsilon(1e-6));
    CHECK(s.drawbar_pull.derivatives()[0] != 0.0);
  }
}
