// The fast path of the resultants for double parameters: the same rim points, the same integrand
// and the same sums as resultants<N, P>() in wheel.hpp, four rim points at a time (AVX2 + FMA,
// exp, log, sin and cos from glibc's libmvec), chosen at run time; on a CPU without AVX2 (or a
// compiler other than GCC on x86-64 Linux) it is resultants<N, P>() itself. Only the order of the
// additions and the last bits of the elementary functions differ (libmvec: at most 4 ulp), so
// both agree to about 1e-15 of W (tests/unit/test_quadrature.cpp checks it).
//
// Every angle of the rim scales with theta1 (front = (1 − a) theta1, rear = (a + c) theta1, the
// split points' u fixed as in the Dual pass of resultants()), so each node's derivative with
// respect to theta1 is its value over theta1: dW/dtheta1 comes from the same pass, as a Dual would.
#pragma once

#include <array>
#include <cstddef>

#include "terra/bekker/wheel.hpp"
#include "terra/numerics/dual.hpp"
#include "terra/numerics/simd.hpp"

namespace terra::bekker {

namespace detail {

/// The rim points of one evaluation: front nodes first (psi = phi), then the rear's, padded at the
/// end to a multiple of four with zero-weight points; [0, front_end) are whole groups of front nodes. phi = theta1 − theta, h = phi / 2,
/// g = psi / 2 (the Wong–Reece front-equivalent half angle), w the weight.
template <std::size_t N>
struct RimNodes {
  static constexpr std::size_t region = (3 * N + 3) / 4 * 4;  // at most three pieces per region
  static constexpr std::size_t capacity = 2 * region;
  alignas(32) std::array<double, capacity> phi;  // [0, end) set by push
  alignas(32) std::array<double, capacity> h;  // [0, end) set by push
  alignas(32) std::array<double, capacity> g;  // [0, end) set by push
  alignas(32) std::array<double, capacity> w;  // [0, end) set by push
  std::size_t front_end = 0;  ///< [0, front_end): groups of four front nodes (the front formula)
  std::size_t end = 0;        ///< [front_end, end): the rest (the rear formula; g = h on front nodes)

  void push(double phi_k, double h_k, double g_k, double w_k) {
    phi[end] = phi_k;
    h[end] = h_k;
    g[end] = g_k;
    w[end] = w_k;
    ++end;
  }
  void pad() {
    while (end % 4 != 0) {
      push(0.0, 0.0, 0.0, 0.0);
    }
  }
};

/// The nodes of resultants<N, P>(p, theta1), piece by piece as there.
template <std::size_t N, int P>
void rim_nodes(const SlipPoint<double>& p, double theta1, RimNodes<N>& out) {
  const double theta_m = p.peak * theta1;
  const double theta2 = -(p.exit * theta1);
  const ShearRoots roots = shear_roots(theta1, theta2, p.slip);
  const double front = theta1 - theta_m;
  auto front_piece = [&](double u_lo, double u_hi) {
    for_each_node<N, P>(front, u_lo, u_hi, [&](double phi, double weight) {
      const double h = 0.5 * phi;
      out.push(phi, h, h, weight);
    });
  };
  if (front > 0.0) {
    double u = 0.0;
    for (int k = 0; k < roots.count; ++k) {
      const double tr = roots.theta[static_cast<std::size_t>(k)];
      if (tr > theta_m && tr < theta1) {
        const double u_r = split_u<P>(theta1 - tr, front);
        front_piece(u, u_r);
        u = u_r;
      }
    }
    front_piece(u, 1.0);
  }
  // No padding between the regions: the front nodes past the last full group of four share a
  // group with the first rear nodes and take the rear's formula, which for them (g = h) is the
  // front's: one group fewer than two padded regions.
  out.front_end = out.end / 4 * 4;
  const double rear = theta_m - theta2;
  if (rear > 0.0) {
    const double span = theta1 - theta2;
    const double ratio = front / rear;
    auto rear_piece = [&](double u_lo, double u_hi) {
      for_each_node<N, P>(rear, u_lo, u_hi, [&](double d, double weight) {
        const double phi = span - d;
        out.push(phi, 0.5 * phi, 0.5 * d * ratio, weight);
      });
    };
    double u = 0.0;
    for (int k = roots.count - 1; k >= 0; --k) {
      const double tr = roots.theta[static_cast<std::size_t>(k)];
      if (tr > theta2 && tr < theta_m) {
        const double u_r = split_u<P>(tr - theta2, rear);
        rear_piece(u, u_r);
        u = u_r;
      }
    }
    rear_piece(u, 1.0);
  }
  out.pad();
}

}  // namespace detail

/// What the theta1 solve takes from one evaluation: W with dW/dtheta1, and the values of H, R, T
/// (their derivatives are not needed, so not computed).
struct LoadDual {
  Dual load;
  double thrust = 0.0;
  double resistance = 0.0;
  double torque = 0.0;
};

}  // namespace terra::bekker

#if TERRA_HAVE_SIMD
#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace terra::bekker::detail {

namespace vs = numerics::simd;

// A constant of the lane type: value only, or value and derivative.
inline auto lanes(double v, double /*d*/, vs::v4d* /*tag*/) -> vs::v4d { return vs::splat(v); }
inline auto lanes(double v, double d, vs::D4* /*tag*/) -> vs::D4 { return {vs::splat(v), vs::splat(d)}; }
// A node quantity x (its derivative: x / theta1).
inline auto node(vs::v4d x, vs::v4d /*inv_t*/, vs::v4d* /*tag*/) -> vs::v4d { return x; }
inline auto node(vs::v4d x, vs::v4d inv_t, vs::D4* /*tag*/) -> vs::D4 { return {x, x * inv_t}; }
// A node quantity from its value at theta1 = 1, x = theta1 xu (its derivative: xu).
inline auto unit_node(vs::v4d xu, vs::v4d t, vs::v4d* /*tag*/) -> vs::v4d { return xu * t; }
inline auto unit_node(vs::v4d xu, vs::v4d t, vs::D4* /*tag*/) -> vs::D4 { return {xu * t, xu}; }

// The sums of W (X: its lanes, with or without dW/dtheta1) and of H, R, T (Y: X, or only the values).
template <class X, class Y = X>
struct Acc4 {
  X w;
  Y h, r, t;
};
// The part of a lane quantity that an accumulator of type Y keeps: all of it, or its value.
inline auto keep(vs::v4d x, vs::v4d* /*tag*/) -> vs::v4d { return x; }
inline auto keep(vs::D4 x, vs::D4* /*tag*/) -> vs::D4 { return x; }
inline auto keep(vs::D4 x, vs::v4d* /*tag*/) -> vs::v4d { return x.v; }

// Four rim points: add_point() of wheel.hpp, lane by lane.
template <bool Front, class X, class Y>
__attribute__((always_inline)) inline void add_points(Acc4<X, Y>& acc, const SlipPoint<double>& p, X sin1, X cos1, X phi, X h, X g, X w) {
  X sh, ch;
  vs::vsincos(h, sh, ch);
  X s_psi = sh;
  X c_psi = ch;
  if constexpr (!Front) {
    vs::vsincos(g, s_psi, c_psi);
  }
  const X sin_phi = 2.0 * (sh * ch);
  const X omc = 2.0 * (sh * sh);
  const X cos_t = cos1 - cos1 * omc + sin1 * sin_phi;
  const X sin_t = sin1 - sin1 * omc - cos1 * sin_phi;
  const X dsin = 2.0 * (sh * (cos1 * ch + sin1 * sh));
  const X dcos = 2.0 * (s_psi * (sin1 * c_psi - cos1 * s_psi));
  const vs::v4d zero = vs::splat(0.0);
  const auto carries = vs::value(dcos) > zero;
  const X one = lanes(1.0, 0.0, static_cast<X*>(nullptr));
  const X none = lanes(0.0, 0.0, static_cast<X*>(nullptr));
  const X sigma = vs::select(carries, p.k_r * vs::vexp(p.n * vs::vlog(vs::select(carries, dcos, one))), none);
  const X j = p.radius * (p.rim * phi - p.q * dsin);
  const vs::v4i back = vs::sign_of(vs::value(j));  // the shear acts backwards where j < 0
  const X aj = vs::flip(j, back);                    // |j|
  const X strength = p.cohesion + sigma * p.tan_phi;
  const X tau_abs = p.full_mobilisation ? strength : X(strength * (1.0 - vs::vexp(aj * (-p.inv_K))));
  const X tau = vs::flip(tau_abs, back);
  acc.w = acc.w + w * (sigma * cos_t + tau * sin_t);
  Y* const kept = nullptr;
  const Y wk = keep(w, kept);
  const Y tk = keep(tau, kept);
  acc.h = acc.h + wk * (tk * keep(cos_t, kept));
  acc.r = acc.r + wk * (keep(sigma, kept) * keep(sin_t, kept));
  acc.t = acc.t + wk * tk;
}

// Unit: nd holds the nodes at theta1 = 1 (scaled here), else at theta1.
template <std::size_t N, class X, class Y = X, bool Unit = false>
inline auto sum_nodes(const SlipPoint<double>& p, double theta1, const RimNodes<N>& nd) -> Acc4<X, Y> {
  X* const tag = nullptr;
  Y* const ytag = nullptr;
  double s1 = 0.0;
  double c1 = 0.0;
  sin_cos(theta1, s1, c1);
  const X sin1 = lanes(s1, c1, tag);
  const X cos1 = lanes(c1, -s1, tag);
  const vs::v4d inv_t = vs::splat(1.0 / theta1);
  const vs::v4d t = vs::splat(theta1);
  auto at = [&](const double* x) -> X {
    if constexpr (Unit) {
      return unit_node(vs::load(x), t, tag);
    } else {
      return node(vs::load(x), inv_t, tag);
    }
  };
  Acc4<X, Y> acc{lanes(0.0, 0.0, tag), lanes(0.0, 0.0, ytag), lanes(0.0, 0.0, ytag), lanes(0.0, 0.0, ytag)};
  for (std::size_t k = 0; k < nd.front_end; k += 4) {
    const X h = at(&nd.h[k]);
    add_points<true>(acc, p, sin1, cos1, at(&nd.phi[k]), h, h, at(&nd.w[k]));
  }
  for (std::size_t k = nd.front_end; k < nd.end; k += 4) {
    add_points<false>(acc, p, sin1, cos1, at(&nd.phi[k]), at(&nd.h[k]), at(&nd.g[k]), at(&nd.w[k]));
  }
  return acc;
}

template <std::size_t N, int P>
auto resultants_avx2(const SlipPoint<double>& p, double theta1) -> Resultants<double> {
  RimNodes<N> nd;
  rim_nodes<N, P>(p, theta1, nd);
  const Acc4<vs::v4d> a = sum_nodes<N, vs::v4d>(p, theta1, nd);
  const double rb = p.radius * p.width;
  return {rb * vs::hsum(a.w), rb * vs::hsum(a.h), rb * vs::hsum(a.r), rb * p.radius * vs::hsum(a.t)};
}

template <std::size_t N, int P>
auto resultants_avx2_dual(const SlipPoint<double>& p, double theta1) -> Resultants<Dual> {
  RimNodes<N> nd;
  rim_nodes<N, P>(p, theta1, nd);
  const Acc4<vs::D4> a = sum_nodes<N, vs::D4>(p, theta1, nd);
  const double rb = p.radius * p.width;
  auto sum = [](const vs::D4& x, double s) { return Dual(s * vs::hsum(x.v), s * vs::hsum(x.d)); };
  return {sum(a.w, rb), sum(a.h, rb), sum(a.r, rb), sum(a.t, rb * p.radius)};
}

// W with dW/dtheta1, H, R, T from the nodes nd (Unit: nd at theta1 = 1, else at theta1).
template <std::size_t N, bool Unit>
auto load_dual_from(const SlipPoint<double>& p, double theta1, const RimNodes<N>& nd) -> LoadDual {
  const Acc4<vs::D4, vs::v4d> a = sum_nodes<N, vs::D4, vs::v4d, Unit>(p, theta1, nd);
  const double rb = p.radius * p.width;
  return {Dual(rb * vs::hsum(a.w.v), rb * vs::hsum(a.w.d)), rb * vs::hsum(a.h), rb * vs::hsum(a.r),
          rb * p.radius * vs::hsum(a.t)};
}

template <std::size_t N, bool Unit>
auto values_from(const SlipPoint<double>& p, double theta1, const RimNodes<N>& nd) -> Resultants<double> {
  const Acc4<vs::v4d> a = sum_nodes<N, vs::v4d, vs::v4d, Unit>(p, theta1, nd);
  const double rb = p.radius * p.width;
  return {rb * vs::hsum(a.w), rb * vs::hsum(a.h), rb * vs::hsum(a.r), rb * p.radius * vs::hsum(a.t)};
}

template <std::size_t N, int P>
auto resultants_avx2_load_dual(const SlipPoint<double>& p, double theta1) -> LoadDual {
  RimNodes<N> nd;
  rim_nodes<N, P>(p, theta1, nd);
  return load_dual_from<N, false>(p, theta1, nd);
}

}  // namespace terra::bekker::detail

#pragma GCC pop_options
#endif

namespace terra::bekker {

/// resultants<N, P>(p, theta1) for double parameters, on the fast path where the CPU has it.
template <std::size_t N = default_order, int P = default_power>
auto fast_resultants(const SlipPoint<double>& p, double theta1) -> Resultants<double> {
#if TERRA_HAVE_SIMD
  if (numerics::simd::available()) {
    return detail::resultants_avx2<N, P>(p, theta1);
  }
#endif
  return resultants<N, P>(p, theta1);
}

/// The same with dW/dtheta1 (and dH, dR, dT): resultants<N, P>(p, Dual(theta1, 1)).
template <std::size_t N = default_order, int P = default_power>
auto fast_resultants_dual(const SlipPoint<double>& p, double theta1) -> Resultants<Dual> {
#if TERRA_HAVE_SIMD
  if (numerics::simd::available()) {
    return detail::resultants_avx2_dual<N, P>(p, theta1);
  }
#endif
  return resultants<N, P>(p, Dual(theta1, 1.0));
}

/// W with dW/dtheta1 and the values of H, R, T: fast_resultants_dual without the derivatives of
/// H, R and T (the same values).
template <std::size_t N = default_order, int P = default_power>
auto fast_load_dual(const SlipPoint<double>& p, double theta1) -> LoadDual {
#if TERRA_HAVE_SIMD
  if (numerics::simd::available()) {
    return detail::resultants_avx2_load_dual<N, P>(p, theta1);
  }
#endif
  const Resultants<Dual> r = resultants<N, P>(p, Dual(theta1, 1.0));
  return {r.load, r.thrust.v, r.resistance.v, r.torque.v};
}

/// The evaluations of the theta1 solve at one slip point. Where j keeps its sign on the rim (slip
/// >= 0: no split of the pieces), every rim angle and weight is theta1 times its value at theta1 = 1,
/// so the nodes are made once here and scaled in each evaluation (the same rule: the sums agree with
/// resultants<N, P>() to round-off); in skid, where the split points move with theta1, each
/// evaluation makes its own.
template <std::size_t N = default_order, int P = default_power>
class FastRim {
 public:
  explicit FastRim(const SlipPoint<double>& p) : p_(p) {
#if TERRA_HAVE_SIMD
    // shear_roots finds none: driving, or the locked wheel (j = −q (sin theta1 − sin theta) <= 0)
    unit_ = numerics::simd::available() && (!(1.0 - p.slip > 1.0) || p.rim == 0.0);
    if (unit_) {
      detail::rim_nodes<N, P>(p_, 1.0, nodes_);
    }
#endif
  }
  /// fast_load_dual(p, theta1)
  [[nodiscard]] auto load_dual(double theta1) const -> LoadDual {
#if TERRA_HAVE_SIMD
    if (unit_) {
      return detail::load_dual_from<N, true>(p_, theta1, nodes_);
    }
#endif
    return fast_load_dual<N, P>(p_, theta1);
  }
  /// fast_resultants(p, theta1)
  [[nodiscard]] auto values(double theta1) const -> Resultants<double> {
#if TERRA_HAVE_SIMD
    if (unit_) {
      return detail::values_from<N, true>(p_, theta1, nodes_);
    }
#endif
    return fast_resultants<N, P>(p_, theta1);
  }

 private:
  SlipPoint<double> p_;  // a copy: a FastRim may outlive the argument
  bool unit_ = false;
  detail::RimNodes<N> nodes_;  // made only where unit_ (not zeroed: 2.8 kB a solve)
};

}  // namespace terra::bekker
