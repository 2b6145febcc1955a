#include "terra/diagnose/diagnose.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <thread>
#include <cmath>
#include <numeric>
#include <optional>

#include "terra/core/error.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::diagnose {
namespace {

// A typical size for each parameter: the solver's unit step.
auto typical_scale(Param p, const Model<double>& m, const Dataset& d) -> double {
  const double x = std::abs(get(m, p));
  switch (p) {
    case Param::k_c: return std::max({x, 0.1 * m.soil.k_phi * m.wheel.width, 1.0});
    case Param::cohesion: return std::max(x, 1000.0);
    case Param::friction_angle: return std::max(x, 30.0);
    case Param::contact_a: return 0.5;
    case Param::contact_b:
    case Param::contact_c: return 0.1;
    case Param::equivalence_coefficient: return 0.5;
    case Param::slip_sinkage: return 0.5;
    case Param::stress_peak_shift: return 0.2;
    case Param::exit_rebound: return 0.1;
    case Param::tread_radius: return 0.05 * m.wheel.equivalent_radius();
    case Param::slip_shear_modulus: return 1.0;
    case Param::rate: return 1.0;
    case Param::lug_thrust: return 0.2;
    case Param::two_sided_sinkage:
    case Param::skid_sinkage: return 0.5;
    case Param::rim_friction: return 0.1;
    case Param::slip_excavation: return 0.5;
    case Param::lug_inertia: return 0.01;
    case Param::skid_bulldozing:
    case Param::bulldozing: {
      // k_b such that R_b = k_b b z0^2 is a tenth of the load at the model's mean sinkage
      const auto states = predict(m, d, all_rows(d));
      double z = 0.0, w = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < states.size(); ++k) {
        if (!states[k]) continue;
        z += states[k]->sinkage;
        w += d.rows[k].load;
        ++n;
      }
      if (n == 0 || z <= 0.0) return 1e6;
      z /= static_cast<double>(n);
      w /= static_cast<double>(n);
      return 0.1 * w / (m.wheel.width * z * z);
    }
    default: return x > 0.0 ? x : 1.0;
  }
}

auto correlation(const std::vector<double>& a, const std::vector<double>& b) -> double {
  const auto n = static_cast<double>(a.size());
  if (a.size() < 3) return 0.0;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sab += (a[k] - ma) * (b[k] - mb);
    saa += (a[k] - ma) * (a[k] - ma);
    sbb += (b[k] - mb) * (b[k] - mb);
  }
  return (saa > 0.0 && sbb > 0.0) ? sab / std::sqrt(saa * sbb) : 0.0;
}

auto aicc(double rss, std::size_t cells, std::size_t k) -> double {
  const auto m = static_cast<double>(cells);
  const auto p = static_cast<double>(k + 1);  // the parameters and the residual variance
  const double base = m * std::log(std::max(rss, 1e-300) / m) + 2.0 * p;
  return m - p - 1.0 > 0.0 ? base + 2.0 * p * (p + 1.0) / (m - p - 1.0) : inf;
}

// Fold of each row: its load level's index when there are three levels or more, otherwise its
// operating point's rank in slip within its level modulo k (interleaved slip bands; every trial of
// a set point in the same fold).
struct Folds {
  std::vector<std::size_t> of;
  std::size_t count = 0;
  std::string text;
};

auto make_folds(const Dataset& d, const Groups& g, int k) -> Folds {
  Folds f;
  f.of.assign(d.rows.size(), 0);
  if (g.level_load.size() >= 3) {
    f.of = g.level_of;
    f.count = g.level_load.size();
    f.text = fmt::format("leave one load level out ({} levels)", g.level_load.size());
    return f;
  }
  // the points are ordered by level, then slip: each point's rank within its level
  std::vector<std::size_t> rank(g.points.size(), 0);
  std::size_t most = 0;
  for (std::size_t p = 0; p < g.points.size(); ++p) {
    rank[p] = p > 0 && g.level_of[g.points[p].front()] == g.level_of[g.points[p - 1].front()] ? rank[p - 1] + 1 : 0;
    most = std::max(most, rank[p] + 1);
  }
  f.count = std::min<std::size_t>(static_cast<std::size_t>(std::max(k, 2)), most);
  if (f.count < 2) {
    f.count = 0;
    f.text = "none (one operating point: nothing to cross-validate)";
    return f;
  }
  for (std::size_t r = 0; r < d.rows.size(); ++r) f.of[r] = rank[g.point_of[r]] % f.count;
  const std::size_t reps = g.replicated();
  f.text = fmt::format("{} interleaved slip folds over {} operating points (every {}th in slip order held out{})", f.count,
                       g.points.size(), f.count, reps > 0 ? ", all trials of a point together" : "");
  return f;
}

// The noise model before any fit: the sigma columns, the stated sigmas, and the channels to
// estimate (held at the channel's RMS until the pilot's residuals are known: `pilot`).
auto initial_noise(const Dataset& d, const std::array<double, channel_count>& stated) -> NoiseModel {
  NoiseModel n;
  n.scales = channel_scales(d);
  n.dof.fill(inf);
  for (std::size_t c = 0; c < channel_count; ++c) {
    std::size_t cells = 0, with_sigma = 0;
    for (const Row& r : d.rows) {
      if (!r.has[c]) continue;
      ++cells;
      with_sigma += r.sigma[c] > 0.0 ? 1 : 0;
    }
    if (cells == 0) n.source[c] = NoiseSource::absent;
    else if (with_sigma == cells) n.source[c] = NoiseSource::column;
    else if (stated[c] > 0.0) {
      n.source[c] = NoiseSource::stated;
      n.scales.channel[c] = stated[c];
    } else {
      n.source[c] = NoiseSource::pilot;
      n.dof[c] = 0.0;
    }
  }
  return n;
}

// The residuals (measured − model) of every measured cell of `rows`; nullopt where a row cannot be solved.
auto residual_cells(const Model<double>& m, const Dataset& d, const std::vector<std::size_t>& rows)
    -> std::optional<std::vector<Cell>> {
  const auto states = predict(m, d, rows);
  std::vector<Cell> out;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& row = d.rows[rows[k]];
    for (std::size_t c = 0; c < channel_count; ++c) {
      if (!row.has[c]) continue;
      if (!states[k]) return std::nullopt;
      out.push_back({rows[k], c, row.value[c] - channel_value(*states[k], c)});
    }
  }
  return out;
}

// Each channel still to estimate (source `pilot`): the pure error of the replicated operating
// points where they give two degrees of freedom or more (of the measured values, their load
// elasticity taken out); else Gasser–Sroka–Jennen-Steinmetz pseudo-residuals of consecutive slips
// within each load level (at least one triple) of the pilot's residuals `cells` (the base model,
// fitted with `params` parameters); else the pilot's residual RMS.
// Cells with a row sigma keep it and are left out. Floored at 1e-3 of the channel's RMS.
auto estimate_noise(const NoiseModel& n, const std::vector<Cell>& cells, const Dataset& d, const Groups& g,
                    std::size_t params) -> NoiseModel {
  NoiseModel out = n;
  const Scales rms = channel_scales(d);
  for (std::size_t c = 0; c < channel_count; ++c) {
    if (n.source[c] != NoiseSource::pilot) continue;
    std::vector<double> e(d.rows.size(), 0.0);
    std::vector<bool> has(d.rows.size(), false);
    std::size_t m = 0;
    double ss_all = 0.0;
    for (const Cell& x : cells) {
      if (x.channel != c || d.rows[x.row].sigma[c] > 0.0) continue;
      e[x.row] = x.residual;
      has[x.row] = true;
      ss_all += x.residual * x.residual;
      ++m;
    }
    if (m == 0) continue;
    // pure error, of the measured values themselves: the trials about their point's mean, less a
    // common load elasticity per channel (an analysis of covariance: y_ij − ȳ_i = β ȳ_i (W_ij − W̄_i)
    // / W̄_i + e_ij) where the trials' measured loads differ, so that a rig that does not hold the
    // load is not read as noise; one degree of freedom for β
    std::vector<double> dy, dx;
    double df = 0.0;
    for (const std::vector<std::size_t>& point : g.points) {
      double sy = 0.0, sw = 0.0;
      std::size_t k = 0;
      for (std::size_t r : point)
        if (has[r]) {
          sy += d.rows[r].value[c];
          sw += d.rows[r].load;
          ++k;
        }
      if (k < 2) continue;
      const double my = sy / static_cast<double>(k), mw = sw / static_cast<double>(k);
      for (std::size_t r : point)
        if (has[r]) {
          dy.push_back(d.rows[r].value[c] - my);
          dx.push_back(my * (d.rows[r].load - mw) / mw);
        }
      df += static_cast<double>(k - 1);
    }
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t k = 0; k < dy.size(); ++k) {
      sxx += dx[k] * dx[k];
      sxy += dx[k] * dy[k];
    }
    const bool covariate = sxx > 0.0 && df >= 3.0;
    const double beta = covariate ? sxy / sxx : 0.0;
    double ss = 0.0;
    for (std::size_t k = 0; k < dy.size(); ++k) ss += (dy[k] - beta * dx[k]) * (dy[k] - beta * dx[k]);
    if (covariate) df -= 1.0;
    double sigma2 = 0.0;
    if (df >= 2.0) {
      sigma2 = ss / df;
      out.source[c] = NoiseSource::replicates;
    } else {
      // differences over slip, one value per operating point (the mean of its trials), per level
      ss = 0.0;
      df = 0.0;
      for (std::size_t l = 0; l < g.level_load.size(); ++l) {
        std::vector<std::pair<double, double>> xy;  // (slip, residual)
        for (const std::vector<std::size_t>& point : g.points) {
          if (g.level_of[point.front()] != l) continue;
          double sx = 0.0, sy = 0.0;
          std::size_t k = 0;
          for (std::size_t r : point)
            if (has[r]) {
              sx += d.rows[r].slip.s;
              sy += e[r];
              ++k;
            }
          if (k > 0) xy.emplace_back(sx / static_cast<double>(k), sy / static_cast<double>(k));
        }
        for (std::size_t k = 1; k + 1 < xy.size(); ++k) {
          const double h = xy[k + 1].first - xy[k - 1].first;
          if (!(h > 0.0)) continue;
          const double a = (xy[k + 1].first - xy[k].first) / h;
          const double b = 1.0 - a;
          const double pseudo = a * xy[k - 1].second + b * xy[k + 1].second - xy[k].second;
          ss += pseudo * pseudo / (a * a + b * b + 1.0);
          df += 1.0;
        }
      }
      if (df >= 1.0) {
        sigma2 = ss / df;
        out.source[c] = NoiseSource::differences;
        // consecutive pseudo-residuals share points (correlation -2/3, then 1/6): the estimate has
        // the variance of a chi^2 with 18/35 of a degree of freedom per pseudo-residual (GSJ 1986)
        df *= 18.0 / 35.0;
      } else {
        const double share = std::max(static_cast<double>(m) * (1.0 - static_cast<double>(params) /
                                                                          static_cast<double>(cells.size())), 1.0);
        sigma2 = ss_all / share;
        df = share;
        out.source[c] = NoiseSource::pilot;
      }
    }
    out.scales.channel[c] = std::max(std::sqrt(sigma2), 1e-3 * rms.channel[c]);
    out.dof[c] = df;
  }
  return out;
}

// A fit of `params` from `start` under a fixed noise model; `multistart`: the last parameter is
// also started from the best point of a small grid over its box.
struct NoiseFit {
  FitResult fit;
  NoiseModel noise;
  std::vector<Cell> cells;
};

auto start_grid(const FitParam& p, double at) -> std::vector<double> {
  std::vector<double> v;
  const bool base = !info(p.id).effect;
  const double mult[] = {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0};
  const double ratio[] = {0.3, 0.5, 0.7, 1.4, 2.0, 3.0};
  for (int k = 0; k < 6; ++k) {
    double x = base && at != 0.0 ? at * ratio[k] : at + mult[k] * p.scale;
    x = std::clamp(x, p.lo, p.hi);
    if (x != at) v.push_back(x);
  }
  return v;
}

// Starts a parameter's meaning reads off the data, beside the grid: for `rim_friction` the torque
// ratios T / (r W) of the driven rows (a rim at its friction cap turns at T = μ_r r W; the largest
// ratio, and the mean of the upper half), so that a cap above the grid's reach is still found.
auto data_starts(const FitParam& p, const Model<double>& m, const Dataset& d) -> std::vector<double> {
  std::vector<double> v;
  if (p.id != Param::rim_friction) return v;
  const double r = m.wheel.equivalent_radius();
  std::vector<double> ratio;
  for (const Row& row : d.rows) {
    const auto t = static_cast<std::size_t>(Channel::torque);
    if (row.has[t] && row.load > 0.0 && row.slip.s > 0.0 && r > 0.0) ratio.push_back(row.value[t] / (r * row.load));
  }
  if (ratio.empty()) return v;
  std::sort(ratio.begin(), ratio.end());
  const std::size_t half = ratio.size() / 2;
  const double upper = std::accumulate(ratio.begin() + static_cast<std::ptrdiff_t>(half), ratio.end(), 0.0) /
                       static_cast<double>(ratio.size() - half);
  for (const double x : {ratio.back(), upper})
    if (x > p.lo && x < p.hi) v.push_back(x);
  return v;
}

// Each estimated channel's weight inflated by a fit's own lack of fit there, sqrt(chi^2 / dof) where
// above 1 (the Birge ratio): a channel the model misses in shape is weighed by its misfit, so that it does
// not swamp or dilute an effect seen in another; never by more than its noise allows (the factor
// is at least 1, the noise is model-free), so a channel fitted exactly by chance gains no weight.
auto inflate_by_misfit(const NoiseModel& noise, const std::vector<Cell>& cells, const Dataset& d, std::size_t params)
    -> NoiseModel {
  NoiseModel w = noise;
  const auto total = static_cast<double>(cells.size());
  for (std::size_t c = 0; c < channel_count; ++c) {
    // a sigma the data or the user give is the noise as it is; only an estimated one is inflated
    if (noise.source[c] == NoiseSource::column || noise.source[c] == NoiseSource::stated) continue;
    double chi2 = 0.0;
    double m = 0.0;
    for (const Cell& x : cells) {
      if (x.channel != c) continue;
      const double e = x.residual / noise.scales.of(d.rows[x.row], c);
      chi2 += e * e;
      m += 1.0;
    }
    if (m == 0.0) continue;
    const double dof = std::max(m * (1.0 - static_cast<double>(params) / std::max(total, 1.0)), 1.0);
    w.scales.inflate[c] = std::max(1.0, std::sqrt(chi2 / dof));
  }
  return w;
}

// Fit `params` from `start`, the weights inflated by the fit's own lack of fit until they settle
// (inflate_by_misfit; iterated reweighting). `multistart`: the last parameter is also started from
// the best point of a small grid over its box.
auto fit_noise(const Model<double>& start, const std::vector<FitParam>& params, const Dataset& d, const NoiseModel& noise,
               const FitOptions& o, bool multistart, bool inflate = true, const Model<double>* given = nullptr)
    -> NoiseFit {
  const std::vector<std::size_t> rows = all_rows(d);
  NoiseModel w = noise;
  Model<double> from = start;
  NoiseFit out;
  for (int it = 0; it < 5; ++it) {
    FitResult f = fit(from, params, d, w.scales, rows, o);
    if (it == 0 && multistart && !params.empty()) {
      // a second start from the best point of a grid over the last parameter's box, when that
      // point alone (the others at the current optimum) already fits better than the first fit
      // (and, with `given`, the same grid with the other parameters back at their given values: a
      // refit that an earlier step bent to make up for the missing effect need not trap the fit)
      const FitParam& p = params.back();
      double best = f.misfit.rss;
      std::optional<Model<double>> best_start;
      std::vector<Model<double>> bases{from};
      if (given != nullptr && params.size() > 1) {
        Model<double> reset = from;
        for (std::size_t k = 0; k + 1 < params.size(); ++k) set(reset, params[k].id, get(*given, params[k].id));
        bases.push_back(reset);
      }
      for (const Model<double>& base : bases) {
        std::vector<double> xs = start_grid(p, get(from, p.id));
        for (const double x : data_starts(p, base, d)) xs.push_back(x);
        if (&base != &bases.front()) xs.push_back(get(from, p.id));
        for (double x : xs) {
          Model<double> m = base;
          set(m, p.id, x);
          const Misfit e = misfit(m, d, w.scales, rows);
          if (e.ok && e.rss < best) {
            best = e.rss;
            best_start = m;
          }
        }
      }
      if (best_start) {
        try {
          FitResult g = fit(*best_start, params, d, w.scales, rows, o);
          if (g.misfit.rss < f.misfit.rss) f = std::move(g);
        } catch (const terra::error&) {
          // that start could not be fitted: the start at the current optimum stands
        }
      }
    }
    auto cells = residual_cells(f.model, d, rows);
    if (!cells) {
      std::string at;
      const auto states = predict(f.model, d, rows);
      for (std::size_t k = 0; k < rows.size() && at.empty(); ++k)
        if (!states[k]) at = fmt::format("{}:{} (slip {}, load_N {})", d.file, d.rows[rows[k]].line, d.slip_of(d.rows[rows[k]]), d.rows[rows[k]].load);
      std::string values;
      for (std::size_t k = 0; k < params.size(); ++k)
        values += fmt::format("{}{} = {:.6g}", k ? ", " : "", info(params[k].id).name, f.value[k]);
      raise(errc::bad_input, fmt::format("the fitted model ({}) cannot be solved at {}", values, at));
    }
    out.fit = std::move(f);
    out.noise = w;
    out.cells = std::move(*cells);
    if (!inflate) break;
    const NoiseModel next = inflate_by_misfit(noise, out.cells, d, params.size());
    double change = 0.0;
    for (std::size_t c = 0; c < channel_count; ++c)
      change = std::max(change, std::abs(next.scales.inflate[c] / w.scales.inflate[c] - 1.0));
    if (change < 0.05) break;  // the weights settled to 5 %: the fit under them stands
    w = next;
    from = out.fit.model;
  }
  return out;
}

// Held-out residuals of fitting `params` from `full` (the fit to all data): each fold's rows
// predicted by the model fitted to the others, every trial of that fit kept valid and solvable at
// the held-out rows too. A fold that cannot be refitted is said in `notes` and its rows are
// predicted by the fit to all data.
auto holdout(const Model<double>& full, const std::vector<FitParam>& params, const Dataset& d, const Scales& s,
             const Folds& folds, const FitOptions& o, std::vector<std::string>& notes) -> std::vector<Cell> {
  std::vector<Cell> out;
  if (folds.count < 2) return out;
  for (std::size_t f = 0; f < folds.count; ++f) {
    std::vector<std::size_t> train, test;
    for (std::size_t r = 0; r < d.rows.size(); ++r) (folds.of[r] == f ? test : train).push_back(r);
    if (test.empty()) continue;
    Model<double> m = full;
    if (!params.empty()) {
      try {
        m = fit(full, params, d, s, train, o, test).model;
      } catch (const terra::error& e) {
        notes.push_back(fmt::format("fold {} could not be refitted ({}); its rows are predicted by the fit to all data",
                                    f + 1, e.what()));
      }
    }
    auto cells = residual_cells(m, d, test);
    if (!cells) {
      notes.push_back(fmt::format("fold {}: the fold's fit cannot be solved at its held-out rows; they are predicted "
                                  "by the fit to all data",
                                  f + 1));
      cells = residual_cells(full, d, test);
    }
    if (cells) out.insert(out.end(), cells->begin(), cells->end());
  }
  return out;
}

// The held-out residuals of a scored fit (the folds start from the full-data fit, a warm start,
// under its noise model).
void cross_validate_scored(Scored& out, const Dataset& d, const Folds& folds, const FitOptions& o) {
  out.holdout_cells = holdout(out.fit.model, out.params, d, out.noise.scales, folds, o, out.notes);
  out.holdout_rmse = folds.count < 2 ? std::nan("") : normalised_rmse(out.holdout_cells, d, out.noise.scales);
}

auto score(const Model<double>& start, std::vector<FitParam> params, const Dataset& d, const NoiseModel& noise,
           const Folds& folds, const FitOptions& o, bool multistart, bool cross_validate = true, bool inflate = true,
           const Model<double>* given = nullptr) -> Scored {
  Scored out;
  out.params = std::move(params);
  NoiseFit nf = fit_noise(start, out.params, d, noise, o, multistart, inflate, given);
  out.fit = std::move(nf.fit);
  out.noise = nf.noise;
  out.cells = std::move(nf.cells);
  out.aicc = aicc(out.fit.misfit.rss, out.fit.misfit.cells, out.params.size());
  out.holdout_rmse = std::nan("");
  if (cross_validate) cross_validate_scored(out, d, folds, o);
  return out;
}

auto contains(const std::vector<Param>& v, Param p) -> bool { return std::find(v.begin(), v.end(), p) != v.end(); }

auto describe_channel(const ChannelSummary& c) -> std::string {
  const char* name = channel_names[static_cast<std::size_t>(c.channel)];
  if (c.cells < 3) return fmt::format("{}: {} cells, too few to describe", name, c.cells);
  constexpr double trend = 0.5;  // |correlation| that counts as a trend
  std::string t;
  if (std::abs(c.t_bias) > 3.0 && std::abs(c.bias) > 0.01) {
    t = fmt::format("{} {}-predicted by {:.1f} % of its RMS on average", name, c.bias > 0.0 ? "under" : "over",
                    100.0 * std::abs(c.bias));
    if (std::abs(c.slip_trend) > trend)
      t += (c.slip_trend > 0.0) == (c.bias > 0.0) ? ", more so at high slip" : ", more so at low slip";
    if (std::abs(c.load_trend) > trend)
      t += (c.load_trend > 0.0) == (c.bias > 0.0) ? ", more so at high load" : ", more so at low load";
  } else if (std::abs(c.slip_trend) > trend || std::abs(c.load_trend) > trend) {
    const bool slip = std::abs(c.slip_trend) >= std::abs(c.load_trend);
    const double r = slip ? c.slip_trend : c.load_trend;
    const char* var = slip ? "slip" : "load";
    t = fmt::format("{}: no offset on average, but {}-predicted at high {} and {}-predicted at low {}", name,
                    r > 0.0 ? "under" : "over", var, r > 0.0 ? "over" : "under", var);
  } else if (c.consistent) {
    t = fmt::format("{}: no structure in the residuals", name);
  } else {
    t = fmt::format("{}: no offset or trend in slip or load, but a misfit beyond the noise", name);
  }
  const std::string fit = fmt::format("chi^2 {:.3g} for {:.3g} dof, p = {:.2g}: {}", c.chi2, c.dof, c.p_fit,
                                      c.consistent ? "consistent with the noise" : "not consistent with the noise");
  return t + fmt::format(" (normalised RMSE {:.3g}; {})", c.rmse, fit);
}

// Every fitted value of a scored model within its physical range, and the candidate's own value,
// when it is a base parameter's refit, within its refit range (refit_range); `why` names the first
// that is not.
auto plausible(const Scored& sc, const Model<double>& m, std::string& why) -> bool {
  for (std::size_t k = 0; k < sc.params.size(); ++k) {
    const Param p = sc.params[k].id;
    const bool candidate_refit = k + 1 == sc.params.size() && !info(p).effect;
    const Bounds b = candidate_refit ? refit_range(p, m) : physical_range(p, m);
    const double v = sc.fit.value[k];
    if (v < b.lo || v > b.hi) {
      why = fmt::format("{} = {:.4g} lies outside its {} range [{:.4g}, {:.4g}]", info(p).name, v,
                        candidate_refit ? "refit" : "physical", b.lo, b.hi);
      return false;
    }
  }
  return true;
}

}  // namespace

auto fit_param(Param p, const Model<double>& m, const Dataset& d) -> FitParam {
  const ParamInfo& i = info(p);
  FitParam f{p, i.lo, i.hi, typical_scale(p, m, d)};
  if (p == Param::exit_rebound) {  // 0 <= c + Δc <= 1
    f.lo = -m.contact.c;
    f.hi = 1.0 - m.contact.c;
  }
  if (p == Param::tread_radius) {  // half the radius either way
    f.lo = -0.5 * m.wheel.equivalent_radius();
    f.hi = 0.5 * m.wheel.equivalent_radius();
  }
  if (p == Param::slip_sinkage) {
    f.lo = -5.0;
    f.hi = 5.0;
  }
  if (p == Param::stress_peak_shift) {
    f.lo = -2.0;
    f.hi = 2.0;
  }
  return f;
}

auto physical_range(Param p, const Model<double>& m) -> Bounds {
  if (p == Param::tread_radius) {
    const double most = m.wheel.lug_height > 0.0 ? m.wheel.lug_height : 0.08 * m.wheel.equivalent_radius();
    return {-most, most};
  }
  return {info(p).physical_lo, info(p).physical_hi};
}

auto refit_range(Param p, const Model<double>& m) -> Bounds {
  Bounds b = physical_range(p, m);
  const double given = get(m, p);
  auto within = [&](double lo, double hi) {
    b.lo = std::max(b.lo, lo);
    b.hi = std::min(b.hi, hi);
  };
  switch (p) {
    case Param::friction_angle: within(given - 10.0, given + 10.0); break;     // a shear test's φ, ± 10°
    case Param::cohesion: within(0.0, given + 5e3); break;                     // c, + 5 kPa at most
    case Param::n: within(given - 0.5, given + 0.5); break;                    // a plate test's n, ± 0.5
    case Param::shear_modulus: within(given / 4.0, given * 4.0); break;        // K within 4x
    default: break;
  }
  return b;
}

auto diagnose_options(const DiagnoseRequest& r) -> DiagnoseOptions {
  DiagnoseOptions opt;
  for (const std::string& name : r.fit) {
    const auto p = find_parameter(name);
    if (!p) {
      std::string known;
      for (const ParamInfo& i : parameters)
        if (!i.effect) known += (known.empty() ? "" : ", ") + std::string(i.name);
      raise_field("fit", name, "is not a base parameter (one of: " + known + ")");
    }
    if (std::find(opt.fit.begin(), opt.fit.end(), *p) != opt.fit.end()) raise_field("fit", name, "is named twice");
    opt.fit.push_back(*p);
  }
  opt.alpha = r.alpha;
  opt.min_gain = r.min_gain;
  opt.max_steps = r.max_steps;
  if (r.folds < 2) raise_field("folds", std::to_string(r.folds), "must be >= 2");
  opt.folds = r.folds;
  for (const auto& [name, value] : r.sigma) {
    const std::string item = fmt::format("{}={}", name, value);
    std::size_t c = channel_count;
    for (std::size_t k = 0; k < channel_count; ++k)
      if (name == channel_columns[k]) c = k;
    if (c == channel_count)
      raise_field("sigma", item, "must be CHANNEL=VALUE with CHANNEL one of drawbar_pull_N, torque_Nm, sinkage_m");
    if (!(value > 0.0) || !std::isfinite(value))
      raise_field("sigma", item, "the value must be a finite number > 0 (the channel's 1-sigma, in its unit)");
    if (opt.sigma[c] > 0.0) raise_field("sigma", item, "names the channel twice");
    opt.sigma[c] = value;
  }
  return opt;
}

auto default_candidates() -> std::vector<Param> {
  std::vector<Param> v(candidates.begin(), candidates.end());
  v.insert(v.end(), base_candidates.begin(), base_candidates.end());
  return v;
}

auto to_string(NoiseSource s) -> const char* {
  switch (s) {
    case NoiseSource::absent: return "absent";
    case NoiseSource::column: return "column";
    case NoiseSource::stated: return "stated";
    case NoiseSource::replicates: return "replicates";
    case NoiseSource::differences: return "differences";
    case NoiseSource::pilot: return "pilot";
  }
  return "absent";
}

auto describe_noise(NoiseSource s, double dof) -> std::string {
  switch (s) {
    case NoiseSource::absent: return "not measured";
    case NoiseSource::column: return "the sigma column of each row";
    case NoiseSource::stated: return "stated (--sigma)";
    case NoiseSource::replicates:
      return fmt::format("the pure error of the replicated operating points ({:.0f} dof)", dof);
    case NoiseSource::differences:
      return fmt::format("differences over slip (Gasser, Sroka and Jennen-Steinmetz 1986) of the base model's residuals "
                         "({:.3g} dof)", dof);
    case NoiseSource::pilot:
      return fmt::format("the base model's residual RMS ({:.3g} dof): too few slips per load for differences and no "
                         "replicates", dof);
  }
  return "";
}

auto normalised_rmse(const std::vector<Cell>& cells, const Dataset& d, const Scales& s) -> double {
  if (cells.empty()) return std::nan("");
  double ss = 0.0;
  for (const Cell& c : cells) {
    const double e = c.residual / s.of(d.rows[c.row], c.channel);
    ss += e * e;
  }
  return std::sqrt(ss / static_cast<double>(cells.size()));
}

namespace {
// The candidates a forward-selection path took, in order.
auto taken(const std::vector<Step>& path) -> std::vector<const Candidate*> {
  std::vector<const Candidate*> v;
  for (const Step& s : path)
    if (s.chosen) v.push_back(&s.candidates[*s.chosen]);
  return v;
}

// A candidate that may be taken: significant, plausible, and practically (the held-out gain).
auto qualifies(const Candidate& c) -> bool { return c.significant && c.practical && c.plausible; }
}  // namespace

auto Diagnosis::chosen() const -> std::vector<const Candidate*> { return taken(steps); }

auto Diagnosis::effects() const -> std::vector<Param> {
  std::vector<Param> v;
  for (const Candidate* c : chosen())
    if (info(c->effect).effect) v.push_back(c->effect);
  return v;
}

auto Diagnosis::refits() const -> std::vector<Param> {
  std::vector<Param> v;
  for (const Candidate* c : chosen())
    if (!info(c->effect).effect) v.push_back(c->effect);
  return v;
}

auto Diagnosis::suggested_fit() const -> std::vector<Param> {
  std::vector<Param> v;
  for (const FitParam& p : base.params) v.push_back(p.id);
  for (Param p : refits()) v.push_back(p);
  return v;
}

auto Diagnosis::effect_name() const -> std::string {
  const std::vector<Param> e = effects();
  return e.empty() ? "none" : info(e.front()).name;
}

auto Diagnosis::final_model() const -> const Scored& {
  const auto c = chosen();
  return c.empty() ? base : c.back()->scored;
}


auto summarise(const Model<double>& m, const Dataset& d, const NoiseModel& noise, std::size_t params)
    -> std::vector<ChannelSummary> {
  std::vector<ChannelSummary> out;
  const Scales& s = noise.scales;
  const auto states = predict(m, d, all_rows(d));
  const auto total = static_cast<double>(d.cells());
  for (std::size_t c = 0; c < channel_count; ++c) {
    std::vector<double> res, slip, load;
    double ss = 0.0, e2 = 0.0;
    for (std::size_t r = 0; r < d.rows.size(); ++r) {
      const Row& row = d.rows[r];
      if (!row.has[c] || !states[r]) continue;
      res.push_back(row.value[c] - channel_value(*states[r], c));
      slip.push_back(row.slip.s);
      load.push_back(row.load);
      ss += row.value[c] * row.value[c];
      const double e = res.back() / s.of(row, c);
      e2 += e * e;
    }
    if (res.empty()) continue;
    ChannelSummary cs;
    cs.channel = static_cast<Channel>(c);
    cs.cells = res.size();
    const auto n = static_cast<double>(res.size());
    cs.rmse = std::sqrt(e2 / n);
    cs.chi2 = e2;
    cs.dof = std::max(n - static_cast<double>(params) * n / std::max(total, 1.0), 1.0);
    const double noise_dof = noise.dof[c];
    cs.p_fit = std::isfinite(noise_dof) ? (noise_dof > 0.0 ? gsl_cdf_fdist_Q(e2 / cs.dof, cs.dof, noise_dof) : 1.0)
                                        : gsl_cdf_chisq_Q(e2, cs.dof);
    cs.consistent = cs.p_fit >= 0.01;
    const double rms = std::sqrt(ss / n);
    const double mean = std::accumulate(res.begin(), res.end(), 0.0) / n;
    double var = 0.0;
    for (double x : res) var += (x - mean) * (x - mean);
    var = res.size() > 1 ? var / (n - 1.0) : 0.0;
    cs.bias = rms > 0.0 ? mean / rms : 0.0;
    cs.t_bias = var > 0.0 ? mean / std::sqrt(var / n) : (mean != 0.0 ? std::copysign(inf, mean) : 0.0);
    cs.slip_trend = correlation(res, slip);
    cs.load_trend = correlation(res, load);
    cs.text = describe_channel(cs);
    out.push_back(std::move(cs));
  }
  return out;
}

auto diagnose(const Model<double>& m, const Dataset& d, const DiagnoseOptions& o) -> Diagnosis {
  if (!(o.alpha > 0.0 && o.alpha < 1.0))
    raise_field("alpha", fmt::format("{}", o.alpha), "must satisfy 0 < alpha < 1");
  if (!(o.min_gain >= 0.0 && o.min_gain < 1.0))
    raise_field("min_gain", fmt::format("{}", o.min_gain), "must satisfy 0 <= min_gain < 1");
  if (o.max_steps < 1) raise_field("max_steps", fmt::format("{}", o.max_steps), "must be >= 1");
  for (std::size_t c = 0; c < channel_count; ++c)
    if (!(o.sigma[c] >= 0.0 && std::isfinite(o.sigma[c])))
      raise_field("sigma", fmt::format("{}={}", channel_columns[c], o.sigma[c]), "must be a finite value > 0");
  for (Param p : o.fit)
    if (info(p).effect)
      raise_field("fit", info(p).name, "is an effect of MODEL.md §7: diagnose tries it as a candidate, not in --fit");
  if (o.fit.size() + 1 > static_cast<std::size_t>(max_fit_parameters))
    raise_field("fit", fmt::format("{} parameters", o.fit.size()),
                fmt::format("at most {} base parameters can be refitted", max_fit_parameters - 1));
  // each step adds a parameter: no more steps than the fit can carry
  const int steps = std::min(o.max_steps, max_fit_parameters - static_cast<int>(o.fit.size()));
  Diagnosis out;
  out.alpha = o.alpha;
  out.min_gain = o.min_gain;
  const Groups groups = group_rows(d);
  const Folds folds = make_folds(d, groups, o.folds);
  out.folds = folds.text;
  out.fold_count = folds.count;
  const NoiseModel noise0 = initial_noise(d, o.sigma);
  // the model as given must be evaluable at every row (the error names the row)
  (void)fit(m, {}, d, noise0.scales, all_rows(d), o.fit_options);

  // The base: the --fit set, less any parameter the data cannot determine (held at its given value).
  // A pressure-sinkage modulus of the other law than the soil's means this law's own (MODEL.md §2:
  // Bekker's k_c, k_phi are Reece's k'_c, k'_phi), said in the report.
  std::vector<Param> fitset;
  for (Param p : o.fit) {
    Param q = p;
    const bool reece = m.soil.pressure_law == PressureLaw::reece;
    if (reece && p == Param::k_phi) q = Param::k_phi_prime;
    if (reece && p == Param::k_c) q = Param::k_c_prime;
    if (!reece && p == Param::k_phi_prime) q = Param::k_phi;
    if (!reece && p == Param::k_c_prime) q = Param::k_c;
    if (q != p)
      out.remarks.push_back(fmt::format("{} is not a parameter of the soil's {} law: {} (its counterpart) is refitted "
                                        "instead",
                                        info(p).name, reece ? "Reece" : "Bekker", info(q).name));
    if (!contains(fitset, q)) fitset.push_back(q);
  }
  while (true) {
    std::vector<FitParam> params;
    for (Param p : fitset) params.push_back(fit_param(p, m, d));
    const NoiseFit nf = fit_noise(m, params, d, noise0, o.fit_options, false);
    std::optional<std::size_t> worst;
    double badness = 0.0;
    std::string reason;
    for (std::size_t k = 0; k < params.size(); ++k) {
      const double v = nf.fit.value[k], se = nf.fit.se[k];
      double b = 0.0;
      std::string why;
      const Bounds phys = physical_range(params[k].id, m);
      if (nf.fit.at_bound[k]) {
        b = inf;
        why = fmt::format("the fit ends on its bound ({:.4g})", v);
      } else if (v < phys.lo || v > phys.hi) {
        b = inf;
        why = fmt::format("the fit takes it to {:.4g}, outside its physical range [{:.4g}, {:.4g}]", v, phys.lo, phys.hi);
      } else if (!(se <= std::abs(v))) {
        b = std::isfinite(se) ? se / std::max(std::abs(v), 1e-300) : inf;
        why = std::isfinite(se) ? fmt::format("its standard error {:.2g} exceeds its value {:.4g}", se, v)
                                : fmt::format("it is not identifiable (singular Jacobian) at {:.4g}", v);
      }
      if (b > badness) {
        badness = b;
        worst = k;
        reason = why;
      }
    }
    if (!worst) break;
    const Param p = params[*worst].id;
    out.held.push_back({p, nf.fit.value[*worst], nf.fit.se[*worst],
                        fmt::format("{} held at its given value {:.5g}{}: {}", info(p).name, get(m, p),
                                    info(p).unit == std::string("-") ? "" : std::string(" ") + info(p).unit, reason)});
    fitset.erase(std::find(fitset.begin(), fitset.end(), p));
  }
  // The noise: from the replicates, else by differences over slip, of the base model's residuals
  // (the pilot: fitted under the channels' RMS first), then the base scored again under it.
  NoiseModel noise = noise0;
  {
    std::vector<FitParam> params;
    for (Param p : fitset) params.push_back(fit_param(p, m, d));
    const NoiseFit pilot = fit_noise(m, params, d, noise0, o.fit_options, false);
    noise = estimate_noise(noise0, pilot.cells, d, groups, params.size());
    out.base = score(m, params, d, noise, folds, o.fit_options, false);
  }

  // Forward selection.
  std::vector<Param> pool;
  for (Param p : o.candidates) {
    if (contains(o.fit, p) || contains(fitset, p) || contains(pool, p)) continue;
    pool.push_back(p);
  }
  // where some channel's noise is estimated, each candidate is tested under two weightings
  int weightings = 1;
  for (std::size_t c = 0; c < channel_count; ++c)
    if (noise.source[c] == NoiseSource::replicates || noise.source[c] == NoiseSource::differences ||
        noise.source[c] == NoiseSource::pilot)
      weightings = 2;
  // One forward-selection path from the base: at each step the qualifying candidate of largest F,
  // or at the first step `first` where it qualifies there.
  // `step0`: the first step already evaluated (every path starts from the base: the same step).
  auto forward = [&](std::vector<Param> left, std::optional<Param> first, const Step* step0) -> std::vector<Step> {
  std::vector<Step> path;
  const Scored* current = &out.base;
  for (int step = 0; step < steps && !left.empty(); ++step) {
    Step st;
    if (step == 0 && step0 != nullptr) {
      st = *step0;
      st.chosen.reset();
    } else {
    const Model<double>& mc = current->fit.model;
    // every candidate of the step is independent: evaluated on worker threads, kept in left order
    std::vector<std::optional<Candidate>> found(left.size());
    std::vector<std::string> why(left.size());
    auto evaluate = [&](std::size_t i) {
      const Param e = left[i];
      if (e == Param::rate && !d.has_speed()) {
        // MODEL.md §7: at one speed of zero the rate factor is 1; without a speed k_v has no data
        why[i] = "rate: the data hold no speed (no speed_m_s column, no --speed), so a rate effect cannot be told "
                 "from the moduli";
        return;
      }
      if ((e == Param::lug_thrust || e == Param::lug_inertia) && !(mc.wheel.lug_height > 0.0)) {
        why[i] = fmt::format("{}: the wheel has no lugs (wheel.tread.lug_height 0)", info(e).name);
        return;
      }
      if (e == Param::lug_inertia) {
        const bool spins = std::any_of(d.rows.begin(), d.rows.end(),
                                       [](const Row& r) { return r.speed > 0.0 && !(r.slip.s < 1.0); });
        const char* reason = !d.has_speed() ? "the data hold no speed (no speed_m_s column, no --speed): the lugs' "
                                              "slip speed is unknown"
                             : spins ? "a row spins in place (slip 1) at a forward speed, where the slip speed has no "
                                       "value"
                             : !(mc.soil.density > 0.0) ? "the soil has no density (soil.density), the thrown soil's mass"
                                                        : nullptr;
        if (reason != nullptr) {
          why[i] = fmt::format("lug_inertia: {}", reason);
          return;
        }
      }
      if ((e == Param::two_sided_sinkage || e == Param::skid_sinkage || e == Param::skid_bulldozing) &&
          !d.has_braking()) {
        why[i] = fmt::format("{}: the data hold no braked row (slip < 0), where it differs from {}", info(e).name,
                             e == Param::skid_bulldozing ? "the base model" : "slip_sinkage");
        return;
      }
      if (e == Param::slip_excavation && d.count(Channel::sinkage) == 0) {
        why[i] = "slip_excavation: the data hold no sinkage, the only channel it changes";
        return;
      }
      if ((e == Param::slip_sinkage || e == Param::stress_peak_shift || e == Param::slip_shear_modulus) &&
          d.has_locked()) {
        why[i] = fmt::format("{}: written in terra's slip i (MODEL.md §1), it is not defined at the locked rows "
                             "(i = -inf)", info(e).name);
        return;
      }
      std::vector<FitParam> params = current->params;
      params.push_back(fit_param(e, mc, d));
      // Two weightings where a channel's noise is estimated: the noise as it is, and inflated by
      // the fit's own lack of fit (inflate_by_misfit); the more significant is kept.
      std::optional<Candidate> best;
      for (int weighting = 0; weighting < weightings; ++weighting) {
        Candidate c;
        c.effect = e;
        try {
          // reweighting starts from the data's noise model, not the current model's: a channel the
          // current model gave up on must get its weight back to be fitted
          c.scored = score(mc, params, d, noise, folds, o.fit_options, true, false, weighting == 1, &m);
        } catch (const terra::error& err) {
          if (!best) why[i] = fmt::format("{}: {}", info(e).name, err.what());
          continue;
        }
        const Scales& w = c.scored.noise.scales;
        // the current model refitted under the candidate's weights: the F-test's null
        double rss0 = misfit(mc, d, w, all_rows(d)).rss;
        if (!current->params.empty()) {
          try {
            rss0 = std::min(rss0, fit(mc, current->params, d, w, all_rows(d), o.fit_options).misfit.rss);
          } catch (const terra::error&) {
            // the current model stands as its own refit
          }
        }
        const double rss1 = c.scored.fit.misfit.rss;
        // the extra sum of squares against the candidate's residual mean square; each channel whose
        // weight the fit inflated costs a degree of freedom beyond the first
        std::size_t inflated = 0;
        for (std::size_t ch = 0; ch < channel_count; ++ch) inflated += w.inflate[ch] > 1.0 ? 1 : 0;
        const double dof = static_cast<double>(c.scored.fit.misfit.cells) - static_cast<double>(params.size()) -
                           static_cast<double>(std::max<std::size_t>(inflated, 1) - 1);
        if (dof > 0.0 && rss1 > 0.0) {
          c.f_statistic = std::max(rss0 - rss1, 0.0) / (rss1 / dof);
          c.p_value = gsl_cdf_fdist_Q(c.f_statistic, 1.0, dof);
        } else if (dof > 0.0 && rss1 == 0.0 && rss0 > 0.0) {
          c.f_statistic = inf;
          c.p_value = 0.0;
        }
        if (!best || c.p_value < best->p_value) best = std::move(c);
      }
      if (!best) return;
      Candidate& c = *best;
      c.identifiable = !c.at_bound() && std::isfinite(c.se());
      c.plausible = plausible(c.scored, mc, c.implausible);
      c.holdout_current = normalised_rmse(current->holdout_cells, d, c.scored.noise.scales);
      c.gain = std::nan("");
      found[i] = std::move(c);
    };
    const unsigned hw = o.threads > 0 ? static_cast<unsigned>(o.threads) : std::max(1u, std::thread::hardware_concurrency());
    runtime::for_each_parallel(left.size(), hw, evaluate);  // rethrows the first candidate's failure
    for (std::size_t i = 0; i < left.size(); ++i) {
      if (found[i]) st.candidates.push_back(std::move(*found[i]));
      else st.skipped.push_back(why[i]);
    }
    // The family of the Bonferroni correction: the candidates the data can determine (fit inside
    // its box, finite standard error). One on a bound is the null model itself (F = 0 at a bound
    // the null lies on) or a fit outside the physical range, and cannot be named anyway.
    const auto family = static_cast<std::size_t>(std::count_if(
        st.candidates.begin(), st.candidates.end(), [](const Candidate& c) { return c.identifiable; }));
    // (a candidate's two weightings are nearly one test, not two: the family counts it once; the
    // study measures the false alarms this gives, tests/diagnose/study.py)
    st.family = std::max<std::size_t>(family, 1);
    st.p_threshold = o.alpha / static_cast<double>(st.family);
    // only a significant candidate can be taken: the others are not cross-validated (time)
    std::vector<std::size_t> to_check;
    for (std::size_t i = 0; i < st.candidates.size(); ++i) {
      Candidate& c = st.candidates[i];
      c.significant = c.identifiable && c.p_value < st.p_threshold;
      if (c.significant) to_check.push_back(i);
    }
    runtime::for_each_parallel(to_check.size(), hw, [&](std::size_t k) {
      Candidate& c = st.candidates[to_check[k]];
      const Scales& w = c.scored.noise.scales;
      cross_validate_scored(c.scored, d, folds, o.fit_options);
      c.scored.holdout_rmse = normalised_rmse(c.scored.holdout_cells, d, w);
      c.gain = 1.0 - c.scored.holdout_rmse / c.holdout_current;
    });
    for (Candidate& c : st.candidates) c.practical = c.gain >= o.min_gain;
    // the candidates that qualify (significant, plausible, and practically: the held-out gain) by
    // their in-sample evidence (F: with one parameter each, the likelihood's order), then the others by p
    std::stable_sort(st.candidates.begin(), st.candidates.end(), [&](const Candidate& a, const Candidate& b) {
      const bool qa = qualifies(a), qb = qualifies(b);
      if (qa != qb) return qa;
      if (qa) return a.f_statistic > b.f_statistic;
      return a.p_value < b.p_value;
    });
    }
    if (!st.candidates.empty() && qualifies(st.candidates.front())) st.chosen = 0;
    if (step == 0 && first) {
      st.chosen.reset();
      for (std::size_t q = 0; q < st.candidates.size(); ++q)
        if (st.candidates[q].effect == *first && qualifies(st.candidates[q])) st.chosen = q;
    }
    path.push_back(std::move(st));
    const Step& done = path.back();
    if (!done.chosen) break;
    current = &done.candidates[*done.chosen].scored;
    left.erase(std::find(left.begin(), left.end(), done.candidates[*done.chosen].effect));
  }
  return path;
  };
  out.steps = forward(pool, std::nullopt, nullptr);
  // Forward selection is greedy: where other candidates explain the first step nearly as well (F at
  // least half the chosen one's), the search follows each of them too and keeps the path whose
  // final model predicts the held-out points best, when it does so by at least the practical gain
  // (o.min_gain); in a near tie (within 1 %) a path that opens with a §7 effect is preferred to one
  // that opens with a refit of a measured base parameter.
  if (!out.steps.empty() && out.steps.front().chosen) {
    const Step& s0 = out.steps.front();
    const Candidate& c0 = s0.candidates[*s0.chosen];
    auto final_holdout = [&](const std::vector<Step>& path) {
      const auto t = taken(path);
      return normalised_rmse((t.empty() ? out.base : t.back()->scored).holdout_cells, d, noise.scales);
    };
    const double usual = final_holdout(out.steps);
    std::optional<std::vector<Step>> best;
    double best_h = usual;
    bool best_effect = false;
    for (const Candidate& c : s0.candidates) {
      if (c.effect == c0.effect || !qualifies(c) || !(c.f_statistic >= 0.5 * c0.f_statistic)) continue;
      std::vector<Step> alt = forward(pool, c.effect, &s0);
      const double h = final_holdout(alt);
      const bool effect = info(c.effect).effect;
      out.alternatives.push_back({c.effect, h, taken(alt).size()});
      const bool better = best ? (h < best_h * 0.99 || (h <= best_h * 1.01 && effect && !best_effect))
                               : h <= (1.0 - o.min_gain) * usual;
      if (better) {
        best = std::move(alt);
        best_h = h;
        best_effect = effect;
      }
    }
    out.usual_holdout = usual;
    if (best) {
      out.alternative_taken = best->front().candidates[*best->front().chosen].effect;
      out.steps = std::move(*best);
    }
  }

  // Every figure under the noise model (model-free; not the steps' inflated weights).
  const Scored& fin = out.final_model();
  out.noise = noise;
  const Scales& s = out.noise.scales;
  out.given = misfit(m, d, s, all_rows(d));
  out.figures.given = out.given.rmse();
  out.figures.before = normalised_rmse(out.base.cells, d, s);
  out.figures.after = normalised_rmse(fin.cells, d, s);
  out.figures.holdout_before = normalised_rmse(out.base.holdout_cells, d, s);
  out.figures.holdout_after = normalised_rmse(fin.holdout_cells, d, s);
  const auto given_cells = residual_cells(m, d, all_rows(d));
  for (std::size_t c = 0; c < channel_count; ++c) {
    if (out.noise.source[c] == NoiseSource::absent) continue;
    ChannelChi2 x;
    x.channel = static_cast<Channel>(c);
    auto chi2 = [&](const std::vector<Cell>& cells) {
      double v = 0.0;
      for (const Cell& e : cells)
        if (e.channel == c) v += std::pow(e.residual / s.of(d.rows[e.row], c), 2);
      return v;
    };
    x.cells = d.count(x.channel);
    x.given = given_cells ? chi2(*given_cells) : inf;
    x.base = chi2(out.base.cells);
    x.final = chi2(fin.cells);
    // the model as given against the noise: chi^2 for an exact sigma, else F against the noise's own dof
    const double nd = out.noise.dof[c];
    const double cells = static_cast<double>(x.cells);
    x.p_given = !std::isfinite(x.given) ? 0.0
                : std::isfinite(nd)      ? (nd > 0.0 ? gsl_cdf_fdist_Q(x.given / cells, cells, nd) : 1.0)
                                         : gsl_cdf_chisq_Q(x.given, cells);
    out.chi2.push_back(x);
  }
  out.before = summarise(out.base.fit.model, d, out.noise, out.base.params.size());
  out.after = summarise(fin.fit.model, d, out.noise, fin.params.size());
  return out;
}

}  // namespace terra::diagnose
