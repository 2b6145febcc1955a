// Four doubles at a time for the fast path (x86-64 with AVX2 and FMA, chosen at run time): a GCC
// vector type, the value-and-derivative pair over it, and exp, log, sin, cos from glibc's libmvec
// (the AVX2 variants _ZGVdN4v_*, at most 4 ulp: glibc manual, "Vector Math"). Everything here is
// compiled for AVX2 by a target pragma, so one binary still runs on any x86-64: callers check
// numerics::simd::available() first and take the scalar path otherwise.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define TERRA_HAVE_SIMD 1


namespace terra::numerics::simd {

/// Whether this CPU runs the AVX2 + FMA kernels (checked once).
inline auto available() noexcept -> bool {
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
}

}  // namespace terra::numerics::simd

#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace terra::numerics::simd {
/// Four doubles in one AVX register: + − * / and comparisons lane by lane, `mask ? a : b` selects.
using v4d = double __attribute__((vector_size(32)));
}  // namespace terra::numerics::simd

extern "C" {
terra::numerics::simd::v4d _ZGVdN4v_exp(terra::numerics::simd::v4d);  // NOLINT: glibc libmvec names
terra::numerics::simd::v4d _ZGVdN4v_log(terra::numerics::simd::v4d);  // NOLINT
terra::numerics::simd::v4d _ZGVdN4v_sin(terra::numerics::simd::v4d);  // NOLINT
terra::numerics::simd::v4d _ZGVdN4v_cos(terra::numerics::simd::v4d);  // NOLINT
}

namespace terra::numerics::simd {

inline auto splat(double x) -> v4d { return v4d{x, x, x, x}; }
inline auto load(const double* p) -> v4d {
  v4d x;
  __builtin_memcpy(&x, p, sizeof x);
  return x;
}
inline auto hsum(v4d x) -> double { return (x[0] + x[1]) + (x[2] + x[3]); }
/// Lanes where mask is set take a, the others b (mask: a vector comparison's result).
template <class M>
inline auto select(M mask, v4d a, v4d b) -> v4d {
  return mask ? a : b;
}
inline auto vexp(v4d x) -> v4d { return _ZGVdN4v_exp(x); }
inline auto vlog(v4d x) -> v4d { return _ZGVdN4v_log(x); }
inline auto vsin(v4d x) -> v4d { return _ZGVdN4v_sin(x); }
inline auto vcos(v4d x) -> v4d { return _ZGVdN4v_cos(x); }

/// Four 64-bit integers: the bits of a v4d.
using v4i = long long __attribute__((vector_size(32)));
/// The sign bits of x's lanes (for flip).
inline auto sign_of(v4d x) -> v4i {
  constexpr long long sign = static_cast<long long>(0x8000000000000000ULL);
  return reinterpret_cast<v4i>(x) & v4i{sign, sign, sign, sign};
}
/// x with its sign flipped in the lanes where `sign` (from sign_of) is set: |s| for x = s.
inline auto flip(v4d x, v4i sign) -> v4d { return reinterpret_cast<v4d>(reinterpret_cast<v4i>(x) ^ sign); }

/// Four values and their derivatives with respect to one variable (four terra::Dual side by side).
struct D4 {
  v4d v;
  v4d d;
};
inline auto operator+(D4 a, D4 b) -> D4 { return {a.v + b.v, a.d + b.d}; }
inline auto operator-(D4 a, D4 b) -> D4 { return {a.v - b.v, a.d - b.d}; }
inline auto operator-(D4 a) -> D4 { return {-a.v, -a.d}; }
inline auto operator*(D4 a, D4 b) -> D4 { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline auto operator*(double s, D4 a) -> D4 { return {s * a.v, s * a.d}; }
inline auto operator*(D4 a, double s) -> D4 { return {s * a.v, s * a.d}; }
inline auto operator+(double s, D4 a) -> D4 { return {s + a.v, a.d}; }
inline auto operator-(double s, D4 a) -> D4 { return {s - a.v, -a.d}; }
template <class M>
inline auto select(M mask, D4 a, D4 b) -> D4 { return {select(mask, a.v, b.v), select(mask, a.d, b.d)}; }
inline auto vexp(D4 x) -> D4 {
  const v4d e = vexp(x.v);
  return {e, e * x.d};
}
inline auto vlog(D4 x) -> D4 { return {vlog(x.v), x.d / x.v}; }
/// sin and cos of four angles: for |x| <= pi/4 in all lanes (the rim's half angles, usually)
/// their Taylor polynomials to x^15 and x^16 (remainder below (pi/4)^17/17! = 5e-17, so within
/// an ulp or two of libm), else libmvec's.
inline void vsincos(v4d x, v4d& s, v4d& c) {
  const v4d z = x * x;
  // any lane with x² > (pi/4)²: one compare and the sign bits in one mask (vmovmskpd)
  const v4d big = reinterpret_cast<v4d>(z > splat(0.6168502750680849));
  if (__builtin_expect(__builtin_ia32_movmskpd256(big) != 0, 0)) {
    s = vsin(x);
    c = vcos(x);
    return;
  }
  // sin x = x (1 − z/3! + z²/5! − ...), cos x = 1 − z/2! + z²/4! − ..., Horner in z
  v4d ps = splat(-1.0 / 1307674368000.0);     // −1/15!
  ps = ps * z + 1.0 / 6227020800.0;           // 1/13!
  ps = ps * z - 1.0 / 39916800.0;             // −1/11!
  ps = ps * z + 1.0 / 362880.0;               // 1/9!
  ps = ps * z - 1.0 / 5040.0;                 // −1/7!
  ps = ps * z + 1.0 / 120.0;                  // 1/5!
  ps = ps * z - 1.0 / 6.0;                    // −1/3!
  s = x + x * (z * ps);
  v4d pc = splat(1.0 / 20922789888000.0);     // 1/16!
  pc = pc * z - 1.0 / 87178291200.0;          // −1/14!
  pc = pc * z + 1.0 / 479001600.0;            // 1/12!
  pc = pc * z - 1.0 / 3628800.0;              // −1/10!
  pc = pc * z + 1.0 / 40320.0;                // 1/8!
  pc = pc * z - 1.0 / 720.0;                  // −1/6!
  pc = pc * z + 1.0 / 24.0;                   // 1/4!
  pc = pc * z - 0.5;                          // −1/2!
  c = 1.0 + z * pc;
}
inline void vsincos(D4 x, D4& s, D4& c) {
  v4d sv;
  v4d cv;
  vsincos(x.v, sv, cv);
  s = {sv, cv * x.d};
  c = {cv, -sv * x.d};
}
inline auto flip(D4 x, v4i sign) -> D4 { return {flip(x.v, sign), flip(x.d, sign)}; }
inline auto value(v4d x) -> v4d { return x; }
inline auto value(D4 x) -> v4d { return x.v; }

}  // namespace terra::numerics::simd

#pragma GCC pop_options

#else
#define TERRA_HAVE_SIMD 0
namespace terra::numerics::simd {
inline auto available() noexcept -> bool { return false; }
}  // namespace terra::numerics::simd
#endif
