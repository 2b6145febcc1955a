// terra::calibrate's closed loop (seed §3.3: path of steepest ascent → Box–Behnken → quadratic →
// optimum → verification) on analytic responses with known answers, and its run store: resume
// without repeating a run, refusal of another calibration's store, a torn last line, and the same
// answer for any number of jobs.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "terra/calibrate/loop.hpp"
#include "terra/calibrate/store.hpp"
#include "terra/core/error.hpp"
#include "../unit/temp_dir.hpp"

using namespace terra::calibrate;
namespace fs = std::filesystem;

namespace {

// The seed's GEMM ranges (§3.3.2): the bounds of the path.
auto gemm_factors() -> std::vector<Factor> {
  return {{"restitution", 0.15, 0.75}, {"static_friction", 0.44, 2.5}, {"rolling_friction", 0.05, 0.3}};
}

auto seed_surface_response(double noise_sd) -> Response {
  return [noise_sd](const std::vector<double>& x, std::uint64_t seed) {
    return seed_table3_noisy(x[0], x[1], x[2], seed, noise_sd);
  };
}

using TempDir = terra::test::TempDir;  // tests/unit/temp_dir.hpp

auto read(const fs::path& p) -> std::string {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The whole answer, compared bit for bit.
void require_same(const LoopResult& a, const LoopResult& b) {
  REQUIRE(a.path.size() == b.path.size());
  for (std::size_t l = 0; l < a.path.size(); ++l) REQUIRE(a.path[l].values == b.path[l].values);
  REQUIRE(a.path_choice == b.path_choice);
  REQUIRE(a.stages.size() == b.stages.size());
  for (std::size_t s = 0; s < a.stages.size(); ++s) {
    const Stage& x = a.stages[s];
    const Stage& y = b.stages[s];
    REQUIRE(x.values == y.values);
    REQUIRE(x.surface.coef_coded == y.surface.coef_coded);
    REQUIRE(x.optimum.best.actual == y.optimum.best.actual);
    REQUIRE(x.verification.values == y.verification.values);
    REQUIRE(x.verification.seeds == y.verification.seeds);
  }
  REQUIRE(a.converged == b.converged);
}

}  // namespace

TEST_CASE("closed loop on the seed's own Table 3 surface: Table 3's box, the equation, the target", "[calibrate][loop]") {
  LoopOptions o;  // the seed's plan: 6 levels, 5 centre points, 4 verification runs, target 31.579°
  RunStore store;
  const LoopResult r = run_loop(gemm_factors(), o, seed_surface_response(0.0), store);

  // Table 2's levels, equal steps from the GEMM lower to the upper limits.
  REQUIRE(r.path.size() == 6);
  CHECK(r.path[4].factors[0] == Approx(0.63));
  CHECK(r.path[4].factors[1] == Approx(2.088));
  CHECK(r.path[4].factors[2] == Approx(0.25));
  // On the diagonal of Table 3's box the surface is 28.93 + 5.921 t − 1.015 t² (t = level − 5): level 6
  // (33.84°) is nearer 31.579° than level 5 (28.93°), so the window moves inward to levels 4..6 —
  // Table 3's box exactly.
  CHECK(r.path_choice == 5);
  CHECK(r.box_low == 3);
  CHECK(r.box_high == 5);
  const Stage& s = r.stages.front();
  CHECK(s.design == "box-behnken");
  CHECK(s.coded.rows() == 17);
  CHECK(s.box[0].low == Approx(0.51));
  CHECK(s.box[1].high == Approx(2.5));
  CHECK(s.box[2].low == Approx(0.2));
  // A quadratic response is fitted exactly: the coded coefficients are the seed's printed ones.
  const double printed[] = {28.93, 1.09, -0.3188, 5.15, 1.45, 2.15, 0.215, -1.81, -1.75, -1.27};
  for (Eigen::Index t = 0; t < 10; ++t) CHECK(s.surface.coef_coded(t) == Approx(printed[t]).margin(1e-9));
  CHECK(s.surface.r2 == Approx(1.0).margin(1e-12));
  // The optimum meets the target and the verification runs (noise-free) hit it.
  REQUIRE(s.optimum.target_met);
  CHECK(s.optimum.best.predicted == Approx(31.579).margin(1e-6));
  CHECK(s.verification.mean == Approx(31.579).margin(1e-6));
  CHECK(s.verification.sd == Approx(0.0).margin(1e-9));
  CHECK(s.verification.tolerance == 1.0);
  CHECK(r.converged);
  CHECK(r.stages.size() == 1);
  CHECK(r.runs == 6 + 17 + 4);
  CHECK(store.size() == 27);
}

TEST_CASE("closed loop with the seed's pure error as noise converges within max(1°, 2 SE)", "[calibrate][loop]") {
  // Noise of sd 0.544° = √(Table 4's pure-error MS 0.2963), as the DEM's seed-to-seed scatter.
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    LoopOptions o;
    o.seed = seed;
    RunStore store;
    const LoopResult r = run_loop(gemm_factors(), o, seed_surface_response(0.544), store);
    INFO("seed " << seed);
    const Verification& v = r.final_stage().verification;
    CHECK(r.converged);
    CHECK(std::abs(v.mean - o.target) <= v.tolerance);
    CHECK(v.tolerance == Approx(std::max(1.0, 2.0 * v.sd / 2.0)));
    // the noise-free surface at the calibrated point is near the target too
    const std::vector<double>& x = v.factors;
    CHECK(std::abs(seed_table3_angle(x[0], x[1], x[2]) - o.target) < 1.0);
  }
}

TEST_CASE("closed loop on a smooth monotone response (not a quadratic)", "[calibrate][loop]") {
  // Angle rising with each friction and, weakly, with restitution; saturating in rolling friction.
  const Response f = [](const std::vector<double>& x, std::uint64_t) {
    return 12.0 + 26.0 * std::tanh(x[2] / 0.12) * (0.85 + 0.15 * x[0]) + 3.0 * std::log1p(x[1]);
  };
  LoopOptions o;
  o.levels = 7;
  o.centre_points = 3;
  o.verify = 2;
  RunStore store;
  const LoopResult r = run_loop(gemm_factors(), o, f, store);
  CHECK(r.converged);
  CHECK(std::abs(r.final_stage().verification.mean - o.target) <= 1.0);
  // the path choice is the level nearest the target
  for (const PathLevel& l : r.path) CHECK(std::abs(r.path[r.path_choice].mean - o.target) <= std::abs(l.mean - o.target));
}

TEST_CASE("the path's choice: the level nearest the target, and the window at the ends", "[calibrate][loop]") {
  // Response = the level number × 10 along the path (rolling friction 0..0.4 in 5 levels: 0, 10, ..., 40).
  const Response level = [](const std::vector<double>& x, std::uint64_t) { return 100.0 * x[2] + 0.0 * x[0]; };
  const std::vector<Factor> f{{"a", 0.0, 1.0}, {"b", 0.0, 1.0}, {"c", 0.0, 0.4}};
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 2;
  o.verify = 2;
  o.refine = false;
  SECTION("interior: the nearest level is the centre, its neighbours low and high") {
    o.target = 21.0;  // nearest 20 (level 2)
    RunStore store;
    const LoopResult r = run_loop(f, o, level, store);
    CHECK(r.path_choice == 2);
    CHECK(r.box_low == 1);
    CHECK(r.box_high == 3);
    CHECK(r.stages.front().box[2].low == Approx(0.1));
    CHECK(r.stages.front().box[2].high == Approx(0.3));
    CHECK(r.final_stage().verification.mean == Approx(21.0).margin(1e-6));
  }
  SECTION("first level: the window is levels 0..2") {
    o.target = 3.0;
    RunStore store;
    const LoopResult r = run_loop(f, o, level, store);
    CHECK(r.path_choice == 0);
    CHECK(r.box_low == 0);
    CHECK(r.box_high == 2);
  }
  SECTION("last level: the window is levels L-3..L-1") {
    o.target = 39.0;
    RunStore store;
    const LoopResult r = run_loop(f, o, level, store);
    CHECK(r.path_choice == 4);
    CHECK(r.box_low == 2);
    CHECK(r.box_high == 4);
  }
  SECTION("a target beyond the path is not met: not converged, after the refinement") {
    o.target = 60.0;
    o.refine = true;
    RunStore store;
    const LoopResult r = run_loop(f, o, level, store);
    CHECK_FALSE(r.converged);
    REQUIRE(r.stages.size() == 2);
    CHECK_FALSE(r.stages[0].optimum.target_met);
    // the refinement: halved ranges, kept within the factor bounds
    CHECK(r.stages[1].box[2].half_range() == Approx(0.5 * r.stages[0].box[2].half_range()));
    CHECK(r.stages[1].box[2].high <= 0.4);
    CHECK(r.runs == 5 + 2 * (12 + 2 + 2));
  }
}

TEST_CASE("two factors: the face-centred central composite design", "[calibrate][loop]") {
  const Response f = [](const std::vector<double>& x, std::uint64_t) { return 20.0 + 50.0 * x[1] + 2.0 * x[0] * x[0]; };
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 2;
  o.verify = 2;
  RunStore store;
  const LoopResult r = run_loop({{"restitution", 0.15, 0.75}, {"rolling_friction", 0.05, 0.3}}, o, f, store);
  CHECK(r.stages.front().design == "face-centred-ccd");
  CHECK(r.stages.front().coded.rows() == 10);
  CHECK(r.converged);
  CHECK(r.final_stage().verification.mean == Approx(o.target).margin(1e-6));
}

TEST_CASE("resume: stored runs are read back and not run again, and the answer is the same", "[calibrate][loop][store]") {
  const std::vector<Factor> f = gemm_factors();
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 2;
  o.verify = 2;
  const StoreSettings settings = loop_settings(f, o, {{"response", "seed_table3+noise0.544"}});
  std::atomic<int> calls{0};
  const Response base = seed_surface_response(0.544);
  const Response counted = [&](const std::vector<double>& x, std::uint64_t s) {
    ++calls;
    return base(x, s);
  };

  RunStore memory;
  const LoopResult whole = run_loop(f, o, counted, memory);
  const int total = calls.load();
  CHECK(total == static_cast<int>(whole.runs));
  CHECK(whole.runs_resumed == 0);

  TempDir dir;
  const std::string file = (dir.path / "runs.jsonl").string();
  for (int killed_after : {1, 7, 16, total - 1}) {
    INFO("interrupted after " << killed_after << " runs");
    {  // the first attempt dies after `killed_after` runs (the response throws, as a kill would stop it)
      RunStore store(file, settings, /*restart*/ true);
      calls = 0;
      const Response dies = [&](const std::vector<double>& x, std::uint64_t s) {
        if (calls.load() >= killed_after) terra::raise(terra::errc::internal, "killed");
        return counted(x, s);
      };
      CHECK_THROWS_AS(run_loop(f, o, dies, store), terra::error);
      CHECK(store.size() == static_cast<std::size_t>(killed_after));
    }
    RunStore store(file, settings, /*restart*/ false);
    CHECK(store.resumed() == static_cast<std::size_t>(killed_after));
    calls = 0;
    const LoopResult resumed = run_loop(f, o, counted, store);
    CHECK(calls.load() == total - killed_after);
    CHECK(resumed.runs_resumed == static_cast<std::size_t>(killed_after));
    require_same(whole, resumed);
    // a third run has nothing left to do
    RunStore again(file, settings, false);
    calls = 0;
    require_same(whole, run_loop(f, o, counted, again));
    CHECK(calls.load() == 0);
  }
}

TEST_CASE("a store of another calibration is refused unless restarted", "[calibrate][loop][store]") {
  const std::vector<Factor> f = gemm_factors();
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 2;
  o.verify = 2;
  TempDir dir;
  const std::string file = (dir.path / "runs.jsonl").string();
  {
    RunStore store(file, loop_settings(f, o, {}), false);
    run_loop(f, o, seed_surface_response(0.544), store);
  }
  LoopOptions other = o;
  other.target = 30.0;
  try {
    RunStore store(file, loop_settings(f, other, {}), false);
    FAIL("a store of another calibration was accepted");
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::bad_input);
    const std::string m = e.what();
    CHECK(m.find("field 'work'") != std::string::npos);
    CHECK(m.find("setting 'target' is 31.579 there, 30 now") != std::string::npos);
    CHECK(m.find("restart the store") != std::string::npos);
  }
  std::vector<Factor> f2 = f;
  f2[1].high = 2.4;
  CHECK_THROWS_WITH(RunStore(file, loop_settings(f2, o, {}), false),
                    Catch::Contains("setting 'factor.static_friction' is 0.44:2.5 there, 0.44:2.4 now"));
  CHECK_THROWS_WITH(RunStore(file, loop_settings(f, o, {{"response", "dem"}}), false),
                    Catch::Contains("setting 'response' is (absent) there, dem now"));
  // jobs is not a setting: any number of jobs resumes
  LoopOptions jobs = o;
  jobs.jobs = 4;
  CHECK_NOTHROW(RunStore(file, loop_settings(f, jobs, {}), false));
  // --restart discards the runs
  RunStore fresh(file, loop_settings(f, other, {}), true);
  CHECK(fresh.resumed() == 0);
  CHECK(read(file) == store_header_line(loop_settings(f, other, {})) + "\n");
  // a file that is not a store
  std::ofstream(dir.path / "junk.jsonl") << "hello\n";
  CHECK_THROWS_WITH(RunStore((dir.path / "junk.jsonl").string(), loop_settings(f, o, {}), false),
                    Catch::Contains("is not a terra calibration run store"));
}

TEST_CASE("the store: exact round trip, a torn last line dropped, stale temporaries removed", "[calibrate][store]") {
  TempDir dir;
  const std::string file = (dir.path / "runs.jsonl").string();
  const StoreSettings settings{{"target", "31.579"}, {"note", "quote \" and backslash \\"}};
  const RunRecord a{{"path", 0, 0, {0.15, 0.1 + 0.2, 1.0 / 3.0}, 9007199254740991ULL}, 26.123456789012345, 1.5};
  const RunRecord b{{"bbd", 3, 1, {0.51, 2.5, 0.3}, 42}, -1e-300, 0.25};
  {
    RunStore s(file, settings, false);
    s.append(a);
    s.append(b);
  }
  // a torn append (a process killed in the middle of the line) and a stale temporary
  { std::ofstream(file, std::ios::app) << R"({"phase":"bbd","index":4,"repl)"; }
  { std::ofstream(dir.path / ".runs.jsonl.tmp12345") << "partial"; }
  RunStore s(file, settings, false);
  CHECK(s.resumed() == 2);
  CHECK_FALSE(fs::exists(dir.path / ".runs.jsonl.tmp12345"));
  CHECK(read(file) == store_header_line(settings) + "\n" + store_record_line(a) + "\n" + store_record_line(b) + "\n");
  REQUIRE(s.find(a.key).has_value());
  CHECK(*s.find(a.key) == a.value);  // bit for bit
  CHECK(*s.find(b.key) == b.value);
  CHECK(s.records()[0].key.factors == a.key.factors);
  CHECK(s.records()[0].key.seed == a.key.seed);
  RunKey missing = b.key;
  missing.replicate = 0;
  CHECK_FALSE(s.find(missing).has_value());
  // the same run at other factor values: the store belongs to another calibration
  RunKey moved = a.key;
  moved.factors[1] = 0.3;
  CHECK_THROWS_WITH(s.find(moved), Catch::Contains("at other factor values or another seed"));
  // a corrupt line in the middle is an error, not silently skipped
  { std::ofstream(file, std::ios::app) << "garbage\n" << store_record_line(b) << "\n"; }
  CHECK_THROWS_WITH(RunStore(file, settings, false), Catch::Contains("runs.jsonl:4: not a run record"));
}

TEST_CASE("the store's reader: a torn first line, deep nesting, settings in another order (issue 8, tests/fuzz)",
          "[calibrate][store]") {
  TempDir dir;
  const std::string file = (dir.path / "runs.jsonl").string();
  const StoreSettings settings{{"target", "31.579"}, {"levels", "6"}};
  // a file that is not a store is refused even without a newline, and left as it was
  std::ofstream(file, std::ios::binary) << "hello, not a store";
  CHECK_THROWS_WITH(RunStore(file, settings, false), Catch::Contains("is not a terra calibration run store"));
  CHECK(read(file) == "hello, not a store");
  // a header without its newline is a header: the newline is put back
  std::ofstream(file, std::ios::binary | std::ios::trunc) << store_header_line(settings);
  { RunStore s(file, settings, false); }
  CHECK(read(file) == store_header_line(settings) + "\n");
  // nesting deeper than a store's is not a record (and no stack overflow)
  const std::string deep = store_header_line(settings) + "\n{\"phase\":" + std::string(100000, '[') + "\n";
  CHECK_THROWS_WITH(parse_store(deep, "deep.jsonl", nullptr), Catch::Contains("deep.jsonl:2: not a run record"));
  // the same settings in another order: named as such
  const StoreSettings swapped{{"levels", "6"}, {"target", "31.579"}};
  CHECK_THROWS_WITH(parse_store(store_header_line(swapped) + "\n", "r.jsonl", &settings),
                    Catch::Contains("the same settings in another order"));
  CHECK(parse_store("", "r.jsonl", &settings).records.empty());
}

TEST_CASE("the answer does not depend on the number of jobs", "[calibrate][loop]") {
  const std::vector<Factor> f = gemm_factors();
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 3;
  o.verify = 3;
  o.seeds_per_run = 2;
  RunStore one;
  const LoopResult r1 = run_loop(f, o, seed_surface_response(0.544), one);
  for (std::size_t jobs : {2, 3, 8}) {
    INFO("jobs " << jobs);
    o.jobs = jobs;
    RunStore many;
    const Response slow = [](const std::vector<double>& x, std::uint64_t s) {  // out-of-order finishes
      std::this_thread::sleep_for(std::chrono::microseconds(s % 300));
      return seed_table3_noisy(x[0], x[1], x[2], s, 0.544);
    };
    require_same(r1, run_loop(f, o, slow, many));
  }
  CHECK(r1.runs == (5 + 15) * 2 + 3);
}

TEST_CASE("run seeds, progress, a failing run", "[calibrate][loop]") {
  CHECK(run_seed(1, "path", 0, 0) != run_seed(1, "path", 1, 0));
  CHECK(run_seed(1, "path", 0, 0) != run_seed(1, "bbd", 0, 0));
  CHECK(run_seed(1, "path", 0, 0) != run_seed(1, "path", 0, 1));
  CHECK(run_seed(1, "path", 0, 0) != run_seed(2, "path", 0, 0));
  CHECK(run_seed(7, "verify", 3, 0) == run_seed(7, "verify", 3, 0));
  CHECK(run_seed(7, "verify", 3, 0) < (std::uint64_t{1} << 53U));

  const std::vector<Factor> f = gemm_factors();
  LoopOptions o;
  o.levels = 5;
  o.centre_points = 2;
  o.verify = 2;
  o.jobs = 2;
  std::vector<LoopProgress> seen;
  RunStore store;
  const LoopResult r = run_loop(f, o, seed_surface_response(0.544), store, [&](const LoopProgress& p) { seen.push_back(p); });
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back().done == r.runs);
  CHECK(seen.back().total == r.runs);
  CHECK(seen.back().phase == "verify");
  for (std::size_t i = 1; i < seen.size(); ++i) CHECK(seen[i].done >= seen[i - 1].done);

  const Response broken = [](const std::vector<double>& x, std::uint64_t) -> double {
    if (x[2] > 0.2) terra::raise(terra::errc::no_convergence, "the heap did not come to rest");
    return 20.0;
  };
  RunStore s2;
  try {
    run_loop(f, o, broken, s2);
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::no_convergence);
    CHECK_THAT(std::string(e.what()), Catch::Contains("path run") && Catch::Contains("the heap did not come to rest"));
  }
  CHECK(s2.size() >= 3);  // the runs before it (and those in flight) were stored

  CHECK_THROWS_WITH(run_loop(f, LoopOptions{.levels = 2}, broken, s2), Catch::Contains("'levels' = 2"));
  CHECK_THROWS_WITH(run_loop(f, LoopOptions{.verify = 1}, broken, s2), Catch::Contains("'verify' = 1"));
  CHECK_THROWS_WITH(run_loop({f[0]}, LoopOptions{}, broken, s2), Catch::Contains("2 to 7 factors"));
}
