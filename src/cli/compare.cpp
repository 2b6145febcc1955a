// terra compare: DEM soil-bin sweeps (terra dem sweep's sweep.csv) beside the analytic model on the
// same sand (a soil file, e.g. from terra dem bevameter): drawbar pull, torque and sinkage against
// slip in one table and one plot, per tire (the treaded tire through its model file's tread, the
// equivalent radius of the paper's Eq. 13). terra/io/compare.hpp does the work.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/io/compare.hpp"

namespace terra::cli {
namespace {

struct CompareOptions {
  std::vector<std::string> dem;     // NAME=sweep.csv
  std::vector<std::string> wheels;  // NAME=wheel.toml (default models/wheels/205_55_R16_NAME.toml)
  io::CompareRequest request;
  std::string plot = "compare.png";
  bool no_plot = false;
  std::string csv;
  bool json = false;
  SlipConvention convention = SlipConvention::terra;  // the DEM bin's slips are driven: the same in both
};

auto split_pair(const std::string& s, const char* option) -> std::pair<std::string, std::string> {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) raise_field(option, s, "must be NAME=FILE");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

void run_compare(CompareOptions& o) {
  io::CompareRequest& r = o.request;
  r.dem.clear();
  r.wheels.clear();
  for (const std::string& d : o.dem) r.dem.push_back(split_pair(d, "--dem"));
  for (const std::string& w : o.wheels) r.wheels.push_back(split_pair(w, "--wheel"));
  r.models_dir = models_dir();
  const std::vector<io::CompareTire> tires = io::compare_tires(r);
  if (!o.csv.empty()) runtime::write_durably(o.csv, io::compare_csv(tires, o.convention));
  if (!o.no_plot) plot::write_png(io::compare_figure(tires, r.load), o.plot);
  if (o.json) {
    fmt::print("{}\n", io::compare_json(tires, r, o.convention));
    return;
  }
  fmt::print("{}", io::compare_text(tires));
  if (!o.no_plot) fmt::print("wrote {}\n", o.plot);
  if (!o.csv.empty()) fmt::print("wrote {}\n", o.csv);
}

}  // namespace

void setup_compare(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare", "DEM soil-bin sweeps beside the analytic model on the same sand: drawbar pull, torque, sinkage");
  c->add_option("--dem", o->dem, "NAME=sweep.csv (terra dem sweep's); NAME picks models/wheels/205_55_R16_NAME.toml")
      ->required();
  c->add_option("--wheel", o->wheels, "NAME=wheel.toml: another wheel model for a DEM sweep");
  c->add_option("--soil", o->request.soil, "The sand's soil file (e.g. from terra dem bevameter)")->required();
  c->add_option("--contact", o->request.contact, "Contact rule file (default models/contact/seed_paper.toml)");
  c->add_option("--set", o->request.overrides, "KEY=VALUE overrides of the model, as for solve");
  c->add_option("--load", o->request.load, "Vertical load W, N (the DEM sweeps' load)")->capture_default_str();
  c->add_option("--plot", o->plot, "PNG: three panels against slip")->capture_default_str();
  c->add_flag("--no-plot", o->no_plot, "Do not write the PNG");
  c->add_option("--csv", o->csv, "CSV of the table");
  c->add_flag("--json", o->json, "Print one JSON object");
  add_slip_convention(*c, o->convention);
  c->callback(naming_flags({{"dem", "--dem"}, {"soil", "--soil"}, {"load", "--load"}}, [o] { run_compare(*o); }));
}

}  // namespace terra::cli
