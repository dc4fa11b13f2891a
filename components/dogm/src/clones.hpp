// RDOGM_CLONES: an AVX2 version of a hot function besides the baseline one (GCC function
// multi-versioning, picked at load time by the CPU). AVX2 without FMA and -ffp-contract=off for the
// core: the same IEEE operations in the same order, so the same results on every CPU.
#pragma once

// Not under ThreadSanitizer: the clones' ifunc resolvers run during relocation, before the TSan
// runtime is initialised, and the instrumented resolver crashes the program at load.
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__clang__) && \
    !defined(__SANITIZE_THREAD__)
#define RDOGM_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RDOGM_CLONES
#endif
