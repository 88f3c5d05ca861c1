// AVX-512 code paths (the renderer's, the banded distance's): the CPU check and the target they are compiled for, as a
// function attribute (VILIVO_AVX512) or over a region of a file (VILIVO_AVX512_BEGIN / _END, put
// after the includes so that no header's code is compiled for it), for GCC and clang alike.
//
// Each AVX-512 path has an SSE2 twin that gives the same bytes (docs/renderer.md, "Determinism"):
// files with floating-point AVX-512 code are compiled with -ffp-contract=off (sim/CMakeLists.txt),
// since the target would otherwise let the compiler fuse a product and a sum into one rounding.
#pragma once

// The CPU has AVX-512 F, BW, DQ and VL (checked once).
inline bool cpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  return has;
}

#define VILIVO_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl")))
#if defined(__clang__)
#define VILIVO_AVX512_BEGIN \
  _Pragma("clang attribute push(__attribute__((target(\"avx512f,avx512bw,avx512dq,avx512vl\"))), apply_to = function)")
#define VILIVO_AVX512_END _Pragma("clang attribute pop")
#else
#define VILIVO_AVX512_BEGIN \
  _Pragma("GCC push_options") _Pragma("GCC target(\"avx512f,avx512bw,avx512dq,avx512vl\")")
#define VILIVO_AVX512_END _Pragma("GCC pop_options")
#endif
