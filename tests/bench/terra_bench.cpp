// terra_bench: how fast the fast path solves theta1 for the load, and how much faster it is than the
// GSL reference path, at the accuracy it reaches against that reference.
//
// Case: 205/55 R16 slick on dry sand (LLL), seed contact (a = 0.5, b = 0, c = 0), W = 1000 N, the 61
// slips 0:0.6:0.01. Benchmarks (all in one run):
//   BM_solve_warm       one solve per iteration, cycling through the slips in order, each warm-started
//                       from a terra::bekker::WarmStart of the previous solves (the guess extrapolated
//                       along the slip from the last three roots; at the wrap 0.6 -> 0 slip 0.6's root)
//   BM_solve_warm_theta1  the same, the guess only the previous solve's theta1
//   BM_solve_cold       the same slips, cold start (Bekker's closed-form sinkage as the guess)
//   BM_solve_reference  terra::reference::solve (QAGS + Brent) at the same slips (default Options)
//   BM_solve_skid_warm, BM_solve_skid_warm_theta1, BM_solve_skid_cold, BM_solve_skid_reference
//                       the same four on the braked wheel: the 60 slips -0.6:0.01:-0.01
//   BM_sweep            61 slips x 3 loads (500, 1000, 2000 N), warm along slip; time per sweep
//   BM_diagnose_20_points      the diagnose workflow with the five MODEL.md §7 effects and one step
//                              (base fit of k_phi, 5-fold cross-validation) on 20 synthetic points x 3
//                              channels with a hidden stress_peak_shift, Jacobians by AutoDiff (the fast path)
//   BM_diagnose_20_points_fd   the same with central-difference Jacobians (the reference path)
//   BM_diagnose_20_points_catalogue           the whole catalogue (five effects and five base-parameter
//                              refits) with forward selection (default options: up to 3 steps, the
//                              candidates of a step on one thread per core), the data's sigma columns
//   BM_diagnose_20_points_catalogue_no_sigma  the same data without sigma columns: each channel's
//                              noise estimated by iterated reweighting (the profile likelihood)
//   BM_diagnose_cmu_rig_27_rows the public CMU rig test (smooth wheel, 27 trials), as validation/diagnose
//   BM_diagnose_rig_27_rows    a rig test: 9 set points from the lock to 0.9 x 3 trials, the load per
//                              trial, pull and sinkage, no sigma (the noise from the replicates),
//                              --fit k_phi,n, the whole catalogue (goal: a 30-row diagnosis < 2 s)
//   BM_vehicle_4_wheels_1kHz   embedding: 4 quarter-vehicle wheels (LETE sand, 205/55 R16, slip
//                              controller at 0.3, 30 kW motor, from 5 m/s) stepped by fixed RK4 at 1 ms for one
//                              simulated second per iteration; counter "real_time_factor"
//   BM_vehicle_adaptive        the same second by the adaptive Dopri5 integration (the reference path)
//   BM_vehicle_4_wheels_1kHz_braking  the same 4 wheels braked from 10 m/s by a PI slip controller
//                              (target slip -0.2, brake torque up to 1000 N m), RK4 at 1 ms, 1 s
//   BM_vehicle_4_wheels_1kHz_braking_to_lock  4 braked wheels (terra/dynamics/braking.hpp) from 10 m/s,
//                              a brake ramp to 3000 N m in 0.5 s: 0.4 s turning braked, then locked
//                              and sliding; RK4 at 1 ms, 1 s; real_time_factor >= 50 is <= 2 % of a core
//   BM_dem_bed_batched, BM_dem_bed_one_by_one  the DEM engine, 100 steps of the settled 20,825-sphere
//                              bed on one thread: contacts in batches (8 or 4 lanes) against one pair
//                              after the other (the same results); counter "particle_steps_per_second"
// Counter "iters": mean W evaluations per solve (WheelState::iterations).
//
// At startup the binary compares fast and reference solves at the 61 slips and prints the largest
// relative theta1 difference; at the end it prints the ratios reference/cold and reference/warm.
// Both go to stdout with the console format and to stderr otherwise, so that
// --benchmark_format=json keeps stdout valid JSON; they are also in the JSON "context" (accuracy)
// and --benchmark_out=F.json works as usual.
#if defined(TERRA_BENCH_DEM_DATA)
#include "terra/dem/bench.hpp"
#endif
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <unistd.h>
#include <vector>

#include "terra/bekker/equilibrium.hpp"
#include "terra/bekker/wheel.hpp"
#include "terra/io/model_file.hpp"
#include "terra/reference.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "terra/dynamics/braking.hpp"
#include "terra/dynamics/launch.hpp"
#include "terra/diagnose/synth.hpp"

namespace {

constexpr int slip_count = 61;  // 0:0.6:0.01
constexpr int skid_count = 60;  // -0.6:0.01:-0.01
constexpr double load_N = 1000.0;
constexpr std::array<double, 3> sweep_loads{500.0, 1000.0, 2000.0};

auto slip_at(int k) -> double { return 0.01 * k; }
auto skid_at(int k) -> double { return -0.01 * (skid_count - k); }

auto bench_model() -> const terra::Model<double>& {
  static const terra::Model<double> m = [] {
    const std::string dir = TERRA_MODELS_DIR;
    return terra::io::load_model({dir + "/soils/dry_sand.toml", dir + "/wheels/205_55_R16_slick.toml",
                                  dir + "/contact/seed_paper.toml"})
        .model;
  }();
  return m;
}

// One fast solve: prepare the slip point and solve (what terra::bekker::solve does, without throwing).
auto fast_solve(const terra::Model<double>& m, double load, double slip, double guess)
    -> terra::bekker::Solution<double> {
  return terra::bekker::solve_status(terra::bekker::at_slip(m, slip), load,
                                     terra::bekker::SolveOptions{guess});
}

// How a solve of run_solves starts: cold, from the previous root alone, or from the WarmStart of the
// previous roots (the guess extrapolated along the slip).
enum class Start { cold, previous_theta1, warm_state };

// One solve per iteration over `count` slips in order, started as `start` says (after the wrap from
// the last slip's root).
void run_solves(benchmark::State& state, Start start, int count, double (*slip)(int)) {
  const auto& m = bench_model();
  terra::bekker::WarmStart warm;
  if (start != Start::cold) {
    for (int k = count - 3; k < count; ++k) {  // as if after a cycle
      terra::bekker::solve_status(terra::bekker::at_slip(m, slip(k)), load_N, warm);
    }
  }
  double theta1 = warm.last[0].theta1;
  int k = 0;
  long long evaluations = 0;
  for (auto _ : state) {
    const auto sol = start == Start::warm_state
                         ? terra::bekker::solve_status(terra::bekker::at_slip(m, slip(k)), load_N, warm)
                         : fast_solve(m, load_N, slip(k), start == Start::previous_theta1 ? theta1 : 0.0);
    benchmark::DoNotOptimize(sol);
    if (sol.status != terra::bekker::SolveStatus::ok) {
      state.SkipWithError("solve failed");
      break;
    }
    theta1 = sol.state.theta1;
    evaluations += sol.state.iterations;
    k = (k + 1 == count) ? 0 : k + 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["iters"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kAvgIterations);
}

void run_reference(benchmark::State& state, int count, double (*slip)(int)) {
  const auto& m = bench_model();
  int k = 0;
  for (auto _ : state) {
    try {
      const auto s = terra::reference::solve(m, load_N, slip(k));
      benchmark::DoNotOptimize(s);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    k = (k + 1 == count) ? 0 : k + 1;
  }
  state.SetItemsProcessed(state.iterations());
  // No "iters": reference::solve does not report its Brent iterations (WheelState::iterations = 0).
}

void BM_solve_warm(benchmark::State& state) { run_solves(state, Start::warm_state, slip_count, slip_at); }
void BM_solve_warm_theta1(benchmark::State& state) { run_solves(state, Start::previous_theta1, slip_count, slip_at); }
void BM_solve_cold(benchmark::State& state) { run_solves(state, Start::cold, slip_count, slip_at); }
void BM_solve_reference(benchmark::State& state) { run_reference(state, slip_count, slip_at); }
void BM_solve_skid_warm(benchmark::State& state) { run_solves(state, Start::warm_state, skid_count, skid_at); }
void BM_solve_skid_warm_theta1(benchmark::State& state) {
  run_solves(state, Start::previous_theta1, skid_count, skid_at);
}
void BM_solve_skid_cold(benchmark::State& state) { run_solves(state, Start::cold, skid_count, skid_at); }
void BM_solve_skid_reference(benchmark::State& state) { run_reference(state, skid_count, skid_at); }

void BM_sweep(benchmark::State& state) {
  const auto& m = bench_model();
  long long evaluations = 0;
  for (auto _ : state) {
    for (const double load : sweep_loads) {
      double theta1 = 0.0;  // cold at the first slip of each load, warm along slip after
      for (int k = 0; k < slip_count; ++k) {
        const auto sol = fast_solve(m, load, slip_at(k), theta1);
        benchmark::DoNotOptimize(sol);
        theta1 = sol.state.theta1;
        evaluations += sol.state.iterations;
      }
    }
  }
  const double solves = static_cast<double>(state.iterations()) * slip_count * static_cast<double>(sweep_loads.size());
  state.SetItemsProcessed(static_cast<int64_t>(solves));
  state.counters["solves"] = static_cast<double>(slip_count * static_cast<int>(sweep_loads.size()));
  state.counters["iters"] = solves > 0.0 ? static_cast<double>(evaluations) / solves : 0.0;
}

auto diagnose_data() -> const terra::diagnose::Dataset& {
  static const terra::diagnose::Dataset d = [] {
    terra::Model<double> truth = bench_model();
    truth.effects.stress_peak_shift = 0.05;
    terra::diagnose::SynthOptions o;
    o.loads = {3000.0, 5000.0};
    for (int k = 0; k < 10; ++k) o.slips.push_back(0.02 + 0.08 * k);
    o.noise = 0.03;
    o.seed = 11;
    return terra::diagnose::synthesize(truth, o);
  }();
  return d;
}

auto diagnose_data_no_sigma() -> const terra::diagnose::Dataset& {
  static const terra::diagnose::Dataset d = [] {
    terra::diagnose::Dataset out = diagnose_data();
    for (auto& r : out.rows) r.sigma = {0.0, 0.0, 0.0};
    return out;
  }();
  return d;
}

void run_diagnose(benchmark::State& state, terra::diagnose::Jacobian j, bool catalogue = false, bool sigma = true) {
  terra::diagnose::DiagnoseOptions o;
  o.fit = {terra::diagnose::Param::k_phi};
  o.fit_options.jacobian = j;
  if (!catalogue) {
    o.candidates.assign(terra::diagnose::candidates.begin(), terra::diagnose::candidates.end());
    o.max_steps = 1;
    o.threads = 1;
  }
  for (auto _ : state) {
    const auto dg = terra::diagnose::diagnose(bench_model(), sigma ? diagnose_data() : diagnose_data_no_sigma(), o);
    if (dg.effect_name() != "stress_peak_shift") {
      state.SkipWithError("diagnose named the wrong effect");
      break;
    }
    benchmark::DoNotOptimize(dg);
  }
}
void BM_diagnose_20_points(benchmark::State& state) { run_diagnose(state, terra::diagnose::Jacobian::autodiff); }
void BM_diagnose_20_points_fd(benchmark::State& state) {
  run_diagnose(state, terra::diagnose::Jacobian::central_difference);
}
void BM_diagnose_20_points_catalogue(benchmark::State& state) {
  run_diagnose(state, terra::diagnose::Jacobian::autodiff, true);
}
void BM_diagnose_20_points_catalogue_no_sigma(benchmark::State& state) {
  run_diagnose(state, terra::diagnose::Jacobian::autodiff, true, false);
}

// A rig test's diagnosis with --fit k_phi,n (the rig acceptance's), labelled with what it names.
void time_rig_diagnosis(benchmark::State& state, const terra::Model<double>& m, const terra::diagnose::Dataset& d) {
  terra::diagnose::DiagnoseOptions o;
  o.fit = {terra::diagnose::Param::k_phi, terra::diagnose::Param::n};
  std::string named;
  for (auto _ : state) {
    const terra::diagnose::Diagnosis dg = terra::diagnose::diagnose(m, d, o);
    named = dg.effect_name();
    benchmark::DoNotOptimize(named);
  }
  state.SetLabel("named " + named);
}

// A rig test of 27 rows (9 set points from the locked wheel to 0.9 x 3 trials, the load measured per
// trial, drawbar pull and sinkage, no sigma: the noise from the replicates), the whole catalogue,
// forward selection, --fit k_phi,n (issue 30: a 30-row diagnosis under 2 s)
void BM_diagnose_rig_27_rows(benchmark::State& state) {
  const std::string dir = TERRA_MODELS_DIR;
  terra::Model<double> m = terra::io::load_model({dir + "/soils/dry_sand.toml", dir + "/wheels/205_55_R16_slick.toml",
                                                  dir + "/contact/seed_paper.toml"})
                               .model;
  terra::Model<double> truth = m;
  truth.effects.two_sided_sinkage = 0.2;
  truth.effects.skid_sinkage = 0.1;
  terra::diagnose::SynthOptions so;
  so.loads = {2000.0};
  so.slips = {-1.0, -0.7, -0.5, -0.2, 0.0, 0.25, 0.5, 0.75, 0.9};
  so.convention = terra::SlipConvention::skid;
  so.replicates = 3;
  so.load_scatter = 0.05;
  so.write_sigma = false;
  so.channels = {true, false, true};
  so.noise = 0.03;
  so.seed = 7;
  const terra::diagnose::Dataset d = terra::diagnose::synthesize(truth, so);
  time_rig_diagnosis(state, m, d);
}

// The public rig test itself (validation/diagnose/cmu_rig_smooth.csv: the CMU testbed's smooth wheel,
// 27 trials from the lock to 0.9, measured loads, drawbar pull and sinkage), its soil and wheel,
// --fit k_phi,n: the slowest real 27-row diagnosis in the repository (two paths of three steps).
void BM_diagnose_cmu_rig_27_rows(benchmark::State& state) {
  const std::string dir = TERRA_MODELS_DIR;
  const std::string valid = dir + "/../validation/diagnose/";
  const terra::Model<double> m = terra::io::load_model({valid + "cmu_smooth_wheel_soil.toml",
                                                        valid + "cmu_rig_smooth_wheel.toml",
                                                        dir + "/contact/seed_paper.toml"})
                                     .model;
  const terra::diagnose::Dataset d = terra::diagnose::read_dataset(valid + "cmu_rig_smooth.csv");
  time_rig_diagnosis(state, m, d);
}

auto vehicle_model() -> const terra::Model<double>& {
  static const terra::Model<double> m = [] {
    const std::string dir = TERRA_MODELS_DIR;
    return terra::io::load_model({dir + "/soils/lete_sand.toml", dir + "/wheels/205_55_R16_slick.toml",
                                  dir + "/contact/seed_paper.toml"})
        .model;
  }();
  return m;
}

auto vehicle_wheel() -> terra::dynamics::Launch<terra::dynamics::SlipController> {
  terra::dynamics::VehicleParams vp;
  vp.motor_power = 30e3;
  vp.v0 = 5.0;  // driving, not creeping: at creep speed the slip's time constant is below 1 ms
  return {vehicle_model(), vp, terra::dynamics::SlipController{0.3, 1000.0, 2000.0, 20000.0}};
}

// Braking: PI control of the slip towards a negative target, the torque limited to [-T_max, 0]
// (the same anti-windup as terra::dynamics::SlipController, mirrored).
struct BrakeController {
  double target_slip = -0.2;
  double t_max = 1000.0;
  double kp = 2000.0;
  double ki = 20000.0;
  [[nodiscard]] auto unlimited(double slip, double z) const noexcept -> double { return kp * (target_slip - slip) + ki * z; }
  [[nodiscard]] auto torque(double /*t*/, double slip, double z) const noexcept -> double {
    return std::clamp(unlimited(slip, z), -t_max, 0.0);
  }
  [[nodiscard]] auto integral_rate(double /*t*/, double slip, double z) const noexcept -> double {
    const double e = target_slip - slip;
    const double u = unlimited(slip, z);
    if ((u <= -t_max && e < 0.0) || (u >= 0.0 && e > 0.0)) return 0.0;
    return e;
  }
  [[nodiscard]] auto check() const noexcept -> std::optional<terra::Violation> { return std::nullopt; }
};

auto braking_wheel() -> terra::dynamics::Launch<BrakeController> {
  terra::dynamics::VehicleParams vp;
  vp.v0 = 10.0;  // about 4 m/s lost in the simulated second; below ~2 m/s the slip's time constant nears 1 ms
  return {vehicle_model(), vp, BrakeController{}};
}

template <class Wheel>
void run_vehicle(benchmark::State& state, const std::array<Wheel, 4>& wheels) {
  for (auto _ : state) {
    std::array<terra::dynamics::State, 4> s{};
    for (std::size_t w = 0; w < 4; ++w) s[w] = wheels[w].initial_state();
    try {
      for (int k = 0; k < 1000; ++k)
        for (std::size_t w = 0; w < 4; ++w) wheels[w].step(s[w], 1e-3 * k, 1e-3);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    benchmark::DoNotOptimize(s);
  }
  // one iteration simulates 1 s: the real-time factor is 1 s over the time per iteration
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_vehicle_4_wheels_1kHz(benchmark::State& state) {
  run_vehicle(state, std::array<terra::dynamics::Launch<terra::dynamics::SlipController>, 4>{
                         vehicle_wheel(), vehicle_wheel(), vehicle_wheel(), vehicle_wheel()});
}
void BM_vehicle_4_wheels_1kHz_braking(benchmark::State& state) {
  run_vehicle(state, std::array<terra::dynamics::Launch<BrakeController>, 4>{braking_wheel(), braking_wheel(),
                                                                              braking_wheel(), braking_wheel()});
}

// 4 wheels braked from 10 m/s to the lock: a brake-torque ramp to 3000 N m in 0.5 s (the wheel turns
// braked, its skid growing, for 0.4 s, then locks and slides), stepped by fixed RK4 at 1 ms for one
// simulated second (terra::dynamics::Braking::step: the lock and the stop found within the step)
void BM_vehicle_4_wheels_1kHz_braking_to_lock(benchmark::State& state) {
  terra::dynamics::VehicleParams vp;
  vp.v0 = 10.0;
  auto make = [&] {
    return terra::dynamics::Braking<terra::dynamics::BrakeRamp>(vehicle_model(), vp, terra::dynamics::BrakeRamp{3000.0, 0.5});
  };
  const std::array<terra::dynamics::Braking<terra::dynamics::BrakeRamp>, 4> wheels{make(), make(), make(), make()};
  bool locked = false;
  for (auto _ : state) {
    std::array<terra::dynamics::BrakeState, 4> s{};
    for (std::size_t w = 0; w < 4; ++w) s[w] = wheels[w].initial_state();
    try {
      for (int k = 0; k < 1000; ++k)
        for (std::size_t w = 0; w < 4; ++w) wheels[w].step(s[w], 1e-3);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    locked = s[0].locked;
    benchmark::DoNotOptimize(s);
  }
  if (!locked) state.SkipWithError("the wheel did not lock within the simulated second");
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_vehicle_adaptive(benchmark::State& state) {
  terra::dynamics::IntegrationOptions o;
  o.duration = 1.0;
  const auto wheel = vehicle_wheel();
  for (auto _ : state) {
    for (int w = 0; w < 4; ++w) {
      const auto samples = terra::dynamics::simulate(wheel, o);
      benchmark::DoNotOptimize(samples);
    }
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

#if defined(TERRA_BENCH_DEM_DATA)
// The DEM engine on the settled 20,825-sphere bed of validation/dem/bench (`terra dem bench`'s
// case), 100 steps an iteration on one thread, timed without reading the bed: the contacts in
// batches, 8 or 4 lanes as the CPU has (the fast path), and one pair after the other (the
// reference path, the same results to the bit). Counter "particle_steps_per_second".
constexpr long long dem_steps = 100;
std::size_t dem_particles = 0;  // the bed's, as the last run read it (for the summary line)
void run_dem(benchmark::State& state, bool batch) {
  terra::dem::BenchSettings s;
  s.data = TERRA_BENCH_DEM_DATA;
  s.steps = dem_steps;
  s.batch = batch;
  double seconds = 0.0;
  double particle_steps = 0.0;
  for (auto _ : state) {
    const terra::dem::BenchResult r = terra::dem::run_bench(s);
    state.SetIterationTime(r.seconds);
    seconds += r.seconds;
    particle_steps += static_cast<double>(r.particles) * static_cast<double>(s.steps);
    dem_particles = r.particles;
  }
  state.counters["particle_steps_per_second"] = particle_steps / seconds;
}
void BM_dem_bed_batched(benchmark::State& state) { run_dem(state, true); }
void BM_dem_bed_one_by_one(benchmark::State& state) { run_dem(state, false); }
BENCHMARK(BM_dem_bed_batched)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_dem_bed_one_by_one)->Unit(benchmark::kMillisecond)->UseManualTime();
#endif

BENCHMARK(BM_solve_warm)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_warm_theta1)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_cold)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_reference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_solve_skid_warm)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_skid_warm_theta1)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_skid_cold)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_solve_skid_reference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_diagnose_20_points)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_diagnose_20_points_fd)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_diagnose_20_points_catalogue)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_diagnose_20_points_catalogue_no_sigma)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_diagnose_rig_27_rows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_diagnose_cmu_rig_27_rows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_vehicle_4_wheels_1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vehicle_4_wheels_1kHz_braking)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vehicle_4_wheels_1kHz_braking_to_lock)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vehicle_adaptive)->Unit(benchmark::kMillisecond);

// Delegates to the reporter the format flag asks for, and records each benchmark's real time per
// iteration (as the console shows it) for the ratios printed at the end: the median aggregate when
// there are repetitions, else the mean over its iteration runs. For the solve benchmarks one
// iteration is one solve.
class RecordingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit RecordingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner) : inner_(std::move(inner)) {}

  auto ReportContext(const Context& context) -> bool override { return inner_->ReportContext(context); }

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) {
        continue;
      }
      const double seconds = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const std::string& name = r.run_name.function_name;
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        auto& acc = mean_[name];
        acc.first += seconds;
        acc.second += 1;
      } else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        median_[name] = seconds;
      }
    }
    inner_->ReportRuns(runs);
  }

  void Finalize() override { inner_->Finalize(); }

  /// Real seconds per iteration of a benchmark, or NaN when it did not run.
  [[nodiscard]] auto seconds_per_iteration(const std::string& name) const -> double {
    if (const auto m = median_.find(name); m != median_.end()) {
      return m->second;
    }
    const auto it = mean_.find(name);
    return it == mean_.end() ? std::nan("") : it->second.first / it->second.second;
  }

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::string, std::pair<double, int>> mean_;
  std::map<std::string, double> median_;
};

// The display format as --benchmark_format (or BENCHMARK_FORMAT) gives it; Initialize removes the
// flag from argv, so read it first.
auto display_format(int argc, char** argv) -> std::string {
  std::string fmt = "console";
  if (const char* env = std::getenv("BENCHMARK_FORMAT"); env != nullptr && *env != '\0') {
    fmt = env;
  }
  const std::string key = "--benchmark_format=";
  for (int a = 1; a < argc; ++a) {
    if (std::strncmp(argv[a], key.c_str(), key.size()) == 0) {
      fmt = argv[a] + key.size();
    }
  }
  return fmt;
}

auto make_display_reporter(const std::string& fmt) -> std::unique_ptr<benchmark::BenchmarkReporter> {
  if (fmt == "json") {
    return std::make_unique<benchmark::JSONReporter>();
  }
  if (fmt == "csv") {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    return std::make_unique<benchmark::CSVReporter>();
#pragma GCC diagnostic pop
  }
  const bool tty = isatty(fileno(stdout)) != 0;
  return std::make_unique<benchmark::ConsoleReporter>(tty ? benchmark::ConsoleReporter::OO_ColorTabular
                                                          : benchmark::ConsoleReporter::OO_Tabular);
}

struct Accuracy {
  double theta1_rel = 0.0;   // max |Δθ1| / θ1_ref
  double theta1_slip = 0.0;  // where
  double torque_rel = 0.0;   // max |ΔT| / T_ref
  double dp_over_w = 0.0;    // max |ΔDP| / W
  double load_rel = 0.0;     // max |W_check − W| / W of the fast solve
};

// Fast (warm along slip, as in a sweep) against reference at the slips.
auto check_accuracy(int count, double (*slip_of)(int)) -> Accuracy {
  const auto& m = bench_model();
  Accuracy a;
  double theta1 = 0.0;
  for (int k = 0; k < count; ++k) {
    const double slip = slip_of(k);
    const auto fast = fast_solve(m, load_N, slip, theta1);
    if (fast.status != terra::bekker::SolveStatus::ok) {
      std::fprintf(stderr, "terra_bench: fast solve failed at slip %.2f\n", slip);
      std::exit(1);
    }
    theta1 = fast.state.theta1;
    const auto ref = terra::reference::solve(m, load_N, slip);
    const double d_theta = std::abs(fast.state.theta1 - ref.theta1) / ref.theta1;
    if (d_theta > a.theta1_rel) {
      a.theta1_rel = d_theta;
      a.theta1_slip = slip;
    }
    a.torque_rel = std::max(a.torque_rel, std::abs(fast.state.torque - ref.torque) / std::abs(ref.torque));
    a.dp_over_w = std::max(a.dp_over_w, std::abs(fast.state.drawbar_pull - ref.drawbar_pull) / load_N);
    a.load_rel = std::max(a.load_rel, std::abs(fast.state.load_check - load_N) / load_N);
  }
  return a;
}

}  // namespace

auto main(int argc, char** argv) -> int {
  const std::string fmt = display_format(argc, argv);
  std::FILE* const notes = (fmt == "console") ? stdout : stderr;  // keep JSON/CSV on stdout clean

  const Accuracy acc = check_accuracy(slip_count, slip_at);
  const Accuracy acc_skid = check_accuracy(skid_count, skid_at);
  char line[256];
  std::snprintf(line, sizeof line, "%.3e", acc.theta1_rel);
  benchmark::AddCustomContext("accuracy_max_rel_theta1", line);
  std::snprintf(line, sizeof line, "%.3e", acc_skid.theta1_rel);
  benchmark::AddCustomContext("accuracy_skid_max_rel_theta1", line);
  std::fprintf(notes,
               "case: 205/55 R16 slick, dry sand (LLL), seed contact, W = %.0f N, slips 0:0.6:0.01 (%d), "
               "skid -0.6:0.01:-0.01 (%d)\n",
               load_N, slip_count, skid_count);
  for (const auto& [label, a] : {std::pair{"driving", acc}, std::pair{"skid", acc_skid}}) {
    std::fprintf(notes,
                 "accuracy fast vs reference (%s): max |dtheta1|/theta1 = %.3e (at slip %.2f), "
                 "max |dT|/T = %.3e, max |dDP|/W = %.3e, max |W(theta1)-W|/W = %.1e\n",
                 label, a.theta1_rel, a.theta1_slip, a.torque_rel, a.dp_over_w, a.load_rel);
  }
  std::fflush(notes);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  RecordingReporter reporter(make_display_reporter(fmt));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double warm = reporter.seconds_per_iteration("BM_solve_warm");
  const double cold = reporter.seconds_per_iteration("BM_solve_cold");
  const double ref = reporter.seconds_per_iteration("BM_solve_reference");
  std::fflush(stdout);
  // "what: a ns, b ns, c us" with the parts that ran (a --benchmark_filter may skip some)
  auto times = [&](const char* what, double w, double c, double r) {
    std::string parts;
    auto part = [&](const char* name, double v, double scale, const char* unit) {
      if (!std::isfinite(v)) return;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%s %.1f %s", parts.empty() ? "" : ", ", name, v * scale, unit);
      parts += buf;
    };
    part("warm", w, 1e9, "ns");
    part("cold", c, 1e9, "ns");
    part("reference", r, 1e6, "us");
    if (!parts.empty()) std::fprintf(notes, "%s: %s\n", what, parts.c_str());
  };
  times("per solve", warm, cold, ref);
  if (std::isfinite(ref) && std::isfinite(cold)) {
    std::fprintf(notes, "ratio reference/cold = %.1fx\n", ref / cold);
  }
  if (std::isfinite(ref) && std::isfinite(warm)) {
    std::fprintf(notes, "ratio reference/warm = %.1fx\n", ref / warm);
  }
  const double skid_warm = reporter.seconds_per_iteration("BM_solve_skid_warm");
  const double skid_cold = reporter.seconds_per_iteration("BM_solve_skid_cold");
  const double skid_ref = reporter.seconds_per_iteration("BM_solve_skid_reference");
  times("per skid solve", skid_warm, skid_cold, skid_ref);
  if (std::isfinite(skid_ref) && std::isfinite(skid_warm)) {
    std::fprintf(notes, "ratio skid reference/cold = %.1fx, reference/warm = %.1fx\n", skid_ref / skid_cold,
                 skid_ref / skid_warm);
  }
  const double dg = reporter.seconds_per_iteration("BM_diagnose_20_points");
  const double dg_fd = reporter.seconds_per_iteration("BM_diagnose_20_points_fd");
  if (std::isfinite(dg)) std::fprintf(notes, "diagnose, 20 points, five effects: %.1f ms (goal < 10 s)\n", dg * 1e3);
  const double dg_cat = reporter.seconds_per_iteration("BM_diagnose_20_points_catalogue");
  const double dg_ns = reporter.seconds_per_iteration("BM_diagnose_20_points_catalogue_no_sigma");
  if (std::isfinite(dg_cat))
    std::fprintf(notes, "diagnose, 20 points, whole catalogue and forward selection: %.1f ms (goal < 2 s)\n",
                 dg_cat * 1e3);
  if (std::isfinite(dg_ns))
    std::fprintf(notes, "diagnose, 20 points, whole catalogue, noise estimated: %.1f ms (goal < 2 s)\n", dg_ns * 1e3);
  if (std::isfinite(dg) && std::isfinite(dg_fd))
    std::fprintf(notes, "ratio diagnose central-difference/AutoDiff = %.2fx\n", dg_fd / dg);
  const double veh = reporter.seconds_per_iteration("BM_vehicle_4_wheels_1kHz");
  const double veh_ad = reporter.seconds_per_iteration("BM_vehicle_adaptive");
  if (std::isfinite(veh))
    std::fprintf(notes, "4 wheels at 1 kHz (RK4): %.1f ms per simulated second, real-time factor %.0f, %.2f %% of a core\n",
                 veh * 1e3, 1.0 / veh, 100.0 * veh);
  const double veh_brake = reporter.seconds_per_iteration("BM_vehicle_4_wheels_1kHz_braking");
  if (std::isfinite(veh_brake))
    std::fprintf(notes, "4 wheels at 1 kHz braking (RK4): %.1f ms per simulated second, %.2f %% of a core\n",
                 veh_brake * 1e3, 100.0 * veh_brake);
  const double veh_lock = reporter.seconds_per_iteration("BM_vehicle_4_wheels_1kHz_braking_to_lock");
  if (std::isfinite(veh_lock))
    std::fprintf(notes, "4 wheels at 1 kHz braking to the lock (RK4): %.1f ms per simulated second, %.2f %% of a core\n",
                 veh_lock * 1e3, 100.0 * veh_lock);
  if (std::isfinite(veh) && std::isfinite(veh_ad))
    std::fprintf(notes, "ratio adaptive Dopri5 / fixed RK4 = %.2fx\n", veh_ad / veh);
#if defined(TERRA_BENCH_DEM_DATA)
  const double dem_batch = reporter.seconds_per_iteration("BM_dem_bed_batched");
  const double dem_one = reporter.seconds_per_iteration("BM_dem_bed_one_by_one");
  const double dem_work = static_cast<double>(dem_particles) * static_cast<double>(dem_steps);
  if (std::isfinite(dem_batch) && std::isfinite(dem_one))
    std::fprintf(notes, "DEM bed, %zu spheres, 1 thread: %.3g particle-steps/s in batches, %.3g one by one, ratio %.2fx\n",
                 dem_particles, dem_work / dem_batch, dem_work / dem_one, dem_one / dem_batch);
#endif
  return 0;
}
