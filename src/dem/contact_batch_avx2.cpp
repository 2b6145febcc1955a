// The batch kernel of contact_batch.hpp four contacts at a time: compiled for AVX2 (without FMA,
// so that every lane rounds as the scalar law does) and called only where the CPU has AVX2.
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
#pragma GCC target("avx2")
#endif
// The kernel's templates defined here under the target, for the four-lane type only (the scalar
// instantiation is the other translation units').
#include "contact_batch.hpp"

namespace terra::dem::detail {

#if TERRA_HAVE_SIMD
using numerics::simd::v4d;
using numerics::simd::v4i;

template <>
struct Ops<v4d> {
  static auto splat(double x) -> v4d { return v4d{x, x, x, x}; }
  static auto load(const double* p) -> v4d {
    v4d x;
    std::memcpy(&x, p, sizeof x);
    return x;
  }
  static void store(double* p, v4d x) { std::memcpy(p, &x, sizeof x); }
  static auto sqrt(v4d x) -> v4d { return __builtin_ia32_sqrtpd256(x); }
  static auto abs(v4d x) -> v4d {
    constexpr long long magnitude = 0x7fffffffffffffffLL;
    return reinterpret_cast<v4d>(reinterpret_cast<v4i>(x) & v4i{magnitude, magnitude, magnitude, magnitude});
  }
  template <class M>
  static auto any(M mask) -> bool {
    return __builtin_ia32_movmskpd256(reinterpret_cast<v4d>(mask)) != 0;
  }
};

void run_batch_avx2(ContactBatch& b, const BatchLaw& law, double dt) {
  for (std::size_t o = 0; o < b.n; o += 4) batch_lanes<v4d>(b, o, law, dt);
}

void run_batch_avx512(ContactBatch& b, const BatchLaw& law, double dt) {
  // eight lanes while more than four remain, then four (the padding stays below a multiple of 4)
  for (std::size_t o = run_batch_avx512_groups(b, law, dt); o < b.n; o += 4) batch_lanes<v4d>(b, o, law, dt);
}
#endif

}  // namespace terra::dem::detail

#if TERRA_HAVE_SIMD
#pragma GCC pop_options
#endif
