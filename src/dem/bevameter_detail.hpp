// What the virtual bevameter's experiments (bevameter_experiments.cpp) and the whole test
// (bevameter.cpp) share inside terra::dem: the progress report and the engine restored from the
// settled bed with the shear tray's material.
#pragma once

#include <algorithm>
#include <string_view>

#include "terra/dem/bevameter.hpp"
#include "terra/dem/engine.hpp"

namespace terra::dem::detail {

inline void report(const BevameterProgress& progress, std::string_view run, std::string_view stage, double f) {
  if (progress) progress(run, stage, std::clamp(f, 0.0, 1.0));
}

/// The bed's engine (its checkpoint), with the tray's material in the bin's rubber slot.
auto restored_engine(const BevameterSettings& s, const SettledBed& bed, int threads) -> Engine;

}  // namespace terra::dem::detail
