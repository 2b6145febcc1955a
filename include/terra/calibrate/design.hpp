// Experimental designs for calibration: factors and their coding, the path of steepest ascent,
// Box–Behnken, central composite and full factorial designs, randomised run order.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace terra::calibrate {

/// A factor with its low and high levels in actual units. Coded x = (X − centre) / half-range, so
/// low ↦ −1 and high ↦ +1.
struct Factor {
  std::string name;
  double low = -1.0;
  double high = 1.0;

  [[nodiscard]] auto centre() const -> double { return 0.5 * (low + high); }
  [[nodiscard]] auto half_range() const -> double { return 0.5 * (high - low); }
  [[nodiscard]] auto to_coded(double actual) const -> double { return (actual - centre()) / half_range(); }
  [[nodiscard]] auto to_actual(double coded) const -> double { return centre() + coded * half_range(); }
};

/// Throw terra::error(bad_input) unless every factor has a name and low < high (finite).
void check_factors(const std::vector<Factor>& factors);

/// NAME=LOW:HIGH with finite LOW < HIGH. Throws bad_input naming `factor` (the malformed spec) or
/// `factor NAME` (a bad number or range); `names` is added to the rule of a malformed spec
/// (e.g. "NAME restitution, static_friction or rolling_friction").
auto parse_factor(const std::string& spec, const std::string& names = {}) -> Factor;
/// Each spec parsed and the factors checked (check_factors).
auto parse_factors(const std::vector<std::string>& specs) -> std::vector<Factor>;

/// Coded ↔ actual for a whole design (runs × factors).
auto to_coded(const std::vector<Factor>& factors, const Eigen::MatrixXd& actual) -> Eigen::MatrixXd;
auto to_actual(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded) -> Eigen::MatrixXd;

/// The Design-Expert letter of factor i: A, B, ..., H, J, K, ... (I is skipped, as Design-Expert does).
auto factor_letter(std::size_t i) -> std::string;

/// Box–Behnken design in coded units, standard order, with `centre_points` centre runs at the end.
/// k = 3, 4, 5: every pair of factors at (±1, ±1), the others 0, pairs in lexicographic order (AB, AC,
/// ..., the first of the pair varying fastest); k = 6, 7: Box & Behnken's (1960) incomplete-block
/// designs, blocks of three factors at (±1, ±1, ±1): k = 6 {124, 235, 346, 145, 256, 136} (48 + n0 runs),
/// k = 7 {456, 167, 257, 124, 347, 135, 236} (56 + n0 runs).
auto box_behnken(std::size_t k, std::size_t centre_points) -> Eigen::MatrixXd;

/// Central composite design: the 2^k full factorial, the 2k axial points at ±alpha, the centre runs.
auto central_composite(std::size_t k, double alpha, std::size_t centre_points) -> Eigen::MatrixXd;
/// Rotatable alpha for a CCD on the full 2^k factorial: (2^k)^(1/4).
auto rotatable_alpha(std::size_t k) -> double;

/// Full factorial with `levels` equally spaced coded levels in [−1, 1] for each factor (levels = 2:
/// the 2^k design), the first factor varying fastest (Yates / standard order), then the centre runs.
auto full_factorial(std::size_t k, std::size_t levels, std::size_t centre_points = 0) -> Eigen::MatrixXd;

/// Path of steepest ascent by equal steps: `levels` points from each factor's low to its high level,
/// in actual units (the seed paper's Table 2: A 0.15→0.75, B 0.44→2.5, C 0.05→0.3 in 6 levels).
auto steepest_ascent_path(const std::vector<Factor>& factors, std::size_t levels) -> Eigen::MatrixXd;

/// Path of steepest ascent along a fitted first-order model y = b0 + Σ b_i x_i (coded units): the
/// factor with the largest |b_i| moves `step` coded units per level, the others b_j / |b_max| · step
/// (Montgomery's rule); `levels` points starting at the design centre (point 0 is the centre), in
/// actual units. Use a negative step for steepest descent.
auto steepest_ascent_gradient(const std::vector<Factor>& factors, const Eigen::VectorXd& gradient, double step,
                              std::size_t levels) -> Eigen::MatrixXd;

/// The seed paper's choice on a steepest-ascent path: the level whose response is nearest the target
/// (smallest relative error |y − T| / T) becomes the centre, its neighbours the low and high levels.
struct PathChoice {
  std::size_t centre = 0;  ///< 0-based index of the chosen level
  std::size_t low = 0;     ///< centre − 1 (clamped)
  std::size_t high = 0;    ///< centre + 1 (clamped)
  std::vector<double> relative_error_percent;  ///< 100 |y − T| / |T| for each level
};
auto choose_on_path(const std::vector<double>& responses, double target) -> PathChoice;

/// A random run order: run_order[s] is the 1-based run number of standard-order row s. A permutation
/// of 1..n, the same for the same seed (std::mt19937_64 and a Fisher–Yates shuffle of our own, so it
/// does not depend on the standard library's distributions).
auto random_run_order(std::size_t n, std::uint64_t seed) -> std::vector<std::size_t>;

}  // namespace terra::calibrate
