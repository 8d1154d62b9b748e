// SPDX-License-Identifier: BSD-3-Clause
// Element-wise kernels of the strip integrals (model/vector_math.h). The clones are AVX-512F,
// AVX2 and the default (SSE2); none of them contracts, since the kernels hold a single operation.
#include "model/vector_math.h"

#include <cmath>

#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define SUBSIM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef SUBSIM_CLONES
#define SUBSIM_CLONES
#endif

namespace subsim::vecmath {

SUBSIM_CLONES void sqrt_all(const double* in, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::sqrt(in[i]);
}

SUBSIM_CLONES void reciprocal_or_zero(const double* in, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = in[i] > 0.0 ? 1.0 / in[i] : 0.0;
}

}  // namespace subsim::vecmath
