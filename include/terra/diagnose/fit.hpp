// Bounded nonlinear least squares of the model against measured data: Levenberg–Marquardt
// (Madsen, Nielsen & Tingleff 2004, Alg. 3.16) on normalised residuals, steps projected onto the
// parameter box, trial points the model's validator rejects (or where a wheel is buried) refused
// like an uphill step; the Jacobian exact from Eigen's AutoDiffScalar through the theta1 solve.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/parameters.hpp"
#include "terra/core/params.hpp"

namespace terra::diagnose {

/// The most parameters one fit moves (the AD gradient's fixed size).
inline constexpr int max_fit_parameters = 8;

/// A parameter being fitted: which, its box (user units) and its scale (the size of a step of 1
/// in the solver's variables).
struct FitParam {
  Param id;
  double lo, hi, scale;
};

/// Normalisation of residuals: s = the row's sigma where given, else the channel's scale (the RMS
/// of its measured values over the whole dataset).
/// `inflate`: a factor >= 1 per channel on both (diagnose's selection weights: a channel the current
/// model misses by more than its noise is weighed by its misfit, never by more than its noise).
struct Scales {
  std::array<double, channel_count> channel{1.0, 1.0, 1.0};
  std::array<double, channel_count> inflate{1.0, 1.0, 1.0};
  [[nodiscard]] auto of(const Row& r, std::size_t c) const -> double {
    return (r.sigma[c] > 0.0 ? r.sigma[c] : channel[c]) * inflate[c];
  }
};
auto channel_scales(const Dataset& d) -> Scales;

/// The model's value of a channel in a state.
auto channel_value(const WheelState<double>& s, std::size_t c) -> double;

/// Model predictions at some rows; nullopt where the point cannot be solved (buried).
auto predict(const Model<double>& m, const Dataset& d, const std::vector<std::size_t>& rows)
    -> std::vector<std::optional<WheelState<double>>>;

/// Sum of squared normalised residuals over the measured cells of `rows`, and their count.
struct Misfit {
  double rss = 0.0;
  std::size_t cells = 0;
  bool ok = false;  ///< every point solved
  [[nodiscard]] auto rmse() const -> double;
};
auto misfit(const Model<double>& m, const Dataset& d, const Scales& s, const std::vector<std::size_t>& rows) -> Misfit;

/// How the Jacobian is formed: exact by AutoDiff (the fast path), or by central differences of
/// the double model (the reference path, for checks and the benchmark).
enum class Jacobian { autodiff, central_difference };

struct FitOptions {
  Jacobian jacobian = Jacobian::autodiff;
  double difference_step = 1e-6;     ///< central-difference step, relative to max(|u|, 1) (scaled)
  int max_iterations = 200;
  double gradient_tolerance = 1e-9;  ///< stop when the projected gradient's max norm is below this (scaled)
  double step_tolerance = 1e-9;      ///< stop when a step is below this relative to the parameters (scaled)
};

struct FitResult {
  Model<double> model{};           ///< the fitted model
  std::vector<double> value;       ///< fitted values, user units
  std::vector<double> se;          ///< standard errors (inf where not identifiable, 0 at a bound)
  std::vector<bool> at_bound;
  Eigen::MatrixXd covariance;      ///< user units
  Misfit misfit{};
  int iterations = 0;
  bool converged = false;
};

/// Fit `params` of `start` to `rows` of the data. With no parameters, evaluates the misfit.
/// `also_valid`: further rows (a fold's held-out rows) where every trial model must be valid and
/// solvable too, so that the fit stays inside the domain where it will be used.
/// Throws terra::error(bad_input) when the starting model cannot be evaluated at some row.
auto fit(const Model<double>& start, const std::vector<FitParam>& params, const Dataset& d, const Scales& s,
         const std::vector<std::size_t>& rows, const FitOptions& o = {},
         const std::vector<std::size_t>& also_valid = {}) -> FitResult;

/// Every row index of a dataset.
auto all_rows(const Dataset& d) -> std::vector<std::size_t>;

}  // namespace terra::diagnose
