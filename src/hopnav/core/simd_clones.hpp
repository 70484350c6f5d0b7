#pragma once

// HOPNAV_SIMD_CLONES before a function compiles it twice on x86-64, for the
// baseline (SSE2) and for AVX2, and picks the one the CPU runs at load time
// (GCC and Clang function multiversioning). For plain element-wise float
// loops the compiler vectorises: eight lanes instead of four. AVX2 alone
// does not enable fused multiply-add, so both clones round every product
// and sum alike and give the same results to the bit; only loops whose
// order of operations does not depend on the vector width may use it.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(HOPNAV_NO_SIMD_CLONES)
#define HOPNAV_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HOPNAV_SIMD_CLONES
#endif
