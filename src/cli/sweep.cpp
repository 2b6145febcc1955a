// terra sweep: slip sweeps for one or more loads, a table, a CSV and a PNG (MODEL.md §10; the
// sweep and its reports are terra/io/slip_sweep.hpp's).
#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/io/slip_sweep.hpp"

namespace terra::cli {
namespace {

struct SweepOptions {
  ModelOptions model;
  std::string loads = "1000";
  std::string slips = "0:0.6:0.02";
  std::string out;
  std::string plot;
  bool quiet = false;
  SlipConvention convention = SlipConvention::terra;
};

void run_sweep(const SweepOptions& o) {
  const io::ModelSpec spec = load(o.model);
  const std::vector<double> loads = parse_list(o.loads, "load_N");
  std::vector<Slip> slips;
  for (double x : parse_range(o.slips, "slip")) slips.push_back(Slip::from(o.convention, x));
  const io::SlipSweep sw = io::run_slip_sweep(spec, loads, slips);
  if (!o.quiet) fmt::print("{}", io::sweep_table(sw, describe(spec), o.convention));
  if (!o.out.empty()) {
    runtime::write_durably(o.out, io::sweep_csv(sw, o.convention));
    if (!o.quiet) fmt::print("wrote {}\n", o.out);
  }
  if (!o.plot.empty()) {
    plot::write_png(io::sweep_figure(sw, describe(spec), o.convention), o.plot);
    if (!o.quiet) fmt::print("wrote {}\n", o.plot);
  }
  if (!sw.failures.empty()) raise(errc::wheel_buried, io::failure_message(sw));
}

}  // namespace

void setup_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "Sweep slip for one or more loads: table, CSV (--out) and PNG (--plot)");
  add_model_options(*sub, o->model);
  sub->add_option("--load", o->loads, "Load(s) per wheel, N: N or N,N,...")->capture_default_str();
  sub->add_option("--slip", o->slips, "Slips START:STOP:STEP (inclusive), e.g. -0.3:0.8:0.05")->capture_default_str();
  add_slip_convention(*sub, o->convention);
  sub->add_option("--out", o->out, "Write the sweep as CSV (columns of MODEL.md §10)");
  sub->add_option("--plot", o->plot, "Write a PNG of DP, torque and sinkage against slip, one line per load");
  sub->add_flag("--quiet", o->quiet, "Do not print the table");
  sub->callback([o] { run_sweep(*o); });
}

}  // namespace terra::cli
