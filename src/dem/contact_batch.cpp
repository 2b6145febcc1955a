// The batch kernel's dispatch: AVX2 where the CPU has it, else one contact at a time.
#include "contact_batch.hpp"

#include "terra/numerics/simd.hpp"

namespace terra::dem::detail {

#if !TERRA_HAVE_SIMD
void run_batch_avx2(ContactBatch& b, const BatchLaw& law, double dt) { run_batch_scalar(b, law, dt); }
#endif

void run_batch(ContactBatch& b, const BatchLaw& law, double dt) {
  if (numerics::simd::available()) run_batch_avx2(b, law, dt);
  else run_batch_scalar(b, law, dt);
}

}  // namespace terra::dem::detail
