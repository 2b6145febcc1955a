// The DEM repose test as a calibration response (terra/calibrate/repose.hpp).
#include "terra/calibrate/repose.hpp"

#include <fmt/format.h>

#include <string>

namespace terra::calibrate {

auto repose_response(const dem::ReposeSettings& base, const std::vector<Factor>& factors) -> Response {
  dem::ReposeSettings one = base;
  one.threads = 1;
  return [one, factors](const std::vector<double>& x, std::uint64_t seed) {
    dem::ReposeSettings s = one;
    s.restitution = factor_value(factors, x, "restitution", s.restitution);
    s.static_friction = factor_value(factors, x, "static_friction", s.static_friction);
    s.rolling_friction = factor_value(factors, x, "rolling_friction", s.rolling_friction);
    return dem::run_repose(s, seed).angle_deg;
  };
}

auto repose_store_settings(const dem::ReposeSettings& s) -> StoreSettings {
  auto num = [](double v) { return fmt::format("{}", v); };  // shortest round trip
  StoreSettings out{{"repose.restitution", num(s.restitution)},
          {"repose.static_friction", num(s.static_friction)},
          {"repose.rolling_friction", num(s.rolling_friction)},
          {"repose.radius", num(s.radius)},
          {"repose.radius_spread", num(s.radius_spread)},
          {"repose.density", num(s.density)},
          {"repose.youngs_modulus", num(s.youngs_modulus)},
          {"repose.poisson", num(s.poisson)},
          {"repose.cylinder_diameter", num(s.cylinder_diameter)},
          {"repose.cylinder_height", num(s.cylinder_height)},
          {"repose.fill_height", num(s.fill_height)},
          {"repose.lift_speed", num(s.lift_speed)},
          {"repose.wall_restitution", num(s.wall_restitution)},
          {"repose.wall_static_friction", num(s.wall_static_friction)},
          {"repose.wall_rolling_friction", num(s.wall_rolling_friction)},
          {"repose.floor_static_friction", num(s.floor_static_friction)},
          {"repose.floor_rolling_friction", num(s.floor_rolling_friction)},
          {"repose.floor_contact", std::string(dem::floor_name(s.floor_contact))},
          {"repose.bulk_fraction", num(s.bulk_fraction)},
          {"repose.insert_fraction", num(s.insert_fraction)},
          {"repose.fill_from_settled", s.fill_from_settled ? "true" : "false"},
          {"repose.fill_static_friction", num(s.fill_static_friction)},
          {"repose.fill_rolling_friction", num(s.fill_rolling_friction)},
          {"repose.fit_inner", num(s.fit_inner)},
          {"repose.fit_outer", num(s.fit_outer)},
          {"repose.rayleigh_fraction", num(s.rayleigh_fraction)},
          {"repose.settle_energy_ratio", num(s.settle_energy_ratio)},
          {"repose.lift_energy_ratio", num(s.lift_energy_ratio)},
          {"repose.lift_time", num(s.lift_time)},
          {"repose.max_time", num(s.max_time)}};
  // Eq. 26's stores keep the settings they had before the law could be chosen
  if (!s.contact.is_default())
    for (const auto& [k, v] : dem::contact_meta(s.contact)) out.push_back({"repose." + k, v});
  return out;
}

}  // namespace terra::calibrate
