// The installed component libraries, each called once on a small case whose answer is known:
// terra::reference, terra::autodiff, terra::dem, terra::bevameter, terra::diagnose,
// terra::calibrate and terra::dynamics, through their public headers under <terra/...>
// (terra::dem where the installed terra was built with it: TERRA_CONSUMER_DEM).
#include <terra/autodiff.hpp>
#include <terra/bevameter/fit.hpp>
#include <terra/calibrate/design.hpp>
#ifdef TERRA_CONSUMER_DEM
#include <terra/dem/collision.hpp>
#include <terra/dem/material.hpp>
#include <terra/calibrate/repose.hpp>
#endif
#include <terra/diagnose/diagnose.hpp>
#include <terra/diagnose/fit.hpp>
#include <terra/diagnose/synth.hpp>
#include <terra/dynamics/cases.hpp>
#include <terra/dynamics/launch.hpp>
#include <terra/io/model_file.hpp>
#include <terra/reference.hpp>
#include <terra/terra.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
  if (!ok) ++failures;
}

auto rel(double a, double b) -> double { return std::abs(a - b) / std::abs(b); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string d = argv[1];
  const terra::Model<double> model =
      terra::io::load_model({d + "/soils/dry_sand.toml", d + "/wheels/205_55_R16_slick.toml"}).model;
  const double load = 1000.0, slip = 0.2;
  const terra::WheelState<double> fast = terra::bekker::solve(model, load, slip);

  // terra::reference: the adaptive GSL path agrees with the fast path (models/MODEL.md §12: within 1e-6 relative).
  const terra::WheelState<double> ref = terra::reference::solve(model, load, slip);
  check(rel(ref.drawbar_pull, fast.drawbar_pull) < 1e-6 && rel(ref.sinkage, fast.sinkage) < 1e-6,
        "reference solve matches the fast path");

  // terra::autodiff: d(DP)/d(slip) by AutoDiff against a central difference of the double model.
  {
    const auto m1 = terra::to_gradient<1>(model);
    const auto s = terra::bekker::solve(m1, terra::constant<1>(load), terra::seed<1>(slip, 0));
    const double h = 1e-6;
    const double fd = (terra::bekker::solve(model, load, slip + h).drawbar_pull -
                       terra::bekker::solve(model, load, slip - h).drawbar_pull) / (2.0 * h);
    check(std::abs(s.drawbar_pull.value() - fast.drawbar_pull) <= 1e-9 * std::abs(fast.drawbar_pull) &&
              rel(s.drawbar_pull.derivatives()(0), fd) < 1e-5,
          "autodiff dDP/dslip matches a central difference");
  }

#ifdef TERRA_CONSUMER_DEM
  // terra::dem: pair mixing (seed Eq. 17) and Chung & Ooi Test 1 (glass, R 10 mm, ±10 m/s) against
  // Hertz theory at dt = t_c/50 (validation/dem/README.md: within 0.04 %).
  {
    terra::dem::MaterialTable mt;
    const auto glass = mt.add({48e9, 0.2, 2800.0});
    check(rel(mt.pair(glass, glass).youngs_eff, 48e9 / (2.0 * (1.0 - 0.04))) < 1e-12, "dem pair mixing E*");
    terra::dem::CollisionSetup c;
    c.radius = 0.01;
    c.youngs_modulus = 48e9;
    c.poisson = 0.2;
    c.density = 2800.0;
    c.speed = 20.0;
    const terra::dem::CollisionResult r = terra::dem::collide(c);
    check(rel(r.max_force, r.hertz_max_force) < 4e-4 && rel(r.max_overlap, r.hertz_max_overlap) < 4e-4 &&
              std::abs(r.restitution - 1.0) < 1e-4,
          "dem elastic collision matches Hertz");
  }
  // terra::calibrate_repose: the run store's key of a repose response, the factors read by name.
  {
    const terra::dem::ReposeSettings coarse = terra::dem::ReposeSettings::coarse();
    const terra::calibrate::StoreSettings key = terra::calibrate::repose_store_settings(coarse);
    // every setting a run depends on, the floor, the fill and the lift's start among them
    auto names = [&](const char* k) {
      return std::any_of(key.begin(), key.end(), [&](const auto& kv) { return kv.first == k; });
    };
    check(key.size() == 30 && key.front().first == "repose.restitution" && names("repose.floor_static_friction") && names("repose.floor_contact") &&
              names("repose.fill_static_friction") && names("repose.lift_time"),
          "calibrate_repose store settings");
    const std::vector<terra::calibrate::Factor> f{{"static_friction", 0.4, 2.5}, {"rolling_friction", 0.05, 0.3}};
    check(terra::calibrate::factor_value(f, {1.5, 0.2}, "rolling_friction", 9.0) == 0.2 &&
              terra::calibrate::factor_value(f, {1.5, 0.2}, "restitution", 0.6) == 0.6,
          "calibrate factor_value");
    const terra::calibrate::Response r = terra::calibrate::repose_response(coarse, f);
    check(static_cast<bool>(r), "calibrate_repose response");
  }
#endif

  // terra::bevameter: the joint Bekker fit recovers n, k_c, k_phi from exact samples of two plates.
  {
    const double n = 1.1, k_c = 2.0e4, k_phi = 1.5e6;
    std::vector<terra::bevameter::PlateCurve> plates;
    for (const double b : {0.05, 0.1}) {
      terra::bevameter::PlateCurve p{b, {}, {}};
      for (int i = 1; i <= 10; ++i) {
        const double z = 0.002 * i;
        p.sinkage_m.push_back(z);
        p.pressure_Pa.push_back((k_c / b + k_phi) * std::pow(z, n));
      }
      plates.push_back(p);
    }
    const terra::bevameter::BekkerFit f = terra::bevameter::fit_bekker(plates, 0.0, 1.0);
    check(rel(f.n, n) < 1e-6 && rel(f.k_c, k_c) < 1e-6 && rel(f.k_phi, k_phi) < 1e-6, "bevameter Bekker fit");
  }

  // terra::diagnose: noise-free synthetic data, the exponent n fitted back from a start 10 % off.
  {
    terra::diagnose::SynthOptions so;
    so.loads = {800.0, 1500.0};
    so.slips = {0.05, 0.2, 0.4, 0.6};
    so.noise = 0.0;
    so.write_sigma = false;
    const terra::diagnose::Dataset data = terra::diagnose::synthesize(model, so);
    terra::Model<double> start = model;
    start.soil.n *= 1.1;
    const auto p = terra::diagnose::fit_param(terra::diagnose::Param::n, start, data);
    const terra::diagnose::FitResult r = terra::diagnose::fit(start, {p}, data, terra::diagnose::channel_scales(data),
                                                              terra::diagnose::all_rows(data));
    check(data.rows.size() == 8 && r.converged && rel(r.value.at(0), model.soil.n) < 1e-6, "diagnose fit of n");
  }

  // terra::calibrate: Box–Behnken, 3 factors and 3 centre runs: 12 edge midpoints + 3 centres.
  {
    const Eigen::MatrixXd bb = terra::calibrate::box_behnken(3, 3);
    bool ok = bb.rows() == 15 && bb.cols() == 3;
    for (Eigen::Index i = 0; ok && i < 12; ++i) ok = bb.row(i).cwiseAbs().sum() == 2.0;
    for (Eigen::Index i = 12; ok && i < 15; ++i) ok = bb.row(i).isZero();
    check(ok, "calibrate Box-Behnken design");
  }

  // terra::dynamics: half a second of full torque from a creep (v0 = 0.1 m/s): faster, forward, slipping.
  {
    const terra::dynamics::VehicleParams vp;
    terra::dynamics::IntegrationOptions o;
    o.duration = 0.5;
    const std::vector<terra::dynamics::Sample> s =
        terra::dynamics::simulate(terra::dynamics::Launch(model, vp, terra::dynamics::TorqueStep{1000.0}), o);
    check(s.size() == 501 && s.back().v > vp.v0 && s.back().x > 0.0 && s.back().slip > 0.0,
          "dynamics launch simulation");
  }

  // terra::vehicle: the braking cases and their CSV: a brake step stops the car on the sand.
  {
    terra::dynamics::BrakeSettings bs;
    const terra::dynamics::BrakeRun r = terra::dynamics::run_brake_case(model, bs, terra::dynamics::BrakeCaseKind::step);
    const std::string t = terra::dynamics::brake_table({r}, bs, "consumer");
    check(r.summary.stopped && r.summary.stopping_distance > 0.0 && t.find("step") != std::string::npos, "vehicle braking case");
  }

  std::printf("components consumer: %d failed\n", failures);
  return failures == 0 ? 0 : 1;
}
