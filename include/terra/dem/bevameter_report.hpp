// terra::dem the virtual bevameter's reports: the soil file (MODEL.md §9, the layout of
// models/soils/*.toml) with its provenance, the p–z, τ–j and Mohr–Coulomb figures (as data for
// terra/plot), and the JSON object and text table of `terra dem bevameter` (with --plates-only:
// the plates and the Bekker fit alone).
#pragma once

#include <string>
#include <vector>

#include "terra/dem/bevameter.hpp"
#include "terra/plot/figure.hpp"

namespace terra::dem {

/// The settings of a scale: smoke, default or paper ("seed" is read as paper). Throws bad_input
/// naming `scale`.
auto bevameter_settings(const std::string& scale) -> BevameterSettings;

/// What the reports say besides the result.
struct BevameterReportHead {
  std::string scale;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string bed;              ///< the bed's checkpoint
  std::string soil_file;        ///< where the soil file was written
  std::string soil_file_error;  ///< why it does not read as a model ("" when it does)
  std::string plot;             ///< the figure's file ("" for none)
};

auto soil_toml(const BevameterResult& r, const BevameterReportHead& h) -> std::string;
/// The figures at `path` (and, with the shear, PATH-coulomb.EXT: the Mohr–Coulomb line).
auto bevameter_figures(const BevameterResult& r, const BevameterReportHead& h, const std::string& path)
    -> std::vector<plot::NamedFigure>;
auto bevameter_json(const BevameterResult& r, const BevameterReportHead& h) -> std::string;
auto bevameter_text(const BevameterResult& r, const BevameterReportHead& h) -> std::string;
auto plates_only_json(const BevameterResult& r, const BevameterReportHead& h) -> std::string;
auto plates_only_text(const BevameterResult& r, const BevameterReportHead& h) -> std::string;

}  // namespace terra::dem
