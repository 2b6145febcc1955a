// The braked quarter vehicle (terra/dynamics/braking.hpp): the lock, the stop, the convergence of
// the stopping distance with the step, the ABS controller holding its skid, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/dynamics/braking.hpp"
#include "terra/io/model_file.hpp"

using namespace terra;
using namespace terra::dynamics;

namespace {
auto lete() -> Model<double> {
  const std::string d = test::models_dir();
  return io::load_model({d + "/soils/lete_sand.toml", d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"})
      .model;
}
auto vehicle(double v0 = 10.0) -> VehicleParams {
  VehicleParams p;
  p.v0 = v0;
  return p;
}
template <class C>
auto distance(const Model<double>& m, const C& c, double dt) -> BrakeSummary {
  BrakingOptions o;
  o.dt = dt;
  return summarise(simulate(Braking<C>(m, vehicle(), c), o), vehicle().mass);
}
}  // namespace

TEST_CASE("braking: a brake-torque step locks the wheel, which then slides to a stop at the lock's deceleration",
          "[dynamics][braking]") {
  const Model<double> m = lete();
  const Braking<BrakeStep> sys(m, vehicle(), BrakeStep{3000.0});
  BrakingOptions o;
  const std::vector<BrakeSample> run = simulate(sys, o);
  const BrakeSummary s = summarise(run, vehicle().mass);
  REQUIRE(s.stopped);
  REQUIRE(s.lock_time > 0.0);
  CHECK(s.lock_time < 0.05);  // 3000 N m against a wheel of 1.5 kg m^2 spinning at 32 rad/s
  // after the lock: the locked wheel's drawbar pull, constant, decelerates the vehicle to the stop
  const WheelState<double> lock = bekker::solve(m, vehicle().vertical_load(), Slip::from_skid(-1.0));
  const double a = -lock.drawbar_pull / vehicle().mass;
  REQUIRE(a > 0.0);
  std::size_t k = 0;
  while (k < run.size() && !run[k].locked) ++k;
  REQUIRE(k < run.size());
  const BrakeSample& at = run[k];
  CHECK(s.stopping_distance == Approx(at.x + at.v * at.v / (2.0 * a)).epsilon(1e-9));
  CHECK(s.stopping_time == Approx(at.t + at.v / a).epsilon(1e-9));
  CHECK(s.peak_deceleration == Approx(a).epsilon(1e-8));  // two solves of the same point, each to 5e-10 W
  CHECK(s.final_sinkage == Approx(lock.sinkage).epsilon(1e-8));
  for (std::size_t j = k; j < run.size(); ++j) {
    CHECK(run[j].locked);
    CHECK(run[j].omega == 0.0);
    CHECK(run[j].skid == -1.0);
    CHECK(run[j].brake_torque <= 3000.0);
    CHECK(run[j].brake_torque == Approx(-lock.torque));  // the static torque holds the soil's
  }
}

TEST_CASE("braking: the stopping distance converges with the step", "[dynamics][braking]") {
  const Model<double> m = lete();
  for (const int which : {0, 1, 2}) {
    INFO("case " << which);
    std::vector<double> d;
    for (const double dt : {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4}) {
      const BrakeSummary s = which == 0   ? distance(m, BrakeStep{3000.0}, dt)
                             : which == 1 ? distance(m, BrakeRamp{3000.0, 0.5}, dt)
                                          : distance(m, AbsController{}, dt);
      REQUIRE(s.stopped);
      d.push_back(s.stopping_distance);
    }
    // successive differences shrink (at least first order), and the 1 ms step is within 0.1 % of the finest
    for (std::size_t k = 2; k < d.size(); ++k) CHECK(std::abs(d[k] - d[k - 1]) <= 0.6 * std::abs(d[k - 1] - d[k - 2]) + 1e-9);
    CHECK(std::abs(d[2] - d[4]) < 1e-3 * d[4]);
    UNSCOPED_INFO("stopping distances " << d[0] << " " << d[1] << " " << d[2] << " " << d[3] << " " << d[4]);
  }
}

TEST_CASE("braking: the ABS controller holds its skid above the cut-off, and the cases order as physics says",
          "[dynamics][braking]") {
  const Model<double> m = lete();
  AbsController abs;
  abs.target_skid = -0.15;
  const std::vector<BrakeSample> run = simulate(Braking<AbsController>(m, vehicle(), abs));
  double worst = 0.0;
  std::size_t n = 0;
  for (const BrakeSample& q : run) {
    if (q.t < 0.3 || q.v < abs.cutoff_speed + 0.5) continue;
    worst = std::max(worst, std::abs(q.skid - abs.target_skid));
    ++n;
  }
  CHECK(n > 100);
  CHECK(worst < 0.02);
  const BrakeSummary held = summarise(run, vehicle().mass);
  const BrakeSummary lock = distance(m, BrakeStep{3000.0}, 1e-3);
  const BrakeSummary ramp = distance(m, BrakeRamp{3000.0, 0.5}, 1e-3);
  REQUIRE(held.stopped);
  CHECK(held.lock_time > 0.0);  // below the cut-off the wheel locks
  // on sand a locked wheel ploughs: the soil brakes it harder than at 15 % skid, so it stops sooner
  CHECK(lock.stopping_distance < held.stopping_distance);
  CHECK(lock.stopping_distance < ramp.stopping_distance);
  CHECK(lock.peak_sinkage > held.peak_sinkage);
}

TEST_CASE("braking: bad input names the field", "[dynamics][braking][errors]") {
  const Model<double> m = lete();
  CHECK_THROWS_WITH(Braking<BrakeStep>(m, vehicle(), BrakeStep{-1.0}), Catch::Matchers::Contains("brake_torque"));
  AbsController bad;
  bad.target_skid = 0.2;
  CHECK_THROWS_WITH(Braking<AbsController>(m, vehicle(), bad), Catch::Matchers::Contains("target_skid"));
  CHECK_THROWS_WITH(Braking<BrakeStep>(m, vehicle(-1.0), BrakeStep{}), Catch::Matchers::Contains("v0"));
  BrakingOptions o;
  o.dt = 0.0;
  CHECK_THROWS_WITH(simulate(Braking<BrakeStep>(m, vehicle(), BrakeStep{}), o), Catch::Matchers::Contains("dt"));
}
