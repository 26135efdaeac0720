// Runtime dispatch of auto-vectorised pixel loops without -march=native.
//
// MBTRACK_SIMD_CLONES compiles a function twice on x86-64 GCC: for the baseline ISA and for
// x86-64-v3 (AVX2 + FMA); the loader picks one per machine, so binaries stay portable. `flatten`
// inlines every helper into each clone (a helper left out of line would be compiled for the
// baseline only). Loops inside must be branch-free (selects, & and |) to vectorise; the project
// compiles with -fno-math-errno -fno-trapping-math for that. MBTRACK_BASELINE_ISA builds the
// baseline alone, to compare the two paths (scripts/isa_compare.sh).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(MBTRACK_NATIVE) && \
    !defined(MBTRACK_BASELINE_ISA)
#define MBTRACK_SIMD_CLONES __attribute__((target_clones("default", "arch=x86-64-v3"), flatten))
#else
#define MBTRACK_SIMD_CLONES
#endif
