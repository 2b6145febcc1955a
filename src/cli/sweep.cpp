// terra sweep: slip sweeps for one or more loads, a table, a CSV and a PNG (MODEL.md §10).
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "terra/io/state_columns.hpp"
#include "plot.hpp"
#include "terra/bekker/sweep.hpp"
#include "terra/core/error.hpp"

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
  for (double w : loads) spec.check_operating_point(w, slips.front());
  for (const Slip& i : slips) spec.check_operating_point(loads.front(), i);
  const SlipConvention conv = o.convention;

  std::vector<std::vector<WheelState<double>>> rows(loads.size());
  std::vector<std::string> failures;
  const std::size_t ns = slips.size();
  bekker::sweep(
      spec.model, loads.size() * ns, [&](std::size_t k) { return loads[k / ns]; }, [&](std::size_t k) { return slips[k % ns]; },
      [&](std::size_t k, const bekker::Solution<double>& sol) {
        if (sol.status == bekker::SolveStatus::ok) rows[k / ns].push_back(sol.state);
        else failures.push_back(fmt::format("load {} N, slip {}: {}", loads[k / ns], slips[k % ns].in(conv), bekker::failure_reason(sol)));
      });

  if (!o.quiet) {
    fmt::print("# {} — slip sweep\n", describe(spec));
    fmt::print("{:>7} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7}\n", "slip", "load", "theta1",
               "sinkage", "DP", "torque", "thrust", "resist", "DP/W", "eff");
    fmt::print("{:>7} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7}\n", "[-]", "[N]", "[deg]", "[mm]",
               "[N]", "[N m]", "[N]", "[N]", "[-]", "[-]");
    for (const auto& series : rows) {
      for (const WheelState<double>& s : series) {
        fmt::print("{:>7.3f} {:>9.1f} {:>9.3f} {:>9.3f} {:>10.2f} {:>10.2f} {:>10.2f} {:>10.2f} {:>8.4f} {:>7}\n",
                   slip_of(s, conv), s.load, s.theta1 * 180.0 / pi, s.sinkage * 1e3, s.drawbar_pull, s.torque, s.thrust,
                   s.resistance, s.dp_over_w, s.has_efficiency ? fmt::format("{:.4f}", s.efficiency) : "-");
      }
    }
  }
  if (!o.out.empty()) {
    std::string csv = slip_convention_comment(conv) + "\n";
    csv += io::state_csv_header();
    csv += "\n";
    for (const auto& series : rows)
      for (const WheelState<double>& s : series) csv += io::state_csv_row(s, conv) + "\n";
    runtime::write_durably(o.out, csv);
    if (!o.quiet) fmt::print("wrote {}\n", o.out);
  }
  if (!o.plot.empty()) {
    plot::Figure fig;
    fig.title = describe(spec);
    fig.xlabel = slip_label(conv);
    fig.panels = {{"drawbar pull DP [N]", {}}, {"driving torque T [N m]", {}}, {"sinkage z0 [mm]", {}}};
    for (std::size_t l = 0; l < loads.size(); ++l) {
      plot::Series dp{fmt::format("W = {:g} N", loads[l]), {}, {}};
      plot::Series tq = dp;
      plot::Series z = dp;
      for (const WheelState<double>& s : rows[l]) {
        dp.x.push_back(slip_of(s, conv));
        dp.y.push_back(s.drawbar_pull);
        tq.x.push_back(slip_of(s, conv));
        tq.y.push_back(s.torque);
        z.x.push_back(slip_of(s, conv));
        z.y.push_back(s.sinkage * 1e3);
      }
      fig.panels[0].series.push_back(dp);
      fig.panels[1].series.push_back(tq);
      fig.panels[2].series.push_back(z);
    }
    plot::write_png(fig, o.plot);
    if (!o.quiet) fmt::print("wrote {}\n", o.plot);
  }
  if (!failures.empty()) {
    std::string m = fmt::format("{} of {} points could not be solved:", failures.size(), loads.size() * slips.size());
    for (const auto& f : failures) m += "\n  " + f;
    raise(errc::wheel_buried, m);
  }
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
