// The diagnose workflow (MODEL.md §7, §10): where the model and the data disagree, which effect of
// §7 is missing (or which base parameter is off), the model with it added and its fitted
// parameter, and how much of the gap it closes.
//
// Noise model. Each channel (drawbar pull, torque, sinkage) has its own 1-sigma noise: the row's
// sigma_* column where given, else a stated value (DiagnoseOptions::sigma, --sigma), else
// estimated from the data: the profile likelihood with one variance per channel, maximised by
// iterated reweighting (each channel's variance = its residual sum of squares over its share of
// the degrees of freedom, refitted until the weights settle).
//
// Selection rule (forward selection, at most max_steps steps). At each step every remaining
// candidate (the MODEL.md §7 effects and a refit of each base parameter not in --fit) is fitted on
// top of the current model, multi-started (a small grid over its box plus the current optimum),
// with its own noise model. It is compared with the current model under its noise model by a
// weighted F-test (the current model refitted under the same weights; one extra parameter; the
// residual degrees of freedom less one per estimated variance beyond the first) and by its
// cross-validated error
// (leave one load out with three loads or more, otherwise k interleaved slip folds; each fold's
// fit kept inside the model's valid domain at every row). A candidate qualifies when p < alpha/m
// (Bonferroni over the m identifiable candidates of the step: fitted inside the box with a finite
// standard error) and it lowers the held-out error by at least
// min_gain. The qualifying candidate with the largest F (with one parameter each: the highest
// likelihood) is taken; selection stops when
// none qualifies.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/fit.hpp"
#include "terra/diagnose/parameters.hpp"

namespace terra::diagnose {

/// Base parameters tried as candidates (a refit) when they are not in --fit (issue: "K is off").
inline constexpr std::array base_candidates{Param::shear_modulus, Param::n, Param::friction_angle, Param::cohesion,
                                            Param::contact_a};

/// Every default candidate: the §7 effects, then the base-parameter refits.
auto default_candidates() -> std::vector<Param>;

struct DiagnoseOptions {
  std::vector<Param> fit;                          ///< base parameters to refit
  std::vector<Param> candidates = default_candidates();
  double alpha = 0.01;                             ///< family-wise level of the test, per step
  double min_gain = 0.10;                          ///< least held-out improvement that counts (fraction)
  int max_steps = 3;                               ///< forward-selection steps at most
  int folds = 5;                                   ///< slip folds when < 3 loads
  std::array<double, channel_count> sigma{};       ///< stated 1-sigma noise per channel (0: not stated)
  int threads = 0;                                 ///< worker threads for a step's candidates (0: one per core)
  FitOptions fit_options{};
};

/// Where a channel's noise comes from.
enum class NoiseSource { absent, column, stated, estimated };
auto to_string(NoiseSource s) -> const char*;

/// The noise model: per channel, its sigma (for cells with no row sigma) and where it came from.
struct NoiseModel {
  Scales scales;
  std::array<NoiseSource, channel_count> source{};
  [[nodiscard]] auto estimated() const -> std::size_t;  ///< channels whose variance is estimated
};

/// A residual (measured − model) of one measured cell, in the channel's unit.
struct Cell {
  std::size_t row = 0;
  std::size_t channel = 0;
  double residual = 0.0;
};

/// Root mean square of cells normalised by a noise model (inf when `cells` is empty but expected).
auto normalised_rmse(const std::vector<Cell>& cells, const Dataset& d, const Scales& s) -> double;

/// How one channel's residuals (measured − model) are structured.
struct ChannelSummary {
  Channel channel{};
  std::size_t cells = 0;
  double rmse = 0.0;       ///< normalised RMSE of this channel
  double bias = 0.0;       ///< mean(measured − model) / RMS(measured), as a fraction
  double t_bias = 0.0;     ///< the bias over its standard error
  double slip_trend = 0.0; ///< correlation of (measured − model) with slip
  double load_trend = 0.0; ///< correlation with load (0 for one load)
  std::string text;        ///< the plain-language summary
};

/// χ² of one channel's residuals under the noise model, and its upper-tail probability.
struct ChannelChi2 {
  Channel channel{};
  std::size_t cells = 0;
  double given = 0.0, base = 0.0, final = 0.0;  ///< χ² of the model as given, the base, the final model
  double p_given = 1.0;                          ///< P(χ²_cells > given)
};

/// A fitted model: its parameters (the --fit set, then the candidates taken) and scores.
struct Scored {
  std::vector<FitParam> params;
  FitResult fit;
  NoiseModel noise;                  ///< the noise model it was fitted under
  std::vector<Cell> cells;           ///< in-sample residuals
  std::vector<Cell> holdout_cells;   ///< held-out residuals (each fold's rows, fitted without them)
  std::vector<std::string> notes;    ///< folds that could not be refitted, in words
  double holdout_rmse = 0.0;         ///< under its own noise model
  double aicc = 0.0;
};

struct Candidate {
  Param effect{};
  Scored scored;
  double f_statistic = 0.0;
  double p_value = 1.0;
  double holdout_current = 0.0;  ///< the current model's held-out error under this candidate's noise model
  double gain = 0.0;             ///< 1 − holdout / holdout_current
  bool identifiable = false;     ///< fitted inside its box with a finite standard error
  bool significant = false;      ///< identifiable and p < alpha / (identifiable candidates of the step)
  bool practical = false;        ///< gain >= min_gain
  [[nodiscard]] auto value() const -> double { return scored.fit.value.back(); }
  [[nodiscard]] auto se() const -> double { return scored.fit.se.back(); }
  [[nodiscard]] auto at_bound() const -> bool { return scored.fit.at_bound.back(); }
};

/// One forward-selection step: every candidate tried (those that qualify first, by F; then by p), and the one taken.
struct Step {
  std::vector<Candidate> candidates;
  std::optional<std::size_t> chosen;
  std::size_t family = 1;            ///< identifiable candidates: the Bonferroni family
  double p_threshold = 0.01;         ///< alpha / family
  std::vector<std::string> skipped;  ///< candidates that could not be evaluated, with the reason
};

/// A base parameter of --fit held at its given value because the data cannot determine it.
struct Held {
  Param param{};
  double value = 0.0, se = 0.0;  ///< where the fit left it
  std::string reason;
};

struct Diagnosis {
  Misfit given;                          ///< the model as given, no fit (under the final noise model)
  Scored base;                           ///< the identifiable --fit set refitted, no candidate
  std::vector<Held> held;                ///< --fit parameters held for identifiability
  std::vector<std::string> remarks;      ///< what was changed in the request, in words
  std::vector<Step> steps;               ///< forward selection, in order
  std::string folds;                     ///< how the data were split, in words
  std::size_t fold_count = 0;
  double alpha = 0.01;
  double min_gain = 0.10;
  NoiseModel noise;                      ///< the final model's noise model (used for every figure reported)
  std::vector<ChannelChi2> chi2;         ///< per channel, under `noise`
  std::vector<ChannelSummary> before, after;  ///< residual structure of the base and the final model

  /// The candidates taken, in order.
  [[nodiscard]] auto chosen() const -> std::vector<const Candidate*>;
  /// The first §7 effect taken, or "none".
  [[nodiscard]] auto effect_name() const -> std::string;
  /// The §7 effects taken, and the base parameters whose refit was taken.
  [[nodiscard]] auto effects() const -> std::vector<Param>;
  [[nodiscard]] auto refits() const -> std::vector<Param>;
  /// The --fit the data ask for: the identifiable --fit set and the base refits taken.
  [[nodiscard]] auto suggested_fit() const -> std::vector<Param>;
  [[nodiscard]] auto final_model() const -> const Scored&;
  /// Normalised RMSE under `noise`: the model as given, the base and the final model, in sample and held out.
  struct Figures {
    double given = 0.0, before = 0.0, after = 0.0, holdout_before = 0.0, holdout_after = 0.0;
  } figures;
  [[nodiscard]] auto rmse_given() const -> double { return figures.given; }
  [[nodiscard]] auto rmse_before() const -> double { return figures.before; }
  [[nodiscard]] auto rmse_after() const -> double { return figures.after; }
  [[nodiscard]] auto holdout_before() const -> double { return figures.holdout_before; }
  [[nodiscard]] auto holdout_after() const -> double { return figures.holdout_after; }
};

/// The parameter box and scale a fit of `p` starts from, given the model and data.
auto fit_param(Param p, const Model<double>& m, const Dataset& d) -> FitParam;

/// Run the workflow. Throws terra::error(bad_input) when the model cannot be evaluated at the data.
auto diagnose(const Model<double>& m, const Dataset& d, const DiagnoseOptions& o = {}) -> Diagnosis;

/// The residual structure of a model against the data, channel by channel.
auto summarise(const Model<double>& m, const Dataset& d, const Scales& s) -> std::vector<ChannelSummary>;

}  // namespace terra::diagnose
