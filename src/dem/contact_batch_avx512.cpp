// The batch kernel of contact_batch.hpp eight contacts at a time: compiled for AVX-512F (without
// floating-point contraction: -ffp-contract=off in src/dem/CMakeLists.txt, since AVX-512F has the
// fused multiply-add, so that every lane rounds as the scalar law does) and called only where the
// CPU has AVX-512F. A batch's last four lanes or fewer go through the AVX2 kernel.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "terra/dem/contact.hpp"
#include "terra/numerics/simd.hpp"

#if TERRA_HAVE_SIMD
#pragma GCC push_options
#pragma GCC target("avx512f")
#include <immintrin.h>
#endif
// The kernel's templates defined here under the target, for the eight-lane type only.
#include "contact_batch.hpp"

namespace terra::dem::detail {

#if TERRA_HAVE_SIMD
using v8d = double __attribute__((vector_size(64)));
using v8i = long long __attribute__((vector_size(64)));

template <>
struct Ops<v8d> {
  static auto splat(double x) -> v8d { return v8d{x, x, x, x, x, x, x, x}; }
  static auto load(const double* p) -> v8d {
    v8d x;
    std::memcpy(&x, p, sizeof x);
    return x;
  }
  static void store(double* p, v8d x) { std::memcpy(p, &x, sizeof x); }
  // _mm512_sqrt_pd's pass-through operand is _mm512_undefined_pd (GCC 12 warns of it): x itself,
  // unused under a full mask
  static auto sqrt(v8d x) -> v8d {
    return __builtin_ia32_sqrtpd512_mask(x, x, static_cast<__mmask8>(0xff), _MM_FROUND_CUR_DIRECTION);
  }
  static auto abs(v8d x) -> v8d {
    constexpr long long magnitude = 0x7fffffffffffffffLL;
    return reinterpret_cast<v8d>(reinterpret_cast<v8i>(x) & v8i{magnitude, magnitude, magnitude, magnitude, magnitude,
                                                               magnitude, magnitude, magnitude});
  }
  template <class M>
  static auto any(M mask) -> bool {
    const auto m = reinterpret_cast<__m512i>(mask);
    return _mm512_test_epi64_mask(m, m) != 0;
  }
};

auto run_batch_avx512_groups(ContactBatch& b, const BatchLaw& law, double dt) -> std::size_t {
  std::size_t o = 0;
  for (; o + 4 < b.n; o += 8) batch_lanes<v8d>(b, o, law, dt);
  return o;
}
#endif

}  // namespace terra::dem::detail

#if TERRA_HAVE_SIMD
#pragma GCC pop_options
#endif
