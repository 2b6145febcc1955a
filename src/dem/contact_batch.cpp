// The batch kernel's dispatch: AVX-512F (eight lanes) or AVX2 (four) where the CPU has it, else one
// contact at a time.
#include "contact_batch.hpp"

#include "terra/numerics/simd.hpp"

namespace terra::dem::detail {

#if !TERRA_HAVE_SIMD
void run_batch_avx2(ContactBatch& b, const BatchLaw& law, double dt) { run_batch_scalar(b, law, dt); }
void run_batch_avx512(ContactBatch& b, const BatchLaw& law, double dt) { run_batch_scalar(b, law, dt); }
auto avx512_available() noexcept -> bool { return false; }
#else
auto avx512_available() noexcept -> bool {
  static const bool ok = numerics::simd::available() && __builtin_cpu_supports("avx512f");
  return ok;
}
#endif

auto batch_lanes() noexcept -> int {
  if (avx512_available()) return 8;
  return numerics::simd::available() ? 4 : 1;
}

void run_batch(ContactBatch& b, const BatchLaw& law, double dt) {
  switch (batch_lanes()) {
    case 8: run_batch_avx512(b, law, dt); break;
    case 4: run_batch_avx2(b, law, dt); break;
    default: run_batch_scalar(b, law, dt);
  }
}

}  // namespace terra::dem::detail
