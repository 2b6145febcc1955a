// A bracketed, safeguarded Newton iteration in double (Numerical Recipes' rtsafe shape): a Newton
// step when it stays inside the bracket and shrinks fast enough, bisection otherwise. It never
// leaves the bracket, so it never diverges. Derivatives of a root with respect to parameters come
// from one Newton step in the scalar type at the converged root (implicit function theorem), not
// from differentiating the iteration (STYLE.md §5).
#pragma once

#include <cmath>

namespace terra::numerics {

enum class RootStatus { converged, no_sign_change, max_iterations };

/// Result of a bracketed root solve: the root, the final bracket and how it ended.
struct Root {
  double x = 0.0;   ///< the root
  double fx = 0.0;  ///< f at x
  double dfx = 0.0; ///< f' at x
  double lo = 0.0;  ///< bracket: f(lo) <= 0
  double hi = 0.0;  ///< bracket: f(hi) >= 0
  int iterations = 0;
  RootStatus status = RootStatus::max_iterations;
};

/// Solve f(x) = 0 for f increasing through the root on [lo, hi] with f(lo) < 0.
/// `fdf(x, f, df)` evaluates f and f'. `f_hi_known` says whether f(hi) >= 0 is already known;
/// if not, f(hi) is evaluated only when the iteration needs it (a warm start usually does not).
/// Stops when |f| <= ftol, or the bracket is narrower than xtol.
/// `power_steps` > 0: the first power_steps steps, where F = f + power_target > 0 and x > 0, are
/// Newton's on log F against log x, x · (power_target / F)^(F / (x F')) (exact where F is a power of
/// x, as W(theta1) nearly is), under the same safeguards; 0: plain Newton throughout.
template <class FdF>
auto safeguarded_newton(FdF&& fdf, double lo, double hi, double x0, double ftol, double xtol,
                        int max_iter = 100, bool f_hi_known = false, int power_steps = 0,
                        double power_target = 0.0) -> Root {
  Root r;
  r.lo = lo;
  r.hi = hi;
  double x = (x0 > lo && x0 < hi) ? x0 : 0.5 * (lo + hi);
  double dx_old = hi - lo;
  for (int it = 1; it <= max_iter; ++it) {
    double f = 0.0;
    double df = 0.0;
    fdf(x, f, df);
    r.iterations = it;
    r.x = x;
    r.fx = f;
    r.dfx = df;
    if (std::abs(f) <= ftol) {
      r.status = RootStatus::converged;
      return r;
    }
    if (f < 0.0) {
      r.lo = x;
    } else {
      r.hi = x;
      f_hi_known = true;
    }
    if (r.hi - r.lo <= xtol) {
      r.status = RootStatus::converged;
      return r;
    }
    double step = (df > 0.0) ? f / df : 0.0;
    if (it <= power_steps && df > 0.0 && x > 0.0 && f + power_target > 0.0 && power_target > 0.0) {
      const double F = f + power_target;
      step = x - x * std::exp(std::log(power_target / F) * (F / (x * df)));
    }
    const double xn = x - step;
    const bool newton_ok = df > 0.0 && xn > r.lo && xn < r.hi && std::abs(step) <= 0.5 * dx_old;
    if (newton_ok) {
      dx_old = std::abs(step);
      x = xn;
      continue;
    }
    if (!f_hi_known) {
      // The upper end has not been checked: do it once, before bisecting towards it.
      double fh = 0.0;
      double dfh = 0.0;
      fdf(r.hi, fh, dfh);
      if (fh < 0.0) {
        r.x = r.hi;
        r.fx = fh;
        r.dfx = dfh;
        r.status = RootStatus::no_sign_change;
        return r;
      }
      f_hi_known = true;
      if (fh <= ftol) {
        r.x = r.hi;
        r.fx = fh;
        r.dfx = dfh;
        r.status = RootStatus::converged;
        return r;
      }
      if (df > 0.0 && xn > r.lo && xn < r.hi) {  // the Newton step was only refused for its size
        dx_old = std::abs(step);
        x = xn;
        continue;
      }
    }
    dx_old = 0.5 * (r.hi - r.lo);
    x = r.lo + dx_old;
  }
  r.status = RootStatus::max_iterations;
  return r;
}

}  // namespace terra::numerics
