#pragma once
// MITRALSPH_PAIR_LOOP marks a flat loop over pairs that the divider bounds (a sqrt and a
// division per pair): GCC builds it for AVX-512, AVX2 and the x86-64 baseline and picks one
// at run time by what the processor has (eight, four or two pairs per instruction). Contraction
// into FMA is off in it, so every build does the same correctly rounded operations and gives
// the same bits (the neighbour and solid-patch tests compare them with the scalar
// expressions). Other compilers (clang, for the fuzz build) and processors get the baseline.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define MITRALSPH_PAIR_LOOP \
  __attribute__((target_clones("avx512f", "avx2", "default"), optimize("fp-contract=off")))
#else
#define MITRALSPH_PAIR_LOOP
#endif
