// Experimental designs: coding, Box–Behnken, central composite, factorial, steepest ascent, run order.
#include "terra/calibrate/design.hpp"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <string_view>
#include <cmath>
#include <numeric>
#include <random>

#include "terra/core/error.hpp"
#include "terra/core/number.hpp"

namespace terra::calibrate {
namespace {

auto idx(std::size_t i) -> Eigen::Index { return static_cast<Eigen::Index>(i); }

// Append all 2^m sign combinations of the factors in `block` (0-based), the first varying fastest.
void append_block(std::vector<std::vector<double>>& rows, std::size_t k, const std::vector<std::size_t>& block) {
  const std::size_t m = block.size();
  for (std::size_t c = 0; c < (std::size_t{1} << m); ++c) {
    std::vector<double> r(k, 0.0);
    for (std::size_t j = 0; j < m; ++j) r[block[j]] = ((c >> j) & 1U) ? 1.0 : -1.0;
    rows.push_back(r);
  }
}

auto to_matrix(const std::vector<std::vector<double>>& rows, std::size_t k) -> Eigen::MatrixXd {
  Eigen::MatrixXd m(idx(rows.size()), idx(k));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < k; ++j) m(idx(i), idx(j)) = rows[i][j];
  return m;
}

void append_centres(std::vector<std::vector<double>>& rows, std::size_t k, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) rows.emplace_back(k, 0.0);
}

}  // namespace

void check_factors(const std::vector<Factor>& factors) {
  if (factors.empty()) raise_field("factor", "(none)", "at least one factor is needed");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const Factor& f = factors[i];
    if (f.name.empty()) raise_field("factor", fmt::format("#{}", i + 1), "needs a name");
    if (!std::isfinite(f.low) || !std::isfinite(f.high) || !(f.low < f.high))
      raise_field(fmt::format("factor {}", f.name), fmt::format("{}:{}", f.low, f.high),
                  "must satisfy LOW < HIGH (finite numbers)");
    for (std::size_t j = 0; j < i; ++j)
      if (factors[j].name == f.name) raise_field("factor", f.name, "is named twice");
  }
}

auto to_coded(const std::vector<Factor>& factors, const Eigen::MatrixXd& actual) -> Eigen::MatrixXd {
  Eigen::MatrixXd c(actual.rows(), actual.cols());
  for (Eigen::Index j = 0; j < actual.cols(); ++j)
    for (Eigen::Index i = 0; i < actual.rows(); ++i)
      c(i, j) = factors[static_cast<std::size_t>(j)].to_coded(actual(i, j));
  return c;
}

auto to_actual(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded) -> Eigen::MatrixXd {
  Eigen::MatrixXd a(coded.rows(), coded.cols());
  for (Eigen::Index j = 0; j < coded.cols(); ++j)
    for (Eigen::Index i = 0; i < coded.rows(); ++i)
      a(i, j) = factors[static_cast<std::size_t>(j)].to_actual(coded(i, j));
  return a;
}

auto factor_letter(std::size_t i) -> std::string {
  static constexpr std::string_view letters = "ABCDEFGHJKLMNOPQRSTUVWXYZ";
  if (i < letters.size()) return std::string(1, letters[i]);
  return fmt::format("X{}", i + 1);
}

auto box_behnken(std::size_t k, std::size_t centre_points) -> Eigen::MatrixXd {
  std::vector<std::vector<std::size_t>> blocks;
  if (k >= 3 && k <= 5) {
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b) blocks.push_back({a, b});
  } else if (k == 6) {  // Box & Behnken (1960): each factor in 3 blocks, every pair in at least one
    blocks = {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  } else if (k == 7) {  // a balanced incomplete block design: every pair exactly once
    blocks = {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  } else {
    raise_field("factors", std::to_string(k), "a Box-Behnken design needs 3 to 7 factors");
  }
  std::vector<std::vector<double>> rows;
  for (const auto& b : blocks) append_block(rows, k, b);
  append_centres(rows, k, centre_points);
  return to_matrix(rows, k);
}

auto rotatable_alpha(std::size_t k) -> double { return std::pow(std::ldexp(1.0, static_cast<int>(k)), 0.25); }

auto central_composite(std::size_t k, double alpha, std::size_t centre_points) -> Eigen::MatrixXd {
  if (k < 2 || k > 10) raise_field("factors", std::to_string(k), "a central composite design needs 2 to 10 factors");
  if (!(alpha > 0.0) || !std::isfinite(alpha)) raise_field("alpha", fmt::format("{}", alpha), "must be > 0");
  std::vector<std::size_t> all(k);
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::vector<std::vector<double>> rows;
  append_block(rows, k, all);
  for (std::size_t j = 0; j < k; ++j)
    for (double s : {-1.0, 1.0}) {
      std::vector<double> r(k, 0.0);
      r[j] = s * alpha;
      rows.push_back(r);
    }
  append_centres(rows, k, centre_points);
  return to_matrix(rows, k);
}

auto full_factorial(std::size_t k, std::size_t levels, std::size_t centre_points) -> Eigen::MatrixXd {
  if (k < 1 || k > 12) raise_field("factors", std::to_string(k), "a full factorial needs 1 to 12 factors");
  if (levels < 2 || levels > 20) raise_field("levels", std::to_string(levels), "must be 2 to 20");
  std::size_t n = 1;
  for (std::size_t j = 0; j < k; ++j) n *= levels;
  if (n > 1000000) raise_field("levels", std::to_string(levels), "the full factorial would have over 10^6 runs");
  std::vector<std::vector<double>> rows;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<double> row(k);
    std::size_t c = r;
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t l = c % levels;
      c /= levels;
      row[j] = -1.0 + 2.0 * static_cast<double>(l) / static_cast<double>(levels - 1);
    }
    rows.push_back(row);
  }
  append_centres(rows, k, centre_points);
  return to_matrix(rows, k);
}

auto steepest_ascent_path(const std::vector<Factor>& factors, std::size_t levels) -> Eigen::MatrixXd {
  check_factors(factors);
  if (levels < 2) raise_field("levels", std::to_string(levels), "a path needs at least 2 levels");
  Eigen::MatrixXd m(idx(levels), idx(factors.size()));
  for (std::size_t l = 0; l < levels; ++l)
    for (std::size_t j = 0; j < factors.size(); ++j) {
      const double t = static_cast<double>(l) / static_cast<double>(levels - 1);
      m(idx(l), idx(j)) = l + 1 == levels ? factors[j].high : factors[j].low + t * (factors[j].high - factors[j].low);
    }
  return m;
}

auto steepest_ascent_gradient(const std::vector<Factor>& factors, const Eigen::VectorXd& gradient, double step,
                              std::size_t levels) -> Eigen::MatrixXd {
  check_factors(factors);
  if (gradient.size() != idx(factors.size()))
    raise_field("gradient", std::to_string(gradient.size()), "needs one coefficient per factor");
  const double bmax = gradient.cwiseAbs().maxCoeff();
  if (!(bmax > 0.0)) raise_field("gradient", "0", "a zero gradient has no direction of ascent");
  if (!std::isfinite(step) || step == 0.0) raise_field("step", fmt::format("{}", step), "must be non-zero");
  const Eigen::VectorXd delta = gradient / bmax * step;  // coded units per level
  Eigen::MatrixXd coded(idx(levels), idx(factors.size()));
  for (std::size_t l = 0; l < levels; ++l) coded.row(idx(l)) = (static_cast<double>(l) * delta).transpose();
  return to_actual(factors, coded);
}

auto choose_on_path(const std::vector<double>& responses, double target) -> PathChoice {
  if (responses.empty()) raise_field("responses", "(none)", "a path needs at least one response");
  if (target == 0.0 || !std::isfinite(target)) raise_field("target", fmt::format("{}", target), "must be finite and non-zero");
  PathChoice c;
  for (double y : responses) c.relative_error_percent.push_back(100.0 * std::abs(y - target) / std::abs(target));
  for (std::size_t i = 1; i < responses.size(); ++i)
    if (c.relative_error_percent[i] < c.relative_error_percent[c.centre]) c.centre = i;
  c.low = c.centre == 0 ? 0 : c.centre - 1;
  c.high = c.centre + 1 < responses.size() ? c.centre + 1 : c.centre;
  return c;
}

auto random_run_order(std::size_t n, std::uint64_t seed) -> std::vector<std::size_t> {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{1});
  std::mt19937_64 rng(seed);
  for (std::size_t i = n; i > 1; --i) {  // Fisher–Yates; rejection sampling for an unbiased index
    const std::uint64_t bound = i;
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
    std::uint64_t r = rng();
    while (r >= limit) r = rng();
    std::swap(order[i - 1], order[static_cast<std::size_t>(r % bound)]);
  }
  return order;
}

auto parse_factor(const std::string& spec, const std::string& names) -> Factor {
  const auto eq = spec.find('=');
  const auto colon = spec.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    raise_field("factor", spec, names.empty() ? "must be NAME=LOW:HIGH" : "must be NAME=LOW:HIGH (" + names + ")");
  Factor f;
  f.name = spec.substr(0, eq);
  const std::string lo = spec.substr(eq + 1, colon - eq - 1);
  const std::string hi = spec.substr(colon + 1);
  const auto l = parse_number(lo), h = parse_number(hi);
  if (!l) raise_field("factor " + f.name, lo, "LOW must be a finite number (NAME=LOW:HIGH)");
  if (!h) raise_field("factor " + f.name, hi, "HIGH must be a finite number (NAME=LOW:HIGH)");
  f.low = *l;
  f.high = *h;
  if (!(f.low < f.high)) raise_field("factor " + f.name, lo + ":" + hi, "must satisfy LOW < HIGH");
  return f;
}

auto parse_factors(const std::vector<std::string>& specs) -> std::vector<Factor> {
  std::vector<Factor> f;
  for (const auto& s : specs) f.push_back(parse_factor(s));
  check_factors(f);
  return f;
}

}  // namespace terra::calibrate
