// Synthetic measured data: a model (with whatever effect it holds) solved at chosen loads and
// slips, Gaussian noise added, channels or cells left out. The test bed of the diagnose workflow.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "terra/diagnose/data.hpp"
#include "terra/core/params.hpp"

namespace terra::diagnose {

struct SynthOptions {
  std::vector<double> loads;
  std::vector<double> slips;
  std::array<bool, channel_count> channels{true, true, true};  ///< channels to write
  double noise = 0.02;        ///< 1-sigma noise as a fraction of each channel's RMS over the clean data
  std::uint64_t seed = 1;     ///< GSL's mt19937 seed: the same seed gives the same data on every machine
  double missing = 0.0;       ///< probability that a cell is left empty (at least one cell stays per row)
  bool write_sigma = true;    ///< write the sigma_* columns (the noise's sigma)
  std::vector<double> speeds; ///< forward speeds, m/s (each load at each speed; empty: no speed column)
  SlipConvention convention = SlipConvention::terra;  ///< of `slips` and of the data written
  int replicates = 1;         ///< trials per operating point, each with its own noise (a rig's repeats)
  double load_scatter = 0.0;  ///< 1-sigma of each trial's measured load, a fraction of the nominal (rigs
                              ///< that do not hold the load): the row's load_N is the trial's
};

/// Channels by name (drawbar_pull, torque, sinkage). Throws terra::error(bad_input) naming
/// `option` and the unknown name.
auto parse_channels(const std::vector<std::string>& names, const char* option) -> std::array<bool, channel_count>;

/// Generate the data. Throws terra::error(wheel_buried) naming the point when one cannot be solved,
/// terra::error(bad_input) on a bad option.
auto synthesize(const Model<double>& m, const SynthOptions& o) -> Dataset;

}  // namespace terra::diagnose
