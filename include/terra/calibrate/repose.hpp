// terra::calibrate_repose: the DEM repose test (terra::dem::run_repose, seed §3.3.1) as the
// response of the calibration loop, with the settings that key its run store. Built with the DEM
// (TERRA_BUILD_DEM); `terra calibrate repose --response dem` is this.
#pragma once

#include <vector>

#include "terra/calibrate/design.hpp"
#include "terra/calibrate/loop.hpp"
#include "terra/calibrate/store.hpp"
#include "terra/dem/repose.hpp"

namespace terra::calibrate {

/// The angle of repose (degrees) at the factors' values: the factors named `restitution`,
/// `static_friction` and `rolling_friction` set the sand–sand contact of `base`, every other
/// setting is base's. Runs on one thread (base.threads is ignored): bit-for-bit repeatable.
auto repose_response(const dem::ReposeSettings& base, const std::vector<Factor>& factors) -> Response;

/// Everything one repose run depends on but the seed and the calibrated factors (threads
/// excluded), as `repose.<name>` entries of the run store's settings.
auto repose_store_settings(const dem::ReposeSettings& s) -> StoreSettings;

}  // namespace terra::calibrate
