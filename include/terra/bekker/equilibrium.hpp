// theta1 for a given load (MODEL.md §6): a bracketed, safeguarded Newton solve in double on
// W(theta1) − W = 0 over (0, pi/2], with dW/dtheta1 from a Dual evaluation, a cold start from
// Bekker's closed-form sinkage or a warm start from a previous theta1. For other scalars (AutoDiff)
// the root is lifted by one Newton step in T at the converged theta1 (implicit function theorem), so
// derivatives with respect to the load, the slip or any soil parameter are those of the root.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "terra/bekker/fast.hpp"
#include "terra/bekker/wheel.hpp"
#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"
#include "terra/numerics/dual.hpp"
#include "terra/numerics/root.hpp"

namespace terra::bekker {

/// The largest entry angle: the wheel's axle at the original surface.
inline constexpr double theta1_max = pi / 2.0;

/// Options of a solve.
struct SolveOptions {
  double theta1_guess = 0.0;       ///< warm start in (0, pi/2]; 0: cold start from Bekker's closed form
  /// dW/dtheta1 expected at the root, N/rad (> 0, with theta1_guess; 0: none): the first steps are
  /// then chord steps with it, value passes without derivatives (WarmStart extrapolates it)
  double dload_dtheta1_guess = 0.0;
  double load_tolerance = 5e-10;   ///< stop when |W(theta1) − W| <= load_tolerance · W (MODEL.md asks 1e-9)
  int max_iterations = 60;         ///< W evaluations at most
};

/// How a solve ended (no exception, no allocation: for time-stepping callers and the C API).
enum class SolveStatus {
  ok,
  wheel_buried,    ///< W(pi/2) < W: the soil cannot carry the load
  no_convergence,  ///< ran out of iterations (not seen in the tested envelope; a bug if it happens)
};

template <class T>
struct Solution {
  SolveStatus status = SolveStatus::ok;
  WheelState<T> state{};
  /// dW/dtheta1 near the root, N/rad: from a derivative pass within 1e-4 theta1 of it, else the
  /// secant of the last two evaluations (within the same 1e-4), else (the guess met the tolerance
  /// at once) the guessed slope
  double dload_dtheta1 = 0.0;
  double max_load = 0.0;       ///< W(pi/2) when buried, N
};

/// Bekker's closed-form sinkage of a rigid wheel, z0 = [3W / ((3 − n) b k_p √(2r))]^(2/(2n+1))
/// (Bekker 1956; Wong, Theory of Ground Vehicles, Eq. 2.63 with k_c + b k_phi = b k_p). Valid for n < 3.
template <class S>
auto closed_form_sinkage(const SlipPoint<S>& p, const S& load) -> S {
  using std::exp;
  using std::log;
  using std::sqrt;
  const S base = 3.0 * load / ((3.0 - p.n) * p.width * p.k_p * sqrt(2.0 * p.radius));
  return exp((2.0 / (2.0 * p.n + 1.0)) * log(base));
}

/// W(theta1) need not be monotone. In skid the shear of a braked wheel acts upwards on its front
/// and can lift a barely sunk wheel; at the edge of the domain (tiny loads on strongly cohesive
/// soil, a long rear contact) driving can do the same past the root. One load may then be carried
/// at several entry angles, and the answer is the first crossing: the wheel sinks from the surface
/// until the soil first carries the load. It is bracketed by a scan of skid_scan_points intervals,
/// at theta1 = upto (u + u²) / 2, u = k / skid_scan_points (twice as fine towards theta1 = 0, where
/// the narrow crossings are, as at the top): in skid below
/// every Newton root, in driving and skid whenever W(pi/2) is below the load ("buried" only if no
/// grid point carries it). A crossing narrower than the local spacing can be missed;
/// tests/unit/test_domain.cpp checks over the whole valid domain on an independent, finer grid.
inline constexpr int skid_scan_points = 20;

/// An upper bound of W(theta1), increasing in theta1 on (0, upto], for the certificate of the first
/// crossing: where it is below the load, W is too, on the whole of (0, theta1] (no evaluation of W).
/// With theta = s theta1 (the front is s in [a, 1], a = theta_m/theta1 the peak factor), A the
/// largest |theta|/theta1 on the rim and L the rim's length:
///   sigma cos theta + tau sin theta <= sigma (cos theta + mu tan phi |sin theta|) + mu c min(A theta1, 1)
///   (|tau| <= c + sigma tan phi; mu below);
///   cos theta − cos theta1 <= theta1² (1 − s²) / 2 for |theta| <= theta1 <= pi (sin x <= x), so on
///   the front ∫ sigma <= k_r (theta1²/2)^n theta1 J and ∫ sigma |sin theta| <= k_r (theta1²/2)^n
///   theta1² K, with J >= ∫_a^1 (1 − s²)^n ds, K >= ∫_a^1 |s| (1 − s²)^n ds = (1 − a²)^(n+1) / (2(n+1))
///   for a >= 0 (1/(n+1) for a < 0); for a >= 0, J bounds (1 + s)^n by a line on [a, 1]: for n >= 1
///   (convex) its chord, J = (1 − a)^(n+1)/(n+1) [(1 + a)^n + (2^n − (1 + a)^n)/(n + 2)]; for n < 1
///   (concave) its tangent at s = 1, J = 2^n (1 − a)^(n+1)/(n+1) − n 2^(n−1) (1 − a)^(n+2)/(n+2);
///   for −1 <= a < 0, J = beta_n + |a|, beta_n = sqrt(pi) Γ(n+1) / (2 Γ(n+3/2)); on the front cos theta
///   <= cos(a theta1) <= C(a theta1) = 1 − x²/2 + x⁴/24 when a >= 0; the rear (Wong–Reece) is the
///   front's stress compressed by rear/front (there cos theta <= 1, |sin theta| <= A theta1).
/// The shear's mobilisation mu: where theta >= 0 (sin theta >= 0), tau sin theta <= (c + sigma tan phi)
/// (1 − e^(−j⁺/K)) sin theta, and j = r[rim (theta1 − theta) − q (sin theta1 − sin theta)] <= r theta1
/// (rim − q cos theta1) there (sin theta1 − sin theta >= (theta1 − theta) cos theta1 on [0, pi/2], q >= 0;
/// rim = 1 and q = 1 − i but in Wong's braked form, MODEL.md §3), so mu = min(1, r theta1 (rim − q cos
/// theta1)⁺ / K): 0 while q cos theta1 >= rim (a braked wheel barely sunk: its shear holds it up), which
/// is most of the skid scan; at the lock timed by the rim's turn (full mobilisation) mu = 1. mu applies to the front's
/// sine term when a >= 0, to the rear's and the cohesion's when the whole rim has theta >= 0 (a >= 0
/// and theta2 >= 0); elsewhere mu = 1, the plain bound |tau| <= c + sigma tan phi.
/// Increasing: theta1^(2n+1) C(a theta1) is wherever x² <= 2 (2n+1)/(2n+3) (x = a theta1; then
/// (2n+1) C + theta1 C' >= (2n+1)(1 − x²/2) − x² >= 0), checked at upto (else C = 1); mu increases
/// with theta1; the other terms are products of increasing factors. `usable` is false where the
/// bound does not apply (a outside [−1, 1), non-positive n or k_r, negative c or tan phi): the caller
/// then evaluates W. The computed W is a positive-weight sum of the same integrand, within 1e-6 of
/// the integral; the factor 1 + 1e-5 covers that.
struct LoadBound {
  static constexpr double ln2 = 0.6931471805599453;
  double front_coefficient = 0.0;  ///< front: times theta1^(2n+1) C(a theta1)
  double sine_coefficient = 0.0;   ///< front: times theta1^(2n+2) mu_front (the tan phi |sin theta| part)
  double rear_coefficient = 0.0;   ///< rear: times theta1^(2n+1) (1 + mu_rim tan phi A theta1)
  double exponent = 0.0;           ///< 2n + 1
  double cohesion = 0.0;           ///< r b c L / theta1, times mu_rim
  double angle = 0.0;              ///< A
  double peak = 0.0;               ///< a where C(a theta1) is used, else 0 (C = 1)
  double tan_phi = 0.0;
  double shear_scale = 0.0;        ///< r / K: mu = min(1, shear_scale theta1 (1 − q cos theta1)⁺)
  double q = 1.0;                  ///< the travel's share of j (1 − i timed by the rim's turn)
  double rim = 1.0;                ///< the turn's share of j (1 but in Wong's braked form)
  bool front_mu = false;           ///< mu applies to the front's sine term (a >= 0)
  bool rim_mu = false;             ///< mu applies to the rear's and the cohesion's (a >= 0, theta2 >= 0)
  bool usable = false;

  LoadBound(const SlipPoint<double>& p, double upto) {
    const double front = 1.0 - p.peak;  // per unit theta1
    const double rear = std::max(p.peak + p.exit, 0.0);
    if (!(front > 0.0 && front <= 2.0 && p.n > 0.0 && p.k_r > 0.0 && p.cohesion >= 0.0 && p.tan_phi >= 0.0)) {
      return;
    }
    const double n1 = p.n + 1.0;
    double J = 0.0;
    double K = 0.0;
    const double pn = std::exp(p.n * ln2);  // 2^n
    if (p.peak >= 0.0) {
      // powers by exp and log (cheaper than pow; the factor 1 + 1e-5 below covers their last bits)
      const double front_n1 = std::exp(n1 * std::log(front));  // (1 − a)^(n+1)
      const double pa = std::exp(p.n * std::log1p(p.peak));    // (1 + a)^n
      const double f1 = front_n1 / n1;                         // ∫_a^1 (1 − s)^n ds
      if (p.n >= 1.0) {
        J = f1 * (pa + (pn - pa) / (p.n + 2.0));
      } else {
        J = f1 * pn - p.n * 0.5 * pn * f1 * front * n1 / (p.n + 2.0);
      }
      K = front_n1 * pa * (1.0 + p.peak) / (2.0 * n1);  // ((1 − a)(1 + a))^(n+1) / (2(n+1))
    } else {
      J = std::sqrt(pi) * std::tgamma(n1) / (2.0 * std::tgamma(p.n + 1.5)) - p.peak;
      K = 1.0 / n1;
    }
    const double rb = p.radius * p.width * (1.0 + 1e-5);
    const double base = rb * p.k_r / pn;
    front_coefficient = base * J;
    sine_coefficient = base * K * p.tan_phi;
    rear_coefficient = front_coefficient * rear / front;
    exponent = 2.0 * p.n + 1.0;
    cohesion = rb * p.cohesion * (front + rear);
    angle = std::max({1.0, p.exit, std::abs(p.peak)});
    const double x = p.peak * upto;
    peak = (p.peak >= 0.0 && x * x <= 2.0 * exponent / (exponent + 2.0)) ? p.peak : 0.0;
    tan_phi = p.tan_phi;
    q = p.q;
    rim = p.rim;
    shear_scale = p.radius * p.inv_K;
    front_mu = p.peak >= 0.0 && q >= 0.0 && rim >= 0.0 && shear_scale > 0.0 && std::isfinite(shear_scale) &&
               !p.full_mobilisation;
    rim_mu = front_mu && p.exit <= 0.0;
    usable = std::isfinite(front_coefficient) && std::isfinite(sine_coefficient) && std::isfinite(rear_coefficient) &&
             std::isfinite(cohesion);
  }

  /// The bound at theta1 = t in (0, upto]; +inf when not usable.
  [[nodiscard]] auto at(double t) const -> double {
    if (!usable) {
      return std::numeric_limits<double>::infinity();
    }
    double mu = 1.0;
    if (front_mu) {
      mu = std::min(1.0, shear_scale * t * std::max(rim - q * std::cos(t), 0.0));
    }
    const double mu_rim = rim_mu ? mu : 1.0;
    const double mu_front = front_mu ? mu : 1.0;
    const double at = angle * t;
    const double x2 = (peak * t) * (peak * t);
    const double c = 1.0 - 0.5 * x2 + x2 * x2 / 24.0;
    const double tp = std::exp(exponent * std::log(t));
    return tp * (front_coefficient * c + mu_front * sine_coefficient * t + rear_coefficient * (1.0 + mu_rim * tan_phi * at)) +
           mu_rim * cohesion * t * std::min(at, 1.0);
  }
};

namespace detail {
/// The first grid interval [lo, hi] of (0, upto) with W(lo) < load <= W(hi); false when none.
/// Grid points below one where LoadBound is below the load are certified without evaluating W
/// (the bound increases with theta1): searching down from the top (then bisecting), W is evaluated
/// only above the last certified point, and the answer is that of the plain scan.
template <std::size_t N, int P>
auto first_crossing(const SlipPoint<double>& p, const FastRim<N, P>& rim, double load, double upto, double& lo,
                    double& hi, double ftol, bool below_root) -> bool {
  auto grid = [&](int k) {
    const double u = static_cast<double>(k) / skid_scan_points;
    return upto * 0.5 * u * (1.0 + u);
  };
  const LoadBound bound(p, upto);
  int first = 1;  // the first grid point not certified
  if (bound.usable) {
    int k = skid_scan_points - 1;  // down from the top a few points (the usual case), then bisect
    for (; k >= skid_scan_points - 4 && first == 1; --k) {
      if (bound.at(grid(k)) < load) {
        first = k + 1;
      }
    }
    if (first == 1) {
      int a = 0;      // certified (0 stands for theta1 = 0)
      int b = k + 1;  // not
      while (b - a > 1) {
        const int mid = (a + b) / 2;
        (bound.at(grid(mid)) < load ? a : b) = mid;
      }
      first = a + 1;
    }
  }
  double prev = first > 1 ? grid(first - 1) : 0.0;
  int best = -1;  // the grid point of the largest W
  double best_w = -std::numeric_limits<double>::infinity();
  for (int k = first; k < skid_scan_points; ++k) {
    const double t = grid(k);
    const double w = rim.values(t).load;
    if (w >= load) {
      lo = prev;
      hi = t;
      return true;
    }
    if (w > best_w) {
      best_w = w;
      best = k;
    }
    prev = t;
  }
  // No grid point carries the load. W may still exceed it in a window narrower than the grid's
  // spacing about its largest value (a locked wheel: W rises, then falls where the backward shear
  // lifts the front more than the normal stress carries): a golden-section search for the
  // maximum about the best grid point, whose left neighbour does not carry the load. A maximum
  // within the solve's tolerance `ftol` below the load counts, as the Newton iteration counts it.
  // Below a root (`below_root`) only an interior maximum is a window of its own: W rising to the
  // grid's last point is the rise to that root.
  if (best < 0 || (below_root && best == skid_scan_points - 1)) return false;
  double a = best > first ? grid(best - 1) : (first > 1 ? grid(first - 1) : 0.0);
  double b = best + 1 < skid_scan_points ? grid(best + 1) : upto;
  const double left = a;
  constexpr double g = 0.6180339887498949;
  double c = b - g * (b - a);
  double d = a + g * (b - a);
  double wc = rim.values(c).load;
  double wd = rim.values(d).load;
  for (int it = 0; it < 40 && b - a > 1e-12 * upto; ++it) {
    if (std::max(wc, wd) >= load - ftol) break;
    if (wc > wd) {
      b = d;
      d = c;
      wd = wc;
      c = b - g * (b - a);
      wc = rim.values(c).load;
    } else {
      a = c;
      c = d;
      wc = wd;
      d = a + g * (b - a);
      wd = rim.values(d).load;
    }
  }
  if (std::max(wc, wd) < load - ftol) return false;
  lo = left;
  hi = wc >= wd ? c : d;
  return true;
}
}  // namespace detail

/// Solve theta1 for the load at the prepared slip point; double only, never throws.
template <std::size_t N = default_order, int P = default_power>
auto solve_status(const SlipPoint<double>& p, double load, const SolveOptions& o = {}) -> Solution<double> {
  Solution<double> out;
  double guess = o.theta1_guess;
  // Cold, the closed form is off by up to 0.1 rad (no shear, another stress law): the first two
  // steps are Newton's on log W against log theta1 (W is nearly a power of theta1: 2e-3 rad left
  // after the first, against 3e-2 for a plain Newton step), one evaluation fewer a cold solve.
  int power_steps = 0;
  if (!(guess > 0.0 && guess <= theta1_max)) {
    power_steps = 2;
    guess = 0.5;
    if (p.n < 3.0) {
      const double z = closed_form_sinkage(p, load);
      const double c = 1.0 - z / p.radius;
      guess = (c > 0.0 && c < 1.0) ? std::acos(c) : 1.2;
    }
  }
  const FastRim<N, P> rim(p);
  LoadDual last{};
  double x_d = 0.0;  // where dW/dtheta1 was last evaluated (0: not yet)
  // A warm start's slope stands for a derivative pass at the guess (the chord steps below); the
  // derivative reported is then the secant of the last two value passes. Driving only (slip >= 0):
  // in skid the split points move with theta1 and the secants' slopes extrapolate to about 1e-3 of
  // W', too far for one chord step to meet the tolerance, so a skid solve keeps its derivative pass.
  bool slope_guessed = false;
  if (power_steps == 0 && o.dload_dtheta1_guess > 0.0 && std::isfinite(o.dload_dtheta1_guess) && p.slip >= 0.0) {
    x_d = guess;
    last.load.d = o.dload_dtheta1_guess;
    slope_guessed = true;
  }
  double x_last = 0.0;  // the last two value passes (x, W) since the last derivative pass
  double w_last = 0.0;
  double x_before = 0.0;
  double w_before = 0.0;
  // The iteration's last evaluation is at the root it returns: its H, R, T are the outputs. Within
  // 1e-4 theta1 of the last derivative evaluation (the step after a good guess), a value pass with
  // that derivative: a chord step, whose error ratio |W''/W'| |x − x_d| (about 4e-4 at most) keeps
  // the iteration converging in as many steps, for one pass without derivatives. A warm start's
  // slope, extrapolated along the slip (about 1e-5 of W' off), makes the step from the guess a
  // chord step too: the usual warm solve is then two value passes.
  auto fdf = [&](double x, double& f, double& df) {
    if (x_d > 0.0 && std::abs(x - x_d) <= 1e-4 * x) {
      const Resultants<double> v = rim.values(x);
      last = {Dual(v.load, last.load.d), v.thrust, v.resistance, v.torque};
      x_before = x_last;
      w_before = w_last;
      x_last = x;
      w_last = v.load;
    } else {
      last = rim.load_dual(x);
      x_d = x;
      slope_guessed = false;
    }
    f = last.load.v - load;
    df = last.load.d;
  };
  numerics::Root r =
      numerics::safeguarded_newton(fdf, 0.0, theta1_max, guess, o.load_tolerance * load, 1e-15 * theta1_max,
                                   o.max_iterations, false, power_steps, load);
  if (power_steps > 0 && r.status == numerics::RootStatus::converged && r.dfx > 0.0 &&
      std::abs(r.fx) > 0.01 * o.load_tolerance * load) {
    // A cold solve's last step starts from the log–log steps' ~1e-5 rad and can stop anywhere
    // inside the tolerance (up to 4e-10 W), where a warm solve's step from ~1e-6 rad leaves 1e-12 W:
    // one more Newton step (one evaluation, cold solves only), kept only where it lowers the residual
    // (at tiny loads W's round-off can exceed the residual), so cold and warm solves are equally exact.
    const double x = r.x - r.fx / r.dfx;
    if (x > r.lo && x < r.hi) {
      const LoadDual kept = last;
      double f = 0.0;
      double df = 0.0;
      fdf(x, f, df);
      ++r.iterations;
      if (std::abs(f) < std::abs(r.fx)) {
        r.x = x;
        r.fx = f;
        r.dfx = df;
      } else {
        last = kept;
      }
    }
  }
  if (r.status == numerics::RootStatus::no_sign_change ||
      (p.slip < 0.0 && r.status == numerics::RootStatus::converged)) {
    // an earlier crossing below the root (skid), or below pi/2 when "buried", wins
    const double upto = r.status == numerics::RootStatus::converged ? r.x : theta1_max;
    double lo = 0.0;
    double hi = 0.0;
    if (detail::first_crossing<N, P>(p, rim, load, upto, lo, hi, o.load_tolerance * load,
                                     r.status == numerics::RootStatus::converged)) {
      const int used = r.iterations;
      r = numerics::safeguarded_newton(fdf, lo, hi, 0.5 * (lo + hi), o.load_tolerance * load, 1e-15 * theta1_max,
                                       o.max_iterations, true);
      r.iterations += used;  // Newton iterations (the scan's evaluations are not counted)
    }
  }
  if (r.status == numerics::RootStatus::no_sign_change) {
    out.status = SolveStatus::wheel_buried;
    out.max_load = r.fx + load;
    return out;
  }
  if (r.status != numerics::RootStatus::converged) {
    out.status = SolveStatus::no_convergence;
    return out;
  }
  out.dload_dtheta1 = last.load.d;
  if (p.slip < 0.0 && !(out.dload_dtheta1 > 0.0)) {
    // In skid the Dual pass moves the split points (the sign changes of j) with theta1 as if
    // they scaled with it; where the shear turns nearly at once there (a tiny K against a large
    // cohesion) that misses the turn's motion and the slope can come out of sign at a crossing
    // where W rises. A central difference of W there instead (two evaluations, only in that case).
    const double h = 1e-7 * r.x;
    const double slope = (rim.values(r.x + h).load - rim.values(r.x - h).load) / (2.0 * h);
    out.dload_dtheta1 = slope;
    if (!(out.dload_dtheta1 > 0.0) && r.hi > r.lo) {
      const double w_lo = rim.values(r.lo).load;
      const double w_hi = rim.values(r.hi).load;
      if (w_hi > w_lo) out.dload_dtheta1 = (w_hi - w_lo) / (r.hi - r.lo);
    }
  }
  if (slope_guessed && x_before > 0.0 && std::abs(x_last - x_before) > 1e-9 * x_last) {
    // no derivative pass: the secant through the last two (1e-9 theta1 apart at least, so its
    // round-off stays below 1e-6 of W'; its error, W'' times half the gap, about 1e-6 of W')
    const double secant = (w_last - w_before) / (x_last - x_before);
    if (secant > 0.0) {
      out.dload_dtheta1 = secant;
    }
  }
  const Resultants<double> res{last.load.v, last.thrust, last.resistance, last.torque};
  out.state = assemble(p, r.x, res, load);
  out.state.iterations = r.iterations;
  return out;
}
/// What the solves along a path of operating points (a sweep over slip, a time-stepping loop)
/// leave for the next one: the last three roots, from which the next guess is extrapolated along
/// the slip — the parabola through them, else the line through the newest and the farthest older
/// one, else the newest, never further than 4 of their spacings (so the roots' round-off, about
/// 1e-10 rad, is amplified at most a few times) — after moving each root to the new load by
/// dtheta1/dW = 1/W'. A sweep's step of 0.01 in slip then leaves about 1e-6 rad to the guess
/// (the previous root alone: 6e-4), and one Newton step meets the tolerance, which is checked by
/// evaluating W there as before: 2 W evaluations a solve instead of 3. Only the guess changes: the
/// solve, its bracket and its stopping rule are the same, so a bad guess (a jump to another
/// crossing, another model) costs iterations, never accuracy. The slope dW/dtheta1 is extrapolated
/// by the same weights (start()): driving, the step from the guess is then a chord step with it, a
/// value pass without derivatives (2e-6 of W' off on the benchmark's sweep, where the tolerance
/// asks 1e-4), so a warm solve is two value passes.
struct WarmStart {
  struct Root {
    double slip = 0.0;
    double load = 0.0;
    double theta1 = 0.0;
    double dload_dtheta1 = 0.0;
  };
  std::array<Root, 3> last{};  ///< newest first
  int count = 0;               ///< how many of last[] hold a root (0: the next solve starts cold)

  /// A warm start: theta1 and the slope dW/dtheta1 expected at the root.
  struct Guess {
    double theta1 = 0.0;         ///< 0: cold start
    double dload_dtheta1 = 0.0;  ///< 0: none
  };

  /// The guess for a solve at (load, slip): 0 (cold start) when nothing is recorded.
  [[nodiscard]] auto guess(double load, double slip) const -> double { return start(load, slip).theta1; }

  /// theta1 and the slope for a solve at (load, slip), both extrapolated along the slip by the same
  /// weights; each root's slope moved to the load as W' = p W / theta1 moves (W nearly a power of theta1).
  [[nodiscard]] auto start(double load, double slip) const -> Guess {
    if (count == 0) {
      return {};
    }
    // the Lagrange weights of the parabola through the three roots, else of the line through the
    // newest and the older one farthest from it in slip, else the newest alone (see above)
    std::array<double, 3> weight{1.0, 0.0, 0.0};
    const double h = slip - last[0].slip;
    if (count >= 2 && h != 0.0) {
      const std::size_t j = (count >= 3 && std::abs(last[2].slip - last[0].slip) > std::abs(last[1].slip - last[0].slip)) ? 2 : 1;
      const double d = last[0].slip - last[j].slip;
      if (d != 0.0 && std::abs(h) <= 4.0 * std::abs(d)) {
        const double d01 = last[0].slip - last[1].slip;
        const double d12 = last[1].slip - last[2].slip;
        const double d02 = last[0].slip - last[2].slip;
        const double spacing = std::min({std::abs(d01), std::abs(d12), std::abs(d02)});
        if (count >= 3 && spacing > 0.0 && std::abs(h) <= 4.0 * spacing) {
          const double h1 = slip - last[1].slip;
          const double h2 = slip - last[2].slip;
          weight = {h1 * h2 / (d01 * d02), -h * h2 / (d01 * d12), h * h1 / (d02 * d12)};
        } else {
          weight[0] = 1.0 + h / d;
          weight[j] = -h / d;
        }
      }
    }
    Guess g;
    double t0 = 0.0;
    for (int k = 0; k < count; ++k) {
      const Root& r = last[static_cast<std::size_t>(k)];
      double t = r.theta1;  // the root moved to this load
      double slope = r.dload_dtheta1;
      if (r.load != load && r.dload_dtheta1 > 0.0) {
        t += (load - r.load) / r.dload_dtheta1;
        slope *= (load * r.theta1) / (r.load * t);
      }
      if (k == 0) {
        t0 = t;
      }
      g.theta1 += weight[static_cast<std::size_t>(k)] * t;
      g.dload_dtheta1 += weight[static_cast<std::size_t>(k)] * slope;
    }
    if (!(g.theta1 > 0.0 && g.theta1 <= theta1_max)) {
      g.theta1 = (t0 > 0.0 && t0 <= theta1_max) ? t0 : last[0].theta1;
      g.dload_dtheta1 = last[0].dload_dtheta1;
    }
    if (!(g.dload_dtheta1 > 0.0 && std::isfinite(g.dload_dtheta1))) {
      g.dload_dtheta1 = 0.0;
    }
    return g;
  }

  /// Keep a solve's root (a failed solve leaves the record as it was).
  void record(double load, double slip, const Solution<double>& s) {
    if (s.status != SolveStatus::ok) {
      return;
    }
    const Root r{slip, load, s.state.theta1, s.dload_dtheta1};
    if (count > 0 && last[0].slip == slip) {
      last[0] = r;  // the same slip again: no new spacing, keep the older roots
      return;
    }
    last[2] = last[1];
    last[1] = last[0];
    last[0] = r;
    count = std::min(count + 1, 3);
  }
};

/// solve_status from a warm state, which it then updates with the root. The path runs along the
/// slip in the skid convention (finite to the locked wheel; the same as terra's i when driving).
template <std::size_t N = default_order, int P = default_power>
auto solve_status(const SlipPoint<double>& p, double load, WarmStart& warm, SolveOptions o = {}) -> Solution<double> {
  const WarmStart::Guess g = warm.start(load, p.skid);
  o.theta1_guess = g.theta1;
  o.dload_dtheta1_guess = g.dload_dtheta1;
  const Solution<double> s = solve_status<N, P>(p, load, o);
  warm.record(load, p.skid, s);
  return s;
}

/// Turn a failed solve into terra::error (the message names the load and what the soil carries).
inline void throw_if_failed(const Solution<double>& sol, double load, double slip) {
  if (!(slip > -std::numeric_limits<double>::infinity()) && sol.status != SolveStatus::ok) {
    // the locked wheel: its slip is -1 in the skid convention (terra's i is -inf)
    if (sol.status == SolveStatus::wheel_buried) {
      raise(errc::wheel_buried, "wheel buried: load_N = " + std::to_string(load) +
                                    " at the locked wheel (skid -1) exceeds the " + std::to_string(sol.max_load) +
                                    " N the soil carries at theta1 = pi/2 (sinkage equal to the radius)");
    }
    raise(errc::no_convergence, "theta1 solve did not converge for load_N = " + std::to_string(load) +
                                    " at the locked wheel (skid -1)");
  }
  if (sol.status == SolveStatus::wheel_buried) {
    raise(errc::wheel_buried, "wheel buried: load_N = " + std::to_string(load) + " at slip " + std::to_string(slip) +
                                  " exceeds the " + std::to_string(sol.max_load) +
                                  " N the soil carries at theta1 = pi/2 (sinkage equal to the radius)");
  }
  if (sol.status == SolveStatus::no_convergence) {
    raise(errc::no_convergence, "theta1 solve did not converge for load_N = " + std::to_string(load) +
                                    " at slip " + std::to_string(slip));
  }
}

/// Solve a model at (load, slip). For T = double this is the fast path; for other scalars the
/// root found in double is lifted to T so derivatives are exact. Throws terra::error when buried.
/// The model and operating point must be valid (terra/validate.hpp).
template <class T, std::size_t N = default_order, int P = default_power>
auto solve(const Model<T>& m, const T& load, const T& slip, const SolveOptions& o = {}) -> WheelState<T> {
  if constexpr (std::is_same_v<T, double>) {
    const Solution<double> sol = solve_status<N, P>(at_slip(m, slip), load, o);
    throw_if_failed(sol, load, slip);
    return sol.state;
  } else {
    const Model<double> md = cast_model<double>(m);
    const double Wd = value_of(load);
    const double id = value_of(slip);
    const Solution<double> sol = solve_status<N, P>(at_slip(md, id), Wd, o);
    throw_if_failed(sol, Wd, id);
    const SlipPoint<T> p = at_slip(m, slip);
    const T theta1_0(sol.state.theta1);
    const Resultants<T> r0 = resultants<N, P>(p, theta1_0);
    double dW = fast_load_dual<N, P>(at_slip(md, id), sol.state.theta1).load.d;  // at the root itself
    if (!(dW > 0.0)) dW = sol.dload_dtheta1;  // a skid's Dual slope out of sign (solve_status)
    const T theta1 = theta1_0 - (r0.load - load) / dW;  // one Newton step in T: the IFT
    WheelState<T> s = state_at<N, P>(p, theta1, load);
    s.iterations = sol.state.iterations;
    return s;
  }
}

/// solve() at a slip given in either convention (terra/core/slip.hpp), the locked wheel and the
/// wheel spinning in place included; for scalars other than double the slip carries no derivative.
template <class T, std::size_t N = default_order, int P = default_power>
auto solve(const Model<T>& m, const T& load, const Slip& slip, const SolveOptions& o = {}) -> WheelState<T> {
  if constexpr (std::is_same_v<T, double>) {
    const Solution<double> sol = solve_status<N, P>(at_slip(m, slip), load, o);
    throw_if_failed(sol, load, slip.i);
    return sol.state;
  } else {
    const Model<double> md = cast_model<double>(m);
    const double Wd = value_of(load);
    const Solution<double> sol = solve_status<N, P>(at_slip(md, slip), Wd, o);
    throw_if_failed(sol, Wd, slip.i);
    const SlipPoint<T> p = at_slip(m, slip);
    const T theta1_0(sol.state.theta1);
    const Resultants<T> r0 = resultants<N, P>(p, theta1_0);
    double dW = fast_load_dual<N, P>(at_slip(md, slip), sol.state.theta1).load.d;
    if (!(dW > 0.0)) dW = sol.dload_dtheta1;  // a skid's Dual slope out of sign (solve_status)
    const T theta1 = theta1_0 - (r0.load - load) / dW;  // one Newton step in T: the IFT
    WheelState<T> s = state_at<N, P>(p, theta1, load);
    s.iterations = sol.state.iterations;
    return s;
  }
}

}  // namespace terra::bekker
