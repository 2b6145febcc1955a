#include "terra/dem/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>

#include "terra/dem/detail/point_store.hpp"
#include "terra/dem/tire.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::dem {

namespace fs = std::filesystem;

auto point_columns() -> const std::vector<std::string>& {
  static const std::vector<std::string> c{
      "slip",           "seed",        "drawbar_pull_N", "drawbar_pull_sd_N", "vertical_force_N", "vertical_force_sd_N",
      "torque_Nm",      "torque_sd_Nm", "sinkage_m",     "sinkage_sd_m",      "steady_samples",   "lowered_sinkage_m",
      "omega_rad_s",    "particles",   "steps",
      "sinkage_touch_m", "touch_z_m", "drawbar_pull_drift_N", "drawbar_pull_drift_ci_N", "sinkage_drift_m", "sinkage_drift_ci_m",
      "steady",         "wall_seconds"};
  return c;
}

auto point_row(double slip, std::uint64_t seed, const BinResult& r) -> std::vector<double> {
  return {slip,          static_cast<double>(seed), r.drawbar_pull_N,        r.drawbar_pull_sd_N, r.vertical_force_N,
          r.vertical_force_sd_N, r.torque_Nm,  r.torque_sd_Nm, r.sinkage_m, r.sinkage_sd_m,
          static_cast<double>(r.steady_samples), r.lowered_sinkage_m, r.omega_rad_s, static_cast<double>(r.particles),
          static_cast<double>(r.steps), r.sinkage_touch_m, r.touch_z_m, r.pull_drift.drift,
          r.pull_drift.drift_ci, r.sinkage_drift.drift, r.sinkage_drift.drift_ci, r.steady ? 1.0 : 0.0, r.wall_seconds};
}

auto slip_tag(double slip) -> std::string { return fmt::format("{:.3f}", slip); }

auto same_slip(double stored, double asked) -> bool { return std::abs(stored - asked) <= 1e-9; }

// v2 (the sand–rubber contact, the drive's ramp, the start above the touch height, the steady
// test's columns): a store of v1 is refused, naming its file and key (its points were driven from
// an instant start).
auto sweep_key(const BinSettings& s, const TriangleMesh& tire, const std::string& tire_name) -> std::string {
  double r = 0.0;
  for (const Vec3& v : tire.vertices) r = std::max(r, std::hypot(v.x, v.z));
  return fmt::format("terra dem sweep v2; {}; rubber e {} mus {} mur {} E {} nu {} rho {}; tire {} ({} triangles, R {:.6f} m, "
                     "volume {:.9f} m3); speed {}; load {}; mass {}; x {} to {}; lower {} m/s tau {} rest {}; drive tau {} ramp {} s; "
                     "monitor {} s; steady from {}",
                     bed_key(s.sand, 0), s.sand.rubber_restitution, s.sand.rubber_static_friction, s.sand.rubber_rolling_friction,
                     s.sand.rubber_youngs_modulus, s.sand.rubber_poisson, s.sand.rubber_density, tire_name, tire.triangles.size(), r,
                     mesh_volume(tire), s.speed, s.load, s.tire_mass, s.start_x, s.end_x, s.lower_speed, s.lower_time_constant,
                     s.rest_velocity, s.drive_time_constant, s.drive_ramp_time, s.monitor_interval, s.steady_from);
}

auto aggregate_points(const std::vector<std::vector<double>>& rows, const std::vector<double>& slips, std::uint64_t first_seed,
                      int seeds) -> std::vector<SweepPoint> {
  // point_columns: the means, their sd (the touch sinkage's samples spread as the sinkage's), steady
  constexpr std::size_t value_col[5] = {2, 4, 6, 8, 15};
  constexpr std::size_t sd_col[5] = {3, 5, 7, 9, 9};
  constexpr std::size_t steady_col = 21;
  const double lo = static_cast<double>(first_seed), hi = static_cast<double>(first_seed) + seeds;
  std::vector<SweepPoint> points;
  for (double i : slips) {
    SweepPoint p;
    p.slip = i;
    std::vector<const std::vector<double>*> mine;
    for (const auto& row : rows)
      if (same_slip(row[0], i) && row[1] >= lo && row[1] < hi) mine.push_back(&row);
    p.seeds = static_cast<int>(mine.size());
    for (const auto* row : mine) p.steady = p.steady && (*row)[steady_col] > 0.5;
    double* value[5] = {&p.drawbar_pull_N, &p.vertical_force_N, &p.torque_Nm, &p.sinkage_m, &p.sinkage_touch_m};
    double* sd[5] = {&p.drawbar_pull_sd_N, &p.vertical_force_sd_N, &p.torque_sd_Nm, &p.sinkage_sd_m, &p.sinkage_touch_sd_m};
    for (std::size_t q = 0; q < 5; ++q) {
      const std::size_t col = value_col[q];
      double m = 0.0;
      for (const auto* row : mine) m += (*row)[col];
      m /= static_cast<double>(std::max<std::size_t>(mine.size(), 1));
      double ss = 0.0;
      for (const auto* row : mine) ss += ((*row)[col] - m) * ((*row)[col] - m);
      *value[q] = m;
      *sd[q] = mine.size() > 1 ? std::sqrt(ss / static_cast<double>(mine.size() - 1)) : (mine.empty() ? 0.0 : (*mine[0])[sd_col[q]]);
    }
    points.push_back(p);
  }
  return points;
}

namespace {

void check(const SweepSpec& s) {
  const auto num = [](double v) { return fmt::format("{}", v); };
  if (!(s.seeds >= 1 && s.seeds <= 100)) raise_field("seeds", num(s.seeds), "must satisfy 1 <= seeds <= 100");
  if (!(s.threads >= 1 && s.threads <= 1024)) raise_field("threads", num(static_cast<double>(s.threads)), "must satisfy 1 <= threads <= 1024");
  if (s.slips.empty()) raise_field("slips", "[]", "must name at least one slip");
  for (double i : s.slips)
    if (!(i >= 0.0 && i < 1.0)) raise_field("slips", num(i), "must satisfy 0 <= slip < 1");
  if (s.out.empty()) raise_field("out", "''", "must name a directory");
  if (s.work.empty()) raise_field("work", "''", "must name a directory");
  validate(s.base);
}

void make_directory(const std::string& path, const char* field) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path)) raise_field(field, path, "must be a directory that can be created");
}

}  // namespace

auto run_sweep(const SweepSpec& spec, const SweepHooks& hooks) -> SweepResult {
  check(spec);
  make_directory(spec.out, "out");
  make_directory(spec.work, "work");

  // The finished runs (a sweep resumes; without resume every run starts afresh).
  std::unique_ptr<PointStore> store;
  if (spec.resume)
    store = std::make_unique<PointStore>((fs::path(spec.out) / "points.csv").string(), sweep_key(spec.base, spec.tire, spec.tire_name),
                                         point_columns());
  std::vector<SweepJob> jobs;
  for (double i : spec.slips)
    for (int k = 0; k < spec.seeds; ++k) {
      const std::uint64_t seed = spec.first_seed + static_cast<std::uint64_t>(k);
      bool done = false;
      if (store)
        for (const auto& row : store->rows()) done = done || (same_slip(row[0], i) && row[1] == static_cast<double>(seed));
      if (!done) jobs.push_back({i, seed});
    }
  std::atomic<std::size_t> finished{0};
  auto say = [&](const std::string& what) {
    if (hooks.progress) hooks.progress(what, finished.load(), jobs.size());
  };
  auto parallel = [&](std::size_t n, auto&& body) {
    const int inner = static_cast<int>(runtime::threads_per_job(spec.threads, n));
    runtime::for_each_parallel(n, spec.threads, [&](std::size_t k) { body(k, inner); });
  };

  // 1. The settled beds, one per seed (in parallel; each cached in work).
  std::vector<std::uint64_t> seeds;
  for (const SweepJob& j : jobs)
    if (std::find(seeds.begin(), seeds.end(), j.seed) == seeds.end()) seeds.push_back(j.seed);
  std::vector<SettledBed> beds(seeds.size());
  parallel(seeds.size(), [&](std::size_t k, int inner) {
    SandBedSettings sand = spec.base.sand;
    sand.threads = inner;
    const std::string path = (fs::path(spec.work) / fmt::format("bed_{}_seed{}.ckpt", spec.scale, seeds[k])).string();
    beds[k] = settle_bed(sand, seeds[k], path, [&](std::string_view stage, double t) {
      say(fmt::format("dem bin: bed seed {} {} t = {:.3f} s", seeds[k], stage, t));
    });
  });

  // 2. The runs: each one's series committed, its figures (hook) and its row stored before it counts as done.
  SweepResult res;
  res.runs.resize(jobs.size());
  std::mutex hook_lock, store_lock;
  parallel(jobs.size(), [&](std::size_t k, int inner) {
    SweepRun& run = res.runs[k];
    run.job = jobs[k];
    run.settings = spec.base;
    run.settings.slip = jobs[k].slip;
    run.settings.sand.threads = inner;
    const std::size_t b = static_cast<std::size_t>(std::find(seeds.begin(), seeds.end(), jobs[k].seed) - seeds.begin());
    const std::string csv = (fs::path(spec.out) / fmt::format("series_slip{}_seed{}.csv", slip_tag(jobs[k].slip), jobs[k].seed)).string();
    const std::string tmp = csv + ".part";
    // a point in flight is checkpointed beside its series (a store's sweep resumes it after a kill)
    BinCheckpoint ck;
    if (store) {
      ck.path = csv + ".ckpt";
      ck.key = fmt::format("{}; slip {:.17g}; seed {}", sweep_key(spec.base, spec.tire, spec.tire_name), jobs[k].slip, jobs[k].seed);
    }
    run.result = run_bin(run.settings, spec.tire, beds[b], [&](std::string_view stage, double t, double x) {
      say(fmt::format("dem bin: slip {} seed {} {} t = {:.3f} s x = {:.3f} m", jobs[k].slip, jobs[k].seed, stage, t, x));
    }, tmp, ck);
    runtime::commit_durably(tmp, csv);  // the series is complete only once the run is
    if (hooks.finished) {
      const std::lock_guard<std::mutex> lock(hook_lock);
      hooks.finished(run);
    }
    if (store) {
      const std::lock_guard<std::mutex> lock(store_lock);
      store->append(point_row(jobs[k].slip, jobs[k].seed, run.result));
    }
    ++finished;
  });

  // 3. Rows of every run (the stored ones and the new ones), per slip over seeds.
  if (store) {
    res.rows = store->rows();
    res.store = store->path();
  } else {
    for (const SweepRun& r : res.runs) res.rows.push_back(point_row(r.job.slip, r.job.seed, r.result));
  }
  res.resumed = res.rows.size() - res.runs.size();
  res.particles = beds.empty() ? 0 : beds[0].particles;
  res.points = aggregate_points(res.rows, spec.slips, spec.first_seed, spec.seeds);
  if (spec.resume) runtime::write_durably((fs::path(spec.out) / "sweep.csv").string(), sweep_csv_text(res.points));
  return res;
}

}  // namespace terra::dem
