// Runtime dispatch of auto-vectorised pixel loops without -march=native.
//
// MBTRACK_SIMD_CLONES compiles a function three times on x86-64 GCC: for the baseline ISA, for
// x86-64-v3 (AVX2 + FMA) and for x86-64-v4 (AVX-512: 32 vector registers and mask registers; GCC
// keeps 256-bit vectors there, which suits the 8-pixel chunks of the rasterizers); the loader
// picks one per machine, so binaries stay portable. `flatten`
// inlines every helper into each clone (a helper left out of line would be compiled for the
// baseline only). Loops inside must be branch-free (selects, & and |) to vectorise; the project
// compiles with -fno-math-errno -fno-trapping-math for that. MBTRACK_BASELINE_ISA builds the
// baseline alone, to compare the two paths (scripts/isa_compare.sh).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(MBTRACK_NATIVE) && \
    !defined(MBTRACK_BASELINE_ISA)
#define MBTRACK_SIMD_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"), flatten))
#else
#define MBTRACK_SIMD_CLONES
#endif
