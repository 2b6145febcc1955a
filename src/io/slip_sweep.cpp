// The slip sweep (terra/io/slip_sweep.hpp).
#include "terra/io/slip_sweep.hpp"

#include <fmt/format.h>

#include "terra/bekker/sweep.hpp"
#include "terra/core/scalar.hpp"
#include "terra/io/state_columns.hpp"

namespace terra::io {
namespace {
auto slip_of(const WheelState<double>& s, SlipConvention c) -> double { return c == SlipConvention::skid ? s.skid : s.slip; }
}  // namespace

auto run_slip_sweep(const ModelSpec& spec, const std::vector<double>& loads, const std::vector<Slip>& slips) -> SlipSweep {
  for (double w : loads) spec.check_operating_point(w, slips.front());
  for (const Slip& i : slips) spec.check_operating_point(loads.front(), i);
  SlipSweep out;
  out.loads = loads;
  out.rows.resize(loads.size());
  const std::size_t ns = slips.size();
  out.points = loads.size() * ns;
  bekker::sweep(
      spec.model, loads.size() * ns, [&](std::size_t k) { return loads[k / ns]; }, [&](std::size_t k) { return slips[k % ns]; },
      [&](std::size_t k, const bekker::Solution<double>& sol) {
        const Slip& i = slips[k % ns];
        if (sol.status == bekker::SolveStatus::ok) out.rows[k / ns].push_back(sol.state);
        else
          out.failures.push_back(
              fmt::format("load {} N, slip {}: {}", loads[k / ns], i.given_skid ? i.s : i.i, bekker::failure_reason(sol)));
      });
  return out;
}

auto sweep_table(const SlipSweep& sw, const std::string& model, SlipConvention conv) -> std::string {
  std::string t = fmt::format("# {} — slip sweep\n", model);
  t += fmt::format("{:>7} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7}\n", "slip", "load", "theta1", "sinkage", "DP",
                   "torque", "thrust", "resist", "DP/W", "eff");
  t += fmt::format("{:>7} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7}\n", "[-]", "[N]", "[deg]", "[mm]", "[N]",
                   "[N m]", "[N]", "[N]", "[-]", "[-]");
  for (const auto& series : sw.rows)
    for (const WheelState<double>& s : series)
      t += fmt::format("{:>7.3f} {:>9.1f} {:>9.3f} {:>9.3f} {:>10.2f} {:>10.2f} {:>10.2f} {:>10.2f} {:>8.4f} {:>7}\n", slip_of(s, conv),
                       s.load, s.theta1 * 180.0 / pi, s.sinkage * 1e3, s.drawbar_pull, s.torque, s.thrust, s.resistance, s.dp_over_w,
                       s.has_efficiency ? fmt::format("{:.4f}", s.efficiency) : "-");
  return t;
}

auto sweep_csv(const SlipSweep& sw, SlipConvention conv) -> std::string {
  std::string csv = std::string(slip_convention_line(conv)) + "\n" + state_csv_header() + "\n";
  for (const auto& series : sw.rows)
    for (const WheelState<double>& s : series) csv += state_csv_row(s, conv) + "\n";
  return csv;
}

auto sweep_figure(const SlipSweep& sw, const std::string& model, SlipConvention conv) -> plot::Figure {
  plot::Figure fig;
  fig.title = model;
  fig.xlabel = slip_axis_label(conv);
  fig.panels = {{"drawbar pull DP [N]", {}}, {"driving torque T [N m]", {}}, {"sinkage z0 [mm]", {}}};
  for (std::size_t l = 0; l < sw.loads.size(); ++l) {
    plot::Series dp{fmt::format("W = {:g} N", sw.loads[l]), {}, {}};
    plot::Series tq = dp;
    plot::Series z = dp;
    for (const WheelState<double>& s : sw.rows[l]) {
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
  return fig;
}

auto failure_message(const SlipSweep& sw) -> std::string {
  std::string m = fmt::format("{} of {} points could not be solved:", sw.failures.size(), sw.points);
  for (const auto& f : sw.failures) m += "\n  " + f;
  return m;
}

}  // namespace terra::io
