// RDOGM_CLONES: an AVX2 version of a hot function besides the baseline one (GCC function
// multi-versioning, picked at load time by the CPU). AVX2 without FMA and -ffp-contract=off for the
// core: the same IEEE operations in the same order, so the same results on every CPU.
#pragma once

#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__clang__)
#define RDOGM_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RDOGM_CLONES
#endif
