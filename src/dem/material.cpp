// Material mixing (seed §3.1 Eqs. 17, 21; EDEM Hertz–Mindlin no-slip) and input rules.
#include "terra/dem/material.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "terra/core/error.hpp"

namespace terra::dem {

auto Material::is_rigid() const noexcept -> bool { return std::isinf(youngs_modulus); }

auto damping_ratio(double restitution) -> double {
  if (!(restitution > 0.0)) return -1.0;  // e -> 0: ln e -> -inf, β -> -1 (guard, DEM-Engine habit)
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

namespace {

// Normal compliance (1-ν²)/E and shear compliance 2(2-ν)(1+ν)/E = (2-ν)/G of one body; 0 if rigid.
auto normal_compliance(const Material& m) -> double {
  return m.is_rigid() ? 0.0 : (1.0 - m.poisson * m.poisson) / m.youngs_modulus;
}
auto shear_compliance(const Material& m) -> double {
  return m.is_rigid() ? 0.0 : 2.0 * (2.0 - m.poisson) * (1.0 + m.poisson) / m.youngs_modulus;
}

}  // namespace

auto MaterialTable::add(const Material& m) -> MaterialId {
  if (!(m.youngs_modulus > 0.0))
    raise_field("material.youngs_modulus", fmt::format("{}", m.youngs_modulus), "must be > 0 (Pa)");
  if (!m.is_rigid()) {
    if (!(m.poisson > -1.0 && m.poisson < 0.5))
      raise_field("material.poisson", fmt::format("{}", m.poisson), "must satisfy -1 < nu < 0.5");
    if (!(m.density > 0.0 && std::isfinite(m.density)))
      raise_field("material.density", fmt::format("{}", m.density), "must be > 0 (kg/m^3)");
  }
  if (materials_.size() >= 0xFFFFu) raise(errc::bad_input, "too many DEM materials (at most 65535)");
  const std::size_t n = materials_.size();
  std::vector<PairProperties> p((n + 1) * (n + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) p[a * (n + 1) + b] = properties_[a * n + b];
  properties_ = std::move(p);
  materials_.push_back(m);
  remix();
  return static_cast<MaterialId>(n);
}

void MaterialTable::set_pair(MaterialId a, MaterialId b, const PairProperties& p) {
  if (a >= materials_.size() || b >= materials_.size())
    raise_field("material pair", fmt::format("({}, {})", a, b), fmt::format("must name materials < {}", size()));
  if (!(p.restitution > 0.0 && p.restitution <= 1.0))
    raise_field("pair.restitution", fmt::format("{}", p.restitution), "must satisfy 0 < e <= 1");
  if (!(p.friction >= 0.0 && std::isfinite(p.friction)))
    raise_field("pair.friction", fmt::format("{}", p.friction), "must be >= 0");
  if (!(p.rolling_friction >= 0.0 && std::isfinite(p.rolling_friction)))
    raise_field("pair.rolling_friction", fmt::format("{}", p.rolling_friction), "must be >= 0");
  properties_[index(a, b)] = p;
  properties_[index(b, a)] = p;
  remix();
}

void MaterialTable::remix() {
  const std::size_t n = materials_.size();
  coefficients_.assign(n * n, PairCoefficients{});
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const Material& ma = materials_[a];
      const Material& mb = materials_[b];
      const PairProperties& p = properties_[a * n + b];
      PairCoefficients& c = coefficients_[a * n + b];
      c.youngs_eff = 1.0 / (normal_compliance(ma) + normal_compliance(mb));  // seed Eq. 17 (inf if both rigid)
      c.shear_eff = 1.0 / (shear_compliance(ma) + shear_compliance(mb));     // EDEM / Mindlin 1949
      c.beta = damping_ratio(p.restitution);                                  // seed Eq. 21
      c.friction = p.friction;
      c.rolling_friction = p.rolling_friction;
    }
  }
}

}  // namespace terra::dem
