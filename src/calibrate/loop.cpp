// The calibration closed loop (seed §3.3): path of steepest ascent → Box–Behnken on the best level →
// quadratic surface → optimum for the target → verification; runs stored as they finish, resumed,
// run on a pool of threads.
#include "terra/calibrate/loop.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>

#include "common/hash.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::calibrate {
namespace {

using Clock = std::chrono::steady_clock;

auto idx(std::size_t i) -> Eigen::Index { return static_cast<Eigen::Index>(i); }

auto splitmix64(std::uint64_t x) -> std::uint64_t {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

using hash::fnv1a;

auto num(double v) -> std::string { return fmt::format("{}", v); }  // shortest round trip

// One run to do: its key (phase, index, replicate, factors, seed).
struct Task {
  RunKey key;
};

// Runs batches of tasks on `jobs` threads, through the store, reporting progress.
class Runner {
 public:
  Runner(const Response& response, RunStore& store, const LoopOptions& o, const LoopProgressFn& progress)
      : response_(response), store_(store), jobs_(std::max<std::size_t>(o.jobs, 1)), progress_(progress),
        start_(Clock::now()) {}

  void plan(std::size_t more) { total_ += more; }
  [[nodiscard]] auto runs() const -> std::size_t { return done_; }
  [[nodiscard]] auto resumed() const -> std::size_t { return resumed_; }

  // The values of `tasks`, in their order: stored ones read back, the others run and stored.
  auto batch(std::string_view phase, const std::vector<Task>& tasks) -> std::vector<double> {
    std::vector<double> out(tasks.size(), 0.0);
    std::vector<std::size_t> todo;
    phase_ = phase;
    phase_done_ = 0;
    phase_total_ = tasks.size();
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if (const std::optional<double> v = store_.find(tasks[i].key)) {
        out[i] = *v;
        ++phase_done_;
        ++done_;
        ++resumed_;
      } else {
        todo.push_back(i);
      }
    }
    report();
    if (todo.empty()) return out;

    // After a failed run no further run starts; the failure of the earliest run is rethrown.
    runtime::for_each_parallel(todo.size(), jobs_, [&](std::size_t k) {
      const std::size_t n = todo[k];
      const Task& t = tasks[n];
      const Clock::time_point t0 = Clock::now();
      const double v = run_one(t);
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      store_.append({t.key, v, wall});  // stored (fsync'ed) before the run counts as done
      const std::lock_guard<std::mutex> lock(mutex_);
      out[n] = v;
      ++phase_done_;
      ++done_;
      ++computed_;
      last_ = v;
      report_locked();
    }, runtime::on_error::stop);
    return out;
  }

 private:
  const Response& response_;
  RunStore& store_;
  std::size_t jobs_;
  const LoopProgressFn& progress_;
  Clock::time_point start_;
  std::optional<Clock::time_point> first_compute_;
  std::mutex mutex_;
  std::string_view phase_;
  std::size_t phase_done_ = 0, phase_total_ = 0, done_ = 0, total_ = 0, resumed_ = 0, computed_ = 0;
  std::optional<double> last_;

  auto run_one(const Task& t) -> double {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!first_compute_) first_compute_ = Clock::now();
    }
    double v = 0.0;
    try {
      v = response_(t.key.factors, t.key.seed);
    } catch (const error& e) {
      raise(e.code(), fmt::format("{} run {} (seed {}, factors {}): {}", t.key.phase, t.key.index + 1, t.key.seed,
                                  fmt::join(t.key.factors, ", "), e.what()));
    }
    if (!std::isfinite(v))
      raise(errc::no_convergence, fmt::format("{} run {} (seed {}, factors {}): the response is {}", t.key.phase,
                                              t.key.index + 1, t.key.seed, fmt::join(t.key.factors, ", "), v));
    return v;
  }

  void report() {
    const std::lock_guard<std::mutex> lock(mutex_);
    report_locked();
  }
  void report_locked() {
    if (!progress_) return;
    LoopProgress p;
    p.phase = phase_;
    p.phase_done = phase_done_;
    p.phase_total = phase_total_;
    p.done = done_;
    p.total = std::max(total_, done_);
    p.resumed = resumed_;
    p.last = last_;
    const Clock::time_point now = Clock::now();
    p.elapsed_s = std::chrono::duration<double>(now - start_).count();
    if (computed_ > 0 && first_compute_) {
      const double rate = static_cast<double>(computed_) / std::chrono::duration<double>(now - *first_compute_).count();
      if (rate > 0.0 && std::isfinite(rate)) p.eta_s = static_cast<double>(p.total - p.done) / rate;
    }
    progress_(p);
  }
};

auto mean_of(const std::vector<double>& v) -> double {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// The design in coded units for k factors: Box–Behnken (3–7), face-centred CCD (2).
auto design_for(std::size_t k, std::size_t centre_points, std::string& name) -> Eigen::MatrixXd {
  if (k == 2) {
    name = "face-centred-ccd";
    return central_composite(2, 1.0, centre_points);
  }
  name = "box-behnken";
  return box_behnken(k, centre_points);
}

// Run one response-surface stage on `box`: the design, its runs, the fit, the optimum, the check.
auto run_stage(const std::string& phase, const std::string& verify_phase, const std::vector<Factor>& box,
               const LoopOptions& o, Runner& runner) -> Stage {
  Stage st;
  st.phase = phase;
  st.box = box;
  const std::size_t k = box.size();
  st.coded = design_for(k, o.centre_points, st.design);
  st.actual = to_actual(box, st.coded);
  const auto n = static_cast<std::size_t>(st.coded.rows());

  std::vector<Task> tasks;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t r = 0; r < o.seeds_per_run; ++r) {
      Task t;
      t.key.phase = phase;
      t.key.index = i;
      t.key.replicate = r;
      for (std::size_t j = 0; j < k; ++j) t.key.factors.push_back(st.actual(idx(i), idx(j)));
      t.key.seed = run_seed(o.seed, phase, i, r);
      tasks.push_back(t);
    }
  const std::vector<double> v = runner.batch(phase, tasks);
  st.values.assign(n, {});
  st.y.resize(idx(n));
  for (std::size_t i = 0; i < n; ++i) {
    st.values[i].assign(v.begin() + static_cast<std::ptrdiff_t>(i * o.seeds_per_run),
                        v.begin() + static_cast<std::ptrdiff_t>((i + 1) * o.seeds_per_run));
    st.y(idx(i)) = mean_of(st.values[i]);
  }

  st.surface = fit_surface(box, st.actual, st.y, {}, fmt::format("the {} runs", phase));
  OptimizeOptions oo;
  oo.target = o.target;
  // Design-Expert's default limits are the observed range; widened to include the target so that a
  // target just outside the observations can still be sought on the surface within the box.
  oo.lower = std::min(st.y.minCoeff(), o.target);
  oo.upper = std::max(st.y.maxCoeff(), o.target);
  if (!(oo.lower < oo.upper)) {
    oo.lower -= 1.0;
    oo.upper += 1.0;
  }
  oo.starts = o.optimizer_starts;
  oo.seed = o.optimizer_seed;
  st.optimum = optimize_target(st.surface, oo);

  // Verification: repeated runs with their own seeds at the optimum (seed §3.3.4: four repetitions).
  Verification& ver = st.verification;
  for (Eigen::Index j = 0; j < st.optimum.best.actual.size(); ++j) ver.factors.push_back(st.optimum.best.actual(j));
  std::vector<Task> vt;
  for (std::size_t r = 0; r < o.verify; ++r) {
    Task t;
    t.key.phase = verify_phase;
    t.key.index = r;
    t.key.replicate = 0;
    t.key.factors = ver.factors;
    t.key.seed = run_seed(o.seed, verify_phase, r, 0);
    ver.seeds.push_back(t.key.seed);
    vt.push_back(t);
  }
  ver.values = runner.batch(verify_phase, vt);
  ver.mean = mean_of(ver.values);
  double ss = 0.0;
  for (double x : ver.values) ss += (x - ver.mean) * (x - ver.mean);
  const auto nv = static_cast<double>(ver.values.size());
  ver.sd = std::sqrt(ss / (nv - 1.0));
  ver.se = ver.sd / std::sqrt(nv);
  ver.error = ver.mean - o.target;
  ver.tolerance = std::max(o.tolerance, 2.0 * ver.se);
  ver.converged = std::abs(ver.error) <= ver.tolerance;
  return st;
}

void check_options(const std::vector<Factor>& factors, const LoopOptions& o) {
  check_factors(factors);
  if (factors.size() < 2 || factors.size() > 7)
    raise_field("factors", std::to_string(factors.size()),
                "the closed loop needs 2 to 7 factors (a Box-Behnken design for 3 to 7, face-centred CCD for 2)");
  if (!std::isfinite(o.target) || o.target == 0.0)
    raise_field("target", num(o.target), "must be a finite, non-zero number (the path's choice is by relative error)");
  if (o.levels < 3 || o.levels > 50)
    raise_field("levels", std::to_string(o.levels), "must be 3 to 50 (the design needs levels k-1, k, k+1)");
  if (o.centre_points < 1 || o.centre_points > 100)
    raise_field("center-points", std::to_string(o.centre_points),
                "must be 1 to 100 (without a centre run the quadratic cannot be estimated)");
  if (o.verify < 2 || o.verify > 1000)
    raise_field("verify", std::to_string(o.verify), "must be 2 to 1000 (the standard deviation needs two runs)");
  if (o.seeds_per_run < 1 || o.seeds_per_run > 100)
    raise_field("seeds-per-run", std::to_string(o.seeds_per_run), "must be 1 to 100");
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
    raise_field("tolerance", num(o.tolerance), "must be a finite number > 0");
  if (o.optimizer_starts < 1) raise_field("optimizer starts", "0", "must be >= 1");
}

}  // namespace

auto run_seed(std::uint64_t base, std::string_view phase, std::size_t index, std::size_t replicate) -> std::uint64_t {
  std::uint64_t h = splitmix64(base);
  h = splitmix64(h ^ fnv1a(phase));
  h = splitmix64(h ^ static_cast<std::uint64_t>(index));
  h = splitmix64(h ^ (static_cast<std::uint64_t>(replicate) << 32U));
  return h >> 11U;  // 53 bits
}

auto loop_settings(const std::vector<Factor>& factors, const LoopOptions& o, const StoreSettings& extra)
    -> StoreSettings {
  StoreSettings s;
  s.emplace_back("target", num(o.target));
  for (const Factor& f : factors) s.emplace_back("factor." + f.name, num(f.low) + ":" + num(f.high));
  s.emplace_back("levels", std::to_string(o.levels));
  s.emplace_back("center_points", std::to_string(o.centre_points));
  s.emplace_back("verify", std::to_string(o.verify));
  s.emplace_back("seeds_per_run", std::to_string(o.seeds_per_run));
  s.emplace_back("seed", std::to_string(o.seed));
  s.emplace_back("tolerance", num(o.tolerance));
  s.emplace_back("refine", o.refine ? "true" : "false");
  s.emplace_back("optimizer_starts", std::to_string(o.optimizer_starts));
  s.emplace_back("optimizer_seed", std::to_string(o.optimizer_seed));
  for (const auto& kv : extra) s.push_back(kv);
  return s;
}

auto run_loop(const std::vector<Factor>& factors, const LoopOptions& o, const Response& response, RunStore& store,
              const LoopProgressFn& progress) -> LoopResult {
  check_options(factors, o);
  if (!response) raise_field("response", "(none)", "a response function is needed");
  LoopResult res;
  res.factors = factors;
  res.options = o;
  const std::size_t k = factors.size();
  Runner runner(response, store, o, progress);
  // Runs planned without the refinement: the path, the first design, its verification.
  std::string design_name;
  const auto design_runs = static_cast<std::size_t>(design_for(k, o.centre_points, design_name).rows());
  runner.plan(o.levels * o.seeds_per_run + design_runs * o.seeds_per_run + o.verify);

  // 1. The path of steepest ascent by equal steps (seed §3.3.2, Table 2).
  const Eigen::MatrixXd path = steepest_ascent_path(factors, o.levels);
  std::vector<Task> tasks;
  for (std::size_t l = 0; l < o.levels; ++l)
    for (std::size_t r = 0; r < o.seeds_per_run; ++r) {
      Task t;
      t.key.phase = "path";
      t.key.index = l;
      t.key.replicate = r;
      for (std::size_t j = 0; j < k; ++j) t.key.factors.push_back(path(idx(l), idx(j)));
      t.key.seed = run_seed(o.seed, "path", l, r);
      tasks.push_back(t);
    }
  const std::vector<double> pv = runner.batch("path", tasks);
  std::vector<double> means;
  for (std::size_t l = 0; l < o.levels; ++l) {
    PathLevel pl;
    for (std::size_t j = 0; j < k; ++j) pl.factors.push_back(path(idx(l), idx(j)));
    pl.values.assign(pv.begin() + static_cast<std::ptrdiff_t>(l * o.seeds_per_run),
                     pv.begin() + static_cast<std::ptrdiff_t>((l + 1) * o.seeds_per_run));
    pl.mean = mean_of(pl.values);
    means.push_back(pl.mean);
    res.path.push_back(pl);
  }

  // 2. The level nearest the target is the centre, its neighbours low and high (seed §3.3.2);
  //    at an end of the path the window of three levels moves inward.
  const PathChoice choice = choose_on_path(means, o.target);
  for (std::size_t l = 0; l < o.levels; ++l) res.path[l].relative_error_percent = choice.relative_error_percent[l];
  res.path_choice = choice.centre;
  const std::size_t c = std::clamp<std::size_t>(choice.centre, 1, o.levels - 2);
  res.box_low = c - 1;
  res.box_high = c + 1;
  std::vector<Factor> box;
  for (std::size_t j = 0; j < k; ++j)
    box.push_back({factors[j].name, path(idx(res.box_low), idx(j)), path(idx(res.box_high), idx(j))});

  // 3.–5. Box–Behnken on that box, the quadratic, the optimum, the verification.
  res.stages.push_back(run_stage("bbd", "verify", box, o, runner));

  // 6. Not converged: one refinement, centred on the optimum with halved ranges, kept within the
  //    factor bounds by moving the box inward.
  if (!res.stages.back().verification.converged && o.refine) {
    const Stage& first = res.stages.back();
    std::vector<Factor> box2;
    for (std::size_t j = 0; j < k; ++j) {
      const double h = 0.5 * first.box[j].half_range();
      double lo = first.optimum.best.actual(idx(j)) - h;
      double hi = first.optimum.best.actual(idx(j)) + h;
      if (lo < factors[j].low) { hi += factors[j].low - lo; lo = factors[j].low; }
      if (hi > factors[j].high) { lo -= hi - factors[j].high; hi = factors[j].high; }
      box2.push_back({factors[j].name, lo, hi});
    }
    runner.plan(design_runs * o.seeds_per_run + o.verify);
    res.stages.push_back(run_stage("bbd2", "verify2", box2, o, runner));
  }
  res.converged = res.stages.back().verification.converged;
  res.runs = runner.runs();
  res.runs_resumed = runner.resumed();
  return res;
}

auto seed_table3_angle(double restitution, double static_friction, double rolling_friction) -> double {
  // Coded on Table 3's levels: A 0.51/0.63/0.75, B 1.676/2.088/2.5, C 0.2/0.25/0.3.
  const double a = (restitution - 0.63) / 0.12;
  const double b = (static_friction - 2.088) / 0.412;
  const double c = (rolling_friction - 0.25) / 0.05;
  // The seed's §3.3.3 equation, coefficients as printed.
  return 28.93 + 1.09 * a - 0.3188 * b + 5.15 * c + 1.45 * a * b + 2.15 * a * c + 0.215 * b * c - 1.81 * a * a -
         1.75 * b * b - 1.27 * c * c;
}

auto seed_table3_noisy(double restitution, double static_friction, double rolling_friction, std::uint64_t seed,
                       double noise_sd) -> double {
  const double y = seed_table3_angle(restitution, static_friction, rolling_friction);
  if (noise_sd == 0.0) return y;
  // Box–Muller on two uniforms in (0, 1] from splitmix64.
  const std::uint64_t r1 = splitmix64(seed ^ 0x5EEDULL);
  const std::uint64_t r2 = splitmix64(r1);
  const double u1 = (static_cast<double>(r1 >> 11U) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(r2 >> 11U) * 0x1.0p-53;
  const double pi = 3.14159265358979323846;
  return y + noise_sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * pi * u2);
}

}  // namespace terra::calibrate
