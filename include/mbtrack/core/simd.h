// Runtime dispatch of auto-vectorised pixel loops without -march=native.
//
// MBTRACK_SIMD_CLONES compiles a function three times on x86-64 GCC: for the baseline ISA, for
// x86-64-v3 (AVX2 + FMA) and for x86-64-v4 (AVX-512: 32 vector registers, mask registers); the
// loader picks one per machine, so binaries stay portable. `flatten`
// inlines every helper into each clone (a helper left out of line would be compiled for the
// baseline only). Loops inside must be branch-free (selects, & and |) to vectorise; the project
// compiles with -fno-math-errno -fno-trapping-math for that. MBTRACK_BASELINE_ISA builds the
// baseline alone, to compare the two paths (scripts/isa_compare.sh).
//
// MBTRACK_WIDE_SIMD compiles one function for x86-64-v4 (AVX-512) with 512-bit vectors preferred.
// GCC's clones (and -march=x86-64-v4) keep 256-bit vectors, and a target_clones entry cannot ask
// for more, so a kernel whose loops are written for 16 lanes gets its own variant under this
// attribute, called only when WideSimdAvailable(). MBTRACK_HAS_WIDE_SIMD says whether the build
// has such variants at all.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(MBTRACK_NATIVE) && \
    !defined(MBTRACK_BASELINE_ISA)
#define MBTRACK_SIMD_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"), flatten))
#define MBTRACK_WIDE_SIMD __attribute__((target("arch=x86-64-v4,prefer-vector-width=512"), flatten))
#define MBTRACK_HAS_WIDE_SIMD 1
#else
#define MBTRACK_SIMD_CLONES
#define MBTRACK_HAS_WIDE_SIMD 0
#endif

namespace mbtrack {

/// True when this build has MBTRACK_WIDE_SIMD variants and this CPU runs them (AVX-512 F, BW,
/// CD, DQ, VL: x86-64-v4).
inline bool WideSimdAvailable() {
#if MBTRACK_HAS_WIDE_SIMD
  static const bool available = __builtin_cpu_supports("x86-64-v4");
  return available;
#else
  return false;
#endif
}

}  // namespace mbtrack
