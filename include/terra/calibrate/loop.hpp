// The calibration closed loop of the seed paper (§3.3): a path of steepest ascent by equal steps
// between the factor bounds (§3.3.2, Table 2), the level whose response is nearest the target, a
// Box–Behnken design on that level's neighbours (§3.3.3, Table 3), the quadratic surface and its
// ANOVA (Table 4), the setting that meets the target nearest the design centre (§3.3.4), and a
// verification by repeated runs at that setting. Every run goes through a RunStore the moment it
// finishes (so an interrupted calibration resumes) and runs in parallel on `jobs` threads.
//
// The loop knows nothing of DEM: the simulated experiment is a callable `Response`, so the same code
// calibrates against the DEM repose test (`terra calibrate repose`) or an analytic stand-in (tests).
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "terra/calibrate/design.hpp"
#include "terra/calibrate/optimize.hpp"
#include "terra/calibrate/store.hpp"
#include "terra/calibrate/surface.hpp"

namespace terra::calibrate {

/// One simulated experiment: the response (e.g. the angle of repose, degrees) at `factors` (actual
/// units, in the order of the loop's factors) for the random seed `seed`. It must be a pure function
/// of its two arguments — only then does a resumed calibration equal an uninterrupted one, and the
/// answer not depend on the number of jobs — and safe to call from several threads at once. It may
/// throw (terra::error); the loop then stops after the runs in flight have finished and been stored.
using Response = std::function<double(const std::vector<double>& factors, std::uint64_t seed)>;

/// The value of the factor called `name` in x (x in the order of `factors`), or `fixed` when no
/// factor has that name: how a response reads the factors it knows.
inline auto factor_value(const std::vector<Factor>& factors, const std::vector<double>& x, const std::string& name,
                         double fixed) -> double {
  for (std::size_t j = 0; j < factors.size(); ++j)
    if (factors[j].name == name) return x[j];
  return fixed;
}

struct LoopOptions {
  double target = 31.579;          ///< the measured response (seed §3.3.1: 31.579°)
  std::size_t levels = 6;          ///< points on the path of steepest ascent (seed Table 2: 6), >= 3
  std::size_t centre_points = 5;   ///< centre runs of the design (seed Table 3: 5), >= 1
  std::size_t verify = 4;          ///< repeated runs at the optimum (seed §3.3.4: 4), >= 2
  std::size_t seeds_per_run = 1;   ///< runs (seeds) averaged at each path level and design point, >= 1
  std::uint64_t seed = 1;          ///< base seed: every run's seed derives from it, its phase and index
  /// Converged when |verification mean − target| <= max(tolerance, 2 × the verification standard
  /// error sd / √verify): the absolute goal, widened where the runs' own scatter cannot resolve it.
  double tolerance = 1.0;
  bool refine = true;              ///< one refinement (a second design, halved ranges) before giving up
  std::size_t jobs = 1;            ///< runs in parallel (the answer does not depend on it)
  std::size_t optimizer_starts = 2000;  ///< random starts of optimize_target
  std::uint64_t optimizer_seed = 1;
};

/// What the loop's runs depend on (everything in `o` but `jobs`, the factors, and the caller's
/// `extra` settings, e.g. the response and its own settings), for the RunStore.
auto loop_settings(const std::vector<Factor>& factors, const LoopOptions& o, const StoreSettings& extra)
    -> StoreSettings;

/// The seed of run (phase, index, replicate): splitmix64 over the base seed, an FNV-1a hash of the
/// phase name, the index and the replicate; below 2^53 so any JSON reader keeps it exact.
auto run_seed(std::uint64_t base, std::string_view phase, std::size_t index, std::size_t replicate) -> std::uint64_t;

/// Where the loop is, after each finished (or resumed) run.
struct LoopProgress {
  std::string_view phase;          ///< "path", "bbd", "verify", "bbd2", "verify2"
  std::size_t phase_done = 0;      ///< runs of this phase finished (including resumed ones)
  std::size_t phase_total = 0;
  std::size_t done = 0;            ///< runs of the whole calibration finished (including resumed ones)
  std::size_t total = 0;           ///< runs planned (grows by the refinement's runs if it is needed)
  std::size_t resumed = 0;         ///< runs read back from the store instead of run
  std::optional<double> last;      ///< the response of the last run finished in this process
  double elapsed_s = 0.0;          ///< since the loop started
  std::optional<double> eta_s;     ///< remaining, from this process's own run rate
};
using LoopProgressFn = std::function<void(const LoopProgress&)>;

/// One level of the path of steepest ascent (seed Table 2).
struct PathLevel {
  std::vector<double> factors;   ///< actual units
  std::vector<double> values;    ///< one per seed
  double mean = 0.0;
  double relative_error_percent = 0.0;  ///< 100 |mean − target| / |target|
};

/// The repeated runs at the optimum.
struct Verification {
  std::vector<double> factors;
  std::vector<std::uint64_t> seeds;
  std::vector<double> values;
  double mean = 0.0;
  double sd = 0.0;          ///< sample standard deviation (n − 1)
  double se = 0.0;          ///< sd / √n
  double error = 0.0;       ///< mean − target
  double tolerance = 0.0;   ///< max(options.tolerance, 2 se)
  bool converged = false;   ///< |error| <= tolerance
};

/// One response-surface stage: the design, its runs, the fitted surface, the optimum, the check.
struct Stage {
  std::string phase;                        ///< "bbd" (first) or "bbd2" (the refinement)
  std::string design;                       ///< "box-behnken" (k >= 3) or "face-centred-ccd" (k = 2)
  std::vector<Factor> box;                  ///< the design's factors: low ↦ −1, high ↦ +1
  Eigen::MatrixXd coded;                    ///< design points, standard order
  Eigen::MatrixXd actual;
  std::vector<std::vector<double>> values;  ///< per point, one per seed
  Eigen::VectorXd y;                        ///< per point, the mean
  Surface surface;
  Optimum optimum;
  Verification verification;
};

struct LoopResult {
  std::vector<Factor> factors;
  LoopOptions options;
  std::vector<PathLevel> path;
  std::size_t path_choice = 0;  ///< 0-based level nearest the target (the seed's rule)
  std::size_t box_low = 0;      ///< 0-based levels giving the first design's low and high levels
  std::size_t box_high = 0;
  std::vector<Stage> stages;    ///< the first design, and the refinement when it was needed
  bool converged = false;
  std::size_t runs = 0;         ///< runs of the calibration (stored or resumed)
  std::size_t runs_resumed = 0; ///< of them, read back from the store (depends on the session)

  [[nodiscard]] auto final_stage() const -> const Stage& { return stages.back(); }
};

/// Run the closed loop. `factors` are the bounds of the path (seed §3.3.2: the GEMM ranges); at least
/// two factors. The path has `levels` equal steps from every factor's low to its high level. The
/// level nearest the target (smallest |mean − T|, choose_on_path) is the design centre, levels k − 1
/// and k + 1 its low and high levels; at an end of the path the three-level window is moved inward
/// (k = 0: levels 0..2, k = L − 1: levels L − 3..L − 1), so the design stays within the factor bounds
/// and still contains the chosen level (on its edge). The design is Box–Behnken (3 to 7 factors) or,
/// for 2 factors, the face-centred central composite (the same three levels). The quadratic is fitted
/// (fit_surface) and optimised to the target (optimize_target, desirability limits the observed range
/// widened to include the target, search box the design box) and the solution nearest the design
/// centre is verified by `verify` runs. Not converged and `refine`: a second design centred on that
/// optimum with halved ranges (moved inward to stay within the factor bounds), fitted, optimised
/// and verified the same way. `converged` says whether the last verification met the tolerance.
/// Throws terra::error(bad_input) for bad options, and whatever the response or the store throw.
auto run_loop(const std::vector<Factor>& factors, const LoopOptions& o, const Response& response, RunStore& store,
              const LoopProgressFn& progress = {}) -> LoopResult;

/// The seed paper's own fitted surface (Table 3 → the coded equation of §3.3.3, the Design-Expert
/// coefficients as printed) in actual units: θ(e, μs, μr) in degrees, coded on Table 3's box
/// A 0.51..0.75, B 1.676..2.5, C 0.2..0.3. A test and demo stand-in for the DEM repose test.
auto seed_table3_angle(double restitution, double static_friction, double rolling_friction) -> double;

/// seed_table3_angle plus Gaussian noise of standard deviation `noise_sd` drawn from `seed`
/// (splitmix64 and Box–Muller of our own: the same on every platform).
auto seed_table3_noisy(double restitution, double static_friction, double rolling_friction, std::uint64_t seed,
                       double noise_sd) -> double;

}  // namespace terra::calibrate
