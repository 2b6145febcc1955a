// The options of terra dem bin, sweep and export: the soil-bin choice (terra/dem/bin_report.hpp)
// and what a run of it needs besides (seeds, threads, directories, output).
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "common.hpp"
#include "terra/dem/bin_report.hpp"

namespace terra::cli {

struct BinOptions {
  dem::BinChoice choice;
  std::string slips = "0.3";
  SlipConvention convention = SlipConvention::terra;  // the bin drives the tire: 0 <= slip < 1, the same in both
  int seeds = 1;
  long long first_seed = 1;
  int threads = 1;
  std::string out = "bin";
  std::string work;  // the settled beds; default OUT/beds
  bool json = false;
  bool progress = false;
  bool no_plot = false;
  bool sweep = false;
};

/// --rolling-law eq26|cdt, --rolling-torsion and --tangential-cap total|liggghts, on every DEM
/// command (terra/dem/contact.hpp).
void add_contact_options(CLI::App& app, dem::ContactChoice& c);
/// Their flags, for naming_flags.
auto contact_flags() -> FlagNames;

/// Register the options every soil-bin command shares.
void add_bin_options(CLI::App* c, const std::shared_ptr<BinOptions>& b);

/// The flags of BinChoice's members (and of the slips: --slips for a sweep, else --slip).
auto bin_flags(bool sweep) -> FlagNames;

/// The subcommands of the other files: tire (dem_tire.cpp), export and import (dem_exchange.cpp).
void setup_dem_tire(CLI::App& dem);
void setup_dem_exchange(CLI::App& dem);

}  // namespace terra::cli
