// terra::bevameter: a real bevameter's measurements (CSV files) and the soil fitted to them —
// what `terra bevameter fit` and terra.bevameter_fit run (README "terra bevameter fit").
//
// Plate sinkage CSV: a header naming the columns plate_width_m, sinkage_m, pressure_Pa (in any
// order; other columns are ignored), then one row per sample; the rows of one plate share its
// plate_width_m (Bekker's b: a rectangular plate's smaller side, a circular plate's radius), at
// least two distinct widths. Shear-box CSV: normal_stress_Pa, shear_displacement_m,
// shear_stress_Pa, the rows of one test sharing its normal_stress_Pa, at least two distinct
// stresses. Blank lines and lines starting with '#' are skipped; a cell may be quoted. Curves
// come in the order of their first row.
//
// The fit (fit_soil): Bekker's n, k_c, k_φ jointly over min_sinkage <= z <= max_sinkage (the
// samples with z > 0 and p > 0); Janosi's K with a free τ_max per shear curve (the curves'
// asymptotic strengths); Mohr–Coulomb's c, φ through those τ_max with their covariance
// (bevameter/fit.hpp).
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "terra/plot/figure.hpp"

#include "terra/bevameter/fit.hpp"

namespace terra::bevameter {

/// The plate curves of a plate sinkage CSV's text; `name` names it in messages. Throws
/// terra::error(bad_input) "NAME:LINE: field 'COLUMN' = 'VALUE': RULE" for a bad cell (not a finite
/// number, a width or a sinkage out of range), a missing column, a row of the wrong length, or
/// too few plates (fewer than two widths) or samples (fewer than three a plate).
auto parse_plate_csv(std::string_view text, std::string_view name) -> std::vector<PlateCurve>;
/// The same from a file (terra::error(io) when it cannot be read).
auto read_plate_csv(const std::string& path) -> std::vector<PlateCurve>;
/// The shear curves of a shear-box CSV's text (the same rules: σ > 0, j >= 0, τ finite).
auto parse_shear_csv(std::string_view text, std::string_view name) -> std::vector<ShearCurve>;
auto read_shear_csv(const std::string& path) -> std::vector<ShearCurve>;

struct FitOptions {
  double min_sinkage_m = 0.0;  ///< the Bekker fit's range (samples with z > 0 only)
  double max_sinkage_m = std::numeric_limits<double>::infinity();
};
/// Throws terra::error(bad_input) naming the option when the range is empty or not >= 0.
void validate(const FitOptions& o);

struct SoilFit {
  FitOptions options;
  std::vector<PlateCurve> plates;
  std::vector<ShearCurve> shears;
  BekkerFit bekker;
  JanosiFit janosi;     ///< K and one τ_max per curve
  CoulombFit coulomb;   ///< through janosi's τ_max
};

/// Fit the soil to the measured curves. Throws terra::error(no_convergence) when a fit cannot
/// be made (too few samples in the sinkage range, widths or stresses that do not separate the
/// parameters).
auto fit_soil(std::vector<PlateCurve> plates, std::vector<ShearCurve> shears, const FitOptions& o = {}) -> SoilFit;

/// The fit as one JSON object (the keys of `terra bevameter fit --json` and terra.bevameter_fit):
/// n, k_c, k_phi, c, phi_deg, K, each with its _se (phi_se_deg), then "bekker" (points,
/// rms_log_residual, r2_log, k, k_se, plates: each width's own n and k), "janosi", "coulomb",
/// "shears" (each σ's τ_max), and the files (null when none). A NaN (c_se when c is held at 0)
/// is null.
struct JsonFiles {
  std::string plates, shear, soil_file, plot;
};
auto to_json(const SoilFit& f, const JsonFiles& files) -> std::string;
/// The fit as the text report of `terra bevameter fit` (the files it wrote named at the end).
auto to_text(const SoilFit& f, const JsonFiles& files) -> std::string;
/// The p–z samples with the Bekker fit above the τ–j samples with the Janosi fit (as data for terra/plot).
auto fit_figure(const SoilFit& f) -> plot::Figure;

/// The soil file of the fit (soil_toml of fit.hpp) with the measurements' summary as its header.
/// density_kg_m3: written as the soil's density (0: not measured; the Bekker law does not use it).
auto soil_toml(const SoilFit& f, const std::string& name, const std::string& source, double density_kg_m3) -> std::string;

}  // namespace terra::bevameter
