// The Bekker, Janosi and Mohr–Coulomb fits of bevameter curves (terra/bevameter/fit.hpp), the
// laws they fit, evaluated, and the soil file they make.
#include "terra/bevameter/fit.hpp"

#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/io/model_file.hpp"

namespace terra::bevameter {

namespace {

using Matrix = std::vector<std::vector<double>>;

auto nan() -> double { return std::numeric_limits<double>::quiet_NaN(); }

// --- small dense linear algebra (a few parameters) -----------------------------------------------

/// The inverse of a symmetric positive definite matrix (Eigen's full-pivot LU); empty when it is
/// singular to a pivot 1e-14 of the largest.
auto invert(const Matrix& a) -> Matrix {
  const auto n = static_cast<Eigen::Index>(a.size());
  Eigen::MatrixXd m(n, n);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < n; ++c) m(r, c) = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  lu.setThreshold(1e-14);
  if (!lu.isInvertible()) return {};
  const Eigen::MatrixXd inv = lu.inverse();
  Matrix out(a.size(), std::vector<double>(a.size()));
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < n; ++c) out[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = inv(r, c);
  return out;
}

/// XᵀX of a design given by rows.
auto gram(const Matrix& rows, std::size_t p) -> Matrix {
  Matrix g(p, std::vector<double>(p, 0.0));
  for (const auto& r : rows)
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b < p; ++b) g[a][b] += r[a] * r[b];
  return g;
}

/// Ordinary least squares: β, (XᵀX)⁻¹ and the residual sum of squares. Empty β when singular.
struct Ols {
  std::vector<double> beta;
  Matrix xtx_inv;
  double rss = 0.0;
};
auto ols(const Matrix& rows, const std::vector<double>& y, std::size_t p) -> Ols {
  Ols o;
  o.xtx_inv = invert(gram(rows, p));
  if (o.xtx_inv.empty()) return o;
  std::vector<double> xty(p, 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t a = 0; a < p; ++a) xty[a] += rows[i][a] * y[i];
  o.beta.assign(p, 0.0);
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) o.beta[a] += o.xtx_inv[a][b] * xty[b];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double f = 0.0;
    for (std::size_t a = 0; a < p; ++a) f += rows[i][a] * o.beta[a];
    o.rss += (y[i] - f) * (y[i] - f);
  }
  return o;
}

}  // namespace

// --- fits ----------------------------------------------------------------------------------------------

auto fit_bekker(const std::vector<PlateCurve>& plates, double z_min, double z_max) -> BekkerFit {
  const std::size_t m = plates.size();
  std::vector<PlateFit> own(m);
  Matrix rows;
  std::vector<double> y;
  for (std::size_t i = 0; i < m; ++i) {
    const PlateCurve& c = plates[i];
    PlateFit& pf = own[i];
    pf.width_m = c.width_m;
    Matrix ri;
    std::vector<double> yi;
    for (std::size_t k = 0; k < c.sinkage_m.size(); ++k) {
      const double z = c.sinkage_m[k];
      const double p = c.pressure_Pa[k];
      if (z < z_min || z > z_max || !(p > 0.0)) continue;
      ri.push_back({1.0, std::log(z)});
      yi.push_back(std::log(p));
      std::vector<double> r(m + 1, 0.0);
      r[i] = 1.0;
      r[m] = std::log(z);
      rows.push_back(std::move(r));
      y.push_back(std::log(p));
    }
    if (ri.size() < 3)
      raise(errc::no_convergence, fmt::format("bevameter: plate {} m has {} bins with p > 0 in {} <= z <= {} m (need 3)",
                                              c.width_m, ri.size(), z_min, z_max));
    const Ols o = ols(ri, yi, 2);
    if (o.beta.empty()) raise(errc::no_convergence, fmt::format("bevameter: plate {} m: singular log-log fit", c.width_m));
    const double s2 = o.rss / static_cast<double>(ri.size() - 2);
    pf.n = o.beta[1];
    pf.n_se = ri.size() > 2 ? std::sqrt(s2 * o.xtx_inv[1][1]) : nan();
    pf.k = std::exp(o.beta[0]);
    pf.k_se = pf.k * std::sqrt(s2 * o.xtx_inv[0][0]);
    pf.fit_points = ri.size();
  }
  BekkerFit f;
  f.plates = std::move(own);
  const Ols o = ols(rows, y, m + 1);
  if (o.beta.empty()) raise(errc::no_convergence, "bevameter: singular joint Bekker fit");
  const std::size_t npts = rows.size();
  const double s2 = o.rss / static_cast<double>(npts - m - 1);
  f.points = npts;
  f.n = o.beta[m];
  f.n_se = std::sqrt(s2 * o.xtx_inv[m][m]);
  f.rms_log_residual = std::sqrt(o.rss / static_cast<double>(npts));
  double ym = 0.0;
  for (double v : y) ym += v;
  ym /= static_cast<double>(npts);
  double tss = 0.0;
  for (double v : y) tss += (v - ym) * (v - ym);
  f.r2_log = tss > 0.0 ? 1.0 - o.rss / tss : nan();
  // k_i = exp(a_i) = k_c / b_i + k_phi: least squares over the plates (exact for two), the
  // covariance propagated from that of the a_i.
  Matrix cov_k(m, std::vector<double>(m, 0.0));
  for (std::size_t i = 0; i < m; ++i) {
    f.k.push_back(std::exp(o.beta[i]));
    f.k_se.push_back(f.k[i] * std::sqrt(s2 * o.xtx_inv[i][i]));
  }
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) cov_k[i][j] = f.k[i] * f.k[j] * s2 * o.xtx_inv[i][j];
  Matrix a2;
  for (const PlateCurve& c : plates) a2.push_back({1.0 / c.width_m, 1.0});
  const Matrix g = invert(gram(a2, 2));
  if (g.empty()) raise(errc::no_convergence, "bevameter: the plate widths do not separate k_c from k_phi");
  Matrix mm(2, std::vector<double>(m, 0.0));  // (AᵀA)⁻¹Aᵀ
  for (std::size_t r = 0; r < 2; ++r)
    for (std::size_t i = 0; i < m; ++i) mm[r][i] = g[r][0] * a2[i][0] + g[r][1] * a2[i][1];
  double beta[2] = {0.0, 0.0};
  double cov[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  for (std::size_t r = 0; r < 2; ++r) {
    for (std::size_t i = 0; i < m; ++i) beta[r] += mm[r][i] * f.k[i];
    for (std::size_t q = 0; q < 2; ++q)
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j) cov[r][q] += mm[r][i] * cov_k[i][j] * mm[q][j];
  }
  f.k_c = beta[0];
  f.k_phi = beta[1];
  f.k_c_se = std::sqrt(cov[0][0]);
  f.k_phi_se = std::sqrt(cov[1][1]);
  return f;
}

auto fit_janosi(const std::vector<ShearCurve>& shears, const std::vector<double>* fixed_tau_max) -> JanosiFit {
  const std::size_t m = shears.size();
  const bool fixed = fixed_tau_max != nullptr;
  if (fixed && fixed_tau_max->size() != m) raise(errc::internal, "fit_janosi: one fixed tau_max per curve");
  struct Point {
    std::size_t curve;
    double j, tau;
  };
  std::vector<Point> pts;
  double jmax = 0.0;
  double jmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < shears[i].displacement_m.size(); ++k) {
      const double j = shears[i].displacement_m[k];
      if (!(j > 0.0)) continue;
      pts.push_back({i, j, shears[i].shear_stress_Pa[k]});
      jmax = std::max(jmax, j);
      jmin = std::min(jmin, j);
      ++n;
    }
    if (n < 3)
      raise(errc::no_convergence, fmt::format("bevameter: the shear curve at {} Pa has {} bins (need 3)",
                                              shears[i].normal_stress_Pa, n));
  }
  // For a given K the free τ_max are linear: τ_max,i = Σ τ f / Σ f², f = 1 − exp(−j/K).
  auto profile = [&](double K, std::vector<double>* tmax) -> double {
    std::vector<double> t(m);
    if (fixed) {
      t = *fixed_tau_max;
    } else {
      std::vector<double> ff(m, 0.0);
      std::vector<double> tf(m, 0.0);
      for (const Point& p : pts) {
        const double f = -std::expm1(-p.j / K);
        ff[p.curve] += f * f;
        tf[p.curve] += p.tau * f;
      }
      for (std::size_t i = 0; i < m; ++i) t[i] = tf[i] / ff[i];
    }
    double rss = 0.0;
    for (const Point& p : pts) {
      const double r = p.tau - t[p.curve] * -std::expm1(-p.j / K);
      rss += r * r;
    }
    if (tmax) *tmax = t;
    return rss;
  };
  const double lo = std::log(0.01 * jmin);
  const double hi = std::log(10.0 * jmax);
  constexpr int grid = 400;
  int best = 0;
  double best_rss = std::numeric_limits<double>::infinity();
  for (int g = 0; g <= grid; ++g) {
    const double rss = profile(std::exp(lo + (hi - lo) * g / grid), nullptr);
    if (rss < best_rss) {
      best_rss = rss;
      best = g;
    }
  }
  JanosiFit f;
  f.fixed_tau_max = fixed;
  f.on_bound = best == 0 || best == grid;
  double a = lo + (hi - lo) * std::max(0, best - 1) / grid;
  double b = lo + (hi - lo) * std::min(grid, best + 1) / grid;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200 && b - a > 1e-12; ++it) {
    const double c1 = b - phi * (b - a);
    const double c2 = a + phi * (b - a);
    if (profile(std::exp(c1), nullptr) < profile(std::exp(c2), nullptr)) b = c2;
    else a = c1;
  }
  const double K = std::exp(0.5 * (a + b));
  const double rss = profile(K, &f.tau_max);
  f.K = K;
  f.points = pts.size();
  f.rms_residual_Pa = std::sqrt(rss / static_cast<double>(pts.size()));
  // Covariance s² (JᵀJ)⁻¹ over (τ_max,1..m, K), or over K alone when the τ_max are given.
  const std::size_t np = fixed ? 1 : m + 1;
  const std::size_t ik = np - 1;  // K's index
  Matrix jtj(np, std::vector<double>(np, 0.0));
  for (const Point& p : pts) {
    std::vector<double> r(np, 0.0);
    const double ex = std::exp(-p.j / K);
    if (!fixed) r[p.curve] = 1.0 - ex;
    r[ik] = -f.tau_max[p.curve] * p.j / (K * K) * ex;
    for (std::size_t u = 0; u < np; ++u)
      for (std::size_t v = 0; v < np; ++v) jtj[u][v] += r[u] * r[v];
  }
  const Matrix inv = invert(jtj);
  const double dof = static_cast<double>(pts.size()) - static_cast<double>(np);
  const double s2 = dof > 0.0 ? rss / dof : nan();
  f.tau_max_cov.assign(m, std::vector<double>(m, fixed ? 0.0 : nan()));
  f.tau_max_se.assign(m, fixed ? 0.0 : nan());
  f.K_se = nan();
  if (!inv.empty()) {
    if (!fixed)
      for (std::size_t u = 0; u < m; ++u) {
        for (std::size_t v = 0; v < m; ++v) f.tau_max_cov[u][v] = s2 * inv[u][v];
        f.tau_max_se[u] = std::sqrt(s2 * inv[u][u]);
      }
    f.K_se = std::sqrt(s2 * inv[ik][ik]);
  }
  return f;
}

auto fit_coulomb(const std::vector<double>& sigma, const std::vector<double>& tau, const Matrix& tau_cov) -> CoulombFit {
  const std::size_t m = sigma.size();
  if (m < 2 || tau.size() != m) raise(errc::internal, "fit_coulomb: needs two or more (sigma, tau) pairs");
  const bool have_cov = tau_cov.size() == m;
  const double deg = 180.0 / std::numbers::pi;
  CoulombFit f;
  Matrix rows;
  for (double s : sigma) rows.push_back({1.0, s});
  const Ols o = ols(rows, tau, 2);
  if (o.beta.empty()) raise(errc::no_convergence, "bevameter: the normal stresses do not separate c from phi");
  // Variances: the larger of the residual one (s² (AᵀA)⁻¹, s² = RSS/(m − 2)) and the one
  // propagated from the τ covariance (M Σ Mᵀ, M = (AᵀA)⁻¹Aᵀ).
  auto line_var = [&](std::size_t r) {
    double v = m > 2 ? o.rss / static_cast<double>(m - 2) * o.xtx_inv[r][r] : 0.0;
    if (have_cov) {
      double pv = 0.0;
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j) {
          const double mi = o.xtx_inv[r][0] + o.xtx_inv[r][1] * sigma[i];
          const double mj = o.xtx_inv[r][0] + o.xtx_inv[r][1] * sigma[j];
          pv += mi * tau_cov[i][j] * mj;
        }
      if (std::isfinite(pv)) v = std::max(v, pv);
    }
    return v;
  };
  f.c_free = o.beta[0];
  f.c_free_se = std::sqrt(line_var(0));
  const double t_free = o.beta[1];
  f.phi_free_deg = std::atan(t_free) * deg;
  f.phi_free_se_deg = std::sqrt(line_var(1)) / (1.0 + t_free * t_free) * deg;
  double t = t_free;
  double t_se = std::sqrt(line_var(1));
  if (f.c_free >= 0.0) {
    f.c = f.c_free;
    f.c_se = f.c_free_se;
  } else {
    // c held at 0: τ = σ tan φ.
    f.c_on_bound = true;
    double ss = 0.0;
    double st = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      ss += sigma[i] * sigma[i];
      st += sigma[i] * tau[i];
    }
    t = st / ss;
    double rss = 0.0;
    for (std::size_t i = 0; i < m; ++i) rss += (tau[i] - t * sigma[i]) * (tau[i] - t * sigma[i]);
    double v = m > 1 ? rss / static_cast<double>(m - 1) / ss : 0.0;
    if (have_cov) {
      double pv = 0.0;
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j) pv += sigma[i] * tau_cov[i][j] * sigma[j];
      pv /= ss * ss;
      if (std::isfinite(pv)) v = std::max(v, pv);
    }
    f.c = 0.0;
    f.c_se = nan();
    t_se = std::sqrt(v);
  }
  f.phi_deg = std::atan(t) * deg;
  f.phi_se_deg = t_se / (1.0 + t * t) * deg;
  double rss = 0.0;
  for (std::size_t i = 0; i < m; ++i) rss += std::pow(tau[i] - f.c - t * sigma[i], 2);
  f.rms_residual_Pa = std::sqrt(rss / static_cast<double>(m));
  return f;
}

// --- the fitted laws -------------------------------------------------------------------------------

auto bekker_pressure(const BekkerFit& f, double width_m, double z) -> double {
  return (f.k_c / width_m + f.k_phi) * std::pow(z, f.n);
}

auto janosi_shear(double tau_max, double K, double j) -> double { return tau_max * -std::expm1(-j / K); }

auto coulomb_strength(const CoulombFit& f, double sigma) -> double {
  return f.c + std::tan(f.phi_deg * std::numbers::pi / 180.0) * sigma;
}

auto bekker_curve(const BekkerFit& f, double width_m, double z_lo, double z_hi, int points) -> LawCurve {
  LawCurve c;
  const int last = std::max(points, 2) - 1;
  for (int k = 0; k <= last; ++k) {
    const double z = z_lo + (z_hi - z_lo) * k / static_cast<double>(last);
    c.x.push_back(z);
    c.y.push_back(bekker_pressure(f, width_m, z));
  }
  return c;
}

auto janosi_curve(double tau_max, double K, double j_max, int points) -> LawCurve {
  LawCurve c;
  const int last = std::max(points, 2) - 1;
  for (int k = 0; k <= last; ++k) {
    const double j = j_max * k / static_cast<double>(last);
    c.x.push_back(j);
    c.y.push_back(janosi_shear(tau_max, K, j));
  }
  return c;
}

// --- the soil file -----------------------------------------------------------------------------------

auto soil_toml(const BekkerFit& b, const CoulombFit& c, const JanosiFit& j, const SoilFile& file) -> std::string {
  Soil<double> soil;
  soil.pressure_law = PressureLaw::bekker;
  soil.n = b.n;
  soil.k_c = b.k_c;
  soil.k_phi = b.k_phi;
  soil.cohesion = c.c;
  soil.friction_angle = c.phi_deg * std::numbers::pi / 180.0;
  soil.shear_modulus = j.K;
  soil.density = file.density_kg_m3;
  io::ModelInfo info;
  info.soil_name = file.name;
  info.soil_source = file.source;
  const std::map<std::string, std::string> comments{
      {"soil.n", fmt::format("+- {:.3g}", b.n_se)},
      {"soil.k_c", fmt::format("N/m^(n+1)   +- {:.3g}", b.k_c_se)},
      {"soil.k_phi", fmt::format("N/m^(n+2)   +- {:.3g}", b.k_phi_se)},
      {"soil.cohesion", c.c_on_bound ? std::string("Pa          (held at 0: no SE)") : fmt::format("Pa          +- {:.3g}", c.c_se)},
      {"soil.friction_angle_deg", fmt::format("+- {:.3g}", c.phi_se_deg)},
      {"soil.shear_modulus", fmt::format("K, m        +- {:.3g}", j.K_se)},
      {"soil.density", "kg/m^3      " + file.density_note},
  };
  std::string t;
  for (const std::string& line : file.header) t += line.empty() ? std::string("#\n") : "# " + line + "\n";
  return t + io::soil_toml(soil, info, comments);
}

}  // namespace terra::bevameter
