/*
 * rng.c - xoshiro256** with splitmix64 seeding (public-domain algorithms by
 * Blackman and Vigna, written here from their description).
 */
#include "rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

void rgrng_seed(rg_rng *g, uint64_t seed)
{
    uint64_t x = seed;
    for (int k = 0; k < 4; k++) g->s[k] = splitmix64(&x);
}

uint64_t rgrng_next(rg_rng *g)
{
    uint64_t *s = g->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double rgrng_uniform(rg_rng *g)
{
    return (double)(rgrng_next(g) >> 11) * 0x1.0p-53;
}

double rgrng_normal(rg_rng *g)
{
    double u, v, s;
    do {
        u = 2.0 * rgrng_uniform(g) - 1.0;
        v = 2.0 * rgrng_uniform(g) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    return u * sqrt(-2.0 * log(s) / s);
}
