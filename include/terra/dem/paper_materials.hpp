// terra::dem::paper — the materials of the DEM tire–sand paper this kernel reproduces (World
// Electric Vehicle Journal 2025, 16(10), 569), stated once: the sand (Table 5, its contact
// parameters as calibrated in §3.3.4), the steel of the cylinder and the bin (Table 6) and the
// sand–steel contact (§3.4, its ref. 23). Every settings struct of the DEM takes its defaults
// from here (ReposeSettings, SandBedSettings; the rubber's in SandBedSettings).
#pragma once

namespace terra::dem::paper {

inline constexpr double sand_radius = 0.002;           ///< R, m (the paper's 4 mm spheres)
inline constexpr double sand_density = 2650.0;         ///< kg/m³
inline constexpr double sand_youngs_modulus = 2e8;     ///< Pa
inline constexpr double sand_poisson = 0.21;
inline constexpr double sand_restitution = 0.638;      ///< e, sand–sand (calibrated)
inline constexpr double sand_static_friction = 1.89;   ///< μs, sand–sand (calibrated)
inline constexpr double sand_rolling_friction = 0.283; ///< μr, sand–sand (calibrated)

inline constexpr double steel_youngs_modulus = 7e10;   ///< Pa
inline constexpr double steel_poisson = 0.3;
inline constexpr double steel_density = 7800.0;        ///< kg/m³
inline constexpr double sand_steel_restitution = 0.6;
inline constexpr double sand_steel_static_friction = 0.5;
inline constexpr double sand_steel_rolling_friction = 0.05;

}  // namespace terra::dem::paper
