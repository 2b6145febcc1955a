// The quadratic response surface by least squares and its ANOVA, as Design-Expert prints them.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "terra/calibrate/design.hpp"

namespace terra::calibrate {

/// One model term: the power of each factor (all 0 for the intercept), named as Design-Expert does:
/// "1", "A", "AB", "A2".
struct Term {
  std::string name;
  std::vector<int> powers;
};

/// The full quadratic in Design-Expert order: 1, A, B, ..., AB, AC, ..., BC, ..., A2, B2, ...
auto quadratic_terms(std::size_t k) -> std::vector<Term>;

/// The model matrix of `terms` at the points `x` (runs × factors).
auto model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& x) -> Eigen::MatrixXd;

/// One row of the ANOVA table. `f` and `p` are empty where the table has none (residual, pure error,
/// total, or a lack of fit with no degrees of freedom).
struct AnovaRow {
  std::string source;  ///< "model", a term name, "residual", "lack_of_fit", "pure_error", "total"
  double ss = 0.0;
  int df = 0;
  double ms = 0.0;
  std::optional<double> f;
  std::optional<double> p;
};

/// The fitted surface, its ANOVA and fit statistics.
struct Surface {
  std::vector<Factor> factors;
  std::vector<Term> terms;
  Eigen::VectorXd coef_coded;   ///< in coded units, in `terms` order
  Eigen::VectorXd coef_actual;  ///< the same polynomial in actual units, same terms (empty: not hierarchical)
  Eigen::VectorXd std_error;    ///< standard errors of the coded coefficients
  Eigen::MatrixXd coded;        ///< the design points, coded
  Eigen::VectorXd y;            ///< the responses
  Eigen::VectorXd fitted;
  Eigen::VectorXd leverage;     ///< diagonal of the hat matrix

  /// model, one row per term (partial / Type III sums of squares: the increase of the residual sum of
  /// squares when the term alone is dropped), residual, lack_of_fit and pure_error (when some points
  /// are replicated), total (corrected).
  std::vector<AnovaRow> anova;
  double ss_residual = 0.0;
  int df_residual = 0;
  double std_dev = 0.0;        ///< √MS_residual
  double mean = 0.0;           ///< mean response
  double cv_percent = 0.0;     ///< 100 std_dev / mean
  double r2 = 0.0;
  double r2_adj = 0.0;
  std::optional<double> r2_pred;  ///< 1 − PRESS / SS_total; empty when a point has leverage 1
  std::optional<double> press;
  double adeq_precision = 0.0;  ///< (max ŷ − min ŷ) / √(p MS_res / n), ŷ over the design points
  int replicate_groups = 0;     ///< distinct design points

  [[nodiscard]] auto predict_coded(const Eigen::VectorXd& x) const -> double;
  [[nodiscard]] auto predict_actual(const Eigen::VectorXd& x) const -> double;
  /// Gradient of the prediction in coded units.
  [[nodiscard]] auto gradient_coded(const Eigen::VectorXd& x) const -> Eigen::VectorXd;
  [[nodiscard]] auto row(const std::string& source) const -> const AnovaRow*;
};

/// Fit `terms` (default: the full quadratic) to the runs, `actual` in actual units (runs × factors).
/// Throws terra::error(bad_input) for too few runs (the residual needs at least one degree of
/// freedom) or a design that cannot estimate every term (rank deficient); `where` names the data's
/// origin in those messages.
auto fit_surface(const std::vector<Factor>& factors, const Eigen::MatrixXd& actual, const Eigen::VectorXd& y,
                 std::vector<Term> terms = {}, const std::string& where = {}) -> Surface;

/// The same polynomial in actual units: coefficients of the same terms in X instead of x = (X − c)/h.
auto to_actual_coefficients(const std::vector<Factor>& factors, const std::vector<Term>& terms,
                            const Eigen::VectorXd& coef_coded) -> Eigen::VectorXd;

/// Upper tail of the F distribution (GSL's gsl_cdf_fdist_Q).
auto f_upper_tail(double f, int df1, int df2) -> double;

}  // namespace terra::calibrate
