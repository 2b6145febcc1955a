// The rigid wheel on soft soil: contact angles, the normal and shear stress along the rim and the
// four resultants W, H, R, T by fixed-order quadrature (MODEL.md §1–5 and §7).
//
// Quadrature. Each region is integrated in the distance from its singular end: the front region
// [theta_m, theta1] in phi = theta1 − theta, the rear region [theta2, theta_m] in d = theta − theta2.
// Near those ends sigma behaves like s^n; the map s = S u^P makes the integrand u^(P(n+1)−1) (times
// smooth functions), so Gauss–Legendre converges fast whatever n is. Where the shear displacement j
// changes sign (skid only), tau has a jump in its second derivative: each region is split there.
// tests/unit/test_quadrature.cpp measures the error against the adaptive reference and picks N and
// P (defaults below); the README states the resulting accuracy.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "terra/bekker/stress.hpp"
#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"
#include "terra/core/slip.hpp"
#include "terra/numerics/gauss_legendre.hpp"
#include "terra/numerics/root.hpp"

namespace terra::bekker {

/// Default quadrature: N Gauss–Legendre points per piece after the power map s = S u^P.
inline constexpr std::size_t default_order = 14;
inline constexpr int default_power = 2;

/// Everything about a model at one slip that does not depend on theta1. S is the parameter scalar.
template <class S>
struct SlipPoint {
  S slip{};          ///< terra's i (−∞: a locked wheel)
  double skid = 0.0; ///< the same slip in the skid convention (−1 locked … 1 spinning in place)
  /// The shear displacement j = r (rim (theta1 − theta) − q (sin theta1 − sin theta)) (MODEL.md §3):
  /// driving, or braking timed by the rim's turn, rim = 1 and q = 1 − i; braking timed by the
  /// travel (Wong's braked wheel), rim = ω r / v and q = 1.
  S rim{1.0};
  S q{};
  bool full_mobilisation = false;  ///< the rim-turn timing at the lock: |j| is infinite, tau = ±(c + sigma tan φ)
  S radius{};        ///< r: equivalent radius plus the tread_radius effect, m
  S width{};         ///< b, m
  S n{};             ///< n(i) = n + n1 i + n2 |s| + n_s i_s
  S k_p{};           ///< p(z) = k_p z^n
  S k_r{};           ///< k_p r^n, so sigma = k_r (cos theta − cos theta1)^n
  S cohesion{};      ///< c at the rim (the interface's adhesion under rim_friction), Pa
  S tan_phi{};       ///< tan φ at the rim (tan δ under rim_friction)
  S inv_K{};         ///< 1 / K(i), 1/m
  S peak{};          ///< a + (b + Δb) i: theta_m / theta1
  S exit{};          ///< c + Δc: −theta2 / theta1
  S bulldozing{};    ///< (k_b + k_s i_s) b, N/m²: R_b = bulldozing z_c²
  S excavation{};    ///< k_x |s|: the reported sinkage z0 = z_c (1 + excavation), z_c the contact's
  S lug{};           ///< k_g b, m: the lug thrust H_g = lug L σ_g m(j_e) (0: off)
  S lug_gamma{};     ///< ½ γ N_φ, Pa/m: σ_g = lug_gamma (z0 + b_L) + lug_cohesion
  S lug_cohesion{};  ///< 2 c √N_φ, Pa
  S lug_height{};    ///< b_L, m
  S inertia{};       ///< k_a b ρ v_s |v_s|, N/m: the thrown soil's thrust H_a = inertia L (0: off)
};

namespace detail {
/// An effect whose parameter is exactly zero and carries no derivative: its terms can be skipped
/// (a derivative scalar keeps them, so d/dk at k = 0 is exact).
template <class S>
constexpr auto effect_off(const S& k) -> bool {
  if constexpr (std::is_arithmetic_v<S>) {
    return k == 0.0;
  } else {
    return false;
  }
}

/// a + b i for a rule written in terra's slip i (MODEL.md §1). At a locked wheel (i = −∞) a rule is
/// defined only without its slip term (validate.hpp refuses b != 0 there), and is a.
template <class S, class I>
auto linear_in_slip(const S& a, const S& b, const I& i) -> S {
  if (!(value_of(i) > -std::numeric_limits<double>::infinity())) return a;
  return a + b * i;
}

/// The model at terra's slip i (a scalar S that may carry a derivative), which is `skid` in the
/// skid convention; `from_skid`: the kinematic shares are made from s (exact where s was given).
template <class S>
auto prepare(const Model<S>& m, const S& slip, double skid, bool from_skid) -> SlipPoint<S> {
  using std::exp;
  using std::log;
  using std::sqrt;
  using std::tan;
  SlipPoint<S> p;
  p.slip = slip;
  p.skid = skid;
  const double i_s = skid < 0.0 ? -skid : 0.0;  // Wong's skid 1 − ω r / v
  if (!(skid < 0.0)) {
    p.rim = S(1.0);
    p.q = 1.0 - slip;
  } else if (skid == -1.0) {  // locked: ω = 0
    p.rim = S(0.0);
    p.q = S(1.0);
    p.full_mobilisation = m.contact.braked_shear == BrakedShear::janosi;
  } else if (m.contact.braked_shear == BrakedShear::wong) {
    p.rim = from_skid ? S(1.0 + skid) : S(1.0 / (1.0 - slip));
    p.q = S(1.0);
  } else {
    p.rim = S(1.0);
    p.q = from_skid ? S(1.0 / (1.0 + skid)) : S(1.0 - slip);
  }
  p.radius = m.wheel.equivalent_radius() + m.effects.tread_radius;
  p.width = m.wheel.width;
  p.n = linear_in_slip(m.soil.n, m.effects.slip_sinkage, slip);  // n(i) = n + n1 i
  if (!effect_off(m.effects.two_sided_sinkage)) p.n = p.n + m.effects.two_sided_sinkage * std::abs(skid);
  if (!effect_off(m.effects.skid_sinkage)) p.n = p.n + m.effects.skid_sinkage * i_s;
  const S rate = 1.0 + m.effects.rate * (m.speed / rate_reference_speed);  // k(v) = k (1 + k_v v / v_ref)
  p.k_p = pressure_coefficient(m.soil, p.n, p.width) * rate;
  p.k_r = p.k_p * exp(p.n * log(p.radius));
  p.cohesion = m.soil.cohesion * rate;
  p.tan_phi = tan(m.soil.friction_angle) * rate;
  // K(i) = K (1 + k_K i)
  p.inv_K = 1.0 / (m.soil.shear_modulus * linear_in_slip(S(1.0), m.effects.slip_shear_modulus, slip));
  p.peak = linear_in_slip(m.contact.a, S(m.contact.b + m.effects.stress_peak_shift), slip);
  p.exit = m.contact.c + m.effects.exit_rebound;
  p.bulldozing = m.effects.bulldozing * p.width;
  if (!effect_off(m.effects.skid_bulldozing)) p.bulldozing = p.bulldozing + m.effects.skid_bulldozing * i_s * p.width;
  p.excavation = m.effects.slip_excavation * std::abs(skid);
  p.lug = m.effects.lug_thrust * p.width;
  if (!effect_off(p.lug)) {
    // Rankine's passive pressure on a lug face, N_φ = tan²(π/4 + φ/2) (Rankine; Wong, Theory of Ground Vehicles, grouser thrust)
    const S t = tan(pi / 4.0 + 0.5 * m.soil.friction_angle);
    const S n_phi = t * t;
    p.lug_gamma = 0.5 * m.soil.density * standard_gravity * n_phi;
    p.lug_cohesion = 2.0 * p.cohesion * t;
    p.lug_height = m.wheel.lug_height;
  }
  // The acceleration term of the earth-moving equation (McKyes 1985, Soil Cutting and Tillage §4;
  // Swick & Perumpral 1988): the lug faces throw soil at the rim's slip speed v_s = ω r − v, which
  // is v i / (1 − i) in terra's slip (−v locked).
  // At slip 1 with a speed v_s is infinite: validate.hpp refuses the effect there, and where it is
  // 0 it adds nothing (nor a derivative).
  p.inertia = S(0.0);
  if (!effect_off(m.effects.lug_inertia) && m.speed > 0.0 && value_of(slip) < 1.0) {
    const S v_s = !(value_of(slip) > -std::numeric_limits<double>::infinity()) ? S(-m.speed)
                                                                                  : S(m.speed * slip / (1.0 - slip));
    const S v_abs_v = value_of(v_s) < 0.0 ? S(0.0 - v_s * v_s) : S(v_s * v_s);
    p.inertia = m.effects.lug_inertia * p.width * m.soil.density * v_abs_v;
  }
  // A rim–soil interface weaker than the soil (Wong, smooth wheels) shears at δ, tan δ = μ_r, with
  // the adhesion in the same ratio, c_a = c tan δ / tan φ; a stronger one changes nothing (the soil
  // fails first). The lugs' passive pressure (above) is the soil's own.
  if (!effect_off(m.effects.rim_friction) && value_of(m.effects.rim_friction) > 0.0 &&
      value_of(m.effects.rim_friction) < value_of(p.tan_phi)) {
    p.cohesion = p.cohesion * (m.effects.rim_friction / p.tan_phi);
    p.tan_phi = m.effects.rim_friction;
  }
  return p;
}
}  // namespace detail

/// Prepare a model at terra's slip i (no validation: see terra/validate.hpp).
template <class S>
auto at_slip(const Model<S>& m, const S& slip) -> SlipPoint<S> {
  return detail::prepare(m, slip, skid_from_terra(value_of(slip)), false);
}

/// Prepare a model at a slip given in either convention (terra/core/slip.hpp), the locked wheel
/// (skid −1) and the wheel spinning in place (1) included.
template <class S>
auto at_slip(const Model<S>& m, const Slip& slip) -> SlipPoint<S> {
  return detail::prepare(m, S(slip.i), slip.s, slip.given_skid);
}

/// The four integrals of MODEL.md §4 (already multiplied by r b, r b, r b and r² b).
template <class T>
struct Resultants {
  T load{};        ///< W, N
  T thrust{};      ///< H, N
  T resistance{};  ///< R, compaction only, N
  T torque{};      ///< T, N m
};

namespace detail {

template <class T>
struct Sums {
  T w{0.0}, h{0.0}, r{0.0}, t{0.0};
};

/// Contact geometry at one theta1.
template <class T>
struct Angles {
  T theta1, theta_m, theta2, sin1, cos1;
};

// One rim point. phi = theta1 − theta (exact, not a difference of angles), (s_psi, c_psi) =
// sin, cos of psi/2 where psi is the front-equivalent angle that sets the sinkage:
// front psi = phi; rear psi = (theta − theta2)(theta1 − theta_m)/(theta_m − theta2) (Wong–Reece).
// The differences of cosines and sines are written as products, so the sinkage near theta1 and
// theta2 keeps its relative accuracy.
template <class S, class T>
inline void add_point(Sums<T>& acc, const SlipPoint<S>& p, const Angles<T>& g, const T& phi, const T& s_psi,
                      const T& c_psi, const T& sh, const T& ch, const T& weight) {
  using std::exp;
  using std::log;
  const T sin_phi = 2.0 * sh * ch;
  const T omc = 2.0 * sh * sh;                                   // 1 − cos phi
  const T cos_t = g.cos1 - g.cos1 * omc + g.sin1 * sin_phi;      // cos theta
  const T sin_t = g.sin1 - g.sin1 * omc - g.cos1 * sin_phi;      // sin theta
  const T dsin = 2.0 * sh * (g.cos1 * ch + g.sin1 * sh);         // sin theta1 − sin theta
  const T dcos = 2.0 * s_psi * (g.sin1 * c_psi - g.cos1 * s_psi);  // cos(theta1 − psi) − cos theta1
  const T sigma = (dcos > 0.0) ? T(p.k_r * exp(p.n * log(dcos))) : T(0.0);
  const T j = p.radius * (p.rim * phi - p.q * dsin);  // the shear displacement, MODEL.md §3
  const T tau = janosi_shear(sigma, j, p.cohesion, p.tan_phi, p.inv_K, p.full_mobilisation);
  acc.w += weight * (sigma * cos_t + tau * sin_t);
  acc.h += weight * (tau * cos_t);
  acc.r += weight * (sigma * sin_t);
  acc.t += weight * tau;
}

// The nodes of one piece: the region's distance variable s = S u^P for u in [u_lo, u_hi] (the map
// always anchored at the region's singular end, so a split near that end does not leave a nearly
// singular piece to plain Gauss–Legendre). Whole region: the compile-time power-mapped rule.
template <std::size_t N, int P, class T, class F>
inline void for_each_node(const T& S, double u_lo, double u_hi, F&& f) {
  if (u_lo == 0.0 && u_hi == 1.0) {
    constexpr auto& rule = numerics::rule01<N, P>;
    for (std::size_t k = 0; k < N; ++k) {
      f(T(S * rule.x[k]), T(S * rule.w[k]));
    }
    return;
  }
  constexpr auto& rule = numerics::rule01<N, 1>;
  const double du = u_hi - u_lo;
  for (std::size_t k = 0; k < N; ++k) {
    const double u = u_lo + du * rule.x[k];
    f(T(S * numerics::map_value<P>(u)), T(S * (numerics::map_derivative<P>(u) * du * rule.w[k])));
  }
}

// Front piece: phi = theta1 − theta.
template <std::size_t N, int P, class S, class T>
inline void front_piece(Sums<T>& acc, const SlipPoint<S>& p, const Angles<T>& g, const T& front, double u_lo,
                        double u_hi) {
  using std::cos;
  using std::sin;
  for_each_node<N, P>(front, u_lo, u_hi, [&](const T& phi, const T& weight) {
    T sh, ch;
    sin_cos(T(0.5 * phi), sh, ch);
    add_point(acc, p, g, phi, sh, ch, sh, ch, weight);
  });
}

// Rear piece: d = theta − theta2; span = theta1 − theta2, ratio = psi / d.
template <std::size_t N, int P, class S, class T>
inline void rear_piece(Sums<T>& acc, const SlipPoint<S>& p, const Angles<T>& g, const T& rear, double u_lo,
                       double u_hi, const T& span, const T& ratio) {
  using std::cos;
  using std::sin;
  for_each_node<N, P>(rear, u_lo, u_hi, [&](const T& d, const T& weight) {
    const T phi = span - d;
    T sh, ch, s_psi, c_psi;
    sin_cos(T(0.5 * phi), sh, ch);
    sin_cos(T(0.5 * d * ratio), s_psi, c_psi);
    add_point(acc, p, g, phi, s_psi, c_psi, sh, ch, weight);
  });
}

// u of a split point at distance s from the singular end of a region of length S: B(u) = s/S,
// B increasing on [0, 1]: u = (s/S)^(1/P) for B = u^P, P = 1 or 2, else bisection to round-off
// (skid only, at most twice per call).
template <int P>
inline auto split_u(double s, double S) -> double {
  const double target = s / S;
  if constexpr (P == 1) {
    return target;
  } else if constexpr (P == 2) {
    return std::sqrt(target);
  }
  double lo = 0.0;
  double hi = 1.0;
  for (int it = 0; it < 60 && hi - lo > 1e-16; ++it) {
    const double mid = 0.5 * (lo + hi);
    (numerics::map_value<P>(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace detail

/// Angles theta in (theta2, theta1) where the shear displacement j changes sign, descending; at
/// most two, only in skid (i < 0). With q = 1 − i > 1, j'(theta) = r (q cos theta − 1) vanishes at
/// ±theta_c, theta_c = acos(1/q): j is monotone on [theta2, −theta_c], [−theta_c, theta_c] and
/// [theta_c, theta1], so each sign change is bracketed and found by safeguarded Newton.
struct ShearRoots {
  std::array<double, 2> theta{};
  int count = 0;
};

inline auto shear_roots(double theta1, double theta2, double slip) -> ShearRoots {
  ShearRoots out;
  const double q = 1.0 - slip;
  if (!(q > 1.0)) {
    return out;  // driving: j >= 0 on the whole rim
  }
  const double cos_c = 1.0 / q;
  const double theta_c = std::acos(cos_c);
  const double sin_c = std::sqrt((1.0 - cos_c) * (1.0 + cos_c));  // sin theta_c, no trigonometry
  const double s1 = std::sin(theta1);
  const double c1 = std::cos(theta1);
  // J at t, given sin t
  auto J = [&](double t, double sin_t) { return (theta1 - t) - q * (s1 - sin_t); };
  auto solve_in = [&](double lo, double hi, double sign, double guess) {
    // sign * J is increasing on [lo, hi], negative at lo, positive at hi: Newton from the guess
    // (the midpoint if outside), bisection where a step would leave the bracket. It stops when
    // Newton's next error, |J''| / (2 |J'|) step² (J'' = −q sin t), or the step or the bracket is
    // within a few ulps of t (not the bisection to a 1e-15 bracket that a zero function tolerance
    // would force).
    double t = (guess > lo && guess < hi) ? guess : 0.5 * (lo + hi);
    for (int it = 0; it < 200; ++it) {
      const double sin_t = std::sin(t);
      const double f = sign * J(t, sin_t);
      if (f == 0.0) {
        break;
      }
      (f < 0.0 ? lo : hi) = t;
      const double df = sign * (q * std::cos(t) - 1.0);
      const double newton = t - f / df;
      const bool is_newton = df > 0.0 && newton > lo && newton < hi;
      const double next = is_newton ? newton : 0.5 * (lo + hi);
      const double step = next - t;
      const double ulps = 2e-16 * std::max(std::abs(t), 1e-3);
      const bool done = (is_newton && q * std::abs(sin_t) * step * step <= 2.0 * df * ulps) ||
                        std::abs(step) <= ulps || hi - lo <= ulps;
      t = next;
      if (done) {
        break;
      }
    }
    out.theta[static_cast<std::size_t>(out.count++)] = t;
  };
  // [max(theta2, −theta_c), min(theta_c, theta1)]: J increasing.
  if (theta1 > theta_c) {
    const double lo = std::max(theta2, -theta_c);
    const double sin_lo = lo == -theta_c ? -sin_c : (lo == 0.0 ? 0.0 : std::sin(lo));
    if (J(lo, sin_lo) < 0.0 && J(theta_c, sin_c) > 0.0) {
      // J(theta1 − x) = x (α − β x/2 + γ x²/6 + O(x³)), α = 1 − q cos theta1, β = q sin theta1,
      // γ = q cos theta1: the front root near theta1 from the quadratic's root, one Newton step on the cubic
      const double alpha = 1.0 - q * c1;
      const double beta = q * s1;
      const double gamma = q * c1;
      double x = 2.0 * alpha / beta;
      const double dg = gamma * x / 3.0 - 0.5 * beta;
      if (dg < 0.0) {
        x -= gamma * x * x / (6.0 * dg);
      }
      solve_in(lo, theta_c, 1.0, theta1 - x);
    }
  }
  // [theta2, −theta_c]: J decreasing.
  if (theta2 < -theta_c) {
    const double a = J(theta2, std::sin(theta2));
    const double b = J(-theta_c, -sin_c);
    if ((a > 0.0) != (b > 0.0) && a != 0.0 && b != 0.0) {
      solve_in(theta2, -theta_c, a < 0.0 ? 1.0 : -1.0, 0.5 * (theta2 - theta_c));
    }
  }
  if (out.count == 2 && out.theta[0] < out.theta[1]) {
    std::swap(out.theta[0], out.theta[1]);
  }
  return out;
}

/// W, H, R (compaction) and T at entry angle theta1 (MODEL.md §4), N points per piece.
/// S: the parameter scalar; T: theta1's scalar (double, Dual for dW/dtheta1, AutoDiff).
template <std::size_t N = default_order, int P = default_power, class S, class T>
auto resultants(const SlipPoint<S>& p, const T& theta1) -> Resultants<T> {
  using std::cos;
  using std::sin;
  detail::Angles<T> g{theta1, T(p.peak * theta1), T(-(p.exit * theta1)), T(0.0), T(0.0)};
  sin_cos(theta1, g.sin1, g.cos1);
  detail::Sums<T> acc;
  const ShearRoots roots = shear_roots(value_of(g.theta1), value_of(g.theta2), value_of(p.slip));

  // Front region: phi in [0, theta1 − theta_m], split at sign changes of j.
  const T front = g.theta1 - g.theta_m;
  if (front > 0.0) {
    double u = 0.0;
    for (int k = 0; k < roots.count; ++k) {  // descending theta: ascending phi
      const double tr = roots.theta[static_cast<std::size_t>(k)];
      if (tr > value_of(g.theta_m) && tr < value_of(g.theta1)) {
        const double u_r = detail::split_u<P>(value_of(g.theta1) - tr, value_of(front));
        detail::front_piece<N, P>(acc, p, g, front, u, u_r);
        u = u_r;
      }
    }
    detail::front_piece<N, P>(acc, p, g, front, u, 1.0);
  }
  // Rear region: d = theta − theta2 in [0, theta_m − theta2], split likewise.
  const T rear = g.theta_m - g.theta2;
  if (rear > 0.0) {
    const T span = g.theta1 - g.theta2;
    const T ratio = front / rear;
    double u = 0.0;
    for (int k = roots.count - 1; k >= 0; --k) {  // ascending theta
      const double tr = roots.theta[static_cast<std::size_t>(k)];
      if (tr > value_of(g.theta2) && tr < value_of(g.theta_m)) {
        const double u_r = detail::split_u<P>(tr - value_of(g.theta2), value_of(rear));
        detail::rear_piece<N, P>(acc, p, g, rear, u, u_r, span, ratio);
        u = u_r;
      }
    }
    detail::rear_piece<N, P>(acc, p, g, rear, u, 1.0, span, ratio);
  }
  const S rb = p.radius * p.width;
  Resultants<T> out;
  out.load = rb * acc.w;
  out.thrust = rb * acc.h;
  out.resistance = rb * acc.r;
  out.torque = rb * p.radius * acc.t;
  return out;
}

/// The lugs' passive thrust at theta1 (MODEL.md §7, the lug_thrust effect): the lug faces, k_g of
/// the contact arc's area b L (k_g ≈ b_L / pitch), carry Rankine's passive pressure at their mean
/// depth, σ_g = ½ γ N_φ (z0 + b_L) + 2 c √N_φ, mobilised as Janosi's law at the exit's shear
/// displacement j_e: H_g = k_g b L σ_g (1 − exp(−|j_e| / K)) sign(j_e), L = r (theta1 − theta2).
/// Tangential at the rim: it adds r H_g to the torque and nothing to W (so theta1 is unchanged).
template <class S, class T>
auto lug_thrust(const SlipPoint<S>& p, const T& theta1, const T& theta2, const T& sinkage) -> T {
  using std::exp;
  using std::sin;
  if (detail::effect_off(p.lug)) return T(0.0);
  const T arc = theta1 - theta2;
  const T j = p.radius * (p.rim * arc - p.q * (sin(theta1) - sin(theta2)));  // the displacement at the exit (§3)
  const T mobilised = p.full_mobilisation ? T(value_of(j) >= 0.0 ? 1.0 : -1.0)
                      : value_of(j) >= 0.0 ? T(1.0 - exp(-(j * p.inv_K)))
                                           : T(exp(j * p.inv_K) - 1.0);
  const T sigma_g = p.lug_gamma * (sinkage + p.lug_height) + p.lug_cohesion;
  return p.lug * p.radius * arc * sigma_g * mobilised;
}

/// The wheel state from the resultants at theta1 (adds sinkage, bulldozing, the lug thrust, DP, DP/W, η).
template <class S, class T>
auto assemble(const SlipPoint<S>& p, const T& theta1, const Resultants<T>& res, const T& load) -> WheelState<T> {
  using std::cos;
  WheelState<T> s;
  s.slip = T(p.slip);
  s.skid = p.skid;
  s.load = load;
  s.theta1 = theta1;
  s.theta_m = p.peak * theta1;
  s.theta2 = 0.0 - p.exit * theta1;  // +0, not -0, when there is no rear region
  const T contact_sinkage = p.radius * (1.0 - cos(theta1));  // z_c, where the rim meets the soil
  const T bulldoze = p.bulldozing * contact_sinkage * contact_sinkage;  // R_b = k_b b z_c²
  // the lugs' passive thrust and the soil they throw (MODEL.md §7, lug_thrust and lug_inertia)
  const T lugs = lug_thrust(p, theta1, s.theta2, contact_sinkage) +
                 (detail::effect_off(p.inertia) ? T(0.0) : T(p.inertia * p.radius * (theta1 - s.theta2)));
  // the rut a slipping rim digs lowers the wheel by k_x |s| z_c more (MODEL.md §7, slip_excavation)
  s.sinkage = detail::effect_off(p.excavation) ? contact_sinkage : T(contact_sinkage * (1.0 + p.excavation));
  s.thrust = res.thrust + lugs;
  s.resistance = res.resistance + bulldoze;
  s.drawbar_pull = s.thrust - s.resistance;
  s.torque = res.torque + p.radius * lugs;
  s.load_check = res.load;
  s.dp_over_w = s.drawbar_pull / load;
  s.has_efficiency = value_of(p.slip) >= 0.0 && value_of(s.torque) > 0.0;
  s.efficiency = s.has_efficiency ? T(s.drawbar_pull * p.q * p.radius / s.torque) : T(0.0);
  return s;
}

/// The full wheel state at a given entry angle: the forward model, no solve (MODEL.md §4, §7).
/// `load` only normalises DP/W; the integral's W is load_check.
template <std::size_t N = default_order, int P = default_power, class S, class T>
auto state_at(const SlipPoint<S>& p, const T& theta1, const T& load) -> WheelState<T> {
  return assemble(p, theta1, resultants<N, P>(p, theta1), load);
}

}  // namespace terra::bekker
