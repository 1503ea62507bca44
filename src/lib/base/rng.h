/*
 * rng.h - deterministic pseudo-random numbers (prefix rgrng_).
 *
 * xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64, so that one
 * 64-bit seed gives the same stream on every machine; the whole state is the
 * plain struct below, which a checkpoint can store and restore as is.
 */
#ifndef RG_RNG_H
#define RG_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s[4]; /* xoshiro256** state, never all zero */
} rg_rng;

void rgrng_seed(rg_rng *g, uint64_t seed);
uint64_t rgrng_next(rg_rng *g);
/* uniform on [0, 1) with 53 random bits */
double rgrng_uniform(rg_rng *g);
/* standard normal (Marsaglia polar method, no cached second value) */
double rgrng_normal(rg_rng *g);

#endif
