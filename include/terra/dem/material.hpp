// terra::dem materials: per-material elastic constants and per-pair contact coefficients
// (restitution, static friction, rolling friction), mixed once into the effective values the
// contact laws read (seed §3.1, Eqs. 17, 21, 24; EDEM Hertz–Mindlin no-slip).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace terra::dem {

using MaterialId = std::uint16_t;

/// Elastic constants of one material, SI units. A rigid body (the plane of Chung & Ooi Test 2)
/// has an infinite Young's modulus and adds no compliance to a pair.
struct Material {
  double youngs_modulus = 0.0;  ///< E, Pa (infinity: rigid)
  double poisson = 0.0;         ///< ν, -1 < ν < 0.5
  double density = 0.0;         ///< ρ, kg/m³ (unused for a rigid wall)

  static constexpr auto rigid() noexcept -> Material {
    return {std::numeric_limits<double>::infinity(), 0.0, std::numeric_limits<double>::infinity()};
  }
  [[nodiscard]] auto is_rigid() const noexcept -> bool;
};

/// What a material pair is given (seed §3.2: the three calibrated contact parameters).
struct PairProperties {
  double restitution = 1.0;       ///< e, 0 < e <= 1 (1: elastic)
  double friction = 0.0;          ///< μs, static (Coulomb) friction coefficient
  double rolling_friction = 0.0;  ///< μr, rolling friction coefficient (dimensionless)
};

/// What the contact laws read for a pair, mixed once when the pair is set.
struct PairCoefficients {
  double youngs_eff = 0.0;        ///< E*: 1/E* = (1-ν1²)/E1 + (1-ν2²)/E2 (seed Eq. 17)
  double shear_eff = 0.0;         ///< G*: 1/G* = 2(2-ν1)(1+ν1)/E1 + 2(2-ν2)(1+ν2)/E2 (EDEM; Mindlin 1949)
  double beta = 0.0;              ///< β = ln e / √(ln² e + π²) <= 0 (seed Eq. 21)
  double friction = 0.0;          ///< μs
  double rolling_friction = 0.0;  ///< μr
};

/// Damping ratio from the restitution coefficient (seed Eq. 21; exact for a linear spring–dashpot):
/// β = ln e / √(ln² e + π²), in [-1, 0]; e -> 0 gives -1 without evaluating ln 0.
auto damping_ratio(double restitution) -> double;

/// Materials and their pair table. Adding a material or setting a pair re-mixes the table; a pair
/// never set is elastic and frictionless (PairProperties{}).
class MaterialTable {
 public:
  /// Add a material (throws terra::error(bad_input) for E <= 0, ν outside (-1, 0.5), ρ <= 0).
  auto add(const Material& m) -> MaterialId;
  /// Set the contact properties of a pair, both orders (throws for e outside (0, 1], μ < 0).
  void set_pair(MaterialId a, MaterialId b, const PairProperties& p);

  [[nodiscard]] auto size() const noexcept -> std::size_t { return materials_.size(); }
  [[nodiscard]] auto material(MaterialId m) const -> const Material& { return materials_.at(m); }
  [[nodiscard]] auto properties(MaterialId a, MaterialId b) const -> const PairProperties& {
    return properties_.at(index(a, b));
  }
  /// The mixed coefficients of a pair: one indexed load, no branches (the contact loop's lookup).
  [[nodiscard]] auto pair(MaterialId a, MaterialId b) const noexcept -> const PairCoefficients& {
    return coefficients_[index(a, b)];
  }

 private:
  [[nodiscard]] auto index(MaterialId a, MaterialId b) const noexcept -> std::size_t {
    return static_cast<std::size_t>(a) * materials_.size() + b;
  }
  void remix();

  std::vector<Material> materials_;
  std::vector<PairProperties> properties_;      // n × n, symmetric
  std::vector<PairCoefficients> coefficients_;  // n × n, symmetric
};

}  // namespace terra::dem
