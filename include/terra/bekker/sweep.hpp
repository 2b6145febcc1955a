// Slip sweeps on the fast path: points solved in order, each warm-started from the previous one
// when that was solved at the same load (a point that fails, or a new load, starts the next one
// cold). What `terra sweep`, `terra compare` and Python's Model.sweep loop with. No allocation,
// never throws: each point's Solution (its status included) goes to the visitor.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "terra/bekker/equilibrium.hpp"

namespace terra::bekker {

struct SweepOptions {
  SolveOptions solve{};  ///< its theta1_guess is the first point's
  bool warm = true;      ///< false: every point from the cold start (as a single solve)
};

/// Solve the points k = 0 .. n − 1 at (load_at(k), slip_at(k)) in order and call visit(k, solution).
/// The operating points must be valid (io::ModelSpec::check_operating_point).
template <std::size_t N = default_order, int P = default_power, class LoadAt, class SlipAt, class Visit>
void sweep(const Model<double>& m, std::size_t n, LoadAt&& load_at, SlipAt&& slip_at, Visit&& visit, const SweepOptions& o = {}) {
  SolveOptions so = o.solve;
  double last_load = std::nan("");
  for (std::size_t k = 0; k < n; ++k) {
    const double load = load_at(k);
    if (load != last_load && k > 0) so.theta1_guess = 0.0;
    last_load = load;
    const Solution<double> sol = solve_status<N, P>(at_slip(m, slip_at(k)), load, so);
    so.theta1_guess = o.warm && sol.status == SolveStatus::ok ? sol.state.theta1 : 0.0;
    visit(k, sol);
  }
}

/// Why a solve failed, in a table's words: "wheel buried (the soil carries at most 812.5 N)" or
/// "theta1 solve did not converge"; "" when it did not fail.
inline auto failure_reason(const Solution<double>& sol) -> std::string {
  if (sol.status == SolveStatus::wheel_buried) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", sol.max_load);
    return std::string("wheel buried (the soil carries at most ") + buf + " N)";
  }
  if (sol.status == SolveStatus::no_convergence) return "theta1 solve did not converge";
  return {};
}

}  // namespace terra::bekker
