// terra::bevameter: soil identification from bevameter tests (MODEL.md §2–3) — the Bekker
// pressure–sinkage law from plate sinkage curves at two or more plate widths, the Janosi shear
// modulus K and the Mohr–Coulomb c, φ from shear-box curves at two or more normal stresses — and
// the soil file (MODEL.md §9) they make. Pure functions of measured curves: no DEM. The virtual
// bevameter (include/terra/dem/bevameter.hpp) feeds them its DEM curves; `terra bevameter fit` and
// terra.bevameter_fit feed them a real bevameter's CSV files (bevameter/csv.hpp).
//
// Bekker (Bekker 1969; Wong, Theory of Ground Vehicles §2.2): p = (k_c / b + k_φ) z^n. In log–log,
// ln p = a_i + n ln z with one intercept a_i per plate and one n (ordinary least squares over the
// samples with z_min <= z <= z_max and p > 0); k_i = exp(a_i) = k_c / b_i + k_φ is then solved for
// (k_c, k_φ) by least squares over the plates (exact for two), the SEs propagated from the a_i's
// covariance. Each plate's own p = k z^n is fitted as well (a check that one n serves all).
//
// Janosi (Janosi & Hanamoto 1961): τ = τ_max (1 − exp(−j / K)), one K for all the curves; the τ_max
// either given (one per curve: K alone is fitted) or fitted with K (linear for a given K, so K is
// found on a 400-point logarithmic grid from 0.01 j_min to 10 j_max, then refined by golden
// section to 1e-12 in ln K). SEs: s² (JᵀJ)⁻¹ at the optimum.
//
// Mohr–Coulomb: τ_max = c + σ tan φ, a line through the (σ_i, τ_max,i); the variances are the
// larger of the residual ones and those propagated from the τ_max's covariance. A negative
// intercept is refitted with c = 0 (c_on_bound; the free line is reported beside it).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace terra::bevameter {

/// One plate's pressure–sinkage samples (in any order of z).
struct PlateCurve {
  double width_m = 0.0;              ///< b: a rectangular plate's smaller side, a circular plate's radius
  std::vector<double> sinkage_m;     ///< z
  std::vector<double> pressure_Pa;   ///< p
};

/// One plate's own p = k z^n (the joint fit's check).
struct PlateFit {
  double width_m = 0.0;
  double n = 0.0, n_se = 0.0;
  double k = 0.0, k_se = 0.0;        ///< N/m^(n+2)
  std::size_t fit_points = 0;
};

struct BekkerFit {
  double n = 0.0, n_se = 0.0;
  double k_c = 0.0, k_c_se = 0.0;      ///< N/m^(n+1)
  double k_phi = 0.0, k_phi_se = 0.0;  ///< N/m^(n+2)
  std::vector<double> k, k_se;         ///< k_c / b + k_φ per plate (joint n)
  double rms_log_residual = 0.0;       ///< RMS of ln p − ln p̂ (≈ relative RMS)
  double r2_log = 0.0;
  std::size_t points = 0;
  std::vector<PlateFit> plates;        ///< each plate alone
};

/// One normal stress's shear stress–displacement samples.
struct ShearCurve {
  double normal_stress_Pa = 0.0;       ///< σ (names the curve in messages; Coulomb takes its σ apart)
  std::vector<double> displacement_m;  ///< j
  std::vector<double> shear_stress_Pa; ///< τ
};

struct JanosiFit {
  double K = 0.0, K_se = 0.0;          ///< m
  bool fixed_tau_max = false;          ///< the τ_max were given (K alone fitted)
  std::vector<double> tau_max, tau_max_se;  ///< Pa, per curve (given, or fitted with K)
  std::vector<std::vector<double>> tau_max_cov;  ///< their covariance, Pa² (0 when given)
  double rms_residual_Pa = 0.0;
  std::size_t points = 0;
  bool on_bound = false;               ///< K at its search bound
};

struct CoulombFit {
  double c = 0.0, c_se = 0.0;          ///< Pa (c_se NaN when c is held at 0)
  double phi_deg = 0.0, phi_se_deg = 0.0;
  double c_free = 0.0, c_free_se = 0.0;  ///< the unconstrained line
  double phi_free_deg = 0.0, phi_free_se_deg = 0.0;
  bool c_on_bound = false;             ///< the free intercept was < 0: refitted with c = 0
  double rms_residual_Pa = 0.0;
};

/// The joint Bekker fit over z_min <= z <= z_max (and each plate's own). Throws
/// terra::error(no_convergence) when a plate has fewer than 3 samples with p > 0 in range, or the
/// widths do not separate k_c from k_φ (fewer than two distinct widths).
auto fit_bekker(const std::vector<PlateCurve>& plates, double z_min, double z_max) -> BekkerFit;
/// τ = τ_max,i (1 − exp(−j/K)) over all the curves' samples with j > 0, one K: with fixed_tau_max
/// the τ_max are those (K alone), else one τ_max per curve is fitted with K. Throws
/// terra::error(no_convergence) when a curve has fewer than 3 samples with j > 0.
auto fit_janosi(const std::vector<ShearCurve>& shears, const std::vector<double>* fixed_tau_max = nullptr) -> JanosiFit;
/// Mohr–Coulomb through (σ_i, τ_i) with the τ covariance (may be empty: residual SEs only).
auto fit_coulomb(const std::vector<double>& sigma, const std::vector<double>& tau,
                 const std::vector<std::vector<double>>& tau_cov) -> CoulombFit;

// --- the fitted laws, evaluated (for plots and checks) -------------------------------------------

/// p = (k_c / b + k_φ) z^n (Bekker).
[[nodiscard]] auto bekker_pressure(const BekkerFit& f, double width_m, double z) -> double;
/// τ = τ_max (1 − exp(−j / K)) (Janosi).
[[nodiscard]] auto janosi_shear(double tau_max, double K, double j) -> double;
/// τ_max = c + σ tan φ (Mohr–Coulomb).
[[nodiscard]] auto coulomb_strength(const CoulombFit& f, double sigma) -> double;

/// A sampled curve of a fitted law.
struct LawCurve {
  std::vector<double> x, y;
};
/// bekker_pressure at `points` evenly spaced z from z_lo to z_hi.
auto bekker_curve(const BekkerFit& f, double width_m, double z_lo, double z_hi, int points = 61) -> LawCurve;
/// janosi_shear at `points` evenly spaced j from 0 to j_max.
auto janosi_curve(double tau_max, double K, double j_max, int points = 61) -> LawCurve;

// --- the soil file -------------------------------------------------------------------------------

/// A [soil] table (MODEL.md §9, the layout of models/soils/*.toml): the fitted n, k_c, k_φ, c, φ, K
/// and a density, each line with its unit and standard error as a comment, after the comment
/// lines `header` (each written as "# line"). Written by terra::io's soil writer (io::soil_toml),
/// so that load_model reads it back. density_note: the density line's comment.
struct SoilFile {
  std::string name, source;
  std::vector<std::string> header;
  double density_kg_m3 = 0.0;
  std::string density_note;
};
auto soil_toml(const BekkerFit& b, const CoulombFit& c, const JanosiFit& j, const SoilFile& file) -> std::string;

}  // namespace terra::bevameter
