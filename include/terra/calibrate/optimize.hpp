// Optimisation of a response surface to a target: Derringer–Suich desirability (target is best)
// within the design box, by many local searches; the target on a smooth surface is a surface of
// solutions, so the answer is the solution nearest the design centre and a spread of others.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

#include "terra/calibrate/surface.hpp"

namespace terra::calibrate {

/// Derringer–Suich target-is-best desirability: ((y − L)/(T − L))^s below T, ((U − y)/(U − T))^t
/// above, 0 outside [L, U].
auto desirability_target(double y, double lower, double target, double upper, double s = 1.0,
                         double t = 1.0) -> double;

struct OptimizeOptions {
  double target = 0.0;
  double lower = 0.0;         ///< desirability limits (Design-Expert's default: the observed range)
  double upper = 0.0;
  double tolerance = 0.0;     ///< |ŷ − T| that counts as meeting the target; 0: 1e-6 (U − L)
  double box = 1.0;           ///< the search box in coded units, [−box, box] for each factor
  std::size_t starts = 2000;  ///< random starting points
  std::size_t spread = 10;    ///< diverse solutions to report
  std::uint64_t seed = 1;
};

struct Solution {
  Eigen::VectorXd coded;
  Eigen::VectorXd actual;
  double predicted = 0.0;
  double desirability = 0.0;
  double distance = 0.0;  ///< from the design centre, coded units
};

struct Optimum {
  Solution best;                   ///< nearest the design centre among those meeting the target
  bool target_met = false;         ///< false: `best` is the most desirable point found instead
  std::vector<Solution> solutions; ///< a spread of other solutions (farthest-point sampling)
  std::size_t solutions_found = 0; ///< local searches that ended on the target
  Eigen::VectorXd range_low;       ///< range of each factor (actual units) over all solutions found
  Eigen::VectorXd range_high;
};

auto optimize_target(const Surface& s, const OptimizeOptions& o) -> Optimum;

}  // namespace terra::calibrate
