// SPDX-License-Identifier: BSD-3-Clause
// Element-wise kernels of the hull's strip integrals, compiled for several x86-64 instruction
// sets and chosen when the library loads (function multi-versioning), so that the portable build
// uses the machine's widest vectors where the strip loops spend their time. Each kernel is an
// operation IEEE 754 rounds correctly (square root, division), with no contraction into fused
// multiply-adds: every version gives the same bits as the scalar loop.
#pragma once

#include <cstddef>

namespace subsim::vecmath {

// out[i] = √(in[i]) for i < n.
void sqrt_all(const double* in, double* out, std::size_t n);

// out[i] = 1 / in[i] where in[i] > 0, and 0 elsewhere, for i < n.
void reciprocal_or_zero(const double* in, double* out, std::size_t n);

}  // namespace subsim::vecmath
