// The diagnose workflow (MODEL.md §7, §10): where the model and the data disagree, which effect of
// §7 is missing (or which base parameter is off), the model with it added and its fitted
// parameter, and how much of the gap it closes.
//
// Noise model. Each channel (drawbar pull, torque, sinkage) has its own 1-sigma noise: the row's
// sigma_* column where given, else a stated value (DiagnoseOptions::sigma, --sigma), else
// estimated from the data without the model being judged:
//  - from the replicates where rows repeat an operating point (the same slip set point and load
//    level, terra/diagnose/data.hpp: Groups): the pure error, the scatter of the trials about
//    their point's mean, as the seed's ANOVA does; where the trials' measured loads differ, less a
//    load elasticity common to the channel's points (an analysis of covariance, one dof);
//  - otherwise by differences over slip: Gasser, Sroka and Jennen-Steinmetz's (1986, Biometrika
//    73) pseudo-residuals of consecutive triples within each load level, taken of the pilot's
//    residuals (the pilot removes the curve's curvature, which would otherwise count as noise);
//  - where neither can be formed (fewer than three slips per level, no replicate), the pilot's
//    own residual RMS, said as such.
// The final model never sets its own noise. Each channel's consistency with its noise is a
// lack-of-fit test: the final model's chi^2 per degree of freedom against the noise estimate's
// own degrees of freedom (an F-test; chi^2 where the noise is a column or stated).
//
// Selection rule (forward selection, at most max_steps steps). At each step every remaining
// candidate (the MODEL.md §7 effects and a refit of each base parameter not in --fit) is fitted on
// top of the current model, multi-started (a small grid over its box plus the current optimum;
// rim_friction also from the data's torque ratios T / (r W), the cap a rim at its friction turns
// at), under the step's weights: the noise, each channel's scale inflated by the current model's lack of
// fit there where it has one (sqrt(chi^2/dof) above 1, so that a channel missed in shape does not
// dilute the test of an effect seen in another, and no channel weighs more than its noise). It is
// compared with the current model by the extra-sum-of-squares F-test (one extra parameter) and by
// its cross-validated error (leave one load level out with three
// levels or more, otherwise k interleaved folds of operating points, all trials of a point held
// out together; each fold's fit kept inside the model's valid domain at every row). A candidate
// qualifies when p < alpha/m (Bonferroni over the m identifiable candidates of the step: fitted
// inside the box with a finite standard error), every fitted value lies in its physical range (the
// field tables' `physical`; otherwise it is reported as implausible) and it lowers the held-out
// error by at least min_gain. The qualifying candidate with the largest F is taken; selection
// stops when none qualifies.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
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

/// The options as a front end names them (the CLI's --fit, --sigma, ...; Python's keywords): the
/// base parameters to refit by name, the channels' stated sigma by column name.
struct DiagnoseRequest {
  std::vector<std::string> fit;
  double alpha = 0.01;
  double min_gain = 0.10;
  int max_steps = 3;
  int folds = 5;
  std::vector<std::pair<std::string, double>> sigma;
};
/// The options of a request. Throws bad_input naming `fit` (not a base parameter, or twice),
/// `sigma` (not a channel, twice, or not > 0) or `folds` (< 2).
auto diagnose_options(const DiagnoseRequest& r) -> DiagnoseOptions;

/// Where a channel's noise comes from (see the file's head).
enum class NoiseSource { absent, column, stated, replicates, differences, pilot };
auto to_string(NoiseSource s) -> const char*;
/// In words: "the pure error of 9 replicated operating points (18 dof)".
auto describe_noise(NoiseSource s, double dof) -> std::string;

/// The noise model: per channel, its sigma (for cells with no row sigma), where it came from and
/// its degrees of freedom (inf for a column or a stated sigma).
struct NoiseModel {
  Scales scales;
  std::array<NoiseSource, channel_count> source{};
  std::array<double, channel_count> dof{};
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
  double chi2 = 0.0;       ///< sum of squared normalised residuals
  double dof = 0.0;        ///< the channel's residual degrees of freedom (cells less its share of the parameters)
  double p_fit = 1.0;      ///< lack of fit: P(F(dof, noise dof) > chi2 / dof) (chi^2 for an exact noise)
  bool consistent = true;  ///< p_fit >= 0.01: the model is consistent with the channel's noise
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
  bool plausible = true;         ///< every fitted value in its physical range
  std::string implausible;       ///< which was not, in words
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
  std::vector<Step> steps;               ///< forward selection, in order (the path kept)
  /// The other first steps followed (a candidate of the first step with at least half the chosen
  /// one's F): the first candidate, the final held-out error of its path, its steps.
  struct Alternative {
    Param first;
    double holdout = 0.0;
    std::size_t steps = 0;  ///< candidates taken on it
  };
  std::vector<Alternative> alternatives;
  std::optional<Param> alternative_taken;  ///< the first step of the path kept, where it is an alternative
  double usual_holdout = 0.0;              ///< the final held-out error of the plain greedy path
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

/// The range a fitted value of `p` is physically plausible in (the file's unit): its row's in the
/// field tables, and for tread_radius no more than the lugs' height on a wheel with lugs, 8 % of
/// the radius on a smooth one (a tyre's rolling radius differs from its nominal by a few per cent).
auto physical_range(Param p, const Model<double>& m) -> Bounds;

/// Where a base parameter tried as a candidate refit (not in --fit) is plausible: its physical
/// range and a band about its given value, which came from a measurement (φ ± 10°, c + 5 kPa at
/// most, n ± 0.5, K within 4x); a refit beyond it contradicts the soil's own tests and is reported
/// as implausible. Effects and --fit parameters: physical_range.
auto refit_range(Param p, const Model<double>& m) -> Bounds;

/// Run the workflow. Throws terra::error(bad_input) when the model cannot be evaluated at the data.
auto diagnose(const Model<double>& m, const Dataset& d, const DiagnoseOptions& o = {}) -> Diagnosis;

/// The residual structure of a model with `params` fitted parameters against the data, channel by
/// channel, and its consistency with the noise model.
auto summarise(const Model<double>& m, const Dataset& d, const NoiseModel& noise, std::size_t params = 0)
    -> std::vector<ChannelSummary>;

}  // namespace terra::diagnose
