// Where the hot loops get an AVX2 version beside the default one (function multiversioning:
// GCC's and Clang's target_clones, chosen at load time by the CPU). Only on x86 with those
// compilers; elsewhere (aarch64, say) the plain version alone, which computes the same values on
// x86 (the clones use no FMA). Internal to the libraries' sources.
#pragma once

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define GRASPSYNTH_X86_SIMD 1
#define GRASPSYNTH_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GRASPSYNTH_X86_SIMD 0
#define GRASPSYNTH_AVX2_CLONES
#endif
