// Private to Deform::Core: where the hand-written x86-64 SIMD paths are compiled.
//
// DEFORM_X86_SIMD is 1 when CMake's DEFORM_ENABLE_SIMD is ON and the compiler accepted a
// test program with AVX2/FMA intrinsics in target("avx2,fma") functions, GCC-style function
// multi-versioning (target_clones) and __builtin_cpu_supports (GCC and Clang on x86-64 ELF).
// Otherwise every path is the portable C++ one: the same results to rounding, tested by the
// CI build that sets DEFORM_ENABLE_SIMD=OFF.
#ifndef deform_DeformSIMD_h
#define deform_DeformSIMD_h

#include <cstddef>

#ifndef DEFORM_X86_SIMD
#define DEFORM_X86_SIMD 0
#endif

#if DEFORM_X86_SIMD
// A function compiled for AVX2 and for the baseline; the loader picks one by CPU.
#define DEFORM_CLONES_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define DEFORM_CLONES_AVX2
#endif

// Inlined into each clone, so that it is compiled for that clone's instructions.
#if defined(__GNUC__)
#define DEFORM_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define DEFORM_ALWAYS_INLINE inline
#endif

// The input of L lanes, x (3 x L, x[c * L + l]), from `used` (1 to L) points given
// row-major; the unused lanes are padded with the last point.
template <std::size_t L>
inline void LoadLanes(const double* points, std::size_t used, double* x)
{
  for (std::size_t l = 0; l < L; ++l)
  {
    const double* p = points + 3 * (l < used ? l : used - 1);
    x[l] = p[0];
    x[L + l] = p[1];
    x[2 * L + l] = p[2];
  }
}

#endif
