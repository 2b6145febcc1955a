// The analytic model at a DEM sweep's points (terra/io/compare.hpp).
#include "terra/io/compare.hpp"

#include <cmath>

#include <fmt/format.h>

#include "terra/bekker/sweep.hpp"

namespace terra::io {

auto model_at_points(const ModelSpec& spec, const std::vector<SweepPoint>& dem, double load) -> ModelAtPoints {
  for (const SweepPoint& p : dem) spec.check_operating_point(load, p.slip);
  ModelAtPoints out;
  out.states.reserve(dem.size());
  bekker::sweep(
      spec.model, dem.size(), [&](std::size_t) { return load; }, [&](std::size_t k) { return dem[k].slip; },
      [&](std::size_t k, const bekker::Solution<double>& sol) {
        if (sol.status == bekker::SolveStatus::ok) {
          out.states.push_back(sol.state);
          return;
        }
        WheelState<double> nan{};
        nan.slip = dem[k].slip;
        nan.drawbar_pull = nan.torque = nan.sinkage = std::nan("");
        out.states.push_back(nan);
        out.failed.push_back(fmt::format("slip {}: {}", dem[k].slip, bekker::failure_reason(sol)));
      },
      {.solve = {}, .warm = false});
  return out;
}

}  // namespace terra::io
