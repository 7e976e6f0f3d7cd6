// Private to Deform::Core: where the hand-written x86-64 SIMD paths are compiled.
//
// DEFORM_X86_SIMD is 1 when CMake's DEFORM_ENABLE_SIMD is ON and the compiler accepted a
// test program with AVX2/FMA intrinsics in target("avx2,fma") functions, GCC-style function
// multi-versioning (target_clones) and __builtin_cpu_supports (GCC and Clang on x86-64 ELF).
// Otherwise every path is the portable C++ one: the same results to rounding, tested by the
// CI build that sets DEFORM_ENABLE_SIMD=OFF.
#ifndef deform_DeformSIMD_h
#define deform_DeformSIMD_h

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

#endif
